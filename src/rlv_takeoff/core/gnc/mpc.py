"""Longitudinal attitude control: closed-form MPC (25)-(29) and its IMPC variant (30)-(31).

The prediction (25) is the double integrator alpha'' = u over n steps of h with u held over
each step, so y = y0 + b u with b[k, j] = h^2/2 + (k - j) h^2 for j <= k. Minimising (27) gives
(28); only the first move is applied (29), so the first row g of (Q b'b + I)^-1 Q b' is
computed once (``mpc_first_row``, in the shell) and each step is a dot product with the
predicted error. The free response is corrected for the flight-path rate (alpha' = omega_z -
theta') and the reference previews the nominal alpha over the horizon.

The moment demand J_z u becomes an elevator deflection after the modelled non-elevator moments
(``plant_model.pitch_moments``); IMPC divides the elevator's aerodynamic moment by its online
estimate K_F of the ground-effect factor (30)-(31).

The constrained MPC (``cmpc_elevator``, docs/model.md §8) minimises the same cost over the
elevator moves d with the mapping frozen over the horizon, u = m0 + s d (m0 = M_F0/J_z, s the
modelled effectiveness over J_z): the Hessian s^2 (Q b'b + I) divided by s^2 is constant, so
only q changes each step, and ``core/qp.py`` solves it within the elevator's position and rate
limits.
"""

import math

from rlv_takeoff.core._jit import njit
from rlv_takeoff.core.gnc import qp
from rlv_takeoff.core.gnc.plant_model import pitch_moments
from rlv_takeoff.core.gnc.tables import grid_at, grid_sample
from rlv_takeoff.core.layout import N_C, Aux, Cmd, Ctl, Disc, Nom, Par, Phase, Pitch, State, Tel

QP_TOL = 1e-12  # rad: a row within this of its bound is met
QP_MAX_ITER = 1000  # a cold start adds about one row per iteration, at most n rows


@njit
def rate_limited(acc, omega_z, p):
    """The pitch-rate limit while the pitch is free: the acceleration asked is cut so that the
    pitch rate reaches +-pitch_rate_max within the elevator's own lag and does not pass it.
    A weak elevator then meets a command far ahead (a nose wheel that lifted late) at the
    limit rate, not with a rate it cannot stop in time; a slower approach would cut the
    elevator that just lifted the nose and drop it back."""
    q, tau = p[Par.pitch_rate_max], p[Par.de_tau]
    return min((q - omega_z) / tau, max((-q - omega_z) / tau, acc))


@njit
def mpc_acceleration(alpha_cmd, alpha, omega_z, theta_dot, tab, p, tau_att):
    """First move (29) of the closed form (28): u = g . (y_c - y0) [rad/s^2].

    y0[k] = alpha + (k+1) h (omega_z - theta'); y_c[k] = alpha_cmd + alpha_nom(tau + (k+1) h)
    - alpha_nom(tau). The first two terms collapse onto the precomputed sums of g; the preview
    term g . (alpha_nom(tau + (k+1) h) - alpha_nom(tau)) depends on tau alone and is tabulated
    on the nominal's grid (``gains.mpc_preview``), exact between samples since both are
    linear in them."""
    h = p[Par.control_period]
    u = p[Par.mpc_sum_g] * (alpha_cmd - alpha) - p[Par.mpc_sum_gk] * h * (omega_z - theta_dot)
    return u + grid_at(tab, p[Par.mpc_preview_off], p[Par.nom_n], p[Par.nom_dt], tau_att)


@njit
def controller_memory_size(p):
    """The length of the controllers' memory of a run: ``Ctl``, then for the constrained MPC
    its buffers (d_u, d, the error's scratch, lo, hi) and the solver's workspace, kept from
    tick to tick."""
    if int(p[Par.pitch_ctrl]) != Pitch.CMPC:
        return N_C
    n = int(p[Par.mpc_n])
    return N_C + 3 * n + 2 * qp.rows(n) + qp.workspace(n).size


@njit
def _cmpc_parts(c, p, tab):
    """Views of the constrained MPC's table (P^-1, K 1, K (k + 1)) and of its memory."""
    n = int(p[Par.mpc_n])
    m = qp.rows(n)
    off = int(p[Par.mpc_qp_off])
    Pinv = tab[off : off + n * n].reshape((n, n))
    K1, Kk = tab[off + n * n : off + n * n + n], tab[off + n * n + n : off + n * n + 2 * n]
    mem = c[N_C:]
    d_u, d, e = mem[:n], mem[n : 2 * n], mem[2 * n : 3 * n]
    lo, hi = mem[3 * n : 3 * n + m], mem[3 * n + m : 3 * n + 2 * m]
    return n, Pinv, K1, Kk, d_u, d, e, lo, hi, mem[3 * n + 2 * m :]


@njit
def _first_move_bounds(omega_z, m0, s, prev, free, p):
    """[lo, hi] of the first move [rad]: within the elevator's limit and a rate step of the
    previous command (the command, not the lagging deflection: a command sequence within the
    rate is one the actuator follows without meeting its own rate limit); while the pitch is
    free also the pitch-rate limit of ``rate_limited`` on its acceleration m0 + s d, which
    gives way to the elevator's limits where they conflict (the nearest hard bound)."""
    de_max, step = p[Par.de_max], p[Par.de_rate] * p[Par.control_period]
    prev = min(de_max, max(-de_max, prev))
    lo, hi = max(-de_max, prev - step), min(de_max, prev + step)
    if free:
        q, tau = p[Par.pitch_rate_max], p[Par.de_tau]
        a, b = ((-q - omega_z) / tau - m0) / s, ((q - omega_z) / tau - m0) / s
        lo, hi = min(max(min(a, b), lo), hi), max(min(max(a, b), hi), lo)
    return lo, hi


@njit
def _nominal_sample(p, tau_att):
    """(i, f): tau lies the fraction f from sample i to sample i + 1 of the nominal's grid,
    clamped to its ends as ``tables.grid_at`` clamps them (the preview's tables are read
    there)."""
    return grid_sample(tau_att, p[Par.nom_dt], p[Par.nom_n])


@njit
def _closed_form_feasible(d0, lo0, hi0, ea, w, m0, s, n, K1, Kk, tab, p, tau_att):
    """Whether the closed form's whole sequence d_u = (K e - m0)/s meets every row, proved
    without forming it: e = ea 1 - w (k + 1) + preview, the first two parts exact from K 1
    and K (k + 1), the preview's part bounded by its tabulated bounds
    (``gains.mpc_preview_bounds``, the larger of the two samples around tau). The first move
    d0 is exact. False only means "not proved": the caller forms d_u."""
    if not lo0 <= d0 <= hi0:
        return False
    de_max, step = p[Par.de_max], p[Par.de_rate] * p[Par.control_period]
    n_nom = int(p[Par.nom_n])
    off = int(p[Par.mpc_bounds_off]) + _nominal_sample(p, tau_att)[0]
    box = max(tab[off], tab[off + 1])
    rate = max(tab[off + n_nom], tab[off + n_nom + 1])
    a = abs(s)
    v_prev = K1[0] * ea - Kk[0] * w - m0
    for k in range(1, n):
        v = K1[k] * ea - Kk[k] * w - m0
        if abs(v) + box > a * de_max or abs(v - v_prev) + rate > a * step:
            return False
        v_prev = v
    return True


@njit
def _closed_form_sequence(ea, w, m0, s, n, Pinv, e, d_u, tab, p, tau_att):
    """d_u = (K e - m0)/s, the closed form's whole sequence, as P^-1 (Q b'e) with b'e in O(n)
    by reverse sums (b[k, j] = h^2/2 + (k - j) h^2 for j <= k): e[k] = ea - (k + 1) w +
    alpha_nom(tau + (k + 1) h) - alpha_nom(tau), interpolated as the tabulated preview is."""
    h, Q = p[Par.control_period], p[Par.mpc_Q]
    n_nom = int(p[Par.nom_n])
    i, f = _nominal_sample(p, tau_att)
    a = tab[int(p[Par.nom_off]) + Nom.alpha * n_nom :]
    top = n_nom - 1
    now = (1.0 - f) * a[i] + f * a[i + 1]
    for k in range(n):
        later = (1.0 - f) * a[min(i + k + 1, top)] + f * a[min(i + k + 2, top)]
        e[k] = ea - (k + 1) * w + later - now
    S1, S2 = 0.0, 0.0
    for j in range(n - 1, -1, -1):
        S2 += S1
        S1 += e[j]
        e[j] = Q * h * h * (0.5 * S1 + S2)  # e_j is summed: its slot takes Q (b'e)_j
    for k in range(n):
        d_u[k] = (qp.row_dot(Pinv, k, e) - m0) / s


@njit
def cmpc_elevator(acc, alpha_cmd, x, aux, M_F0, c_eff, u, free, tab, p, c, tel, tau_att):
    """First move (29) [rad] of the constrained MPC (docs/model.md §8): the QP of (25)-(28)
    over the n moves with the elevator's position and rate limits (and the first move's
    pitch-rate limit while ``free``), exact: the closed form's first move (``acc``
    [rad/s^2], from ``mpc_acceleration``) when its whole sequence meets every row, else the
    optimum of ``core/qp.py`` warm-started from the last tick's working set. ``x``, ``aux``
    as measured, ``c_eff`` = K_F E + G [N m/rad], ``u`` the commands, still the last tick's.
    A solve without an optimum is counted (``Ctl.qp_fallbacks``) and clipped: the command is
    always within the first move's bounds."""
    n, Pinv, K1, Kk, d_u, d, e, lo, hi, ws = _cmpc_parts(c, p, tab)
    # the predicted error y_c - y0 = ea - (k + 1) w + preview, as in ``mpc_acceleration``
    omega_z = x[State.omega_z]
    ea = alpha_cmd - aux[Aux.alpha]
    w = p[Par.control_period] * (omega_z - aux[Aux.theta_dot])
    J_z = p[Par.J_z]
    s, m0 = c_eff / J_z, M_F0 / J_z
    d0 = (acc - m0) / s
    lo0, hi0 = _first_move_bounds(omega_z, m0, s, u[Cmd.delta_e_cmd], free, p)
    if _closed_form_feasible(d0, lo0, hi0, ea, w, m0, s, n, K1, Kk, tab, p, tau_att):
        qp.cold_start(ws)  # the optimum has no active row
        tel[Tel.qp_active] = 0.0
        return d0
    _closed_form_sequence(ea, w, m0, s, n, Pinv, e, d_u, tab, p, tau_att)
    de_max, step = p[Par.de_max], p[Par.de_rate] * p[Par.control_period]
    lo[:n], hi[:n] = -de_max, de_max
    lo[0], hi[0] = lo0, hi0
    lo[n:], hi[n:] = -step, step
    status, _ = qp.solve(Pinv, d_u, lo, hi, ws, d, QP_TOL, QP_MAX_ITER)
    first = d[0]
    if status != qp.OPTIMAL:
        c[Ctl.qp_fallbacks] += 1.0
        qp.cold_start(ws)
        if not math.isfinite(first):
            first = d_u[0]
    tel[Tel.qp_active] = qp.active_rows(ws)
    return min(hi0, max(lo0, first))


@njit
def modelled_moments(x, aux, d, p):
    """(M_F0, E, G) of the controllers' model at the measured state."""
    gyro = (p[Par.J_x] - p[Par.J_y]) * x[State.omega_x] * x[State.omega_y]
    return pitch_moments(
        p,
        aux[Aux.rho],
        aux[Aux.V_air],
        aux[Aux.alpha],
        x[State.omega_z],
        x[State.m],
        aux[Aux.T],
        aux[Aux.pitch],
        d[Disc.phase] != Phase.AIRBORNE,
        gyro,
    )


@njit
def elevator_for(u, K_F, M_F0, E, G, p):
    """Deflection [rad] that makes the modelled pitch acceleration equal u:
    M_F0 + (K_F E + G) delta = J_z u."""
    return (p[Par.J_z] * u - M_F0) / (K_F * E + G)


@njit
def update_K_F(x, aux, d, p, c, de):
    """IMPC estimate (31), docs/model.md §8: K_F = (J_z d(omega_z)/h - M_F) / u_T over the last
    control step, with M_F the modelled non-elevator moment and u_T the modelled elevator moment
    of the actual (lagged) deflection, both averaged over the step. Used only while pitch is
    free, skipping steps that cross a phase change, carry too little elevator or end with it
    at its limit; the raw value is clamped and first-order filtered. ``de`` is the elevator
    deflection acting [rad]."""
    M_F0, E, G = modelled_moments(x, aux, d, p)
    M_F = M_F0 + G * de
    u_T = E * de
    phase = d[Disc.phase]
    free = phase != Phase.THREE_WHEEL
    h = p[Par.control_period]
    if free and c[Ctl.prev_ok] != 0 and c[Ctl.prev_phase] == phase:
        uT = 0.5 * (u_T + c[Ctl.prev_uT])
        MF = 0.5 * (M_F + c[Ctl.prev_MF])
        # anti-windup: an elevator at its limit says nothing of the factor that was asked
        if p[Par.kf_u_min] < abs(de) < p[Par.de_max] - 1e-9 and abs(uT) > 0.0:
            raw = (p[Par.J_z] * (x[State.omega_z] - c[Ctl.prev_omega_z]) / h - MF) / uT
            raw = min(p[Par.kf_max], max(p[Par.kf_min], raw))
            c[Ctl.K_F] += min(1.0, h / p[Par.kf_tau]) * (raw - c[Ctl.K_F])
    c[Ctl.prev_ok] = 1.0 if free else 0.0
    c[Ctl.prev_phase] = phase
    c[Ctl.prev_omega_z] = x[State.omega_z]
    c[Ctl.prev_MF] = M_F
    c[Ctl.prev_uT] = u_T
    return M_F0, E, G


@njit
def lateral_mpc(beta_cmd, beta, beta_dot, gamma_V, gamma_V_dot, alpha, airborne, p):
    """Coupled lateral MPC (33)-(38): (yaw, roll) angular accelerations [rad/s^2].

    With this file's axes the linearised kinematics are beta' = omega_y cos a + omega_x sin a
    + side-force terms and gamma_V' = omega_x cos a - omega_y sin a. In stability axes
    v1 = omega_y' cos a + omega_x' sin a, v2 = omega_x' cos a - omega_y' sin a each channel is
    the double integrator of (25), so each first move is the first row of (37) against its
    predicted error, and the alpha dependence of B_y, C_x (34) is a rotation of the two moves.
    The roll channel's free response carries the sideslip feedback K_beta beta of (33). On the
    runway the gear holds the roll: only the yaw channel acts."""
    h = p[Par.control_period]
    g0, gk = p[Par.latmpc_sum_g], p[Par.latmpc_sum_gk] * h
    v1 = g0 * (beta_cmd - beta) - gk * beta_dot
    if not airborne:
        return v1, 0.0
    v2 = g0 * (0.0 - gamma_V - p[Par.K_beta] * beta) - gk * gamma_V_dot
    return stability_to_body(v1, v2, alpha)


@njit
def stability_to_body(v1, v2, alpha):
    """(yaw, roll) body accelerations of the stability-axis moves v1 = omega_y' cos a +
    omega_x' sin a, v2 = omega_x' cos a - omega_y' sin a (``lateral_mpc``)."""
    ca, sa = math.cos(alpha), math.sin(alpha)
    return v1 * ca - v2 * sa, v1 * sa + v2 * ca
