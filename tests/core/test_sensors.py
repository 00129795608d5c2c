"""What the controllers measure (docs/disturbances.md, Sensors): white noise given as a density,
a Gauss-Markov bias, a latency; perfect sensors read the truth and the laws read measurements."""

import math
import re
import tomllib
from pathlib import Path

import numpy as np
import pytest

from helpers import evaluate, scenario
from rlv_takeoff import load_scenario, simulate
from rlv_takeoff.config import load_vehicle
from rlv_takeoff.config.scenario import sensors_markdown
from rlv_takeoff.core import layout as lay
from rlv_takeoff.core.entry import run_packed
from rlv_takeoff.core.gnc.sensors import gauss_markov, measured_arrays, truth
from rlv_takeoff.design.nominal import design_nominal
from rlv_takeoff.design.pack import pack

DOCS = Path(__file__).parents[2] / "docs"
# open loop with the engine off: the vehicle stands on the runway, H stays 0
AT_REST = {"throttle": {"y": [0.0]}}


def _truth_column(channel: lay.Sens) -> str:
    """The log column of a sensed channel's truth: the one recorded from the same key."""
    return next(c.name for c in lay.Log if c.key == channel.key)


def _meas_column(channel: lay.Sens) -> str:
    return next(c.name for c in lay.Log if c.key == f"meas.{channel.name}")


def _on_ticks(r, period):
    """Row indices of the log at the control ticks (event rows between them dropped)."""
    t = r.column("t_s")
    k = np.round(t / period)
    on = np.flatnonzero(np.abs(t / period - k) < 1e-6)
    return on[np.unique(k[on], return_index=True)[1]]


def test_perfect_sensors_read_the_truth_and_draw_nothing():
    base, vehicle = load_scenario("crosswind")
    packed = pack(base, vehicle, design_nominal(base, vehicle))
    assert packed.p[lay.Par.sens_on] == 0.0 and packed.p[lay.Par.rand_n] == 0.0
    log = run_packed(packed)[0]  # the golden test holds its metrics to before sensors
    for channel in lay.Sens:
        truth = lay.Log[_truth_column(channel)]
        assert np.array_equal(log[:, truth], log[:, lay.Log[_meas_column(channel)]])
    # so the time series leaves them out (and is the one of before sensors), unless measured
    assert not any("_meas_" in c for c in simulate(base).columns)
    assert "H_meas_m" in simulate(scenario(base, sensors={"H": {"latency_s": 0.01}})).columns


def _noise(dt, period, N=0.05, t_end=60.0):
    """The measured-height error at the ticks of a run at rest with white noise N on H."""
    sc = scenario(
        run={"dt_s": dt, "t_end_s": t_end},
        control={**AT_REST, "period_s": period},
        sensors={"seed": 7, "H": {"noise_m_per_rtHz": N}},
    )
    r = simulate(sc)
    rows = _on_ticks(r, period)
    assert np.all(r.column("H_m")[rows] == 0.0)
    return (r.column("H_meas_m") - r.column("H_m"))[rows]


def test_white_noise_is_a_density_independent_of_the_step():
    N = 0.05
    fine, coarse = _noise(0.005, 0.01), _noise(0.01, 0.01)
    # sampled at the ticks from the same normals: the step does not enter at all
    assert np.array_equal(fine, coarse)
    slow = _noise(0.01, 0.02)
    # N^2 / T_s per sample: 6,000 and 3,000 samples give the variance to 1.8 % and 2.6 %
    # (one sigma), so 10 % is about 4 sigma
    for e, T in ((coarse, 0.01), (slow, 0.02)):
        assert np.var(e) * T == pytest.approx(N**2, rel=0.10)
        assert abs(np.mean(e)) < 4.0 * N / math.sqrt(T * e.size)
    assert np.var(slow) / np.var(coarse) == pytest.approx(0.5, rel=0.15)


def test_the_bias_is_gauss_markov():
    sigma, tau, T = 0.3, 0.5, 0.01
    packed = pack(
        scenario(
            control=AT_REST,
            sensors={"alpha": {"bias_deg": math.degrees(sigma), "bias_tau_s": tau}},
        ),
        load_vehicle(),
    )
    row = packed.tab[int(packed.p[lay.Par.sens_off]) + lay.Sens.alpha * lay.N_SC :][: lay.N_SC]
    phi, drive = row[lay.SensCoef.bias_phi], row[lay.SensCoef.bias_drive]
    assert phi == pytest.approx(math.exp(-T / tau), rel=1e-14)
    assert drive == pytest.approx(sigma * math.sqrt(1.0 - math.exp(-2.0 * T / tau)), rel=1e-12)
    n, lag = 400_000, round(tau / T)
    w = np.random.default_rng(3).standard_normal(n)
    b = np.empty(n)
    b[0] = sigma * w[0]
    for k in range(1, n):
        b[k] = gauss_markov(b[k - 1], phi, drive, w[k])
    # 400,000 samples of a correlation time of 50: about 4,000 independent ones, so the
    # variance is known to ~2.5 % and the correlation to ~0.02 (one sigma)
    assert np.var(b) == pytest.approx(sigma**2, rel=0.10)
    rho = np.mean((b[:-lag] - b.mean()) * (b[lag:] - b.mean())) / np.var(b)
    assert rho == pytest.approx(math.exp(-1.0), abs=0.06)


def test_a_latency_shifts_the_truth_by_exactly_that():
    sc = scenario(
        run={"t_end_s": 20.0},
        sensors={"V": {"latency_s": 0.05}, "alpha": {"latency_s": 0.03}},
    )
    r = simulate(sc)  # open loop: the vehicle accelerates down the runway
    rows = _on_ticks(r, 0.01)
    for channel, lag in ((lay.Sens.V, 5), (lay.Sens.alpha, 3)):
        truth = r.column(_truth_column(channel))[rows]
        meas = r.column(_meas_column(channel))[rows]
        assert np.array_equal(meas[lag:], truth[:-lag]), channel.name
        assert np.all(meas[:lag] == truth[0])  # before the first sample is that old
    assert np.array_equal(r.column("H_meas_m"), r.column("H_m"))  # no latency there


def _typical() -> dict:
    """The "typical" sensor set of docs/disturbances.md."""
    text = (DOCS / "disturbances.md").read_text()
    block = next(b for b in re.findall(r"```toml\n(.*?)```", text, re.S) if "[sensors" in b)
    return tomllib.loads(block)["sensors"]


def test_a_takeoff_with_typical_sensors_reaches_the_safe_altitude():
    base, _ = load_scenario("nominal")
    perfect = simulate(base)
    r = simulate(scenario(base, sensors=_typical()))
    assert r.metrics["success"], r.metrics["failure_reason"]
    assert r.metrics["H_rms_error_m"] < 1.0
    assert r.metrics["H_rms_error_m"] != perfect.metrics["H_rms_error_m"]  # they read it
    error = r.column("alpha_meas_deg") - r.column("alpha_deg")
    assert 0.0 < np.std(error) < 0.5


def test_a_height_bias_shifts_the_flown_height_by_it():
    """The guidance holds the measured height on the reference, so the vehicle flies the bias
    below it: a sensor reading low flies high."""
    base, _ = load_scenario("nominal")
    # seed 0 draws a bias of -1.25 sigma; the correlation time makes it a constant
    sensors = {"seed": 0, "H": {"bias_m": 3.0, "bias_tau_s": 1.0e6}}
    biased, perfect = simulate(scenario(base, sensors=sensors)), simulate(base)
    assert biased.metrics["success"], biased.metrics["failure_reason"]
    b = biased.column("H_meas_m") - biased.column("H_m")
    assert np.ptp(b) < 0.2 and b[0] == pytest.approx(-3.74, abs=0.01)

    def offset(r):  # flown less reference height over the last 30 s of the climb
        late = r.column("t_s") > r.column("t_s")[-1] - 30.0
        return np.mean((r.column("H_m") - r.column("H_ref_m"))[late])

    assert offset(biased) - offset(perfect) == pytest.approx(-b.mean(), rel=0.1)


def test_the_sensor_keys_doc_is_the_generated_table():
    text = (DOCS / "scenario.md").read_text()
    block = re.search(r"<!-- generated: sensors -->\n(.*?)\n<!-- end", text, re.S)
    assert block and block.group(1) == sensors_markdown(), (
        "docs/scenario.md is out of date: regenerate its sensors table (see the file)"
    )


def test_what_is_derived_from_measurements_agrees_with_the_truth_model():
    """theta, q_bar and beta_g rebuilt from the measured channels are the truth's own when the
    measurements are the truth, and the ground-track sideslip moves with a yaw error."""
    sc = scenario(
        initial={"V_mps": 120.0, "H_m": 50.0, "theta_deg": 6.0, "yaw_deg": 1.5},
        forces={"gear": False},
        wind={"speed_mps": 8.0, "from_deg": 30.0},
    )
    _, aux, packed = evaluate(sc)
    x = packed.x0
    y = np.array([truth(k, x, aux) for k in range(lay.N_S)])
    xm, am = np.empty(lay.N_X), np.empty(lay.N_A)
    measured_arrays(x, aux, y, xm, am)
    assert np.array_equal(xm, x)
    assert np.allclose(am, aux, rtol=1e-12, atol=1e-12)
    y[lay.Sens.yaw] += 0.01
    y[lay.Sens.H_dot] += 1.0
    measured_arrays(x, aux, y, xm, am)
    assert am[lay.Aux.beta_g] == pytest.approx(aux[lay.Aux.beta_g] + 0.01, abs=1e-15)
    assert am[lay.Aux.theta] > aux[lay.Aux.theta] + 0.008  # 1 m/s more climb at 120 m/s
