"""The fault scenarios on the hosts of `netns.py`, each compared with the embedded run.

`python3 -m tests.hosts.faults [--domain 75] [SCENARIO ...]` runs them (root) and prints
the table of docs/ros.md, section "Faults"; `tests/hosts/test_hosts.py` runs the same
scenarios under pytest. Every wait is bounded; every namespace and process is removed
at the end of each scenario, also on failure.
"""

from __future__ import annotations

import argparse
import os
import pathlib
import re
import sys
import tempfile
import time
from dataclasses import dataclass

from tests.hosts.netns import Hosts, NODES, embedded_csv, install_sigterm_cleanup, stepping_time

#: Flat out: 0.05 s of sim time at h = 0.5 ms, 101 steps (a lost sample on the critical
#: path costs about one RustDDS heartbeat period, 0.1 s: loss runs are kept short).
FLAT = {"sim.duration_s": "0.05", "sim.step_s": "0.0005"}
#: Paced, so a fault lands mid-run: 1.5 s at h = 1 ms (1 501 steps) at half real time
#: (≥ 3 s of stepping).
PACED = {"sim.duration_s": "1.5", "sim.step_s": "0.001", "sim.realtime_factor": "0.5"}
#: The sim clock's stall timeout (its default), s.
STALL_S = 3.0
#: The host cut off in the partition scenarios, and its node.
CUT_HOST = "left-wing"
#: The sim clock's stall timeout in the loss runs, s: at 20 % loss on every packet (data,
#: heartbeats and acknowledgements alike) the repair of one sample has taken more than the
#: default 3 s on the loaded 2-core machine (a recorder stalled at step 0 once and at step
#: 44 once in six CI runs), which the clock then reports as a stall; a user on such a
#: network raises `--stall-timeout` the same way. The cut scenarios keep the default.
LOSS_STALL_S = 10.0
#: Bound on any one run, s (discovery included).
RUN_LIMIT_S = 120.0


@dataclass
class Outcome:
    """What one scenario did."""
    name: str
    expected: str
    observed: str
    ok: bool
    stepping_s: float | None = None
    detail: str = ""


def _csv_check(csv: pathlib.Path, reference: bytes) -> str:
    if not csv.exists():
        return "no CSV written"
    got = csv.read_bytes()
    if got == reference:
        rows = got.count(b"\n") - 1
        return f"CSV identical ({rows} rows)"
    return f"CSV differs ({len(got)} vs {len(reference)} bytes)"


def _failures(hosts: Hosts) -> str:
    """Each host's last errors; for a process still running, its last log line and where
    its threads are (a hang is named by its stack, not only by the timeout it caused)."""
    lines = []
    for h, p in hosts.procs.items():
        text = p.text().splitlines()
        tail = [l for l in text if "ERROR" in l or "failed" in l][-2:]
        if tail:
            lines.append(f"{h}: " + " | ".join(t[-200:] for t in tail))
        if p.popen.poll() is None:
            last = text[-1][-200:] if text else "(nothing logged)"
            lines.append(f"{h} still running, last line: {last}")
            stacks = hosts.stacks(h)
            if stacks:
                lines.append(f"{h} threads:\n{stacks}")
    return "\n".join(lines)


def complete_run(domain: int, work: pathlib.Path, name: str, params: dict[str, str],
                 reference: bytes, loss: int = 0, cut_s: float = 0.0) -> Outcome:
    """A run that must complete with the embedded CSV: optional loss on every host, or
    `CUT_HOST` cut off for `cut_s` one second into the stepping."""
    with Hosts(domain, work / name) as hosts:
        if loss:
            hosts.loss(loss)
        csv = work / name / "hosts.csv"
        clock_args = ["--stall-timeout", str(LOSS_STALL_S)] if loss else []
        hosts.start_suite(params, clock_args=clock_args, csv=csv)
        if cut_s:
            if hosts.wait_for_line("sim-clock", r"running from step 0", RUN_LIMIT_S) is None:
                return Outcome(name, "", "never started", False, detail=_failures(hosts))
            time.sleep(1.0)
            hosts.cut(CUT_HOST)
            time.sleep(cut_s)
            hosts.restore(CUT_HOST)
        status = hosts.wait_all(RUN_LIMIT_S)
        left = hosts.running()
        csv_text = _csv_check(csv, reference)
        ok = all(s == 0 for s in status.values()) and not left and csv_text.startswith(
            "CSV identical")
        observed = f"{csv_text}; exit statuses {sorted(set(status.values()), key=str)}"
        if left:
            observed += f"; still running on {left}"
        return Outcome(name, "completes, CSV identical", observed, ok,
                       stepping_time(hosts.procs["sim-clock"].text()),
                       "" if ok else _failures(hosts))


def long_cut(domain: int, work: pathlib.Path, name: str = "cut-long") -> Outcome:
    """`CUT_HOST` cut off for longer than the stall timeout: the sim clock fails the run
    naming its node within the timeout + 1 s, and every process on every host exits."""
    node = NODES[CUT_HOST][2]
    with Hosts(domain, work / name) as hosts:
        hosts.start_suite(PACED)
        if hosts.wait_for_line("sim-clock", r"running from step 0", RUN_LIMIT_S) is None:
            return Outcome(name, "", "never started", False, detail=_failures(hosts))
        time.sleep(1.0)
        hosts.cut(CUT_HOST)
        t_cut = time.monotonic()
        t_fail = hosts.wait_for_line("sim-clock", r"failed: ", STALL_S + 10)
        clock_text = hosts.procs["sim-clock"].text()
        failed = [l for l in clock_text.splitlines() if "failed: " in l]
        # Bounded: the others exit on the failed status, the cut-off node when the clock
        # has been silent for the stall timeout (+ 2 heartbeats).
        status = hosts.wait_all(STALL_S + 10)
        hosts.restore(CUT_HOST)
        left = hosts.running()
        after = None if t_fail is None else t_fail - t_cut
        named = bool(failed) and node in failed[0]
        all_exited = all(s is not None for s in status.values()) and not left
        ok = (named and after is not None and after <= STALL_S + 1.0 and all_exited
              and status["sim-clock"] == 1)
        reason = failed[0].split("failed: ", 1)[1][:120] if failed else "no failure reported"
        observed = (f"failed after {after:.2f} s: {reason}" if after is not None
                    else "no failure reported")
        observed += "; every process exited" if all_exited else f"; still running: {left}"
        return Outcome(name, f"fails naming {node} within {STALL_S + 1:.0f} s, all exit",
                       observed, ok, None, "" if ok else _failures(hosts))


def kill_restart(domain: int, work: pathlib.Path, reference: bytes,
                 name: str = "kill-restart") -> Outcome:
    """`CUT_HOST`'s node killed with SIGKILL one second into the stepping and started again
    on its host by hand (same command line and run id): the sim clock rolls every
    participant back to the last checkpoint they all have and the run completes with the
    embedded CSV. Checkpoints every 16 exchange steps (32 steps of 1 ms)."""
    node = NODES[CUT_HOST][2]
    env = {"ORNITHOPTER_RUN_ID": f"{os.getpid():x}f417",
           "ORNITHOPTER_CHECKPOINT_DIR": str(work / name / "checkpoints")}
    with Hosts(domain, work / name) as hosts:
        csv = work / name / "hosts.csv"
        hosts.start_suite(PACED, clock_args=["--checkpoint-every", "16"], csv=csv,
                          extra_env=env)
        if hosts.wait_for_line("sim-clock", r"running from step 0", RUN_LIMIT_S) is None:
            return Outcome(name, "", "never started", False, detail=_failures(hosts))
        time.sleep(1.0)
        hosts.kill(CUT_HOST)
        hosts.restart(CUT_HOST)
        status = hosts.wait_all(RUN_LIMIT_S)
        left = hosts.running()
        clock = hosts.procs["sim-clock"].text()
        rolled = re.search(rf"{re.escape(node)} restarted .* back to step (\d+)", clock)
        csv_text = _csv_check(csv, reference)
        ok = (all(s == 0 for s in status.values()) and not left and rolled is not None
              and csv_text.startswith("CSV identical"))
        observed = (f"rolled back to step {rolled.group(1)}; " if rolled else "no rollback; ")
        observed += f"{csv_text}; exit statuses {sorted(set(status.values()), key=str)}"
        return Outcome(name, "rolls back, completes, CSV identical", observed, ok,
                       stepping_time(clock), "" if ok else _failures(hosts))


SCENARIOS = ("baseline", "loss-5", "loss-20", "cut-short", "cut-long", "kill-restart")


def run(names: list[str], domain: int, work: pathlib.Path) -> list[Outcome]:
    flat_ref = embedded_csv(FLAT, work / "embedded-flat.csv")
    paced_ref = embedded_csv(PACED, work / "embedded-paced.csv")
    out = []
    for n in names:
        if n == "baseline":
            out.append(complete_run(domain, work, n, FLAT, flat_ref))
        elif n.startswith("loss-"):
            out.append(complete_run(domain, work, n, FLAT, flat_ref, loss=int(n[5:])))
        elif n == "cut-short":
            out.append(complete_run(domain, work, n, PACED, paced_ref, cut_s=STALL_S / 2))
        elif n == "paced":
            out.append(complete_run(domain, work, n, PACED, paced_ref))
        elif n == "cut-long":
            out.append(long_cut(domain, work, n))
        elif n == "kill-restart":
            out.append(kill_restart(domain, work, paced_ref, n))
        else:
            raise SystemExit(f"unknown scenario `{n}` (one of {', '.join(SCENARIOS)}, paced)")
    return out


def table(outcomes: list[Outcome]) -> str:
    base = {o.name: o.stepping_s for o in outcomes}
    rows = ["| fault | expected | observed | stepping time | slowdown |", "|---|---|---|---|---|"]
    for o in outcomes:
        ref = base.get("paced" if o.name in ("paced", "cut-short", "cut-long", "kill-restart")
                       else "baseline")
        slow = (f"{o.stepping_s / ref:.2f}×" if o.stepping_s and ref else "–")
        t = f"{o.stepping_s:.2f} s" if o.stepping_s else "–"
        rows.append(f"| {o.name} | {o.expected} | {o.observed} | {t} | {slow} |")
    return "\n".join(rows)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--domain", type=int, default=75, help="ROS_DOMAIN_ID (default 75)")
    ap.add_argument("--keep", type=pathlib.Path, help="keep logs and CSVs in this directory")
    ap.add_argument("scenarios", nargs="*", default=list(SCENARIOS))
    a = ap.parse_args(argv)
    install_sigterm_cleanup()
    work = a.keep or pathlib.Path(tempfile.mkdtemp(prefix="orn-hosts-"))
    work.mkdir(parents=True, exist_ok=True)
    outcomes = run(a.scenarios, a.domain, work)
    print(table(outcomes))
    for o in outcomes:
        if not o.ok:
            print(f"\n{o.name} FAILED:\n{o.detail}", file=sys.stderr)
    print(f"\nlogs: {work}")
    return 0 if all(o.ok for o in outcomes) else 1


if __name__ == "__main__":
    sys.exit(main())
