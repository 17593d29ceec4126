"""The node suite across hosts: every node process on its own host with its own address.

A host is a Linux network namespace with one interface `eth0` (10.213.D.i/24, D = the
run's `ROS_DOMAIN_ID`), a veth pair whose other end is a port of a bridge that lives in a
namespace of its own (the "switch"). Nothing is created in the machine's own namespace:
no address, route, bridge or rule of the harness is visible outside its namespaces, and
there is no default route, so no packet can leave the machine. Every host uses Jazzy's
default discovery (`ROS_AUTOMATIC_DISCOVERY_RANGE=SUBNET`: multicast on its only
interface, `eth0`).

Faults:
- `loss(percent)`: an nftables rule in every host drops that share of the packets arriving
  on `eth0` (`numgen random mod 100 < p`);
- `cut(host)` / `restore(host)`: the switch's port of that host goes down / up.

Everything made (processes, nft tables, namespaces with their veths and the bridge) is
removed by `Hosts.close()`, also when a run fails (`with Hosts(...)`, `atexit`, SIGTERM),
with bounded waits. If the harness itself is killed (SIGKILL), its processes die with it
(PR_SET_PDEATHSIG) and its namespaces are removed at the next start (their names carry
the owner's pid).

Needs root, iproute2 and nft. Run `python3 -m tests.hosts.faults` for the measured table.
"""

from __future__ import annotations

import atexit
import os
import pathlib
import re
import signal
import subprocess
import time
from dataclasses import dataclass, field

from ..children import die_with_parent

REPO = pathlib.Path(__file__).resolve().parents[2]
PARAMS_FILE = REPO / "config" / "ornithopter.yaml"
PREFIX = "ornhosts"

#: host name -> (binary, namespace argument, fully qualified node name)
NODES = {
    "left-motor": ("motor_node", "/left", "/left/motor"),
    "right-motor": ("motor_node", "/right", "/right/motor"),
    "left-wing": ("wing_node", "/left", "/left/wing"),
    "right-wing": ("wing_node", "/right", "/right/wing"),
    "body": ("body_node", None, "/body"),
    "aggregator": ("aggregator_node", None, "/aggregator"),
    "sim-clock": ("sim_clock_node", None, "/sim_clock"),
}
RECORDER = "recorder"
#: Frames a condensed backtrace keeps (`Hosts.stacks`).
OWN_FRAMES = r"(rustdds|ros2_client|ornithopter\w*|mio|std::sync)::"
HOSTS = [*NODES, RECORDER]


def bin_dir() -> pathlib.Path:
    """The release binaries: $ORNITHOPTER_BIN_DIR, else $CARGO_TARGET_DIR/release."""
    env = os.environ.get("ORNITHOPTER_BIN_DIR")
    if env:
        return pathlib.Path(env)
    return pathlib.Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target")) / "release"


def available() -> str | None:
    """Why the harness cannot run here (None: it can)."""
    if os.geteuid() != 0:
        return "needs root (network namespaces)"
    for tool in ("ip", "nft"):
        if subprocess.run(["sh", "-c", f"command -v {tool}"], capture_output=True).returncode:
            return f"needs `{tool}`"
    missing = [b for b in {*(n[0] for n in NODES.values()), "ornithopter"}
               if not (bin_dir() / b).is_file()]
    if missing:
        return f"binaries {sorted(missing)} not in {bin_dir()} (cargo build --release)"
    return None



def _ip(*args: str, check: bool = True) -> subprocess.CompletedProcess:
    return subprocess.run(["ip", *args], capture_output=True, text=True, timeout=10,
                          check=check)


def _pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
        return True
    except ProcessLookupError:
        return False
    except PermissionError:
        return True


def _namespaces() -> list[str]:
    out = _ip("netns", "list", check=False).stdout
    return [line.split()[0] for line in out.splitlines() if line.strip()]


def _kill_namespace_processes(ns: str, deadline_s: float = 2.0) -> None:
    """SIGTERM, then SIGKILL after `deadline_s`, every process inside `ns`."""
    for sig in (signal.SIGTERM, signal.SIGKILL):
        pids = [int(p) for p in _ip("netns", "pids", ns, check=False).stdout.split()]
        if not pids:
            return
        for p in pids:
            try:
                os.kill(p, sig)
            except ProcessLookupError:
                pass
        t0 = time.monotonic()
        while time.monotonic() - t0 < deadline_s:
            if not _ip("netns", "pids", ns, check=False).stdout.split():
                return
            time.sleep(0.05)


def own_namespaces() -> list[str]:
    """Namespaces this process made and has not removed yet."""
    return [ns for ns in _namespaces() if ns.startswith(f"{PREFIX}{os.getpid()}-")]


def remove_stale() -> list[str]:
    """Deletes namespaces of this harness whose owner process is gone; returns them."""
    removed = []
    for ns in _namespaces():
        m = re.fullmatch(rf"{PREFIX}(\d+)-.*", ns)
        if m and not _pid_alive(int(m.group(1))):
            _kill_namespace_processes(ns)
            _ip("netns", "del", ns, check=False)
            removed.append(ns)
    return removed


@dataclass
class Proc:
    """A process running in a host."""
    host: str
    popen: subprocess.Popen
    log: pathlib.Path
    started: float

    def text(self) -> str:
        return self.log.read_text(errors="replace") if self.log.exists() else ""


@dataclass
class Hosts:
    """The hosts of one run on `domain` (0..232), logs under `log_dir`."""
    domain: int
    log_dir: pathlib.Path
    procs: dict[str, Proc] = field(default_factory=dict)
    #: The command line and extra environment each host's process was started with.
    argvs: dict[str, tuple[list[str], dict[str, str]]] = field(default_factory=dict)
    _made: list[str] = field(default_factory=list)
    _closed: bool = False

    # --- network -------------------------------------------------------------------------

    def ns(self, host: str) -> str:
        return f"{PREFIX}{os.getpid()}-{self.domain}-{host}"

    @property
    def switch(self) -> str:
        return self.ns("switch")

    def address(self, host: str) -> str:
        return f"10.213.{self.domain}.{HOSTS.index(host) + 1}"

    def open(self) -> "Hosts":
        remove_stale()
        atexit.register(self.close)
        self.log_dir.mkdir(parents=True, exist_ok=True)
        try:
            sw = self.switch
            _ip("netns", "add", sw)
            self._made.append(sw)
            _ip("-n", sw, "link", "set", "lo", "up")
            _ip("-n", sw, "link", "add", "br0", "type", "bridge")
            # Flood multicast to every port (no querier on this bridge to drive snooping).
            _ip("-n", sw, "link", "set", "br0", "type", "bridge", "mcast_snooping", "0")
            _ip("-n", sw, "link", "set", "br0", "up")
            for i, host in enumerate(HOSTS):
                ns = self.ns(host)
                _ip("netns", "add", ns)
                self._made.append(ns)
                # Both ends created directly in their namespaces: nothing in ours.
                _ip("link", "add", "eth0", "netns", ns, "type", "veth",
                    "peer", "name", f"p{i}", "netns", sw)
                _ip("-n", sw, "link", "set", f"p{i}", "master", "br0", "up")
                _ip("-n", ns, "link", "set", "lo", "up")
                _ip("-n", ns, "addr", "add", f"{self.address(host)}/24", "dev", "eth0")
                _ip("-n", ns, "link", "set", "eth0", "up")
                # Multicast (discovery) goes out of eth0; no default route.
                _ip("-n", ns, "route", "add", "224.0.0.0/4", "dev", "eth0")
        except BaseException:
            self.close()
            raise
        return self

    def port(self, host: str) -> str:
        return f"p{HOSTS.index(host)}"

    def cut(self, host: str) -> None:
        """Unplugs `host` from the switch (its veth's switch end goes down)."""
        _ip("-n", self.switch, "link", "set", self.port(host), "down")

    def restore(self, host: str) -> None:
        _ip("-n", self.switch, "link", "set", self.port(host), "up")

    def loss(self, percent: int) -> None:
        """Every host drops `percent` % of the packets arriving on eth0, at random."""
        if not 0 <= percent <= 100:
            raise ValueError(f"loss {percent} %: must be 0..100")
        rules = (
            "table inet ornfault {\n"
            "  chain input {\n"
            "    type filter hook input priority 0; policy accept;\n"
            f'    iifname "eth0" numgen random mod 100 < {percent} drop\n'
            "  }\n"
            "}\n")
        for host in HOSTS:
            subprocess.run(["ip", "netns", "exec", self.ns(host), "nft", "-f", "-"],
                           input=rules, text=True, check=True, timeout=10,
                           capture_output=True)

    # --- processes -----------------------------------------------------------------------

    def start(self, host: str, argv: list[str], extra_env: dict[str, str] | None = None,
              log_name: str | None = None) -> Proc:
        self.argvs[host] = (list(argv), dict(extra_env or {}))
        env = {k: v for k, v in os.environ.items()
               if not k.startswith("ROS_") and k != "RUST_LOG"}
        env.update({
            "ROS_DOMAIN_ID": str(self.domain),
            # Jazzy's default, inside a namespace whose only interface is our bridge.
            "ROS_AUTOMATIC_DISCOVERY_RANGE": "SUBNET",
            "RUST_LOG": "info,rustdds=off,ros2_client=error",
            "NO_COLOR": "1",
            **(extra_env or {}),
        })
        log = self.log_dir / f"{log_name or host}.log"
        with open(log, "wb") as out:
            popen = subprocess.Popen(["ip", "netns", "exec", self.ns(host), *argv],
                                     stdout=out, stderr=subprocess.STDOUT,
                                     stdin=subprocess.DEVNULL, env=env, cwd=REPO,
                                     start_new_session=True,
                                     # SIGKILL when the harness dies (`ip netns exec` execs the
                                     # program in the same process)
                                     preexec_fn=die_with_parent(signal.SIGKILL))
        p = Proc(host, popen, log, time.monotonic())
        self.procs[host] = p
        return p

    def kill(self, host: str) -> None:
        """SIGKILL to `host`'s process (its own process group), reaped."""
        p = self.procs[host].popen
        try:
            os.killpg(p.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        p.wait(timeout=10)

    def restart(self, host: str, n: int = 2) -> Proc:
        """Starts `host`'s process again with the same command line and environment (its
        log: `<host>.<n>.log`)."""
        argv, extra = self.argvs[host]
        return self.start(host, argv, extra, log_name=f"{host}.{n}")

    def start_suite(self, params: dict[str, str], clock_args: list[str] = (),
                    csv: pathlib.Path | None = None,
                    extra_env: dict[str, str] | None = None) -> None:
        """Every node on its host, the sim clock expecting the recorder, and the recorder
        (`ornithopter run --transport dds-record`) writing `csv`; `extra_env` for every
        process (e.g. the run id)."""
        b = bin_dir()
        overrides = [a for k, v in params.items() for a in ("-p", f"{k}:={v}")]
        for host, (binary, ns, _) in NODES.items():
            argv = [str(b / binary)]
            if binary == "sim_clock_node":
                argv += ["--expect", "/suite_observer", *clock_args]
            argv += ["--ros-args"]
            if ns:
                argv += ["-r", f"__ns:={ns}"]
            argv += ["--params-file", str(PARAMS_FILE), *overrides]
            self.start(host, argv, extra_env)
        rec = [str(b / "ornithopter"), "run", "--quiet", "--transport", "dds-record",
               str(PARAMS_FILE)]
        for k, v in params.items():
            rec += ["--set", f"{k}={v}"]
        if csv is not None:
            rec += ["--csv", str(csv)]
        self.start(RECORDER, rec, extra_env)

    def wait(self, host: str, limit_s: float) -> int | None:
        """Exit status of `host`'s process, waiting at most `limit_s` (None: still running)."""
        try:
            return self.procs[host].popen.wait(timeout=limit_s)
        except subprocess.TimeoutExpired:
            return None

    def wait_all(self, limit_s: float) -> dict[str, int | None]:
        deadline = time.monotonic() + limit_s
        return {h: self.wait(h, max(0.0, deadline - time.monotonic())) for h in self.procs}

    def running(self) -> list[str]:
        """Hosts with a process still running inside (any process, not only ours)."""
        return [h for h in HOSTS
                if self.ns(h) in _namespaces()
                and _ip("netns", "pids", self.ns(h), check=False).stdout.split()]

    def wait_for_line(self, host: str, pattern: str, limit_s: float) -> float | None:
        """Monotonic time at which `pattern` (regex) appeared in `host`'s log, or None."""
        t0 = time.monotonic()
        rx = re.compile(pattern)
        while time.monotonic() - t0 < limit_s:
            if rx.search(self.procs[host].text()):
                return time.monotonic()
            if self.procs[host].popen.poll() is not None:
                return time.monotonic() if rx.search(self.procs[host].text()) else None
            time.sleep(0.02)
        return None

    def stacks(self, host: str, frames: int = 8) -> str:
        """The thread backtraces of `host`'s process while it runs (`gdb -batch`, bounded),
        condensed to the innermost function and `frames` of the DDS stack and the suite
        (`OWN_FRAMES`) per thread; the whole dump goes to
        `<host>.stacks.txt` in the log directory. Empty if gdb is missing or it has exited."""
        p = self.procs[host].popen
        if p.poll() is not None:
            return ""
        try:
            out = subprocess.run(["gdb", "-nx", "-batch", "-p", str(p.pid),
                                  "-ex", "thread apply all bt"],
                                 capture_output=True, text=True, timeout=60).stdout
        except (OSError, subprocess.TimeoutExpired) as e:
            return f"(no backtrace: {e})"
        (self.log_dir / f"{host}.stacks.txt").write_text(out)
        threads = []
        for block in re.split(r"\n(?=Thread \d+ )", out):
            head = block.splitlines()[0] if block.strip() else ""
            m = re.match(r'Thread \d+ \(.*?"([^"]*)"\)', head) or re.match(r"Thread (\d+)", head)
            if not m:
                continue
            names = [re.sub(r"::h[0-9a-f]{16}$", "", n) for n in
                     re.findall(r"^#\d+\s+(?:0x[0-9a-f]+ in )?(\S+)", block, re.M)]
            # Where it waits, then the frames of the DDS stack and of the suite (their
            # paths without generic arguments; of a run of std::sync frames, the
            # outermost: the lock or channel operation called).
            own = []
            for n in names[1:]:
                if not re.match(OWN_FRAMES, n):
                    continue
                n = re.sub(r"<.*", "", n)
                if own and n.startswith("std::sync::") and own[-1].startswith("std::sync::"):
                    own[-1] = n
                else:
                    own.append(n)
            short = names[:1] + own[:frames]
            threads.append(f"  [{m.group(1)}] " + " < ".join(short))
        return "\n".join(threads)

    # --- cleanup -------------------------------------------------------------------------

    def stop_processes(self, grace_s: float = 2.0) -> None:
        for p in self.procs.values():
            if p.popen.poll() is None:
                try:
                    os.killpg(p.popen.pid, signal.SIGTERM)
                except ProcessLookupError:
                    pass
        deadline = time.monotonic() + grace_s
        for p in self.procs.values():
            try:
                p.popen.wait(timeout=max(0.0, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                try:
                    os.killpg(p.popen.pid, signal.SIGKILL)
                except ProcessLookupError:
                    pass
                p.popen.wait(timeout=5)

    def close(self) -> None:
        """Stops every process, deletes every namespace (with its veths, bridge, nft table)."""
        if self._closed:
            return
        self._closed = True
        self.stop_processes()
        for ns in reversed(self._made):
            _kill_namespace_processes(ns)
            _ip("netns", "del", ns, check=False)
        atexit.unregister(self.close)

    def __enter__(self) -> "Hosts":
        return self.open()

    def __exit__(self, *exc) -> None:
        self.close()


def _sigterm(signum, frame):  # a SIGTERM to the harness runs the atexit cleanup
    raise SystemExit(128 + signum)


def install_sigterm_cleanup() -> None:
    if signal.getsignal(signal.SIGTERM) in (signal.SIG_DFL, None):
        signal.signal(signal.SIGTERM, _sigterm)


def embedded_csv(params: dict[str, str], out: pathlib.Path) -> bytes:
    """The embedded run's CSV (`ornithopter run`, memory transport) for `params`."""
    argv = [str(bin_dir() / "ornithopter"), "run", "--quiet", str(PARAMS_FILE),
            "--csv", str(out)]
    for k, v in params.items():
        argv += ["--set", f"{k}={v}"]
    subprocess.run(argv, check=True, timeout=120, capture_output=True)
    return out.read_bytes()


_STAMP = re.compile(r"^(\d{4}-\d\d-\d\dT\d\d:\d\d:(\d\d\.\d+))Z")


def log_time(line: str) -> float | None:
    """Seconds since the epoch of a tracing log line's timestamp."""
    m = _STAMP.match(line)
    if not m:
        return None
    import datetime
    return datetime.datetime.fromisoformat(m.group(1)).replace(
        tzinfo=datetime.timezone.utc).timestamp()


def stepping_time(clock_log: str) -> float | None:
    """Wall seconds from `running from step 0` to `finished at step` in the clock's log."""
    start = end = None
    for line in clock_log.splitlines():
        if start is None and "running from step 0" in line:
            start = log_time(line)
        if "finished at step" in line:
            end = log_time(line)
            break
    if start is None or end is None:
        return None
    return end - start
