"""The campaign shell's mistakes are one line on stderr starting "error: ", exit code 2, no
traceback, nothing written or left behind (issue 20): a key that changes nothing flown, a
scheduler that is not there, an --out that cannot be written, too many cases, a number given as
text, a resume of another campaign; a start that fails leaves nothing; rerun checks its --out
first and agrees with `run` on a stopped takeoff; the report draws a near-constant metric; the
progress rate stops at the last case."""

from __future__ import annotations

import contextlib
import os
import socket
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pyarrow as pa
import pytest
from rich.progress import Progress
from typer.testing import CliRunner

import rlv_takeoff.studies.campaign.execute as execute
import rlv_takeoff.studies.campaign.runner as runner_module
from fake_run import fake_result
from rlv_takeoff.cli.campaign import _Rate
from rlv_takeoff.cli.main import app
from rlv_takeoff.config import ConfigError, load_scenario, override
from rlv_takeoff.config.keys import nest
from rlv_takeoff.studies.campaign import store
from rlv_takeoff.studies.campaign.cases import Job
from rlv_takeoff.studies.campaign.cases import row as table_row
from rlv_takeoff.studies.campaign.effect import check_effect
from rlv_takeoff.studies.campaign.execute import CampaignError
from rlv_takeoff.studies.campaign.spec import MAX_RUNS, load_spec, spread
from rlv_takeoff.studies.campaign.stats import KEY_METRICS
from rlv_takeoff.studies.envelope import ROWS, Row, sweep, values
from rlv_takeoff.views.campaign import bin_edges, report_section

runner = CliRunner()
SPEC = """name = "tiny"
base = "nominal"
runs = 2
[scenario.run]
t_end_s = 0.05
[dispersions]
"uncertainty.lift" = { dist = "normal", mean = 1.0, std = 0.05 }
"""
HEAVY = 'name = "heavy"\n[control]\nmode = "closed-loop"\n[mass]\nm_kg = 188000.0\n'


def snapshot(folder: Path) -> dict[str, bytes]:
    """Every path under ``folder`` (folders too, hidden ones included), files with bytes."""
    return {
        str(p.relative_to(folder)): p.read_bytes() if p.is_file() else b""
        for p in sorted(folder.rglob("*"))
    }


def one_line(result, code: int = 2) -> str:
    lines = result.stderr.splitlines()
    assert result.exit_code == code, result.output
    assert len(lines) == 1 and lines[0].startswith("error: "), result.stderr
    assert "Traceback" not in result.output
    return lines[0]


def refused(tmp_path: Path, args: list[str], *named: str, code: int = 2) -> str:
    """``campaign ARGS`` gives one error line naming ``named`` and changes nothing here."""
    before = snapshot(tmp_path)
    line = one_line(runner.invoke(app, ["campaign", *args]), code)
    for name in named:
        assert name in line, line
    assert snapshot(tmp_path) == before
    return line


@pytest.fixture
def spec(tmp_path: Path) -> Path:
    path = tmp_path / "tiny.toml"
    path.write_text(SPEC)
    return path


@contextlib.contextmanager
def unreachable_address() -> Iterator[str]:
    """A loopback address nothing listens on while the test runs: its port bound here but not
    listening, so a connection is refused and no other process (a dask cluster of another
    pytest-xdist worker) can take the port meanwhile, as it could a port found free and let go."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        yield f"tcp://127.0.0.1:{s.getsockname()[1]}"


# ---------------------------------------------------------------- a key that changes nothing --
def test_a_vehicle_key_the_scenario_overrides_is_refused_before_flying(tmp_path, monkeypatch):
    """The trap of a show-config file: its own [mass] m_kg wins over the vehicle's, so a
    dispersed vehicle.mass.m_kg would fly one and the same takeoff in every case."""
    monkeypatch.setattr(runner_module, "run_local", _no_flying)
    (tmp_path / "heavy.toml").write_text(HEAVY)
    (tmp_path / "spec.toml").write_text(
        'base = "heavy.toml"\nruns = 3\n[dispersions]\n'
        '"vehicle.mass.m_kg" = { dist = "normal", mean = 190000.0, std = 5000.0 }\n'
    )
    out = str(tmp_path / "out")
    line = refused(tmp_path, ["run", str(tmp_path / "spec.toml"), "--out", out])
    assert "vehicle.mass.m_kg: does not change the run" in line
    assert "mass.m_kg = 188000 overrides it" in line
    # the scenario's own key does change the run
    (tmp_path / "own.toml").write_text(
        'base = "heavy.toml"\nruns = 3\n[dispersions]\n'
        '"mass.m_kg" = { dist = "normal", mean = 190000.0, std = 5000.0 }\n'
    )
    campaign = load_spec(tmp_path / "own.toml")
    check_effect(campaign.base, spread(campaign.spec), campaign.origin)


def _no_flying(*args, **kwargs):
    raise AssertionError("flew the campaign before checking it")


def test_a_setting_the_scenario_does_not_use_is_refused(tmp_path, spec, monkeypatch):
    monkeypatch.setattr(runner_module, "run_local", _no_flying)
    spec.write_text(SPEC + '"wind.turbulence_seed" = { dist = "seed" }\n')  # turbulence off
    line = refused(tmp_path, ["run", str(spec), "--out", str(tmp_path / "out")])
    assert "wind.turbulence_seed: does not change the run: this scenario does not use it" in line
    spec.write_text(  # on a grid as well
        SPEC.split("[dispersions]")[0] + '[grid]\n"wind.turbulence_seed" = [1, 2]\n'
        '"uncertainty.lift" = [0.9, 1.0]\n'
    )
    refused(tmp_path, ["run", str(spec), "--out", str(tmp_path / "out")], "wind.turbulence_seed")


def test_a_key_that_matters_only_with_another_grid_value_passes():
    """The turbulence seed is not flown without turbulence, but the grid flies some too."""
    base, _ = load_scenario("nominal")
    seeds = {"wind.turbulence_seed": [1, 2]}
    check_effect(base, {"wind.turbulence": ["none", "light"], **seeds}, "spec")
    with pytest.raises(ConfigError, match=r"spec: wind\.turbulence_seed: does not change"):
        check_effect(base, {"uncertainty.lift": [1.0, 1.1], **seeds}, "spec")


def test_every_built_in_envelope_row_changes_the_packed_arrays():
    base, _ = load_scenario("nominal")
    reference = {"X_liftoff_m": 3000.0}  # the runway row's low end, near the base's
    for row in ROWS:
        low = row.low if isinstance(row.low, float) else reference[row.low.metric]
        xs = values(low, row.high, 3)
        context = override(base, **nest(row.extra))
        check_effect(context, {row.key: xs}, row.name)  # raises if the row changes nothing


def test_an_envelope_row_that_changes_nothing_is_refused(tmp_path, monkeypatch):
    """Rows may be any key from Python; one that changes nothing the base flies is refused."""
    monkeypatch.setattr("rlv_takeoff.studies.envelope.run_chunk", _no_flying)
    (tmp_path / "heavy.toml").write_text(HEAVY)
    mass = Row("vehicle-mass", "vehicle.mass.m_kg", 180e3, 200e3, "kg", "vehicle mass")
    with pytest.raises(ConfigError, match=r"row vehicle-mass: vehicle\.mass\.m_kg: does not"):
        sweep((mass,), points=3, base=tmp_path / "heavy.toml")


# -------------------------------------------------------------------- the bad-input corpus --
def test_a_scheduler_that_is_no_address_is_refused_before_anything_is_made(tmp_path, spec):
    out = tmp_path / "out"
    args = ["run", str(spec), "--out", str(out)]
    refused(tmp_path, [*args, "--scheduler", "nonsense"], "--scheduler nonsense")
    refused(tmp_path, [*args, "--scheduler", "foo://host:1"], "unknown address scheme")


def test_an_unreachable_scheduler_is_refused_and_leaves_nothing(tmp_path, spec, monkeypatch):
    monkeypatch.setattr(execute, "CONNECT_TIMEOUT_S", 0.5)
    with unreachable_address() as address:
        line = refused(
            tmp_path, ["run", str(spec), "--out", str(tmp_path / "out"), "--scheduler", address]
        )
        assert f"--scheduler {address}: no dask scheduler to reach there" in line


@pytest.mark.skipif(not Path("/proc/self").is_dir(), reason="needs Linux /proc")
def test_an_out_in_proc_or_under_a_file_is_refused(tmp_path, spec):
    refused(tmp_path, ["run", str(spec), "--out", "/proc/x"], "/proc/x: cannot write in /proc")
    refused(tmp_path, ["run", str(spec), "--out", str(spec / "out")], "is a file, not a folder")
    refused(tmp_path, ["run", str(spec), "--out", str(spec)], "not a folder")


@pytest.mark.skipif(os.geteuid() == 0, reason="root can write anywhere")
def test_an_out_in_a_read_only_folder_is_refused(tmp_path, spec):
    locked = tmp_path / "locked"
    locked.mkdir(mode=0o555)
    refused(tmp_path, ["run", str(spec), "--out", str(locked / "out")], "cannot write")


def test_a_foreign_folder_is_one_line_without_an_empty_one_first(tmp_path, spec):
    """The progress bar used to start first, and print an empty line when it stopped."""
    foreign = tmp_path / "mine"
    foreign.mkdir()
    (foreign / "thesis.tex").write_text("years")
    refused(tmp_path, ["run", str(spec), "--out", str(foreign)], "not a campaign folder")


def test_too_many_cases_are_refused(tmp_path, spec):
    out = str(tmp_path / "out")
    refused(tmp_path, ["run", str(spec), "--out", out, "--runs", "10000000000"], "--runs 1000")
    values_ = "[" + ", ".join(f"{1 + i * 1e-4:.4f}" for i in range(1000)) + "]"
    keys = ("uncertainty.lift", "uncertainty.drag", "uncertainty.pitch_moment")
    spec.write_text('base = "nominal"\n[grid]\n' + "".join(f'"{k}" = {values_}\n' for k in keys))
    line = refused(tmp_path, ["run", str(spec), "--out", out], "1,000,000,000 cases")
    assert f"at most {MAX_RUNS:,}" in line


@pytest.mark.parametrize(
    "parameter", ['mean = "1.0", std = 0.05', 'mean = 1.0, std = "0.05"', "mean = true, std = 1"]
)
def test_a_number_given_as_text_or_a_boolean_is_refused(tmp_path, spec, parameter):
    spec.write_text(SPEC.replace("mean = 1.0, std = 0.05", parameter))
    refused(tmp_path, ["run", str(spec), "--out", str(tmp_path / "out")], '"uncertainty.lift"')


def test_runs_as_text_is_refused(tmp_path, spec):
    spec.write_text(SPEC.replace("runs = 2", 'runs = "2"'))
    refused(tmp_path, ["run", str(spec), "--out", str(tmp_path / "out")], "runs")


def campaign_folder(spec: Path, out: Path, cases: int | None = None, **columns) -> Path:
    """A campaign folder of ``spec`` with its first ``cases`` (default all) finished, nothing
    flown: each row has ``columns`` (a value, or a list of one per case)."""
    campaign = load_spec(spec)
    store.prepare(out, campaign.document(), resume=False)
    job = Job(campaign.scenario, campaign.spec.name, campaign.spec.seed, 60.0, "core")
    rows = [
        table_row(
            job,
            case,
            {"uncertainty.lift": 1.0},
            {k: v[case] if isinstance(v, list) else v for k, v in columns.items()},
            0.01,
        )
        for case in range(campaign.n_cases if cases is None else cases)
    ]
    store.write_shard(out, rows, store.schema({"uncertainty.lift": pa.float64()}))
    return out


def test_a_resume_of_another_campaign_names_the_key(tmp_path, spec):
    out = campaign_folder(spec, tmp_path / "out", outcome="failure", success=False)
    other = tmp_path / "other.toml"
    other.write_text(SPEC.replace("std = 0.05", "std = 0.06"))
    line = refused(tmp_path, ["run", str(other), "--out", str(out), "--resume"])
    assert 'dispersions."uncertainty.lift".std = 0.05, this spec 0.06' in line
    shrink = ["run", str(spec), "--out", str(out), "--resume", "--runs", "1"]
    assert "runs = 2, not 1: a campaign grows, it never shrinks" in refused(tmp_path, shrink)
    lhs = tmp_path / "lhs.toml"
    lhs.write_text(SPEC.replace("runs = 2", 'runs = 2\nsampling = "lhs"'))
    out_lhs = campaign_folder(lhs, tmp_path / "lhs", outcome="failure", success=False)
    grow = ["run", str(lhs), "--out", str(out_lhs), "--resume", "--runs", "3"]
    assert "draws depend on its size" in refused(tmp_path, grow)


def test_a_start_that_fails_leaves_nothing_and_the_command_can_be_given_again(
    tmp_path, spec, monkeypatch
):
    def no_worker(*args, **kwargs):
        """a worker process could not start (exit code 1)"""
        raise CampaignError(no_worker.__doc__)

    monkeypatch.setattr(runner_module, "run_local", no_worker)
    before = snapshot(tmp_path)
    empty = tmp_path / "empty"
    for out in (tmp_path / "o", tmp_path / "o", empty):  # the same command again is no error
        result = runner.invoke(app, ["campaign", "run", str(spec), "--out", str(out)])
        assert result.exit_code == 1 and "Traceback" not in result.output
        assert result.stderr.splitlines()[-1] == f"error: {no_worker.__doc__}", result.stderr
        assert snapshot(tmp_path) == before
        empty.mkdir(exist_ok=True)
        before = snapshot(tmp_path)
    assert not list(empty.iterdir())  # an empty folder given stays, empty


def test_ctrl_c_before_any_chunk_says_nothing_was_written(tmp_path, spec, monkeypatch):
    def interrupt(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(runner_module, "run_local", interrupt)
    result = runner.invoke(app, ["campaign", "run", str(spec), "--out", str(tmp_path / "o")])
    assert result.exit_code == 130, result.output
    assert result.stderr.splitlines()[-1] == "interrupted: nothing written"
    assert not (tmp_path / "o").exists()


# --------------------------------------------------------------------------------- rerun --
def test_rerun_checks_its_out_before_it_flies(tmp_path, spec, monkeypatch):
    out = campaign_folder(spec, tmp_path / "out", outcome="failure", success=False)
    monkeypatch.setattr(runner_module, "rerun_case", _no_flying)
    afile = tmp_path / "afile"
    afile.write_text("keep")
    for target in (afile / "sub", Path("/proc/x")):
        refused(tmp_path, ["rerun", str(out), "--case", "0", "--out", str(target)], str(target))


@pytest.mark.parametrize(("outcome", "code"), [("stopped", 0), ("success", 0), ("failure", 1)])
def test_rerun_exits_as_run_does(tmp_path, spec, monkeypatch, outcome, code):
    """A rejected takeoff that stopped on the runway is a safe outcome: exit 0, as `run`."""
    out = campaign_folder(spec, tmp_path / "out", outcome="failure", success=False)
    monkeypatch.setattr(runner_module, "rerun_case", lambda out, case: fake_result(0, outcome))
    target = tmp_path / "case"
    result = runner.invoke(
        app, ["campaign", "rerun", str(out), "--case", "0", "--out", str(target)]
    )
    assert result.exit_code == code, result.output
    assert f"case 0: {outcome}; results in {target}" in result.stdout
    assert ("takeoff failed" in result.stderr) == (code == 1)
    assert (target / "metrics.json").is_file()


# -------------------------------------------------------------------------------- report --
def test_a_near_constant_metric_is_drawn(tmp_path, spec):
    """engine-out-before-v1 with a dispersed drag: the same stop in every case but for the
    last digits of its metrics (it was ValueError: Too many bins for data range)."""
    near = {metric: [1234.5, 1234.5 + 2.5e-13] for metric, _ in KEY_METRICS}
    out = campaign_folder(spec, tmp_path / "out", outcome="stopped", success=True, **near)
    result = runner.invoke(app, ["campaign", "report", str(out)])
    assert result.exit_code == 0, result.output
    assert "Key metrics" in (out / "report.html").read_text()
    for x in (np.array(near["X_liftoff_m"]), np.zeros(3), np.array([1.0, 2.0])):
        edges = bin_edges(x)
        assert len(edges) == 31 and np.all(np.diff(edges) > 0)
        assert edges[0] <= x.min() and x.max() <= edges[-1]


def test_a_report_that_cannot_be_written_is_one_line(tmp_path, spec, monkeypatch):
    out = campaign_folder(spec, tmp_path / "out", success=True)
    before = snapshot(out)

    def refuse(*args, **kwargs):
        raise PermissionError(13, "Permission denied")

    monkeypatch.setattr("rlv_takeoff.studies.campaign.store.os.replace", refuse)
    message = one_line(runner.invoke(app, ["campaign", "report", str(out)]))
    assert "report.html: cannot write it: Permission denied" in message
    assert snapshot(out) == before


def test_the_report_header_states_the_cases_run(tmp_path, spec):
    spec.write_text(SPEC.replace("runs = 2", "runs = 2000"))
    out = campaign_folder(spec, tmp_path / "out", cases=5, success=True)
    assert "<h2>Campaign 'tiny': 5 cases run</h2>" in report_section(out)
    # a built-in's description quotes no size, which --runs changes
    assert "2,000" not in load_spec("paper-dispersion").spec.description


# ------------------------------------------------------------------------------ progress --
def test_the_rate_stops_with_the_last_case():
    now = [0.0]
    bar = Progress(_Rate(), get_time=lambda: now[0])
    task = bar.add_task("campaign", total=4, resumed=0, failed=1)
    now[0] = 2.0
    bar.update(task, completed=4)
    now[0] = 40.0  # the kept cases and the report take their time
    shown = str(_Rate().render(bar.tasks[0]))
    assert shown.split() == ["2.0", "runs/s", "1", "failed"]
    bar.add_task("report", total=1)
    assert str(_Rate().render(bar.tasks[1])) == ""  # a step after the cases has no rate
