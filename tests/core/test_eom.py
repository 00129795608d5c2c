"""The integrated non-singular state against the paper's trajectory-angle form (1), its
longitudinal reduction (7), and the frame relations of docs/model.md §2."""

import math

import numpy as np
import pytest

from helpers import evaluate, scenario
from rlv_takeoff.core import layout as lay
from rlv_takeoff.core.plant.aero import forces_moments
from rlv_takeoff.core.plant.atmosphere import isa
from rlv_takeoff.core.plant.frames import dcm_bg, euler_from_dcm, quat_from_euler

AIR = scenario(initial={"H_m": 300.0, "V_mps": 120.0})


def paper_eq1(s, p):
    """The paper's (1) written out, with docs/model.md §2's corrected alpha relation and the thrust
    and side-force signs of dtheta/dt, dpsi_V/dt from the direction-cosine derivation."""
    V, th, psV, pit, ps, ga = s["V"], s["theta"], s["psi_V"], s["pitch"], s["psi"], s["gamma"]
    wx, wy, wz, m, T = s["wx"], s["wy"], s["wz"], s["m"], s["T"]
    ct, st, cp, sp, cg, sg = (
        math.cos(th),
        math.sin(th),
        math.cos(pit),
        math.sin(pit),
        math.cos(ga),
        math.sin(ga),
    )
    dps = ps - psV
    beta = math.asin(ct * (cg * math.sin(dps) + sp * sg * math.cos(dps)) - st * cp * sg)
    cb, sb = math.cos(beta), math.sin(beta)
    alpha = math.asin((ct * (sp * cg * math.cos(dps) - sg * math.sin(dps)) - st * cp * cg) / cb)
    ca, sa = math.cos(alpha), math.sin(alpha)
    gV = math.asin((ca * sb * sp - sa * sb * cg * cp + cb * sg * cp) / ct)
    cgV, sgV = math.cos(gV), math.sin(gV)
    rho, _ = isa(s["H"])
    L, D, Z, Mx, My, Mz = forces_moments(
        p,
        rho,
        V,
        alpha,
        beta,
        wx,
        wy,
        wz,
        s["de"],
        s["dr"],
        s["da"],
        0.0,
        1.0 + p[lay.Par.ge_delta] * max(0.0, 1.0 - s["H"] / p[lay.Par.ge_H]),
        0.0,
    )
    Jx, Jy, Jz, g = p[lay.Par.J_x], p[lay.Par.J_y], p[lay.Par.J_z], p[lay.Par.g]
    return {
        "wx": ((Jy - Jz) * wz * wy + Mx) / Jx,
        "wy": ((Jz - Jx) * wx * wz + My) / Jy,
        "wz": ((Jx - Jy) * wx * wy + Mz) / Jz,
        "pitch": wy * sg + wz * cg,
        "psi": (wy * cg - wz * sg) / cp,
        "gamma": wx - math.tan(pit) * (wy * cg - wz * sg),
        "theta": (T * (sa * cgV + ca * sb * sgV) + L * cgV - Z * sgV) / (m * V) - g * ct / V,
        "psi_V": -(T * (sa * sgV - ca * sb * cgV) + L * sgV + Z * cgV) / (m * V * ct),
        "V": (T * ca * cb - D - m * g * st) / m,
        "H": V * st,
        "Y": -V * ct * math.sin(psV),
        "X": V * ct * math.cos(psV),
        "m": -T / (p[lay.Par.Isp] * g),
        "alpha": alpha,
        "beta": beta,
        "gamma_V": gV,
    }


def state_vector(s):
    x = np.zeros(lay.N_X)
    V, th, psV = s["V"], s["theta"], s["psi_V"]
    x[lay.State.H] = s["H"]
    x[lay.State.v_xg] = V * math.cos(th) * math.cos(psV)
    x[lay.State.v_yg] = V * math.sin(th)
    x[lay.State.v_zg] = -V * math.cos(th) * math.sin(psV)
    x[lay.State.q0 : lay.State.q3 + 1] = quat_from_euler(s["psi"], s["pitch"], s["gamma"])
    x[lay.State.omega_x], x[lay.State.omega_y], x[lay.State.omega_z], x[lay.State.m] = (
        s["wx"],
        s["wy"],
        s["wz"],
        s["m"],
    )
    x[lay.State.delta_e], x[lay.State.delta_r], x[lay.State.delta_a], x[lay.State.throttle] = (
        s["de"],
        s["dr"],
        s["da"],
        s["thr"],
    )
    return x


def ours(s):
    """Our derivatives turned into the paper's variables by the exact chain rule. C_bg(q) is a
    quadratic form over |q|^2 and dq/dt is orthogonal to q, so the central difference of C_bg
    along dq/dt, times (1 + eps^2 |dq/dt|^2), is its exact derivative for any eps."""
    x = state_vector(s)
    d = np.array([lay.Phase.AIRBORNE, 0, 1], dtype=np.int64)
    xdot, aux, packed = evaluate(AIR, x=x, d=d)
    v, a = x[lay.State.v_xg : lay.State.v_zg + 1], xdot[lay.State.v_xg : lay.State.v_zg + 1]
    V = np.linalg.norm(v)
    Vdot = v @ a / V
    q, qd = x[lay.State.q0 : lay.State.q3 + 1], xdot[lay.State.q0 : lay.State.q3 + 1]
    eps = 0.1
    C = np.array(dcm_bg(*q))
    Cd = (
        (np.array(dcm_bg(*(q + eps * qd))) - np.array(dcm_bg(*(q - eps * qd))))
        * (1.0 + eps * eps * (qd @ qd))
        / (2 * eps)
    )
    _, pitch, _ = euler_from_dcm(tuple(C))
    return (
        packed.p,
        aux,
        {
            "wx": xdot[lay.State.omega_x],
            "wy": xdot[lay.State.omega_y],
            "wz": xdot[lay.State.omega_z],
            "pitch": Cd[1] / math.cos(pitch),
            "psi": (-Cd[2] * C[0] + C[2] * Cd[0]) / (C[0] ** 2 + C[2] ** 2),
            "gamma": (-Cd[7] * C[4] + C[7] * Cd[4]) / (C[4] ** 2 + C[7] ** 2),
            "theta": (a[1] * V - v[1] * Vdot) / (V * V * math.sqrt(1 - (v[1] / V) ** 2)),
            "psi_V": (v[2] * a[0] - v[0] * a[2]) / (v[0] ** 2 + v[2] ** 2),
            "V": Vdot,
            "H": xdot[lay.State.H],
            "Y": xdot[lay.State.Y],
            "X": xdot[lay.State.X],
            "m": xdot[lay.State.m],
            "alpha": aux[lay.Aux.alpha],
            "beta": aux[lay.Aux.beta],
            "gamma_V": aux[lay.Aux.gamma_V],
        },
    )


def random_state(rng, lateral=True):
    r = math.radians
    s = {
        "V": rng.uniform(40.0, 220.0),
        "theta": r(rng.uniform(-15, 30)),
        "pitch": r(rng.uniform(-10, 40)),
        "H": rng.uniform(20.0, 3000.0),
        "wz": r(rng.uniform(-10, 10)),
        "m": rng.uniform(1.5e5, 1.9e5),
        "de": r(rng.uniform(-20, 20)),
        "thr": rng.uniform(0.0, 1.0),
    }
    if lateral:
        s.update(
            psi_V=r(rng.uniform(-30, 30)),
            psi=r(rng.uniform(-30, 30)),
            gamma=r(rng.uniform(-40, 40)),
            wx=r(rng.uniform(-10, 10)),
            wy=r(rng.uniform(-10, 10)),
            dr=r(rng.uniform(-20, 20)),
            da=r(rng.uniform(-20, 20)),
        )
    else:
        s.update(psi_V=0.0, psi=0.0, gamma=0.0, wx=0.0, wy=0.0, dr=0.0, da=0.0)
    s["psi"] = s["psi_V"] + (s["psi"] - s["psi_V"]) * 0.3  # keep |beta| moderate
    return s


@pytest.mark.parametrize("seed", range(25))
def test_integrated_form_matches_paper_eq1(seed):
    s = random_state(np.random.default_rng(seed))
    p, aux, got = ours(s)
    s["T"] = aux[lay.Aux.T]
    want = paper_eq1(s, p)
    for key, value in want.items():
        assert got[key] == pytest.approx(value, rel=1e-9, abs=1e-12), key


@pytest.mark.parametrize("seed", range(10))
def test_eq1_reduces_to_eq7_without_lateral_states(seed):
    s = random_state(np.random.default_rng(100 + seed), lateral=False)
    p, aux, got = ours(s)
    T, L, D, Mz = aux[lay.Aux.T], aux[lay.Aux.L], aux[lay.Aux.D], aux[lay.Aux.M_z_aero]
    m, V, th, g = s["m"], s["V"], s["theta"], p[lay.Par.g]
    alpha = s["pitch"] - th  # (7): alpha = pitch - theta
    eq7 = {
        "wz": Mz / p[lay.Par.J_z],
        "pitch": s["wz"],
        "theta": (T * math.sin(alpha) + L) / (m * V) - g * math.cos(th) / V,
        "V": (T * math.cos(alpha) - D - m * g * math.sin(th)) / m,
        "H": V * math.sin(th),
        "m": -T / (p[lay.Par.Isp] * g),
        "alpha": alpha,
    }
    for key, value in eq7.items():
        assert got[key] == pytest.approx(value, rel=1e-9, abs=1e-12), key
    for key in ("wx", "wy", "psi", "gamma", "psi_V", "Y", "beta", "gamma_V"):
        assert abs(got[key]) < 1e-12, key


def test_quaternion_is_the_paper_euler_sequence():
    """C_bg = R_x(gamma) R_z(pitch) R_y(psi), and the Euler angles come back out."""
    rng = np.random.default_rng(7)
    for _ in range(20):
        psi, pitch, roll = rng.uniform(-3, 3), rng.uniform(-1.5, 1.5), rng.uniform(-3, 3)
        Ry = np.array(
            [[math.cos(psi), 0, -math.sin(psi)], [0, 1, 0], [math.sin(psi), 0, math.cos(psi)]]
        )
        Rz = np.array(
            [
                [math.cos(pitch), math.sin(pitch), 0],
                [-math.sin(pitch), math.cos(pitch), 0],
                [0, 0, 1],
            ]
        )
        Rx = np.array(
            [[1, 0, 0], [0, math.cos(roll), math.sin(roll)], [0, -math.sin(roll), math.cos(roll)]]
        )
        C = dcm_bg(*quat_from_euler(psi, pitch, roll))
        np.testing.assert_allclose(np.reshape(C, (3, 3)), Rx @ Rz @ Ry, atol=1e-14)
        np.testing.assert_allclose(euler_from_dcm(C), (psi, pitch, roll), atol=1e-12)


def test_body_x_axis_points_left_for_positive_yaw():
    """psi is positive to the left: the nose's earth z component (to the right) is negative."""
    C = dcm_bg(*quat_from_euler(0.2, 0.0, 0.0))
    assert C[2] < 0.0
