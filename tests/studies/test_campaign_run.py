"""Running campaigns: the table is the same for any number of workers, any chunking, the dask
path and any interruption (Ctrl-C, kill -9 of a worker or of the campaign) followed by
--resume; a case that fails in any way is a row; a case re-run gives its metrics bit for bit;
only the tool's own campaign folders are written."""

from __future__ import annotations

import json
import math
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import psutil
import pytest
from typer.testing import CliRunner

from helpers import as_a_shell_starts_it
from rlv_takeoff import (
    load_results,
    run_campaign,  # the public one: the campaign and its report
    simulate,
)
from rlv_takeoff.cli.main import app
from rlv_takeoff.core._jit import CACHE_DIR, core_digest
from rlv_takeoff.studies.campaign import cases, read_table
from rlv_takeoff.studies.campaign.cases import Job, run_case
from rlv_takeoff.studies.campaign.runner import unfinished
from rlv_takeoff.studies.campaign.spec import load_spec
from rlv_takeoff.views.campaign import report_section

pytestmark = pytest.mark.slow  # whole reproduces and campaigns

runner = CliRunner()
CLI = str(Path(sys.executable).parent / "rlv-takeoff")
SPEC = """name = "test"
base = "nominal"
runs = 120
seed = 3
[dispersions]
"uncertainty.lift" = { dist = "normal", mean = 1.0, std = 0.04 }
# about 10 % of the draws fall outside the allowed [-0.9, 2]: those cases are rows 'invalid'
"ground_effect.delta" = { dist = "normal", mean = 0.0, std = 0.7 }
"wind.crosswind_mps" = { dist = "uniform", min = -5.0, max = 5.0 }
[keep]
failures = 1
worst = 1
by = "X_liftoff_m"
"""


def same(a: pd.DataFrame, b: pd.DataFrame) -> None:
    """Equal tables, bit for bit, but for the wall time."""
    pd.testing.assert_frame_equal(
        a.drop(columns="wall_s"), b.drop(columns="wall_s"), check_exact=True
    )


@pytest.fixture(scope="module")
def spec(tmp_path_factory):
    path = tmp_path_factory.mktemp("spec") / "test.toml"
    path.write_text(SPEC)
    return path


@pytest.fixture(scope="module")
def reference(spec, tmp_path_factory):
    """The campaign on one worker, in chunks of 7."""
    out = tmp_path_factory.mktemp("ref") / "out"
    return out, run_campaign(spec, out, workers=1, chunk_size=7)


def test_one_row_per_case_with_inputs_metrics_and_failures(reference):
    out, table = reference
    assert table["case"].tolist() == list(range(120)) and (table["seed"] == 3).all()
    metrics = simulate("nominal").metrics
    assert set(metrics) <= set(table.columns)
    for key, value in metrics.items():  # every metric of metrics.json, with its type
        kind = table[key].dropna().map(type).unique().tolist()
        if isinstance(value, int) and not isinstance(value, bool) and table[key].isna().any():
            value = float(value)  # a count with nulls (the invalid cases) reads back as float
        assert kind == [] or kind[0] is type(value) or value is None, (key, kind)
    invalid = table[table["status"] == "invalid"]
    delta = invalid["ground_effect.delta"]
    assert 3 <= len(invalid) <= 25 and ((delta < -0.9) | (delta > 2.0)).all()
    assert invalid["failure_reason"].str.contains("ground_effect.delta").all()
    assert not invalid["success"].any() and invalid["X_liftoff_m"].isna().all()
    assert table["success"].sum() > 60
    assert pd.read_parquet(out / "runs").shape == table.shape


def test_two_workers_and_other_chunks_give_the_same_table(spec, reference, tmp_path):
    out = tmp_path / "two"
    result = runner.invoke(
        app,
        ["campaign", "run", str(spec), "--out", str(out), "--workers", "2", "--chunk-size", "5"],
    )
    assert result.exit_code == 0, result.output
    assert "120 cases" in result.output
    same(read_table(out), reference[1])


def test_the_dask_path_gives_the_same_table(spec, reference, tmp_path):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None
    ) as cluster:
        table = run_campaign(
            spec, tmp_path / "dask", scheduler=cluster.scheduler_address, chunk_size=11
        )
    same(table, reference[1])


def _start(spec: Path, out: Path, *options: str) -> subprocess.Popen:
    """``campaign run`` on 2 workers in chunks of 2, in a process of its own."""
    return subprocess.Popen(
        [
            CLI,
            "campaign",
            "run",
            str(spec),
            "--out",
            str(out),
            *options,
            "--workers",
            "2",
            "--chunk-size",
            "2",
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        preexec_fn=as_a_shell_starts_it,
        text=True,
    )


def _wait_for_shards(out: Path, n: int, process: subprocess.Popen) -> int:
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and process.poll() is None:
        shards = len(list((out / "runs").glob("part-*"))) if (out / "runs").is_dir() else 0
        if shards >= n:
            return shards
        time.sleep(0.01)
    raise AssertionError("the campaign did not get that far")


def _workers(process: subprocess.Popen) -> list[psutil.Process]:
    return [
        p for p in psutil.Process(process.pid).children() if "spawn_main" in " ".join(p.cmdline())
    ]


def test_a_worker_killed_loses_only_its_chunk(spec, reference, tmp_path):
    out = tmp_path / "killed-worker"
    process = _start(spec, out)
    _wait_for_shards(out, 3, process)
    victim = _workers(process)[0]
    victim.send_signal(signal.SIGKILL)
    assert process.wait(120) == 0, process.stderr.read()
    assert not victim.is_running()
    same(read_table(out), reference[1])  # its case was run again in a new worker
    assert "crashed" not in set(read_table(out)["status"])


def test_ctrl_c_and_kill_9_then_resume_give_the_same_table(spec, reference, tmp_path):
    out = tmp_path / "interrupted"
    process = _start(spec, out)
    _wait_for_shards(out, 3, process)
    process.send_signal(signal.SIGINT)
    assert process.wait(60) == 130
    lines = process.stderr.read().strip().splitlines()
    assert lines[-1].startswith("interrupted:") and "--resume" in lines[-1]
    assert "Traceback" not in "".join(lines)
    done = len(read_table(out))
    assert 0 < done < 120

    again = _start(spec, out, "--resume")
    _wait_for_shards(out, done // 2 + 3, again)
    again.kill()  # kill -9 of the campaign itself
    again.wait(60)
    assert len(read_table(out)) < 120

    result = runner.invoke(app, ["campaign", "run", str(spec), "--out", str(out), "--resume"])
    assert result.exit_code == 0, result.output
    same(read_table(out), reference[1])
    assert not list((out / "runs").glob(".*"))  # no half-written shard left


def test_rerun_gives_the_metrics_bit_for_bit(reference, tmp_path):
    out, table = reference
    flown = table[table["status"] != "invalid"]
    for case in (int(flown["case"].iloc[0]), int(flown.loc[~flown["success"], "case"].iloc[0])):
        target = tmp_path / f"case-{case}"
        result = runner.invoke(
            app, ["campaign", "rerun", str(out), "--case", str(case), "--out", str(target)]
        )
        assert result.exit_code in (0, 1), result.output
        metrics = load_results(target).metrics
        row = table.loc[table["case"] == case].iloc[0]
        for key, value in metrics.items():
            stored = row[key]
            if value is None:
                assert stored is None or (isinstance(stored, float) and math.isnan(stored))
            else:
                assert stored == value, key
    plot = runner.invoke(app, ["plot", str(target)])
    assert plot.exit_code == 0 and (target / "overview.png").is_file()


def test_kept_cases_and_the_report(reference):
    out, table = reference
    kept = sorted(p.name for p in (out / "cases").iterdir())
    worst = int(table.loc[table["X_liftoff_m"].idxmax(), "case"])
    assert f"case-{worst:08d}" in kept and len(kept) == 2
    page = (out / "report.html").read_text()
    assert "data:image/png;base64," in page and "Wilson" in page
    assert "tail clearance" in page and "no such metric" not in page  # every key metric
    assert "invalid" in page and "<html>" not in report_section(out)
    (out / "report.html").unlink()
    result = runner.invoke(app, ["campaign", "report", str(out)])
    assert result.exit_code == 0 and (out / "report.html").is_file()


def test_a_case_that_raises_or_runs_too_long_is_a_row(monkeypatch):
    campaign = load_spec("paper-dispersion")
    job = Job(campaign.scenario, "t", 1, 60.0, core_digest())

    def boom(scenario):
        raise ZeroDivisionError("in the model")

    monkeypatch.setattr(cases, "simulate", boom)
    row = run_case(job, campaign.base, 5, {"uncertainty.lift": 1.0})
    assert row["status"] == "error" and row["failure_reason"] == "ZeroDivisionError: in the model"
    assert row["success"] is False and row["case"] == 5 and row["uncertainty.lift"] == 1.0
    monkeypatch.setattr(cases, "simulate", lambda scenario: time.sleep(0.02))
    slow = Job(campaign.scenario, "t", 1, 0.01, core_digest())
    assert run_case(slow, campaign.base, 0, {})["status"] == "timeout"


def test_a_case_past_its_time_limit_is_stopped(tmp_path):
    """Each case would sit 5 s on the runway; the parent stops it at the limit."""
    spec = tmp_path / "slow.toml"
    spec.write_text(
        'base = "open-loop-takeoff"\nruns = 2\ntime_limit_s = 0.2\n'
        "[scenario.control.throttle]\ny = [0.0]\n"
        "[scenario.run]\nt_end_s = 3600.0\ndt_s = 0.001\nlog_every_steps = 0\n"
        '[dispersions]\n"runway.mu" = { dist = "uniform", min = 0.02, max = 0.03 }\n'
    )
    table = run_campaign(spec, tmp_path / "out", workers=1)
    assert table["status"].tolist() == ["timeout", "timeout"]
    assert (table["wall_s"] < 3.0).all()  # stopped at 0.2 s + the grace, not after 5 s
    assert table["failure_reason"].iloc[0] == "ran past the time limit of 0.2 s"


def test_only_its_own_campaign_folders_are_written(spec, reference, tmp_path):
    foreign = tmp_path / "mine"
    foreign.mkdir()
    (foreign / "thesis.tex").write_text("precious")
    result = runner.invoke(app, ["campaign", "run", str(spec), "--out", str(foreign)])
    assert result.exit_code == 2 and "not a campaign folder" in result.stderr
    assert [p.name for p in foreign.iterdir()] == ["thesis.tex"]

    out, _ = reference
    result = runner.invoke(app, ["campaign", "run", str(spec), "--out", str(out)])
    assert result.exit_code == 2 and "--resume" in result.stderr
    other = spec.parent / "other.toml"
    other.write_text(SPEC.replace("seed = 3", "seed = 4"))
    result = runner.invoke(app, ["campaign", "run", str(other), "--out", str(out), "--resume"])
    assert result.exit_code == 2 and "different campaign" in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1
    manifest = json.loads((out / "manifest.json").read_text())
    assert manifest["kind"] == "campaign" and manifest["core"] == core_digest()
    assert Path(CACHE_DIR).name.endswith(manifest["core"])  # rlv_takeoff.core._jit


def test_resume_runs_exactly_the_ranges_no_shard_holds():
    assert unfinished(10, [(0, 2), (5, 6)]) == [(3, 4), (7, 9)]
    assert unfinished(10, []) == [(0, 9)] and unfinished(3, [(0, 2)]) == []


def test_a_worker_killed_while_it_starts_is_replaced(spec, reference, tmp_path):
    """A signal that kills a worker before it reported ready (it was still loading the core)
    costs a restart, not the campaign; a worker that exits by itself while starting (a script
    without the __main__ guard) still stops it with one line."""
    out = tmp_path / "killed-at-start"
    process = _start(spec, out)
    deadline = time.monotonic() + 30
    while not _workers(process) and time.monotonic() < deadline:
        time.sleep(0.01)
    _workers(process)[-1].send_signal(signal.SIGKILL)  # within its warm-up
    assert process.wait(120) == 0, process.stderr.read()
    same(read_table(out), reference[1])


@pytest.mark.slow
def test_the_joint_dispersion_takes_off_in_at_least_299_of_300(tmp_path):
    """The envelope work's acceptance campaign (issue 12): every truth error and disturbance
    dispersed at once; the 2,000-case version is measured, not tested (docs/campaigns.md)."""
    out = tmp_path / "joint"
    result = runner.invoke(
        app, ["campaign", "run", "joint-dispersion", "--runs", "300", "--out", str(out)]
    )
    assert result.exit_code == 0, result.output
    table = read_table(out)
    assert len(table) == 300 and table["lifted_off"].sum() >= 299
    assert table["success"].sum() >= 299, table.loc[~table["success"], "failure_reason"]


def test_a_finished_campaign_grows_by_resume_to_a_fresh_ones_table(tmp_path):
    """--resume with more runs flies only the new cases; the table, campaign.toml and the kept
    cases are those of a fresh campaign of that many runs. The kept cases and the report show
    their progress after the cases."""
    spec = tmp_path / "tiny.toml"
    spec.write_text(
        'name = "tiny"\nbase = "nominal"\nruns = 2\n[scenario.run]\nt_end_s = 0.05\n'
        '[dispersions]\n"uncertainty.lift" = { dist = "normal", mean = 1.0, std = 0.05 }\n'
        '[keep]\nworst = 1\nby = "max_pitch_deg"\n'
    )
    grown, fresh = tmp_path / "grown", tmp_path / "fresh"
    base = ["campaign", "run", str(spec), "--workers", "1"]
    first = runner.invoke(app, [*base, "--out", str(grown)])
    assert first.exit_code == 0, first.output
    assert "kept cases" in first.stderr and "report" in first.stderr
    shards = sorted(p.name for p in (grown / "runs").iterdir())
    result = runner.invoke(app, [*base, "--out", str(grown), "--resume", "--runs", "4"])
    assert result.exit_code == 0, result.output
    assert sorted(p.name for p in (grown / "runs").iterdir())[: len(shards)] == shards
    assert runner.invoke(app, [*base, "--out", str(fresh), "--runs", "4"]).exit_code == 0
    same(read_table(grown), read_table(fresh))
    assert (grown / "campaign.toml").read_text() == (fresh / "campaign.toml").read_text()
    assert sorted(p.name for p in (grown / "cases").iterdir()) == sorted(
        p.name for p in (fresh / "cases").iterdir()
    )
