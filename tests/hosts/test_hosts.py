"""The suite across hosts (network namespaces, one node process per host, the recorder on
a host of its own) and the faults it survives, each compared with the embedded run's CSV
byte for byte. Needs root, iproute2 and nft (CI runs as root); skipped otherwise.

- baseline: no fault → the CSV equals the embedded run's;
- loss-5, loss-20: every host drops 5 % / 20 % of its incoming packets at random →
  reliable delivery repairs every loss (slower), identical CSV;
- cut-short: one host (`/left/wing`) unplugged for half the stall timeout (1.5 s) mid-run
  → the run resumes, identical CSV;
- cut-long: the same host unplugged for good → the sim clock fails the run naming
  `/left/wing` within the stall timeout (3 s) + 1 s, and every process on every host exits.

The measured table (stepping time, slowdown against the uninterrupted run) is written to
`target/test-logs/hosts_faults.md`; docs/ros.md, section "Faults", records one run.
"""

from __future__ import annotations

import pytest

from tests.hosts import faults
from tests.hosts.netns import REPO, available, own_namespaces

#: ROS_DOMAIN_ID of these runs (traffic never leaves the namespaces; 70-79 by convention).
DOMAIN = 76

pytestmark = pytest.mark.skipif(available() is not None,
                                reason=f"host harness: {available()}")

_outcomes: dict[str, faults.Outcome] = {}


@pytest.fixture(scope="module")
def work(tmp_path_factory):
    d = tmp_path_factory.mktemp("hosts")
    yield d
    table = faults.table(list(_outcomes.values()))
    out = REPO / "target" / "test-logs"
    out.mkdir(parents=True, exist_ok=True)
    (out / "hosts_faults.md").write_text(table + "\n")
    # Nothing of ours may be left behind.
    assert own_namespaces() == []


@pytest.fixture(scope="module")
def references(work):
    return (faults.embedded_csv(faults.FLAT, work / "embedded-flat.csv"),
            faults.embedded_csv(faults.PACED, work / "embedded-paced.csv"))


def _check(o: faults.Outcome) -> None:
    _outcomes[o.name] = o
    assert o.ok, f"{o.name}: {o.observed}\n{o.detail}"


def test_baseline_equals_the_embedded_run(work, references):
    _check(faults.complete_run(DOMAIN, work, "baseline", faults.FLAT, references[0]))


@pytest.mark.parametrize("percent", [5, 20])
def test_random_loss_on_every_host_changes_nothing_but_speed(work, references, percent):
    _check(faults.complete_run(DOMAIN, work, f"loss-{percent}", faults.FLAT, references[0],
                               loss=percent))


def test_short_cut_resumes_with_the_same_csv(work, references):
    _check(faults.complete_run(DOMAIN, work, "paced", faults.PACED, references[1]))
    _check(faults.complete_run(DOMAIN, work, "cut-short", faults.PACED, references[1],
                               cut_s=faults.STALL_S / 2))


def test_killed_node_restarted_rolls_back_with_the_same_csv(work, references):
    _check(faults.kill_restart(DOMAIN, work, references[1]))
    assert own_namespaces() == []


def test_long_cut_fails_naming_the_host_and_nothing_is_left(work, references):
    _check(faults.long_cut(DOMAIN, work))
    assert own_namespaces() == []
