"""The field length of FAR 25.109/25.113 (docs/field-length.md): the balanced V1 balances,
the distances behave as the regulations' definitions make them, V_MCG, the command."""

import json

import pytest
from typer.testing import CliRunner

from helpers import scenario
from rlv_takeoff.cli.main import app
from rlv_takeoff.config import load_scenario
from rlv_takeoff.studies.field_length import (
    AEO_FACTOR,
    V_MCG_DEVIATION_M,
    field_length,
    load_field_length,
    write_field_length,
)

NOMINAL, VEHICLE = load_scenario("nominal")
# at 0.9 throttle the all-engines takeoff is short and one engine out leaves less thrust than
# it used, so on a wet runway the stop and the go cross below V_R
HOT = scenario(NOMINAL, nominal={"throttle": 0.9})


@pytest.fixture(scope="module")
def wet():
    return field_length(HOT, VEHICLE, conditions=("wet",), points=5)


def test_accelerate_stop_equals_accelerate_go_at_the_balanced_v1(wet):
    s = wet.summary["wet"]
    assert s["balanced"]
    assert abs(s["balance_residual_m"]) <= 1.0
    assert s["BFL_m"] == pytest.approx(s["AGD_at_balance_m"], abs=1.0)
    assert s["V1_balanced_mps"] <= wet.summary["V_R_mps"]
    # the stop lengthens and the go shortens with V_EF, so the balance is one crossing
    part = wet.table.sort_values("V_EF_mps")
    assert part["ASD_m"].is_monotonic_increasing
    assert part["AGD_field_m"].is_monotonic_decreasing
    lo = part[part["V1_mps"] < s["V1_balanced_mps"]]
    hi = part[part["V1_mps"] > s["V1_balanced_mps"]]
    assert (lo["ASD_m"] < lo["AGD_field_m"]).all() and (hi["ASD_m"] > hi["AGD_field_m"]).all()
    assert s["field_length_m"] == pytest.approx(max(s["BFL_m"], wet.summary["TOD_aeo_m"]), abs=1.0)


def test_distances_follow_the_definitions(wet):
    t = wet.table
    # the wet accelerate-stop is the greater of the engine-out and the all-engines stop, and
    # of the dry one (FAR 25.109(a), (b)); the 2 s at V1 are in each
    assert (t["ASD_m"] >= t[["ASD_oei_m", "ASD_aeo_m"]].max(axis=1) - 1e-9).all()
    assert (t["V1_mps"] > t["V_EF_mps"]).all()  # the speed gained while recognising
    assert wet.summary["TOD_aeo_m"] == pytest.approx(AEO_FACTOR * wet.summary["AEO_screen_m"])
    assert (t["AGD_15ft_m"] < t["AGD_m"]).all()  # 15 ft comes before 35 ft


def test_v_mcg_is_where_the_deviation_without_nose_wheel_steering_reaches_9_1_m(wet):
    v = wet.summary["V_MCG"]
    assert v["V_MCG_mps"] is not None
    assert v["deviation_m"] <= V_MCG_DEVIATION_M
    assert v["V_MCG_mps"] <= wet.summary["wet"]["V_EF_balanced_mps"]  # FAR 25.107(a)(1)


def test_the_folder_reads_back(wet, tmp_path):
    write_field_length(wet, tmp_path / "fl")
    back = load_field_length(tmp_path / "fl")
    assert back.summary["wet"]["BFL_m"] == wet.summary["wet"]["BFL_m"]
    assert back.table.equals(wet.table)
    manifest = json.loads((tmp_path / "fl" / "manifest.json").read_text())
    assert manifest["kind"] == "field-length"


def test_the_command_writes_the_folder_and_refuses_a_bad_runway(tmp_path):
    runner = CliRunner()
    out = tmp_path / "fl"
    res = runner.invoke(
        app, ["field-length", "nominal", "--out", str(out), "--runway", "dry", "--points", "3"]
    )
    assert res.exit_code == 0, res.output
    summary = json.loads((out / "field-length.json").read_text())
    assert summary["dry"]["field_length_m"] >= summary["TOD_aeo_m"]
    assert (out / "field-length.png").stat().st_size > 0
    bad = runner.invoke(
        app, ["field-length", "nominal", "--out", str(tmp_path / "x"), "--runway", "damp"]
    )
    assert bad.exit_code == 2 and "expected dry, wet or both" in bad.output
    assert not (tmp_path / "x").exists()
    open_loop = runner.invoke(
        app, ["field-length", "open-loop-takeoff", "--out", str(tmp_path / "y")]
    )
    assert open_loop.exit_code == 2 and "closed loop" in open_loop.output
    assert "Traceback" not in open_loop.output and not (tmp_path / "y").exists()
