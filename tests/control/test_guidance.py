"""TLC guidance (9)-(23): Jacobians, pole placement, the second-order specification."""

import math

import numpy as np
import pytest

from helpers import scenario
from rlv_takeoff.config import load_vehicle
from rlv_takeoff.core import layout as lay
from rlv_takeoff.core.gnc.guidance import tlc_gain
from rlv_takeoff.core.gnc.plant_model import point_mass
from rlv_takeoff.design.gains import second_order
from rlv_takeoff.design.nominal import design_nominal
from rlv_takeoff.design.pack import pack

CLOSED = scenario(control={"mode": "closed-loop"})


@pytest.fixture(scope="module")
def setup():
    v = load_vehicle()
    nominal = design_nominal(CLOSED, v)
    return pack(CLOSED, v, nominal=nominal).p, nominal


def _nominal_point(nominal, t):
    i = round(t / nominal.dt)
    return {n.name: nominal.table[n][i] for n in lay.Nom}


def _matrices(p, s, airborne, gear_down=1.0):
    r = point_mass(
        p,
        s["V"],
        s["H"],
        s["H_dot"],
        s["alpha"],
        s["throttle"],
        s["m"],
        s["delta_e"],
        not airborne,
        gear_down,
    )
    A = np.array([[0, 1, 0, 0], [0, r[2], r[3], r[4]], [0, 0, 0, 1], [0, r[7], r[8], r[9]]])
    B = np.array([[0, 0], [r[5], r[6]], [0, 0], [r[10], r[11]]])
    return A, B


def _A_r(wn_V, wn_H, zeta):
    return np.array(
        [
            [0, 1, 0, 0],
            [-(wn_V**2), -2 * zeta * wn_V, 0, 0],
            [0, 0, 0, 1],
            [0, 0, -(wn_H**2), -2 * zeta * wn_H],
        ]
    )


@pytest.mark.parametrize("t_after_liftoff", [0.5, 5.0, 20.0, 45.0])
def test_closed_loop_matrix_equals_the_desired_one(setup, t_after_liftoff):
    p, nominal = setup
    s = _nominal_point(nominal, nominal.t_liftoff + t_after_liftoff)
    gear = 1.0 if s["H"] < 10.0 else 0.0
    A, B = _matrices(p, s, True, gear)
    wn_V, wn_H, zeta = 0.42, 0.37, p[lay.Par.zeta_V]
    K, cond = tlc_gain(
        p,
        s["V"],
        s["H"],
        s["H_dot"],
        s["alpha"],
        s["throttle"],
        s["m"],
        s["delta_e"],
        True,
        gear,
        wn_V,
        wn_H,
    )
    A_r = _A_r(wn_V, wn_H, zeta)
    np.testing.assert_array_equal(A[[0, 2]], A_r[[0, 2]])  # rows 1 and 3 already match
    np.testing.assert_allclose(A + B @ K, A_r, atol=1e-9)
    assert 1.0 < cond < 1e3
    assert np.all(np.linalg.eigvals(A + B @ K).real < 0)


def test_runway_law_is_a_scalar_speed_law(setup):
    p, nominal = setup
    s = _nominal_point(nominal, 15.0)
    A, B = _matrices(p, s, False)
    K, _ = tlc_gain(
        p, s["V"], 0.0, 0.0, s["alpha"], s["throttle"], s["m"], 0.0, False, 1.0, 0.4, 0.4
    )
    assert np.all(K[0] == 0.0) and np.all(K[1, 2:] == 0.0)  # no alpha, no height channel
    Acl = A[:2, :2] + B[:2, 1:2] @ K[1:2, :2]
    np.testing.assert_allclose(Acl, _A_r(0.4, 0.4, p[lay.Par.zeta_V])[:2, :2], atol=1e-12)
    # friction enters the speed channel: d(V')/d(throttle) includes mu sin(alpha)
    ca, sa = math.cos(s["alpha"]), math.sin(s["alpha"])
    assert B[1, 1] == pytest.approx(p[lay.Par.T_max] * (ca + p[lay.Par.mu] * sa) / s["m"])


@pytest.mark.parametrize(("t", "airborne"), [(15.0, False), (45.0, True), (70.0, True)])
def test_jacobians_match_central_differences(setup, t, airborne):
    p, nominal = setup
    s = _nominal_point(nominal, t)
    args = [s["V"], s["H"], s["H_dot"], s["alpha"], s["throttle"]]
    r = point_mass(p, *args, s["m"], s["delta_e"], not airborne, 0.0)
    steps = [1e-3, 1e-3, 1e-4, 1e-6, 1e-6]
    for k, step in enumerate(steps):
        hi, lo = list(args), list(args)
        hi[k] += step
        lo[k] -= step
        f_hi = point_mass(p, *hi, s["m"], s["delta_e"], not airborne, 0.0)
        f_lo = point_mass(p, *lo, s["m"], s["delta_e"], not airborne, 0.0)
        for row, col in ((0, 2 + k), (1, 7 + k)):
            fd = (f_hi[row] - f_lo[row]) / (2 * step)
            assert r[col] == pytest.approx(fd, rel=1e-6, abs=1e-9), (row, k)


@pytest.mark.parametrize("zeta", [0.3, 0.7, 0.9])
def test_second_order_specification_inverts_rise_time_and_overshoot(zeta):
    """(19)-(20): from (omega_n, zeta) to (t_r, sigma) and back; and the step response of
    the second-order system shows them."""
    wn = 0.4
    t_r = (math.pi - math.acos(zeta)) / (wn * math.sqrt(1 - zeta**2))
    sigma = 100 * math.exp(-math.pi * zeta / math.sqrt(1 - zeta**2))
    wn2, zeta2 = second_order(t_r, sigma)
    assert wn2 == pytest.approx(wn, rel=1e-12) and zeta2 == pytest.approx(zeta, rel=1e-12)
    from scipy.signal import lti, step

    t, y = step(lti([wn**2], [1, 2 * zeta * wn, wn**2]), T=np.linspace(0, 5 * t_r, 20001))
    assert t[np.argmax(y >= 1.0)] == pytest.approx(t_r, rel=1e-3)  # first crossing of 1
    assert 100 * (y.max() - 1) == pytest.approx(sigma, rel=1e-3)


# --- the nominal's clocks (docs/model.md §7) -------------------------------------------------


def _run(clock="events", **uncertainty):
    from rlv_takeoff import simulate

    sc = scenario(CLOSED, uncertainty=uncertainty, guidance={"clock": clock})
    return simulate(sc)


def _liftoff_row(r):
    t_lo = next(e["t_s"] for e in r.events if e["event"] == "liftoff")
    return t_lo, int(np.searchsorted(r.column("t_s"), t_lo))


def test_rotation_starts_when_the_airspeed_reaches_V_R():
    """A heavy, weak vehicle accelerates more slowly than its nominal: the alpha program leaves the
    ground attitude at the first control tick with V_air >= V_R, not at the nominal's time."""
    r = _run(mass=1.1, thrust=0.7)
    ground = r.column("alpha_ref_deg")[0]
    i = int(np.argmax(r.column("alpha_ref_deg") > ground + 1e-9))
    V_R = r.nominal.V_R
    k = int(np.argmax(r.column("V_air_mps") >= V_R))  # logged every control period
    assert k <= i <= k + 2  # the tick that sees V_R latches it, the ramp starts from there
    assert r.column("t_s")[i] > r.nominal.t_rotation + 1.0  # well after the nominal's time
    # the paper's time clock rotates on the nominal's schedule, whatever the speed
    rt = _run("time", mass=1.1, thrust=0.7)
    j = int(np.argmax(rt.column("alpha_ref_deg") > ground + 1e-9))
    assert abs(rt.column("t_s")[j] - r.nominal.t_rotation) < 0.035
    assert rt.column("V_air_mps")[j] < V_R - 1.0


def _nominal_column(nominal, col, tau):
    grid = np.arange(nominal.table.shape[1]) * nominal.dt
    return np.interp(tau, grid, nominal.table[col])


def _airborne_ticks(r):
    """Rows logged at the end of a whole step in the air, and the time of the control tick
    whose references they carry (the step's start)."""
    t, h = r.column("t_s"), r.nominal.dt
    on_grid = np.abs(t / h - np.round(t / h)) < 1e-6
    rows = on_grid & (r.column("phase") == lay.Phase.AIRBORNE)
    rows[: int(np.argmax(rows)) + 2] = False  # the lift-off tick itself is off the grid
    return rows, t[rows] - h


def test_time_clock_indexes_the_whole_nominal_by_time():
    r = _run("time", lift=0.95)
    rows, tick = _airborne_ticks(r)
    want = _nominal_column(r.nominal, lay.Nom.H, tick)
    assert np.allclose(r.column("H_ref_m")[rows], want, atol=1e-9)


def test_events_clock_restarts_the_height_reference_at_lift_off_and_keeps_the_speed_one():
    """Late lift-off (less lift): the height reference is the nominal's climb from our
    lift-off, the speed reference goes on without a jump (no throttle cut)."""
    r = _run(lift=0.9)
    t_lo, i = _liftoff_row(r)
    assert t_lo > r.nominal.t_liftoff + 1.0
    rows, tick = _airborne_ticks(r)
    want = _nominal_column(r.nominal, lay.Nom.H, tick - (t_lo - r.nominal.t_liftoff))
    assert np.allclose(r.column("H_ref_m")[rows], want, atol=1e-9)
    assert r.column("H_ref_m")[i] == pytest.approx(0.0, abs=1e-6)
    V_ref, V = r.column("V_ref_mps"), r.column("V_mps")
    assert V_ref[i + 1] == pytest.approx(V[i], abs=0.05)  # from our speed: at most a tick's rise
    assert abs(V_ref[i + 1] - V_ref[i - 1]) < abs(V[i - 1] - V_ref[i - 1]) + 0.05
    thr = r.column("throttle_cmd")
    assert thr[i : i + 200].min() > thr[i - 1] - 0.05  # no throttle cut at lift-off


def test_a_late_lift_off_raises_alpha_on_the_runway_within_the_tail_margin():
    r = _run(lift=0.8)
    assert r.metrics["success"], r.metrics["failure_reason"]
    p = pack(scenario(CLOSED), load_vehicle(), nominal=r.nominal).p
    ground = r.column("phase") != lay.Phase.AIRBORNE
    alpha_lo = _nominal_column(r.nominal, lay.Nom.alpha, r.nominal.t_liftoff)
    alpha_cmd = np.radians(r.column("alpha_cmd_deg")[ground])
    assert alpha_cmd.max() > alpha_lo + np.radians(0.5)  # it rose
    assert alpha_cmd.max() <= p[lay.Par.pitch_runway_max] + 1e-12  # never past the margin
    margin = scenario(CLOSED).guidance.tail_margin_m
    assert r.column("tail_clearance_m")[ground].min() > 0.5 * margin
    # the paper's clock keeps the nominal lift-off attitude: a longer roll to the first
    # lift-off (the events clock then skips: docs/model.md §7)
    paper = _run("time", lift=0.8).metrics
    assert paper["X_first_liftoff_m"] > r.metrics["X_first_liftoff_m"] + 300.0


def test_the_runway_pitch_limit_leaves_the_tail_margin(setup):
    p, _ = setup
    pitch = p[lay.Par.pitch_runway_max]
    clearance = p[lay.Par.cg_height] - p[lay.Par.tail_arm] * math.sin(pitch)
    clearance -= p[lay.Par.tail_height] * math.cos(pitch)
    assert clearance == pytest.approx(scenario(CLOSED).guidance.tail_margin_m, abs=1e-12)
    assert math.radians(13.0) < pitch < math.radians(16.0)  # between the climb and the strike


def test_a_lift_off_at_a_control_tick_restarts_the_height_clock_too():
    """In the ideal-attitude mode the attitude follows each tick's command, so the lift-off
    can fire at the tick itself rather than inside a step; its clocks restart all the same
    (they used to stay on the time clock)."""
    from rlv_takeoff import simulate

    r = simulate("lift-10")  # ideal attitude, 10 % less lift: lifts off late, at a tick
    t_lo, _ = _liftoff_row(r)
    assert abs(t_lo / r.nominal.dt - round(t_lo / r.nominal.dt)) < 1e-6  # on the tick grid
    assert t_lo > r.nominal.t_liftoff + 0.5
    # it skips off the runway twice; until the first re-contact the clock is that of the tick
    t_contact = next(e["t_s"] for e in r.events if e["event"] == "ground_contact_after_liftoff")
    rows, tick = _airborne_ticks(r)
    first = r.column("t_s")[rows] < t_contact  # rows logged before it: their tick too
    want = _nominal_column(r.nominal, lay.Nom.H, tick[first] - (t_lo - r.nominal.t_liftoff))
    assert first.sum() > 20
    assert np.allclose(r.column("H_ref_m")[rows][first], want, atol=1e-9)
