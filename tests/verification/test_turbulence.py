"""Dryden turbulence (docs/disturbances.md "Turbulence"): the discrete step is the exact one
(against the matrix exponential and Van Loan's covariance), the samples have the standard's
intensities, scales and spectra at any step, the angular rates are the filtered gradients with
their signs, the turbulence acts on the vehicle with the right sign, a seed fixes it and
"none" changes nothing."""

import math

import numpy as np
import pandas as pd
import pytest
from scipy import integrate, linalg, signal

from helpers import evaluate, scenario
from rlv_takeoff import load_scenario, simulate
from rlv_takeoff.config import load_vehicle
from rlv_takeoff.core import layout as lay
from rlv_takeoff.core._jit import njit
from rlv_takeoff.core.plant.turbulence import C1, C2, FT, dryden, dryden_block, intensities
from rlv_takeoff.design.pack import pack
from rlv_takeoff.studies.campaign import run_campaign

B = load_vehicle().geometry.b_m
W20 = 30.0 * 1852.0 / 3600.0  # moderate
V, H = 120.0, 10.0 * FT  # near lift-off, at the model's floor: the shortest scales
T_TOTAL = 6000.0  # s of samples at each step (why: test_the_intensities_hold_at_any_step)
OUT = (lay.Cmd.u_g, lay.Cmd.v_g, lay.Cmd.w_g, lay.Cmd.p_g, lay.Cmd.q_g, lay.Cmd.r_g)


@njit
def _series(normals, V, h, dt, W20, b):
    """The six components over len(normals) steps at constant V and h (row 0 starts them)."""
    z = np.zeros(lay.N_TURB)
    u = np.zeros(lay.N_U)
    work = np.empty((6, 3, 3))
    out = np.empty((normals.shape[0], 6))
    for i in range(normals.shape[0]):
        dryden(z, normals[i], V, h, dt, W20, b, i == 0, u, work)
        for k in range(6):
            out[i, k] = u[lay.Cmd.u_g + k]
    return out


def series(dt, seed=1):
    n = int(T_TOTAL / dt)
    normals = np.random.default_rng(seed).standard_normal((n, lay.N_TURB))
    return _series(normals, V, H, dt, W20, B)


def psd(component, omega):
    """MIL-F-8785C's one-sided Dryden spectra Phi(omega) [unit^2 s/rad] at (V, H)."""
    sigma_u, sigma_w, _, L_u, L_w = intensities(H, W20, B)

    def second(sigma, L):
        x = (L * omega / V) ** 2
        return sigma**2 * L / (math.pi * V) * (1.0 + 3.0 * x) / (1.0 + x) ** 2

    if component == "u":
        return sigma_u**2 * 2.0 * L_u / (math.pi * V) / (1.0 + (L_u * omega / V) ** 2)
    if component in ("v", "w"):
        return second(sigma_u if component == "v" else sigma_w, L_u if component == "v" else L_w)
    if component == "p":
        return (
            sigma_w**2
            / (V * L_w)
            * 0.8
            * (math.pi * L_w / (4.0 * B)) ** (1.0 / 3.0)
            / (1.0 + (4.0 * B * omega / (math.pi * V)) ** 2)
        )
    lag = 4.0 if component == "q" else 3.0
    inner = psd("w" if component == "q" else "v", omega)
    return (omega / V) ** 2 / (1.0 + (lag * B * omega / (math.pi * V)) ** 2) * inner


def analytic_sigma(component):
    return math.sqrt(integrate.quad(lambda w: psd(component, w), 0.0, np.inf, limit=400)[0])


def _block(theta, kappa):
    """(Phi, Q, P) of dryden_block read off its action: columns of Phi from unit states with
    zero normals, Q = L L^T from unit normals, P the same at start."""

    def step(z0, n, start):
        z = np.zeros(3)
        z[:] = z0
        dryden_block(z, 0, n, theta, kappa, start, np.empty((6, 3, 3)))
        return z

    eye = np.eye(3)
    Phi = np.column_stack([step(e, np.zeros(3), False) for e in eye])
    L = np.column_stack([step(np.zeros(3), e, False) for e in eye])
    L0 = np.column_stack([step(np.zeros(3), e, True) for e in eye])
    return Phi, L @ L.T, L0 @ L0.T


@pytest.mark.parametrize(
    ("theta", "kappa"), [(0.3, 0.05), (0.05, 0.05), (0.01, 0.0100001), (1.5, 0.2)]
)
def test_the_step_is_the_exact_discretisation(theta, kappa):
    """Against expm of the filter matrix and Van Loan's integral of the noise over the step
    (dt = 1, a = theta, b = kappa), including equal time constants and a step longer than T."""
    a, b = theta, kappa
    A = np.array([[-a, math.sqrt(2.0) * a, 0.0], [0.0, -a, 0.0], [b * C1, b * C2, -b]])
    G = np.array([[0.0], [math.sqrt(2.0 * a)], [0.0]])
    M = linalg.expm(np.block([[-A, G @ G.T], [np.zeros((3, 3)), A.T]]))
    Phi_exact = M[3:, 3:].T
    Q_exact = Phi_exact @ M[:3, 3:]
    P_exact = linalg.solve_continuous_lyapunov(A, -G @ G.T)
    Phi, Q, P = _block(theta, kappa)
    assert np.allclose(Phi, Phi_exact, rtol=0.0, atol=1e-12)
    assert np.allclose(Q, Q_exact, rtol=0.0, atol=1e-12)
    assert np.allclose(P, P_exact, rtol=0.0, atol=1e-12)
    assert np.allclose(P[:2, :2], [[1.0, 1.0 / math.sqrt(2.0)], [1.0 / math.sqrt(2.0), 1.0]])
    assert C1**2 + C2**2 + 2.0 * C1 * C2 * P[0, 1] == pytest.approx(1.0, abs=1e-15)  # unit y


@pytest.fixture(scope="module")
def samples():
    return {dt: series(dt) for dt in (0.005, 0.01, 0.02)}


@pytest.mark.parametrize("dt", [0.005, 0.01, 0.02])
def test_the_intensities_hold_at_any_step(samples, dt):
    """sigma of u_g, v_g, w_g within 2 % of the standard's, and of p_g, q_g, r_g within 3 % of
    the integral of their spectra. Why it is safe: over T_TOTAL the relative standard error of
    a sample sigma is about sqrt(T_c / (2 T_TOTAL)), T_c the integral of rho^2 doubled; it is
    largest for u_g (T_c = L_u / V = 0.19 s here): 0.4 %, so 2 % is five standard errors."""
    s = samples[dt]
    sigma_u, sigma_w, sigma_p, _, _ = intensities(H, W20, B)
    assert np.std(s[:, 0]) == pytest.approx(sigma_u, rel=0.02)
    assert np.std(s[:, 1]) == pytest.approx(sigma_u, rel=0.02)
    assert np.std(s[:, 2]) == pytest.approx(sigma_w, rel=0.02)
    assert sigma_p == pytest.approx(analytic_sigma("p"), rel=1e-9)
    for k, c in ((3, "p"), (4, "q"), (5, "r")):
        assert np.std(s[:, k]) == pytest.approx(analytic_sigma(c), rel=0.03), c
    assert abs(np.mean(s[:, 2])) < 0.03 * sigma_w


def _autocorrelation(x, lags):
    x = x - x.mean()
    f = np.fft.rfft(x, 2 * x.size)
    r = np.fft.irfft(f * np.conj(f))[: lags + 1]
    return r / r[0]


@pytest.mark.parametrize("dt", [0.005, 0.02])
def test_the_scales_are_the_standards(samples, dt):
    """The autocorrelation against the standard's, rho = exp(-x) for u_g and exp(-x)(1 - x/2)
    for v_g, w_g (x = V tau / L): within 0.03 at the lag L/V and at every lag to 10 L/V; and
    the integral scale, V times the integral of rho (L for u_g, L/2 for the second-order
    components), within 5 %, both by the trapezoid on the samples' lags (at dt = 0.02 s a lag
    is 0.8 L_w / V: the rule is off by 15 % there, the same for both)."""
    s = samples[dt]
    _, _, _, L_u, L_w = intensities(H, W20, B)
    for k, L, order in ((0, L_u, 1), (1, L_u, 2), (2, L_w, 2)):
        lag = L / V / dt
        rho = _autocorrelation(s[:, k], int(10 * lag) + 1)
        x = np.arange(rho.size) / lag
        want = np.exp(-x) * (1.0 if order == 1 else 1.0 - 0.5 * x)
        assert np.interp(lag, np.arange(rho.size), rho) == pytest.approx(
            math.exp(-1.0) * (1.0 if order == 1 else 0.5), abs=0.03
        )
        assert np.max(np.abs(rho - want)) < 0.03, k
        scale = V * dt * integrate.trapezoid(rho)
        assert scale == pytest.approx(V * dt * integrate.trapezoid(want), rel=0.05), k


def test_the_spectra_are_drydens(samples):
    """Welch spectra (2048-sample segments, about 580 of them at dt = 0.01 s) against Phi from
    0.2 Hz (below the corners of u_g and the rates) to a fifth of the Nyquist frequency, in
    bands of 16 bins: a band's mean within 7 % for all six components (its sampling error is
    near 1.5 %). The samples' spectrum is Phi folded about the sampling rate, sum over k of
    Phi(f + k/dt): w_g and q_g fall only as 1/f^2 past 6 Hz, so the folding adds 4 % to them
    even at 0.2 Hz (against Phi unfolded they read 1.03-1.06)."""
    dt = 0.01
    f, S = signal.welch(samples[dt], fs=1.0 / dt, nperseg=2048, axis=0)
    band = (f >= 0.2) & (f <= 0.2 / (2.0 * dt))
    n = np.count_nonzero(band) // 16 * 16
    folds = np.arange(-400, 401)[:, None] / dt
    for k, c in enumerate("uvwpqr"):
        want = 2.0 * math.pi * psd(c, 2.0 * math.pi * np.abs(f[band][:n] + folds)).sum(axis=0)
        got = S[band, k][:n]
        ratio = got.reshape(-1, 16).mean(axis=1) / want.reshape(-1, 16).mean(axis=1)
        assert np.all(np.abs(ratio - 1.0) < 0.07), (c, ratio.min(), ratio.max())


def test_the_angular_rates_are_the_gradients_along_the_path(samples):
    """q_g = dw_g/dx and r_g = dv_g/dx, x along the path, through the span's lag 4b/(pi V) and
    3b/(pi V): V q_g is the lagged time derivative of w_g (not its negative), V r_g that of
    v_g; p_g is independent of w_g."""
    dt = 0.005
    s = samples[dt]
    for rate, gust, lag in ((4, 2, 4.0), (5, 1, 3.0)):
        a = math.exp(-dt * math.pi * V / (lag * B))
        lagged = signal.lfilter([1.0 - a], [1.0, -a], np.gradient(s[:, gust], dt) / V)
        assert np.corrcoef(s[:, rate], lagged)[0, 1] > 0.9  # -0.9 with the sign reversed
    assert abs(np.corrcoef(s[:, 3], s[:, 2])[0, 1]) < 0.02


def _airborne(**gusts):
    """aux at 100 m/s in level flight at 50 m with the turbulence components given (in a
    scenario with turbulence: without, the wind is the mean wind bit for bit)."""
    sc = scenario(wind={"turbulence": "light"})
    x = pack(sc, load_vehicle()).x0.copy()
    x[lay.State.v_xg], x[lay.State.H] = 100.0, 50.0
    d = np.array([lay.Phase.AIRBORNE, 0, 1])
    u = np.zeros(lay.N_U)
    for name, value in gusts.items():
        u[lay.Cmd[name]] = value
    return evaluate(sc, x, u, d)[1]


def test_the_turbulence_acts_with_its_signs():
    """An updraft raises alpha by w_g/V, a head gust (u_g < 0) the airspeed, a gust blowing to
    the right gives air from the left (beta < 0); q_g > 0 (more updraft ahead of the CG)
    pitches the nose up, r_g > 0 (more wind to the right ahead) yaws it right (M_y < 0: yaw is
    positive left), p_g > 0 (more downdraft under the right wing) rolls the right wing down."""
    calm = _airborne()
    assert _airborne(w_g=2.0)[lay.Aux.alpha] - calm[lay.Aux.alpha] == pytest.approx(
        math.atan(2.0 / 100.0), rel=1e-3
    )
    assert _airborne(u_g=-5.0)[lay.Aux.V_air] == pytest.approx(105.0)
    assert _airborne(v_g=3.0)[lay.Aux.beta] == pytest.approx(-math.asin(3.0 / math.hypot(100, 3)))
    assert _airborne(q_g=0.05)[lay.Aux.M_z_aero] > calm[lay.Aux.M_z_aero]
    assert _airborne(r_g=0.05)[lay.Aux.M_y_aero] < calm[lay.Aux.M_y_aero]
    assert _airborne(p_g=0.05)[lay.Aux.M_x_aero] > calm[lay.Aux.M_x_aero]


TURBULENT = ("u_g_mps", "v_g_mps", "w_g_mps", "p_g_deg_s", "q_g_deg_s", "r_g_deg_s")


@pytest.fixture(scope="module")
def moderate():
    return load_scenario("turbulence-moderate")[0]


def test_the_shell_draws_one_row_of_normals_per_step_from_the_seed():
    sc = scenario(wind={"turbulence": "severe", "turbulence_seed": 5}, run={"t_end_s": 2.0})
    packed = pack(sc, load_vehicle())
    p, tab = packed.p, packed.tab
    off, n = int(p[lay.Par.turb_off]), int(p[lay.Par.turb_n])
    assert n == 200 and p[lay.Par.turb_W20] == pytest.approx(45.0 * 1852.0 / 3600.0)
    rows = np.random.default_rng(5).standard_normal((n, lay.N_TURB))
    assert np.array_equal(tab[off : off + n * lay.N_TURB], rows.ravel())


def test_the_builtin_scenario_takes_off_in_moderate_turbulence(moderate):
    r = simulate(moderate)
    assert r.metrics["success"], r.metrics["failure_reason"]
    assert r.metrics["status"] == "safe_altitude"
    # the turbulence is in the air data: alpha - (pitch - theta) follows w_g / V_air in flight
    air = r.column("phase") == lay.Phase.AIRBORNE
    gap = np.radians(r.column("alpha_deg") - r.column("pitch_deg") + r.column("theta_deg"))
    w_over_V = r.column("w_g_mps") / r.column("V_air_mps")
    assert np.corrcoef(gap[air], w_over_V[air])[0, 1] > 0.99
    sigma_w = 0.1 * W20
    assert 0.5 * sigma_w < np.std(r.column("w_g_mps")) < 1.5 * sigma_w
    # a gust that unloads the gear at a step's start fires the lift-off there: no load of a
    # phase goes negative unnoticed
    phase = r.column("phase")
    assert np.all((r.column("P_ml_N") + r.column("P_mr_N"))[phase == lay.Phase.TWO_WHEEL] >= 0.0)
    assert np.all(r.column("P_n_N")[phase == lay.Phase.THREE_WHEEL] >= 0.0)
    at_step = [e for e in r.events if abs(e["t_s"] / 0.01 - round(e["t_s"] / 0.01)) < 1e-6]
    assert any(e["event"] == "liftoff" for e in at_step)


def test_a_seed_fixes_the_turbulence(moderate):
    one, again = simulate(moderate), simulate(moderate)
    assert np.array_equal(one.data, again.data)
    other = simulate(scenario(moderate, wind={"turbulence_seed": 1}))
    for column in TURBULENT:
        assert not np.array_equal(one.column(column)[:100], other.column(column)[:100])


def test_none_changes_nothing(moderate):
    """Without turbulence nothing is drawn, the seed does nothing and the components are 0
    (the golden metrics, tests/regression/test_golden.py, hold to 1e-9 besides)."""
    calm = scenario(moderate, wind={"turbulence": "none"})
    packed = pack(scenario(), load_vehicle())
    assert packed.p[lay.Par.turb_n] == 0.0 and packed.p[lay.Par.turb_W20] == 0.0
    a, b = simulate(calm), simulate(scenario(calm, wind={"turbulence_seed": 99}))
    assert np.array_equal(a.data, b.data)
    for column in TURBULENT:
        assert not np.any(a.column(column))
    assert np.array_equal(a.data, simulate("nominal").data)


@pytest.mark.slow  # a campaign on two worker processes
def test_a_campaign_gives_each_case_its_turbulence_for_any_worker_count(tmp_path):
    spec = tmp_path / "turb.toml"
    spec.write_text(
        'name = "turb"\nbase = "turbulence-moderate"\nruns = 3\nseed = 11\n'
        '[dispersions]\n"wind.turbulence_seed" = { dist = "seed" }\n'
    )
    one = run_campaign(spec, tmp_path / "one", workers=1)
    two = run_campaign(spec, tmp_path / "two", workers=2, chunk_size=1)
    pd.testing.assert_frame_equal(
        one.drop(columns="wall_s"), two.drop(columns="wall_s"), check_exact=True
    )
    seeds = one["wind.turbulence_seed"].tolist()
    assert len(set(seeds)) == 3 and all(isinstance(s, int) for s in seeds)
    assert one["X_liftoff_m"].nunique() == 3  # a different seed, a different turbulence
    alone = simulate(
        scenario(load_scenario("turbulence-moderate")[0], wind={"turbulence_seed": seeds[1]})
    )
    assert alone.metrics["X_liftoff_m"] == one["X_liftoff_m"].iloc[1]
