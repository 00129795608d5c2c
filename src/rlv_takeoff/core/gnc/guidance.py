"""Longitudinal TLC guidance (9)-(23): the tracking error of [int V, V, H, H'] against the
nominal trajectory is regulated by a time-varying gain K(t) = B_a^-1 [A_r(t) - A(t)] (16) that
places the closed-loop poles of (15) at the scheduled natural frequency and damping (17)-(18).
A(t), B(t) are the analytic Jacobians of (10) along the nominal (``plant_model.point_mass``).

On the runway the height is held by the gear, B has rank one and the law is a scalar speed
law on the throttle, with the friction in the speed channel; airborne, both channels act.
"""

import math

import numpy as np

from rlv_takeoff.core._jit import njit
from rlv_takeoff.core.gnc.plant_model import point_mass
from rlv_takeoff.core.gnc.tables import grid_at, table_at
from rlv_takeoff.core.layout import Aux, Ctl, Disc, Nom, Par, Phase, State, Tel

COND_LIMIT = 1e8  # beyond this B_a is taken as singular: a violation, and no height channel


@njit
def nominal_at(tab, p, col, tau):
    """Nominal column ``col`` (layout.NOM_*) at nominal time tau."""
    n = int(p[Par.nom_n])
    return grid_at(tab, p[Par.nom_off] + col * n, n, p[Par.nom_dt], tau)


@njit
def nominal_feedforward(tab, p, tau):
    """(alpha, its rate over a control period ahead, the trim elevator) of the nominal at
    program time tau: what a pitch law feeds forward (the baseline laws', a user law's)."""
    h = p[Par.control_period]
    alpha = nominal_at(tab, p, Nom.alpha, tau)
    return (
        alpha,
        (nominal_at(tab, p, Nom.alpha, tau + h) - alpha) / h,
        nominal_at(tab, p, Nom.delta_e, tau),
    )


@njit
def nominal_time_at(tab, p, col, value):
    """The first nominal time at which column ``col`` reaches ``value`` (linear between
    samples; the end of the nominal if it never does)."""
    n = int(p[Par.nom_n])
    off = int(p[Par.nom_off]) + col * n
    dt = p[Par.nom_dt]
    if tab[off] >= value:
        return 0.0
    for i in range(1, n):
        v1 = tab[off + i]
        if v1 >= value:
            v0 = tab[off + i - 1]
            return (i - 1 + (value - v0) / (v1 - v0)) * dt
    return (n - 1) * dt


@njit
def nominal_clocks(t, c, p, airborne):
    """(tau_V, tau_H, tau_att): the nominal times of the speed reference, of the height
    reference and of the attitude program (docs/model.md §7).

    With ``guidance.clock = "time"`` (the paper) all three are the time since brake release,
    but the attitude program waits on the runway at the nominal lift-off attitude. With
    "events" the rotation starts when the airspeed reaches V_R, the height clock restarts at the
    actual lift-off, and the speed clock continues from the nominal time of our lift-off speed;
    on the runway tau_att runs on past the nominal lift-off (the late-lift-off part)."""
    if p[Par.clock_events] == 0:
        return t, t, (t if airborne else min(t, p[Par.nom_t_liftoff]))
    if airborne:
        tau_H = t - c[Ctl.tau_H_shift]
        return t - c[Ctl.tau_V_shift], tau_H, tau_H
    t_R = c[Ctl.t_rotation]
    t_R_nom = p[Par.nom_t_rotation]
    return t, t, (min(t, t_R_nom) if t_R < 0.0 else t_R_nom + (t - t_R))


@njit
def start_rotation(t, V_air, p, c):
    """Latch the start of the rotation: the first tick at which the airspeed reaches V_R."""
    if c[Ctl.t_rotation] < 0.0 and V_air >= p[Par.V_R]:
        c[Ctl.t_rotation] = t


@njit
def anchor_at_liftoff(t, V, tab, c, p):
    """Called at every lift-off (a skip after a re-contact too): restart the height clock at
    the nominal lift-off and set the speed clock where the nominal flies at our speed, so
    neither reference jumps."""
    c[Ctl.tau_H_shift] = t - p[Par.nom_t_liftoff]
    c[Ctl.tau_V_shift] = t - nominal_time_at(tab, p, Nom.V, V)


@njit
def program_time(tau_att, airborne, p):
    """The nominal time of the attitude program proper: on the runway it stops at the
    nominal lift-off (what lies past it, the late-lift-off rise, is not in the nominal)."""
    return tau_att if airborne else min(tau_att, p[Par.nom_t_liftoff])


@njit
def attitude_reference(tau_att, airborne, tab, p, c):
    """The alpha program at tau_att: the nominal's, plus on the runway, once tau_att is past
    the nominal lift-off without a lift-off, a rise at late_alpha_rate up to the pitch that
    leaves the tail margin (alpha = pitch on the runway); after lift-off that extra alpha
    fades out at the same rate."""
    t_lo = p[Par.nom_t_liftoff]
    base = nominal_at(tab, p, Nom.alpha, program_time(tau_att, airborne, p))
    if p[Par.clock_events] == 0:
        return base
    rate = p[Par.late_alpha_rate]
    if not airborne:
        room = max(0.0, p[Par.pitch_runway_max] - base)
        c[Ctl.alpha_late] = min(room, rate * max(0.0, tau_att - t_lo))
        return base + c[Ctl.alpha_late]
    return base + max(0.0, c[Ctl.alpha_late] - rate * max(0.0, tau_att - t_lo))


@njit
def tlc_gain(p, V, H, H_dot, alpha, thr, m, de, airborne, gear_down, wn_V, wn_H):
    """K(t) (2 x 4, rows [d alpha, d throttle]) and cond(B_a) at a nominal point (16).

    Desired closed loop (15), (18): s^2 + 2 zeta w s + w^2 on [int dV, dV] and on [dH, dH']."""
    K = np.zeros((2, 4))
    r = point_mass(p, V, H, H_dot, alpha, thr, m, de, not airborne, gear_down)
    a22, a23, a24, b21, b22 = r[2], r[3], r[4], r[5], r[6]
    a42, a43, a44, b41, b42 = r[7], r[8], r[9], r[10], r[11]
    l1, l2 = -wn_V * wn_V, -2.0 * p[Par.zeta_V] * wn_V
    l3, l4 = -wn_H * wn_H, -2.0 * p[Par.zeta_H] * wn_H
    if not airborne:  # rank-one B: a scalar speed law on the throttle
        K[1, 0] = l1 / b22
        K[1, 1] = (l2 - a22) / b22
        return K, 1.0
    det = b21 * b42 - b22 * b41
    fro = b21 * b21 + b22 * b22 + b41 * b41 + b42 * b42
    disc = math.sqrt(max(fro * fro - 4.0 * det * det, 0.0))
    s_min2 = 0.5 * (fro - disc)
    cond = math.inf if s_min2 <= 0.0 else math.sqrt((0.5 * (fro + disc)) / s_min2)
    if not cond < COND_LIMIT:
        return K, cond
    # R = rows 2 and 4 of A_r - A; K = B_a^-1 R
    R2 = (l1, l2 - a22, -a23, -a24)
    R4 = (0.0, -a42, l3 - a43, l4 - a44)
    for j in range(4):
        K[0, j] = (b42 * R2[j] - b22 * R4[j]) / det
        K[1, j] = (-b41 * R2[j] + b21 * R4[j]) / det
    return K, cond


@njit
def update_references(t, d, p, tab, c, tel):
    """The references V, H, H' and alpha at time t into the telemetry ``tel``; returns the
    nominal times (tau_V, tau_H) of the trajectory."""
    airborne = d[Disc.phase] == Phase.AIRBORNE
    tau_V, tau_H, tau_att = nominal_clocks(t, c, p, airborne)
    tel[Tel.V_ref] = nominal_at(tab, p, Nom.V, tau_V)
    tel[Tel.H_ref] = nominal_at(tab, p, Nom.H, tau_H)
    tel[Tel.H_dot_ref] = nominal_at(tab, p, Nom.H_dot, tau_H)
    tel[Tel.alpha_ref] = attitude_reference(tau_att, airborne, tab, p, c)
    return tau_V, tau_H


@njit
def tlc_commands(t, d, p, tab, c, tel):
    """(alpha_cmd, throttle_cmd) every control period: the references at the current time plus
    the corrections of the last guidance update, saturated. The reference part follows the
    rotation ramp smoothly instead of in 0.1 s stairs."""
    update_references(t, d, p, tab, c, tel)
    thr = nominal_at(tab, p, Nom.throttle, t) + c[Ctl.d_thr]
    alpha = tel[Tel.alpha_ref] + c[Ctl.d_alpha]
    return (
        min(p[Par.alpha_max], max(p[Par.alpha_min], alpha)),
        min(p[Par.thr_max], max(p[Par.thr_min], thr)),
    )


@njit
def tlc_step(t, x, aux_V, d, p, tab, c, tel):
    """One guidance update (every guid_period, and at lift-off): the corrections d_alpha and
    d_throttle of (13) into the controller memory ``c``, the gain K(t), the natural
    frequencies and cond(B_a) into the telemetry ``tel``. The gain is designed at the nominal
    point of the references' clocks; the throttle and the mass are those of the burn time t."""
    airborne = d[Disc.phase] == Phase.AIRBORNE
    _, tau_H = update_references(t, d, p, tab, c, tel)
    V_ref, H_ref, Hd_ref = tel[Tel.V_ref], tel[Tel.H_ref], tel[Tel.H_dot_ref]
    thr_ref = nominal_at(tab, p, Nom.throttle, t)
    wn_V = table_at(tab, p[Par.wnV_off], p[Par.wnV_n], 1, aux_V)
    wn_H = table_at(tab, p[Par.wnH_off], p[Par.wnH_n], 1, aux_V)
    K, cond = tlc_gain(
        p,
        V_ref,
        H_ref,
        Hd_ref,
        nominal_at(tab, p, Nom.alpha, tau_H),
        thr_ref,
        nominal_at(tab, p, Nom.m, t),
        nominal_at(tab, p, Nom.delta_e, tau_H),
        airborne,
        d[Disc.gear_down],
        wn_V,
        wn_H,
    )
    if not (
        wn_V > 0.0
        and wn_H > 0.0
        and 0.0 < p[Par.zeta_V] < 1.0
        and 0.0 < p[Par.zeta_H] < 1.0
        and cond < COND_LIMIT
    ):
        c[Ctl.tlc_violation] = 1.0  # (21)-(23) need 0 < zeta < 1 and omega_n > c > 0
    e = (c[Ctl.int_dV], aux_V - V_ref, x[State.H] - H_ref, x[State.v_yg] - Hd_ref)
    if not airborne:
        e = (e[0], e[1], 0.0, 0.0)
    d_alpha = K[0, 0] * e[0] + K[0, 1] * e[1] + K[0, 2] * e[2] + K[0, 3] * e[3]
    d_thr = K[1, 0] * e[0] + K[1, 1] * e[1] + K[1, 2] * e[2] + K[1, 3] * e[3]
    thr_cmd = thr_ref + d_thr
    # anti-windup: stop integrating the speed error while the throttle is pinned by it
    pinned = (
        (thr_cmd >= p[Par.thr_max] and e[1] < 0.0)
        or (thr_cmd <= p[Par.thr_min] and e[1] > 0.0)
        or (x[State.throttle] >= p[Par.thr_max] - 1e-9 and e[1] < 0.0)
    )
    if not pinned:
        c[Ctl.int_dV] += e[1] * p[Par.guid_period]
    c[Ctl.d_alpha], c[Ctl.d_thr] = d_alpha, d_thr
    for j in range(4):
        tel[Tel.K_a0 + j], tel[Tel.K_t0 + j] = K[0, j], K[1, j]
    tel[Tel.omega_n_V], tel[Tel.omega_n_H], tel[Tel.cond_B] = wn_V, wn_H, cond


@njit
def sideslip_band(q_bar, beta_w, P_n, P_main, airborne, p):
    """(beta_eq, lo, hi) of the sideslip the yaw channel tracks (against the ground track on the
    runway, the air in flight; beta_w is the air sideslip less the tracked one, 0 airborne).

    beta_eq is the crab at which the tyres hold the aerodynamic side force (docs/model.md §9):
    C_s P beta_eq = q S C_Z^beta (beta_eq + beta_w), P all the gear's load. [lo, hi] is where
    the rudder, with rudder_margin of its moment, holds the yaw moment of the crab: the main
    tyres' a_m C_s P_main beta and the weathervane's q S b m_y^beta (beta + beta_w); the paper's
    +-beta_max is always in it (the nose wheel holds it at low speed), and on the runway the
    tyres' saturation bounds it."""
    qS = q_bar * p[Par.S]
    K_z = -qS * p[Par.CZ_beta]  # side force per radian of air sideslip
    K_a = -qS * p[Par.b] * p[Par.Cmy_beta]  # weathervane moment per radian
    K_t = p[Par.C_s] * p[Par.a_m] * P_main  # main tyres' restoring moment per radian of crab
    grip = p[Par.C_s] * (P_n + P_main) + K_z
    beta_eq = -K_z * beta_w / grip if grip > 0.0 else 0.0
    M_r = p[Par.rudder_margin] * qS * p[Par.b] * abs(p[Par.Cmy_delta_r]) * p[Par.dr_max]
    K = K_t + K_a
    centre, half = (-K_a * beta_w / K, M_r / K) if K > 0.0 else (0.0, 0.0)
    lo = min(-p[Par.beta_max], centre - half)
    hi = max(p[Par.beta_max], centre + half)
    if not airborne and p[Par.C_s] > 0.0:
        slip_max = p[Par.side_max] / p[Par.C_s]
        lo, hi = max(lo, -slip_max), min(hi, slip_max)
    return beta_eq, lo, hi


@njit
def lateral_pid_step(y, y_dot, aux, p, c, tel, airborne):
    """Lateral guidance (24) with a crab feedforward: beta_c = beta_eq + k1 dY + k2 dY'
    + k3 int dY from the runway centreline, switched on (and latched) once V reaches lat_V_on;
    held in the band of ``sideslip_band``, with the integral frozen while the command is pinned
    in its direction (anti-windup). beta_c > 0 puts the nose left of the velocity, so the tyres
    and the side force steer the path left."""
    beta_w = 0.0 if airborne else aux[Aux.beta] - aux[Aux.beta_g]
    beta_eq, lo, hi = sideslip_band(
        aux[Aux.q_bar], beta_w, aux[Aux.P_n], aux[Aux.P_ml] + aux[Aux.P_mr], airborne, p
    )
    tel[Tel.beta_lo], tel[Tel.beta_hi] = lo, hi
    if c[Ctl.lat_on] == 0:
        if aux[Aux.V] < p[Par.lat_V_on]:
            c[Ctl.beta_cmd] = 0.0
            return
        c[Ctl.lat_on] = 1.0
    raw = beta_eq + p[Par.lat_k1] * y + p[Par.lat_k2] * y_dot + p[Par.lat_k3] * c[Ctl.int_dY]
    if not ((raw >= hi and y > 0.0) or (raw <= lo and y < 0.0)):
        c[Ctl.int_dY] += y * p[Par.guid_period]
    c[Ctl.beta_cmd] = min(hi, max(lo, raw))
