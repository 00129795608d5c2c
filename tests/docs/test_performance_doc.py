"""docs/performance.md's table is what benchmarks/performance_doc.py makes of the committed JSON
files of one `make bench` run: a number in the doc always comes from a run, the run's own
files, each target's verdict computed; a file of another run, or one without a key the table
reads, stops it with an error that names the file and the key."""

import importlib.util
import json
import os
import re
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).parents[2]
BENCH = ROOT / "benchmarks"


def _module(name, monkeypatch):
    """benchmarks/``name``.py, imported as when it runs (its folder on the path)."""
    monkeypatch.syspath_prepend(str(BENCH))
    spec = importlib.util.spec_from_file_location(name, BENCH / f"{name}.py")
    assert spec and spec.loader
    module = importlib.util.module_from_spec(spec)
    monkeypatch.setitem(sys.modules, name, module)  # its dataclasses look themselves up there
    spec.loader.exec_module(module)
    return module


@pytest.fixture
def pd(monkeypatch):
    return _module("performance_doc", monkeypatch)


def committed(name):
    return json.loads((BENCH / name).read_text())


KERNEL = {  # what benchmarks/kernel_bench.py writes
    "baseline": "ffb414a",
    "runs": 20,
    "rounds": {
        side: [{"median_s": t, "min_s": t, "t_sim_s": 93.2, "X_last_m": 5000.0}] * 3
        for side, t in (("baseline", 0.0212), ("current", 0.0106))
    },
    "best_median_s": {"baseline": 0.0212, "current": 0.0106},
    "speed_up": 2.0,
    "same_run": True,
}


def suite(test_min, fast_min, returncode=0):
    """A test_suite_results.json of ``make test`` and ``make test-fast`` walls [min]."""
    run = {"passed": 1000, "failed": 0, "skipped": 3, "returncode": returncode}
    return {
        "started": "2026-12-22T01:00:00+00:00",
        "ended": "2026-12-22T01:12:00+00:00",
        "machine": committed("bench_run.json")["machine"],
        "jobs": 2,
        "install_s": 30.0,
        "test": {"command": "make test JOBS=2", "wall_s": 60 * test_min, "pytest_s": 400.0} | run,
        "test_fast": {"command": "make test-fast JOBS=2", "wall_s": 60 * fast_min}
        | {"pytest_s": 60.0}
        | run,
    }


def run_in(pd, folder, bench=None, campaign=None, **more):
    """A run stamped in ``folder``: the committed files, or those given (``more``: e.g.
    kernel_results=...), then the table's rows by name: (value, met)."""
    pd.begin(folder)
    files = {"results": bench or committed("results.json")}
    files["campaign_results"] = campaign or committed("campaign_results.json")
    for name, data in (files | more).items():
        (folder / f"{name}.json").write_text(json.dumps(data))
    machine = committed("bench_run.json")["machine"]
    (folder / pd.STAMP).write_text(json.dumps(pd.stamp(folder, machine)))
    return pd.load(folder)


def met(pd, run, start):
    """The verdict of the row whose name starts with ``start``."""
    (row,) = [r for r in pd.rows(run) if r.name.startswith(start)]
    return row.met()


def test_the_table_is_the_committed_run(pd):
    _, part, _ = pd.parts()
    assert part == pd.markdown(pd.load()), "run make bench (or performance_doc.py)"


def test_the_doc_is_rewritten_between_its_marks_alone(pd, tmp_path):
    doc = tmp_path / "doc.md"
    doc.write_text(f"before\n{pd.BEGIN}\nold\n{pd.END}\nafter\n")
    pd.write_doc(pd.load(), doc)
    assert doc.read_text() == f"before\n{pd.BEGIN}\n{pd.markdown(pd.load())}\n{pd.END}\nafter\n"
    doc.write_text(f"{pd.END}\n{pd.BEGIN}\n")
    with pytest.raises(pd.DocError, match="needs one"):
        pd.write_doc(pd.load(), doc)


def test_a_file_of_another_run_is_refused(pd, tmp_path):
    run_in(pd, tmp_path)
    changed = committed("results.json") | {"nominal_wall_s_median": 0.001}
    (tmp_path / "results.json").write_text(json.dumps(changed))
    with pytest.raises(pd.DocError, match=r"results.json: not the file of the run stamped"):
        pd.load(tmp_path)
    run_in(pd, tmp_path)
    (tmp_path / "kernel_results.json").write_text(json.dumps(KERNEL))  # after the stamp
    with pytest.raises(pd.DocError, match=r"kernel_results.json: not the file of the run"):
        pd.load(tmp_path)
    marks = json.loads((tmp_path / pd.STAMP).read_text())
    del marks["files"]["campaign_results.json"]
    (tmp_path / pd.STAMP).write_text(json.dumps(marks))
    with pytest.raises(pd.DocError, match=r"campaign_results.json: not in the run stamped"):
        pd.load(tmp_path)


def test_a_file_written_before_the_run_began_is_not_stamped(pd, tmp_path):
    run_in(pd, tmp_path)
    old = (tmp_path / "results.json").stat().st_mtime - 3600
    os.utime(tmp_path / "results.json", (old, old))
    with pytest.raises(pd.DocError, match=r"results\.json: written before this run began"):
        pd.stamp(tmp_path, {})
    (tmp_path / "results.json").unlink()
    with pytest.raises(pd.DocError, match=r"results\.json: not written: run benchmarks/bench\.py"):
        pd.stamp(tmp_path, {})


@pytest.mark.parametrize(
    "file, path, said",
    [
        ("bench", ["nominal_wall_s_median"], "benchmarks/results.json has no key "),
        ("bench", ["scaling", "t_end_s"], "benchmarks/results.json['scaling'] has no key "),
        ("campaign", ["workers"], "benchmarks/campaign_results.json has no key "),
        (
            "campaign",
            ["whole_campaign", "takeoffs_per_s"],
            "benchmarks/campaign_results.json['whole_campaign'] has no key ",
        ),
    ],
)
def test_a_missing_key_fails_naming_the_file_and_the_key(pd, tmp_path, file, path, said):
    data = committed({"bench": "results.json", "campaign": "campaign_results.json"}[file])
    inner = data
    for key in path[:-1]:
        inner = inner[key]
    del inner[path[-1]]
    run = run_in(pd, tmp_path, **{file: data})
    with pytest.raises(pd.DocError, match=re.escape(f"{said}{path[-1]!r}")):
        pd.markdown(run)


def test_each_verdict_is_computed_from_its_number(pd, tmp_path):
    bench = committed("results.json")
    fast = run_in(pd, tmp_path, bench | {"help_wall_s_median": bench["help_target_s"] / 2})
    assert met(pd, fast, "`rlv-takeoff --help`") == "yes"
    slow = run_in(pd, tmp_path, bench | {"help_wall_s_median": bench["help_target_s"] * 2})
    assert met(pd, slow, "`rlv-takeoff --help`") == "**no**"
    campaign = committed("campaign_results.json") | {"runs": 2000, "workers": 2}
    campaign["whole_campaign"] = campaign["whole_campaign"] | {"takeoffs_per_s": 301.0}
    fast = run_in(pd, tmp_path, campaign=campaign)
    assert met(pd, fast, "campaign `") == "yes"
    other = run_in(pd, tmp_path, campaign=campaign | {"workers": 4})
    assert met(pd, other, "campaign `") == "not comparable: 4 workers, not 2"


def test_the_kernel_and_the_test_suite_show_where_measured(pd, tmp_path):
    bare = run_in(pd, tmp_path)
    assert met(pd, bare, "the same run against the core") == "not measured"
    assert met(pd, bare, "`make test`") == "not measured"
    kernel = run_in(pd, tmp_path, kernel_results=KERNEL | {"speed_up": 1.5})
    assert met(pd, kernel, "the same run against the core of ffb414a") == "**no**"
    (tmp_path / pd.TEST_SUITE).write_text(json.dumps(suite(7.5, 2.5)))
    timed = pd.load(tmp_path)
    assert met(pd, timed, "`make test`,") == "yes"
    assert met(pd, timed, "`make test-fast`") == "**no**"
    (tmp_path / pd.TEST_SUITE).write_text(json.dumps(suite(7.5, 1.5, returncode=2)))
    assert met(pd, pd.load(tmp_path), "`make test`,") == "not comparable: exit status 2"


def test_make_bench_begins_and_ends_the_run():
    text = (ROOT / "Makefile").read_text()
    recipe = [line.strip() for line in text.split("\nbench:")[1].split("\n\n")[0].splitlines()]
    assert recipe[2].endswith("benchmarks/performance_doc.py --begin"), "after the install"
    assert recipe[-1].endswith("benchmarks/performance_doc.py --end"), "the doc is written last"


def test_the_test_suite_bench_reads_pytest_s_summary(monkeypatch):
    bench = _module("test_suite_bench", monkeypatch)
    out = "lint ok\n....\n1022 passed, 3 skipped in 870.70s (0:14:30)\n"
    assert bench.pytest_summary(out) == {
        "pytest_s": 870.70,
        "passed": 1022,
        "failed": 0,
        "skipped": 3,
    }
    decorated = "===== 2 failed, 5 passed, 1 error in 3.20s =====\n"
    assert bench.pytest_summary(decorated)["failed"] == 2
    with pytest.raises(ValueError):
        bench.pytest_summary("make: *** [lint] Error 1\n")
