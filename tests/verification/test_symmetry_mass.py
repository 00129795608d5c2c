"""Mirror symmetry of the lateral dynamics, and the mass flow of (1)."""

import numpy as np
import pytest

from helpers import scenario
from rlv_takeoff import load_scenario, simulate

MIRRORED = (
    "Y_m",
    "yaw_deg",
    "roll_deg",
    "psi_V_deg",
    "beta_deg",
    "gamma_V_deg",
    "omega_x_deg_s",
    "omega_y_deg_s",
    "wind_z_mps",
    "Z_N",
    "F_side_N",
    "M_x_aero_Nm",
    "M_y_aero_Nm",
    "delta_r_deg",
    "delta_a_deg",
    "delta_nw_deg",
)
SAME = ("X_m", "H_m", "V_mps", "pitch_deg", "alpha_deg", "omega_z_deg_s", "P_n_N", "phase")
# the open loop from brake release in a steady crosswind, and the paper's closed loop with
# its offset and crosswind step
MIRROR_CASES = {
    "open-loop-takeoff": {
        "initial": {"Y_m": 1.5, "yaw_deg": 0.5},
        "wind": {"crosswind_mps": 3.0, "crosswind_onset_H_m": 0.0},
    },
    "crosswind": {"initial": {"Y_m": 2.0}, "wind": {"crosswind_mps": 5.0}},
}


def _run(name, sign):
    base, _ = load_scenario(name)
    sections = MIRROR_CASES[name]
    return simulate(
        scenario(
            base,
            initial={k: sign * v for k, v in sections["initial"].items()},
            wind={**sections["wind"], "crosswind_mps": sign * sections["wind"]["crosswind_mps"]},
        )
    )


@pytest.fixture(scope="module", params=sorted(MIRROR_CASES))
def pair(request):
    return _run(request.param, +1.0), _run(request.param, -1.0)


# the guidance's clocks start at the lift-off, which is located to T_EVENT_TOL_S = 1e-9 s: the
# two runs' round-off can move it by that much, and the references with it
TOL = 1e-7


def test_mirrored_offset_and_wind_give_a_mirrored_run(pair):
    right, left = pair
    assert right.data.shape == left.data.shape
    assert np.abs(right.column("Y_m")).max() > 1.0  # the run is really lateral
    assert np.abs(right.column("beta_deg")).max() > 0.5
    for name in MIRRORED:
        scale = max(1.0, np.abs(right.column(name)).max())
        np.testing.assert_allclose(
            left.column(name), -right.column(name), rtol=0, atol=TOL * scale, err_msg=name
        )
    for name in SAME:
        scale = max(1.0, np.abs(right.column(name)).max())
        np.testing.assert_allclose(
            left.column(name), right.column(name), rtol=0, atol=TOL * scale, err_msg=name
        )
    scale = right.column("P_ml_N").max()
    np.testing.assert_allclose(
        left.column("P_ml_N"), right.column("P_mr_N"), rtol=0, atol=TOL * scale
    )


def test_crosswind_loads_the_gear_unevenly():
    """Wind from the left (positive, blowing right) rolls the vehicle right on its gear:
    the right main leg carries more."""
    right = _run("open-loop-takeoff", +1.0)
    ground = right.column("phase") == 3
    assert np.all((right.column("P_mr_N") > right.column("P_ml_N"))[ground][100:])


def test_mass_loss_is_the_integral_of_the_mass_flow():
    sc = scenario(
        control={"throttle": {"x": [0.0, 10.0, 20.0, 30.0], "y": [0.3, 1.0, 0.5, 0.9]}},
        run={"t_end_s": 40.0},
    )
    r = simulate(sc)
    t, T, m = r.column("t_s"), r.column("thrust_N"), r.column("mass_kg")
    assert np.ptp(T) > 4e5  # the thrust really varies (lagged, rate-limited throttle)
    g_Isp = r.vehicle.propulsion.Isp_s * r.scenario.environment.g_mps2
    used = np.concatenate([[0.0], np.cumsum(np.diff(t) * 0.5 * (T[1:] + T[:-1]))]) / g_Isp
    np.testing.assert_allclose(m[0] - m, used, rtol=0, atol=1e-4 * used[-1])
    assert m[0] - m[-1] == pytest.approx(used[-1], rel=1e-5)
