"""Free flight without aerodynamics or thrust: energy and angular momentum are conserved."""

import numpy as np
import pytest

from helpers import scenario
from rlv_takeoff import simulate

BALLISTIC = scenario(
    initial={
        "H_m": 2000.0,
        "V_mps": 80.0,
        "theta_deg": 20.0,
        "psi_V_deg": 10.0,
        "pitch_deg": 15.0,
        "yaw_deg": -5.0,
        "roll_deg": 10.0,
        "omega_deg_s": [6.0, -4.0, 9.0],
    },
    forces={"aero": False, "thrust": False, "gear": False},
    run={"t_end_s": 30.0, "stop_at_H_m": 1.0e5},
)


@pytest.fixture(scope="module")
def ballistic():
    return simulate(BALLISTIC)


def _dcm_gb(psi, pitch, roll):
    """Body -> earth, from the paper's Euler angles (C_bg = R_x R_z R_y)."""
    cy, sy, cp, sp, cr, sr = (
        np.cos(psi),
        np.sin(psi),
        np.cos(pitch),
        np.sin(pitch),
        np.cos(roll),
        np.sin(roll),
    )
    Ry = np.array([[cy, 0, -sy], [0, 1, 0], [sy, 0, cy]])
    Rz = np.array([[cp, sp, 0], [-sp, cp, 0], [0, 0, 1]])
    Rx = np.array([[1, 0, 0], [0, cr, sr], [0, -sr, cr]])
    return (Rx @ Rz @ Ry).T


def test_energy_is_conserved(ballistic):
    r = ballistic
    J = np.array(r.vehicle.mass.J_kgm2)
    w = np.radians(np.column_stack([r.column(f"omega_{a}_deg_s") for a in "xyz"]))
    m = r.column("mass_kg")
    g = r.scenario.environment.g_mps2
    E = 0.5 * m * r.column("V_mps") ** 2 + m * g * r.column("H_m") + 0.5 * (w**2 @ J)
    assert r.column("t_s")[-1] == pytest.approx(30.0)
    np.testing.assert_allclose(E, E[0], rtol=1e-10)


def test_angular_momentum_is_conserved_in_the_earth_frame(ballistic):
    r = ballistic
    J = np.array(r.vehicle.mass.J_kgm2)
    ang = np.radians(np.column_stack([r.column(n) for n in ("yaw_deg", "pitch_deg", "roll_deg")]))
    w = np.radians(np.column_stack([r.column(f"omega_{a}_deg_s") for a in "xyz"]))
    h = np.array([_dcm_gb(*a) @ (J * wi) for a, wi in zip(ang, w, strict=True)])
    np.testing.assert_allclose(
        h, np.broadcast_to(h[0], h.shape), rtol=0, atol=1e-9 * np.linalg.norm(h[0])
    )
    assert np.ptp(w, axis=0).max() > 0.01  # the body rates themselves do change


def test_ballistic_path_is_a_parabola(ballistic):
    """With gravity alone the CG follows the closed-form parabola (RK4 is exact on it)."""
    r = ballistic
    t = r.column("t_s")
    V0, th, ps = 80.0, np.radians(20.0), np.radians(10.0)
    np.testing.assert_allclose(
        r.column("H_m"), 2000.0 + V0 * np.sin(th) * t - 4.9 * t**2, rtol=0, atol=1e-8
    )
    np.testing.assert_allclose(r.column("X_m"), V0 * np.cos(th) * np.cos(ps) * t, atol=1e-8)
    np.testing.assert_allclose(r.column("Y_m"), -V0 * np.cos(th) * np.sin(ps) * t, atol=1e-8)
