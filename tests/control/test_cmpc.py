"""The constrained pitch MPC (control.pitch = "cmpc", docs/controllers.md): it flies the paper's
cases, keeps the elevator within its position and rate limits where the unconstrained law asks
for more, and each step's QP equals quadprog's on problems of a real takeoff."""

import numpy as np
import pytest

from helpers import LONGITUDINAL_CASES, scenario
from helpers import box_and_rate_rows as _rows
from helpers import quadprog_solution as _quadprog
from rlv_takeoff import load_scenario, simulate
from rlv_takeoff.config import load_vehicle
from rlv_takeoff.core import layout as lay
from rlv_takeoff.core.gnc import mpc
from rlv_takeoff.core.plant.atmosphere import isa
from rlv_takeoff.design.gains import mpc_hessian
from rlv_takeoff.design.nominal import design_nominal
from rlv_takeoff.design.pack import pack

WEAK = {"uncertainty": {"pitch_moment": 0.3}}


def _cmpc(name, **sections):
    base, _ = load_scenario(name)
    return scenario(base, control={"pitch": "cmpc"}, **sections)


@pytest.fixture(scope="module")
def weak():
    return {
        pitch: simulate(scenario(_cmpc("nominal"), control={"pitch": pitch}, **WEAK))
        for pitch in ("impc", "cmpc")
    }


@pytest.mark.parametrize("name", LONGITUDINAL_CASES)
def test_cmpc_flies_the_paper_cases_to_the_safe_altitude(name):
    r = simulate(_cmpc(name))
    m = r.metrics
    assert m["success"], m["failure_reason"]
    assert m["tlc_stability_ok"]
    assert m["max_pitch_deg"] < r.vehicle.gear.pitch_tail_strike_deg
    assert m["max_abs_H_error_m"] < 10.0 and m["max_abs_V_error_mps"] < 2.0
    assert r.column("qp_fallbacks")[-1] == 0.0


def test_cmpc_keeps_the_elevator_within_its_limits_where_impc_asks_for_more(weak):
    """With 30 % of the pitching moment the unconstrained law asks for far more than the
    elevator's 30 deg and jumps by more than its rate; the constrained one never does."""
    v = weak["cmpc"].vehicle.actuators.elevator
    step = v.rate_deg_s * 0.01
    impc = weak["impc"].column("delta_e_cmd_deg")
    assert np.abs(impc).max() > v.max_deg + 10.0 and np.abs(np.diff(impc)).max() > 10 * step
    r = weak["cmpc"]
    assert r.metrics["success"], r.metrics["failure_reason"]
    cmd = r.column("delta_e_cmd_deg")
    assert np.abs(cmd).max() <= v.max_deg + 1e-9
    assert np.abs(np.diff(cmd)).max() <= step + 1e-9
    assert (r.column("qp_active_rows") > 0).mean() > 0.05  # the constraints did bind
    assert r.column("qp_fallbacks")[-1] == 0.0


def _problems(sc, run, count):
    """The QPs of ``count`` ticks of ``run`` where rows were active, rebuilt from its log
    rows by the core's own functions (the flight-path rate from the log's theta) on a cold
    memory: (P, d_u, lo, hi, the first move returned, the memory's minimiser)."""
    v = load_vehicle(sc.vehicle)
    packed = pack(sc, v, design_nominal(sc, v))
    p, tab = packed.p, packed.tab
    col = run.column
    t = col("t_s")
    theta_dot = np.gradient(np.radians(col("theta_deg")), t)
    rows = np.flatnonzero((col("qp_active_rows") > 0) & (col("phase") < 2.5))
    n = int(p[lay.Par.mpc_n])
    P = mpc_hessian(n, p[lay.Par.control_period], p[lay.Par.mpc_Q])
    for i in rows[:: max(1, rows.size // count)][:count]:
        x, aux, d = np.zeros(lay.N_X), np.zeros(lay.N_A), np.zeros(lay.N_D, dtype=np.int64)
        x[lay.State.omega_z] = np.radians(col("omega_z_deg_s")[i])
        x[lay.State.m] = col("mass_kg")[i]
        aux[lay.Aux.rho] = isa(p[lay.Par.runway_elevation] + col("H_m")[i])[0]
        aux[lay.Aux.V_air], aux[lay.Aux.T] = col("V_air_mps")[i], col("thrust_N")[i]
        aux[lay.Aux.alpha], aux[lay.Aux.pitch] = np.radians(
            [col("alpha_deg")[i], col("pitch_deg")[i]]
        )
        d[lay.Disc.phase] = int(col("phase")[i])
        M_F0, E, G = mpc.modelled_moments(x, aux, d, p)
        tau = t[i]  # the nominal's clock: close enough for a realistic problem
        alpha_cmd = np.radians(col("alpha_cmd_deg")[i])
        aux[lay.Aux.theta_dot] = theta_dot[i]
        args = (alpha_cmd, aux[lay.Aux.alpha], x[lay.State.omega_z], theta_dot[i])
        acc = mpc.mpc_acceleration(*args, tab, p, tau)
        c, tel = np.zeros(mpc.controller_memory_size(p)), np.zeros(lay.N_T)
        u = np.zeros(lay.N_U)
        u[lay.Cmd.delta_e_cmd] = np.radians(col("delta_e_cmd_deg")[i - 1])
        free = d[lay.Disc.phase] != lay.Phase.THREE_WHEEL
        first = mpc.cmpc_elevator(
            acc, alpha_cmd, x, aux, M_F0, col("K_F_hat")[i] * E + G, u, free, tab, p, c, tel, tau
        )
        _, _, _, _, d_u, dq, _, lo, hi, _ = mpc._cmpc_parts(c, p, tab)
        if tel[lay.Tel.qp_active] > 0:
            yield P, d_u.copy(), lo.copy(), hi.copy(), first, dq.copy()


@pytest.mark.parametrize("case", ["nominal", "pitch_moment 0.3"])
def test_the_qp_of_a_real_takeoff_equals_quadprog(case, weak):
    sc = _cmpc("nominal", **(WEAK if case != "nominal" else {}))
    run = weak["cmpc"] if case != "nominal" else simulate(sc)
    found = 0
    for P, d_u, lo, hi, first, d in _problems(sc, run, 6):
        found += 1
        A = _rows(P.shape[0])
        assert np.all(A @ d <= hi + 1e-10) and np.all(A @ d >= lo - 1e-10)
        np.testing.assert_allclose(d, _quadprog(P, -P @ d_u, lo, hi), rtol=0, atol=1e-9)
        assert first == min(hi[0], max(lo[0], d[0])) and lo[0] <= first <= hi[0]
    assert found >= 3


def test_the_closed_form_test_is_a_proof():
    """Where the constrained MPC takes the closed form's first move without solving, the
    closed form's whole sequence meets every row; its first move is the sequence's first."""
    sc = _cmpc("nominal")
    v = load_vehicle(sc.vehicle)
    packed = pack(sc, v, design_nominal(sc, v))
    p, tab = packed.p, packed.tab
    rng = np.random.default_rng(3)
    c = np.zeros(mpc.controller_memory_size(p))
    n, Pinv, K1, Kk, d_u, _, e, _, _, _ = mpc._cmpc_parts(c, p, tab)
    h = p[lay.Par.control_period]
    step, de_max = p[lay.Par.de_rate] * h, p[lay.Par.de_max]
    proved = 0
    for _ in range(400):
        tau = rng.uniform(0.0, 90.0)
        ea, omega = rng.normal(0.0, 0.01), rng.normal(0.0, 0.02)
        s, m0 = rng.uniform(0.3, 3.0), rng.normal(0.0, 0.2)
        acc = mpc.mpc_acceleration(ea, 0.0, omega, 0.0, tab, p, tau)
        d0 = (acc - m0) / s
        mpc._closed_form_sequence(ea, h * omega, m0, s, n, Pinv, e, d_u, tab, p, tau)
        assert d_u[0] == pytest.approx(d0, abs=1e-12)
        if mpc._closed_form_feasible(
            d0, -de_max, de_max, ea, h * omega, m0, s, n, K1, Kk, tab, p, tau
        ):
            proved += 1
            assert np.all(np.abs(d_u) <= de_max + 1e-12)
            assert np.all(np.abs(np.diff(d_u)) <= step + 1e-12)
    assert proved > 20
