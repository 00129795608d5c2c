"""NESC check case 2 (tumbling brick, no damping) through the normal scenario path."""

from pathlib import Path

import numpy as np
import pytest

from rlv_takeoff import simulate

DATA = Path(__file__).parents[1] / "data" / "nesc"
RATES = [
    "bodyAngularRateWrtEi_deg_s_Roll",
    "bodyAngularRateWrtEi_deg_s_Pitch",
    "bodyAngularRateWrtEi_deg_s_Yaw",
]


def _reference(name: str) -> tuple[np.ndarray, np.ndarray]:
    path = DATA / name
    header = path.read_text().split("\n", 1)[0].split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1)
    return data[:, header.index("time")], data[:, [header.index(c) for c in RATES]]


@pytest.fixture(scope="module")
def brick():
    return simulate("nesc-case-2")


@pytest.mark.parametrize("ref", ["Atmos_02_sim_01.csv", "Atmos_02_sim_05_rates.csv"])
@pytest.mark.parametrize("t_check", [10.0, 30.0])
def test_body_rates_match_nesc(brick, ref, t_check):
    t_ref, pqr = _reference(ref)
    expected = pqr[np.argmin(np.abs(t_ref - t_check))]
    t = brick.column("t_s")
    i = int(np.argmin(np.abs(t - t_check)))
    assert abs(t[i] - t_check) < 1e-9
    # paper body axes -> NESC: p = omega_x, q = omega_z, r = -omega_y
    ours = np.array(
        [
            brick.column("omega_x_deg_s")[i],
            brick.column("omega_z_deg_s")[i],
            -brick.column("omega_y_deg_s")[i],
        ]
    )
    np.testing.assert_allclose(ours, expected, rtol=0, atol=1e-3)


def test_brick_is_left_alone(brick):
    """No force acts: the brick stays where it is and the run ends at its time limit."""
    assert brick.status == "time_limit"
    assert np.ptp(brick.column("H_m")) == 0.0 and np.all(brick.column("V_mps") == 0.0)
