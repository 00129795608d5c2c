"""Metrics that hold however the run is recorded (issue 20, items 3, 4 and 13): the compiled
loop folds every row it makes into running statistics, the lift-off is the last one, and a
record that fills grows instead of ending the run."""

import math
from pathlib import Path

import numpy as np
import pytest

from helpers import scenario
from rlv_takeoff import load_scenario, simulate
from rlv_takeoff.core import layout as lay
from rlv_takeoff.core.entry import EVENTS_FIRST, EVENTS_MAX
from rlv_takeoff.simulation.metrics import METRICS, TRACKING, markdown_table


@pytest.mark.parametrize(
    "name",
    ["nominal", "lift-10", "engine-out-before-v1", "turbulence-moderate", "open-loop-takeoff"],
)
def test_metrics_are_the_same_at_every_log_rate(name):
    base, _ = load_scenario(name)
    every = simulate(base)
    for rate in (10, 0):
        thinned = simulate(scenario(base, run={"log_every_steps": rate}))
        assert thinned.data.shape[0] < every.data.shape[0]
        assert thinned.metrics == every.metrics, rate


def test_the_statistics_are_those_of_the_rows_logged_at_every_step():
    """The running statistics agree with the same reductions over the whole log (when every
    step is logged): the fold is the reduction it declares."""
    r = simulate("lift-10")
    m = r.metrics
    col = r.column
    ground = col("phase") != lay.Phase.AIRBORNE
    assert m["max_pitch_deg"] == col("pitch_deg").max()
    assert m["max_abs_Y_ground_m"] == np.abs(col("Y_m")[ground]).max()
    assert m["min_main_leg_load_N"] == np.minimum(col("P_ml_N"), col("P_mr_N"))[ground].min()
    assert m["max_abs_delta_e_deg"] == np.abs(col("delta_e_deg")).max()
    assert m["V_rms_error_mps"] == pytest.approx(
        math.sqrt(np.mean((col("V_mps") - col("V_ref_mps")) ** 2)), rel=1e-12
    )
    assert m["fuel_used_kg"] == col("mass_kg")[0] - col("mass_kg")[-1]
    # the screen: the first step airborne at 35 ft after the last lift-off
    after = (col("t_s") >= m["t_liftoff_s"]) & ~ground & (col("H_m") >= lay.SCREEN_HEIGHT_M)
    assert m["X_screen_m"] == col("X_m")[np.nonzero(after)[0][0]]


def test_a_skip_reports_the_last_liftoff_and_counts_the_recontacts():
    """lift-10 touches the runway again twice after its first lift-off (ground effect and the
    10 % lift): the takeoff is the last lift-off, after which it stays airborne."""
    r = simulate("lift-10")
    m, events = r.metrics, r.events
    lofs = [e for e in events if e["event"] == "liftoff"]
    contacts = [e for e in events if e["event"] == "ground_contact_after_liftoff"]
    assert len(lofs) == 3 and len(contacts) == 2 and m["recontacts"] == 2
    assert m["t_liftoff_s"] == lofs[-1]["t_s"] > contacts[-1]["t_s"] > lofs[0]["t_s"]
    assert m["X_liftoff_m"] == lofs[-1]["X_m"] and m["V_liftoff_mps"] == lofs[-1]["V_mps"]
    assert m["t_first_liftoff_s"] == lofs[0]["t_s"] and m["X_first_liftoff_m"] == lofs[0]["X_m"]
    assert m["X_liftoff_m"] > m["X_first_liftoff_m"] + 100.0
    assert m["psi_liftoff_deg"] == pytest.approx(
        r.column("yaw_deg")[np.searchsorted(r.column("t_s"), m["t_liftoff_s"])], abs=1e-12
    )
    clean = simulate("nominal").metrics
    assert clean["recontacts"] == 0 and clean["t_first_liftoff_s"] == clean["t_liftoff_s"]


def test_a_chattering_event_grows_the_record_and_is_named_when_it_cannot(monkeypatch):
    """Alpha limits typed in radians make the nose wheel chatter on the runway (39 lift-offs
    and touch-downs): the record grows past its first 64 events and the run ends as it really
    does, an overrun; a record that cannot grow names the event, its count and what to
    check."""
    base, _ = load_scenario("nominal")
    chatter = scenario(base, guidance={"alpha_limits_deg": (-0.087, 0.26)})
    grown = simulate(chatter)
    assert len(grown.events) > EVENTS_FIRST and grown.status == "runway_overrun"
    monkeypatch.setattr("rlv_takeoff.core.entry.EVENTS_MAX", EVENTS_FIRST)
    full = simulate(chatter)
    reason = full.metrics["failure_reason"]
    assert full.status == "log_full" and len(full.events) == EVENTS_FIRST
    assert reason.startswith(f"recorder full: {EVENTS_FIRST} events, nose_wheel_") and (
        "times: it chatters; check the pitch command near the ground attitude: "
        "guidance.alpha_limits_deg (degrees)" in reason
    ), reason
    assert EVENTS_MAX > EVENTS_FIRST


def test_every_metric_is_declared_and_documented():
    m = simulate("nominal").metrics
    declared = [*METRICS, *TRACKING]
    assert [k for k in m if k in declared] == declared
    text = (Path(__file__).parents[2] / "docs" / "metrics.md").read_text()
    assert markdown_table() in text, "docs/metrics.md is out of date: regenerate its table"
    assert (
        f"holds {EVENTS_FIRST} events at first" in text and f"up to {EVENTS_MAX:,} events" in text
    )
