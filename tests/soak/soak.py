"""Endurance soak of the lock-step over DDS (not a CI test: 10^6 steps take 7 min on an
idle 2-core machine, over an hour on a loaded one).

Runs the seven node processes and a recorder (`ornithopter run --transport dds-record`)
on loopback (`ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST`) for `--steps` lock-step steps and
checks:
- no step lost, duplicated or reordered: the recorder's CSV (read from a FIFO, never
  stored) has exactly the rows k = 0..=N in order, t_k = k·h (and every node checks its
  own input stamps, a gap being fatal: docs/ros.md, "The lock-step protocol");
- every process ends with status 0 (`finished at step N`);
- the resident memory (VmRSS) of every process stays flat after the warm-up (the first
  `--warmup` share of the steps, at least the 1 024 steps that fill the lock-step
  history): its largest value in the second half of the rest is within 10 % of its largest
  value in the first half.

    python3 -m tests.soak.soak [--steps 1000000] [--domain 77] [--step-s 0.001]

Prints the figures (steps/s, RSS per process at warm-up and its maximum after) recorded in
docs/ros.md, section "Faults". Every process is stopped at the end, also on failure.
"""

from __future__ import annotations

import argparse
import os
import pathlib
import signal
import subprocess
import sys
import tempfile
import threading
import time

from ..children import die_with_parent

REPO = pathlib.Path(__file__).resolve().parents[2]
PARAMS_FILE = REPO / "config" / "ornithopter.yaml"
NODES = [
    ("motor_node", "/left", "/left/motor"),
    ("motor_node", "/right", "/right/motor"),
    ("wing_node", "/left", "/left/wing"),
    ("wing_node", "/right", "/right/wing"),
    ("body_node", None, "/body"),
    ("aggregator_node", None, "/aggregator"),
    ("sim_clock_node", None, "/sim_clock"),
]


def bin_dir() -> pathlib.Path:
    env = os.environ.get("ORNITHOPTER_BIN_DIR")
    if env:
        return pathlib.Path(env)
    return pathlib.Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target")) / "release"


def rss_kib(pid: int) -> int | None:
    try:
        for line in open(f"/proc/{pid}/status"):
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    except OSError:
        return None
    return None


class Rows(threading.Thread):
    """Reads the recorder's CSV from a FIFO and checks t_k = k·h, k = 0, 1, 2, …"""

    def __init__(self, fifo: pathlib.Path, h_ns: int):
        super().__init__(daemon=True)
        self.fifo, self.h_ns = fifo, h_ns
        self.rows = 0
        self.violations: list[str] = []

    def run(self) -> None:
        with open(self.fifo) as f:
            f.readline()  # header
            for line in f:
                t_s = float(line.split(",", 1)[0])
                # t_k is k·h in integer ns printed in seconds: the nearest step must be k.
                k = round(t_s * 1e9 / self.h_ns)
                if k != self.rows and len(self.violations) < 20:
                    kind = ("duplicated/reordered" if k < self.rows else "lost")
                    self.violations.append(f"row {self.rows}: step {k} ({kind})")
                self.rows += 1


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--steps", type=int, default=1_000_000)
    ap.add_argument("--domain", type=int, default=77)
    ap.add_argument("--step-s", type=float, default=0.001)
    ap.add_argument("--warmup", type=float, default=0.1, help="share of the steps (0.1)")
    ap.add_argument("--sample-s", type=float, default=2.0, help="RSS sampling period")
    a = ap.parse_args(argv)
    h_ns = round(a.step_s * 1e9)
    duration = a.steps * h_ns / 1e9
    params = {"sim.duration_s": repr(duration), "sim.step_s": repr(a.step_s)}
    work = pathlib.Path(tempfile.mkdtemp(prefix="orn-soak-"))
    fifo = work / "frames.csv"
    os.mkfifo(fifo)
    env = {k: v for k, v in os.environ.items() if not k.startswith("ROS_")}
    env.update({"ROS_DOMAIN_ID": str(a.domain), "ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST",
                "RUST_LOG": "warn,rustdds=off", "NO_COLOR": "1",
                "ORNITHOPTER_CHECKPOINT_DIR": str(work / "checkpoints")})
    procs: dict[str, subprocess.Popen] = {}

    def start(name: str, argv: list[str]) -> None:
        log = open(work / (name.strip("/").replace("/", "_") + ".log"), "wb")
        procs[name] = subprocess.Popen(argv, stdout=log, stderr=subprocess.STDOUT,
                                       stdin=subprocess.DEVNULL, env=env,
                                       start_new_session=True, preexec_fn=die_with_parent())

    overrides = [x for k, v in params.items() for x in ("-p", f"{k}:={v}")]
    rows = Rows(fifo, h_ns)
    samples: list[tuple[int, dict[str, int]]] = []  # (rows so far, RSS KiB per process)
    t0 = time.monotonic()
    try:
        for binary, ns, fqn in NODES:
            argv = [str(bin_dir() / binary)]
            if binary == "sim_clock_node":
                argv += ["--expect", "/suite_observer"]
            argv += ["--ros-args", *(["-r", f"__ns:={ns}"] if ns else []),
                     "--params-file", str(PARAMS_FILE), *overrides]
            start(fqn, argv)
        start("/suite_observer", [str(bin_dir() / "ornithopter"), "run", "--quiet",
                                  "--transport", "dds-record", str(PARAMS_FILE),
                                  *[x for k, v in params.items() for x in ("--set", f"{k}={v}")],
                                  "--csv", str(fifo)])
        rows.start()
        # Bounded: at least 50 steps/s, else the soak is not measuring anything useful.
        limit_s = 120 + a.steps / 50
        while any(p.poll() is None for p in procs.values()):
            if time.monotonic() - t0 > limit_s:
                print(f"soak: still running after {limit_s:.0f} s", file=sys.stderr)
                return 1
            samples.append((rows.rows, {n: r for n, p in procs.items()
                                        if (r := rss_kib(p.pid)) is not None}))
            time.sleep(a.sample_s)
        wall = time.monotonic() - t0
        rows.join(timeout=30)
    finally:
        for p in procs.values():
            if p.poll() is None:
                os.killpg(p.pid, signal.SIGTERM)
        for p in procs.values():
            try:
                p.wait(timeout=3)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait(timeout=5)

    ok = True
    statuses = {n: p.returncode for n, p in procs.items()}
    if any(s != 0 for s in statuses.values()):
        print(f"exit statuses: {statuses} (logs in {work})")
        ok = False
    expected_rows = a.steps + 1
    print(f"steps: {rows.rows} rows of {expected_rows} expected, "
          f"{len(rows.violations)} sequence violations {rows.violations[:5]}")
    ok &= rows.rows == expected_rows and not rows.violations
    print(f"wall time {wall:.0f} s, {rows.rows / wall:.0f} steps/s")
    warm_rows = max(a.warmup * a.steps, 2048)  # the lock-step history (1 024) full
    warm = next((s for r, s in samples if r >= warm_rows), None)
    if warm is None:
        print("no RSS sample after the warm-up")
        return 1
    # The RSS of every process at each tenth of the run, to tell a fill from a leak.
    marks = [next((s for r, s in samples if r >= f * a.steps / 10), None) for f in range(1, 11)]
    print("RSS, MiB, at 10 %, 20 %, ..., 100 % of the steps:")
    for name in procs:
        series = [f"{m[name] / 1024:.1f}" if m and name in m else "-" for m in marks]
        print(f"  {name}: {' '.join(series)}")
    # Flat = the peak footprint does not grow: the largest RSS in the second half of the
    # run after the warm-up is within 10 % of the largest in the first half (a leak grows
    # it steadily; the allocator's swings of a few MiB come and go in both halves).
    print("| process | RSS at warm-up, MiB | max, 1st half after, MiB | max, 2nd half, MiB "
          "| growth |")
    print("|---|---|---|---|---|")
    mid_rows = (warm_rows + a.steps) / 2
    for name in procs:
        first = [s[name] for r, s in samples if warm_rows <= r < mid_rows and name in s]
        second = [s[name] for r, s in samples if r >= mid_rows and name in s]
        if name not in warm or not first or not second:
            print(f"| {name} | too few RSS samples | | | |")
            ok = False
            continue
        growth = max(second) / max(first) - 1
        ok &= growth <= 0.10
        print(f"| {name} | {warm[name] / 1024:.1f} | {max(first) / 1024:.1f} | "
              f"{max(second) / 1024:.1f} | {growth * 100:+.1f} % |")
    print("soak passed" if ok else f"soak FAILED (logs in {work})")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
