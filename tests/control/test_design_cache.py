"""The nominal is designed once per design-relevant configuration and reused, from the
vehicle and its program alone, and its transitions are never missed."""

import numpy as np
import pytest

import rlv_takeoff.design.nominal as nominal_module
from helpers import evaluate, scenario
from rlv_takeoff import load_scenario, simulate
from rlv_takeoff.core import layout as lay
from rlv_takeoff.design.nominal import design_key, design_nominal


@pytest.fixture()
def designs(monkeypatch):
    """Count the designs actually flown, with an empty cache."""
    calls = []
    monkeypatch.setattr(nominal_module, "_DESIGNS", type(nominal_module._DESIGNS)())

    def counting(sc, v):
        calls.append(sc.name)
        return design_nominal(sc, v)

    monkeypatch.setattr(nominal_module, "design_nominal", counting)
    return calls


def test_the_key_follows_only_what_the_design_depends_on():
    base, vehicle = load_scenario("nominal")
    key = design_key(base, vehicle)
    for unknown in (
        {"uncertainty": {"lift": 0.9}},
        {"wind": {"crosswind_mps": 5.0}},
        {"ground_effect": {"delta": 0.3}},
        {"name": "other"},
        {"initial": {"Y_m": 3.0, "yaw_deg": 2.0}},  # the disturbed start is the closed loop's
        {"runway": {"length_m": 3000.0}},  # and so is the runway's length
    ):
        assert design_key(scenario(base, **unknown), vehicle) == key, unknown
    for known in (
        {"mass": {"m_kg": 190000.0}},
        {"nominal": {"throttle": 0.75}},
        {"runway": {"mu": 0.03}},
    ):
        assert design_key(scenario(base, **known), vehicle) != key, known


def test_a_dispersion_of_unknowns_designs_once_with_identical_results(designs):
    base, vehicle = load_scenario("nominal")
    cases = [
        scenario(base, uncertainty={"lift": k}, run={"log_every_steps": 0})
        for k in (0.95, 1.0, 1.05)
    ]
    cached = [simulate(sc, vehicle).metrics for sc in cases]
    assert len(designs) == 1
    nominal_module._DESIGNS.clear()
    fresh = simulate(cases[2], vehicle).metrics
    assert fresh == cached[2]
    assert len(designs) == 2


def test_a_cached_design_cannot_be_changed_by_a_user(designs):
    r = simulate("nominal")
    with pytest.raises(ValueError):
        r.nominal.table[0, 0] = 0.0
    assert np.isfinite(r.nominal.table).all()


def test_a_failed_design_is_remembered(designs):
    base, vehicle = load_scenario("nominal")
    short = scenario(base, mass={"m_kg": 300000.0})
    reasons = {simulate(short, vehicle).metrics["failure_reason"] for _ in range(2)}
    assert len(reasons) == 1 and len(designs) == 1
    assert reasons.pop().startswith("nominal design: no lift-off")


def test_a_run_gives_the_same_bits_whatever_the_blas_threads():
    """Packing solves the MPC gains on one BLAS thread: a run in a process with one thread (a
    campaign worker) and one with several (the CLI) agree to the last bit."""
    import os
    import subprocess
    import sys

    code = (
        "import rlv_takeoff as rt; sc, v = rt.load_scenario('nominal', "
        "{'uncertainty.lift': 0.95, 'mpc.horizon_steps': 150}); "
        "print(repr(rt.simulate(sc, v).metrics['X_liftoff_m']))"
    )
    outputs = {
        subprocess.run(
            [sys.executable, "-c", code],
            capture_output=True,
            text=True,
            env=dict(os.environ, OPENBLAS_NUM_THREADS=n),
        ).stdout
        for n in ("1", "2")
    }
    assert len(outputs) == 1 and outputs.pop().strip()


@pytest.mark.parametrize(
    "overrides",
    [
        {"runway.mu": 0.03},
        {"runway.mu": 0.06},
        {"runway.mu": 0.13},
        {"vehicle.propulsion.T_max_N": 1.1e6},
    ],
)
def test_a_retrim_that_unloads_the_gear_at_a_tick_lifts_off(overrides):
    """In the design's ideal attitude the elevator is re-trimmed at each tick; when that alone
    takes the main-gear load below zero the lift-off fires at the tick (these designs used to
    miss it and roll to the runway's end)."""
    sc, vehicle = load_scenario("nominal", overrides)
    nominal = design_nominal(sc, vehicle)
    assert 30.0 < nominal.t_liftoff < 60.0
    assert simulate(sc, vehicle).metrics["success"]


def test_an_event_function_crossing_zero_at_a_tick_fires_there():
    from rlv_takeoff.core.sim.loop import _fire_at_tick

    x = np.zeros(lay.N_X)
    d = np.array([lay.Phase.TWO_WHEEL, 1, 1], dtype=np.int64)
    p = evaluate(scenario())[2].p
    before, after = np.full(lay.N_E, np.inf), np.full(lay.N_E, np.inf)
    before[lay.Ev.liftoff], after[lay.Ev.liftoff] = 10.0, -5.0  # the re-trim unloads it
    events = np.zeros((4, lay.N_EV_COL))
    n_ev, status = _fire_at_tick(2.5, x, d, p, before, after, events, 0, np.zeros(lay.N_A))
    assert n_ev == 1 and status == lay.Status.RUNNING
    assert events[0, lay.EvCol.code] == lay.Ev.liftoff and events[0, lay.EvCol.t] == 2.5
    assert d[lay.Disc.phase] == lay.Phase.AIRBORNE
    n_ev, _ = _fire_at_tick(2.6, x, d, p, after, after, events, n_ev, np.zeros(lay.N_A))
    assert n_ev == 1  # already negative: nothing new
