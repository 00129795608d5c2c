"""The controllers side by side (rlv_takeoff.studies.comparison): every law flies the same cases and
is measured the same way."""

import json

import numpy as np
import pytest
from typer.testing import CliRunner

from rlv_takeoff.cli.main import app
from rlv_takeoff.config.scenario import Control
from rlv_takeoff.simulation.flight import simulate
from rlv_takeoff.studies.comparison import (
    Controller,
    compare,
    controllers,
    load_baselines,
    measure,
    select,
    summary,
    write_baselines,
)
from rlv_takeoff.studies.envelope import ROWS
from rlv_takeoff.studies.paper import PAPER_SCENARIOS

PAPER = Controller("impc", "mpc")


@pytest.fixture(scope="module")
def table():
    return compare([PAPER, Controller("mpc", "mpc")], dispersion_runs=3)


def test_every_controller_flies_every_case(table):
    per = table.groupby("controller")["case"].apply(list)
    assert per["impc/mpc"] == per["mpc/mpc"]  # the same cases, in the same order
    edges = sum(1 for r in ROWS if isinstance(r.low, float | int))
    assert len(per["impc/mpc"]) == len(PAPER_SCENARIOS) + 2 * edges + 3
    paper = table[table["controller"] == "impc/mpc"]
    assert paper["success"].all()  # the paper's laws hold over the paper, the envelope, a draw


def test_the_controllers_are_every_name_the_keys_take():
    names = [c.name for c in controllers()]
    assert names[0] == "impc/mpc"
    for law in Control.model_fields["pitch"].annotation.__args__:
        # every built-in law; "user" names a law of the user's, not the comparison's to fly
        assert any(n.startswith(f"{law}/") for n in names) == (law != "user"), law
    with pytest.raises(ValueError, match="unknown pid/xyz"):
        select("impc/mpc,pid/xyz")


def test_the_effort_and_the_errors_are_measured_from_the_run():
    result = simulate("crosswind")
    m = measure(result, 0.1)
    beta = result.column("beta_deg")[result.column("V_air_mps") > 20.0]
    assert m["beta_rms_deg"] == pytest.approx(np.sqrt(np.mean(beta**2)))
    assert m["beta_rms_deg"] > 0.0 and m["delta_r_rate_rms_deg_s"] > 0.0
    assert m["H_rms_error_m"] == result.metrics["H_rms_error_m"]
    assert m["us_per_step"] == pytest.approx(0.1e6 / (result.column("t_s")[-1] / 0.01))


def test_the_summary_counts_successes_and_takes_the_worst_deflection(table, tmp_path):
    s = summary(table)
    row = s[(s["controller"] == "impc/mpc") & (s["set"] == "paper")].iloc[0]
    assert row["success"] == f"{len(PAPER_SCENARIOS)}/{len(PAPER_SCENARIOS)}"
    part = table[(table["controller"] == "impc/mpc") & (table["set"] == "paper")]
    assert row["max_abs_delta_e_deg"] == part["max_abs_delta_e_deg"].max()
    write_baselines(table, tmp_path / "b")
    assert load_baselines(tmp_path / "b").equals(table)
    kind = json.loads((tmp_path / "b" / "manifest.json").read_text())["kind"]
    assert kind == "baselines" and (tmp_path / "b" / "baselines.png").stat().st_size > 0


def test_the_command_refuses_an_unknown_controller_in_one_line(tmp_path):
    res = CliRunner().invoke(
        app, ["baselines", "--out", str(tmp_path / "b"), "--controllers", "lqg/mpc"]
    )
    assert res.exit_code == 2 and "unknown lqg/mpc" in res.output
    assert not (tmp_path / "b").exists()


@pytest.mark.parametrize("names", ["impc/mpc,impc/mpc", "mpc/mpc, impc/mpc ,mpc/mpc"])
def test_a_controller_named_twice_is_refused_in_one_line(tmp_path, names):
    res = CliRunner().invoke(
        app, ["baselines", "--out", str(tmp_path / "b"), "--controllers", names]
    )
    lines = res.stderr.strip().splitlines()
    assert res.exit_code == 2 and len(lines) == 1, res.output
    twice = "mpc/mpc" if names.startswith("mpc") else "impc/mpc"
    assert lines[0] == f"error: --controllers {names}: {twice} named more than once"
    assert list(tmp_path.iterdir()) == []
