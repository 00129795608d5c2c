"""A user's control law in the loop, through one fixed signature (docs/open-loop.md):

    law(t, sig, ref, prm, mem, rng, out) -> status

t the time [s]; ``sig`` the signals it measures (``layout.Sig``), ``ref`` the guidance's
references (``layout.Ref``), ``prm`` its parameters and ``mem`` its memory (from the
scenario), ``rng`` its random generator (``uniform``, ``normal``), ``out`` the commands it
writes (``layout.Out``); status 0 goes on, anything else ends the run (``user_law_failed``).
The loop is compiled once for the signature (``LAW``), so a new law costs no recompilation of
the core. Called where the built-in laws are: a pitch law every control tick from the rotation
on, a lateral law every closed-loop tick from brake release (the channel holds the runway
heading until the lateral guidance starts: ``Ref.y_lat_cmd`` is 0 then)."""

import math

import numpy as np
from numba import types

from rlv_takeoff.core._jit import njit, njit_signature
from rlv_takeoff.core.gnc.sensors import gathered
from rlv_takeoff.core.layout import Ctl, Lateral, Par, Phase, Pitch, State, Status, Tel
from rlv_takeoff.core.layout.user import LATERAL_ACC, LATERAL_SURFACES, SIG_FROM, Out, Ref

# the statuses a failed law leaves in ``Ctl.user_fail`` (a float array)
FAILED, NON_FINITE = float(Status.user_law_failed), float(Status.user_law_non_finite)
_V = types.float64[::1]
SIGNATURE = types.int64(types.float64, _V, _V, _V, _V, types.uint64[::1], _V)
LAW = types.FunctionType(SIGNATURE)


@njit_signature(SIGNATURE)
def no_law(t, sig, ref, prm, mem, rng, out):
    """The law of a channel no user law flies: never called."""
    return 0


# --- the user laws' random generator: xoshiro256** (Blackman and Vigna), seeded by splitmix64
@njit
def _rotl(v, k):
    return (v << np.uint64(k)) | (v >> np.uint64(64 - k))


@njit
def next_u64(rng):
    """The next 64 random bits of ``rng`` (4 words of state, advanced)."""
    result = _rotl(rng[1] * np.uint64(5), 7) * np.uint64(9)
    shifted = rng[1] << np.uint64(17)
    rng[2] ^= rng[0]
    rng[3] ^= rng[1]
    rng[1] ^= rng[2]
    rng[0] ^= rng[3]
    rng[2] ^= shifted
    rng[3] = _rotl(rng[3], 45)
    return result


@njit
def uniform(rng):
    """A uniform sample in [0, 1) from ``rng`` (53 random bits)."""
    return float(next_u64(rng) >> np.uint64(11)) * (1.0 / 9007199254740992.0)


@njit
def normal(rng):
    """A standard normal sample from ``rng`` (Box-Muller, two uniforms a sample)."""
    u1, u2 = uniform(rng), uniform(rng)
    return math.sqrt(-2.0 * math.log1p(-u1)) * math.cos(2.0 * math.pi * u2)


@njit
def seed(rng, value):
    """The state of ``rng`` from the integer ``value``, by splitmix64 (never all zero)."""
    s = np.uint64(value)
    for k in range(4):
        s += np.uint64(0x9E3779B97F4A7C15)
        z = s
        z = (z ^ (z >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
        z = (z ^ (z >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
        rng[k] = z ^ (z >> np.uint64(31))


# --- calling a law ------------------------------------------------------------------------------
@njit
def active(p):
    """Whether a user law flies a channel of this run."""
    return int(p[Par.pitch_ctrl]) == Pitch.USER or int(p[Par.lat_ctrl]) == Lateral.USER


@njit
def _parameters(tab, p, off, n):
    """A law's parameters: the view of ``tab`` at the offset and length ``p`` holds."""
    o = int(p[off])
    return tab[o : o + int(p[n])]


@njit
def _call(law, t, x, aux, prm, mem, user, first, last, c):
    """Call ``law`` with the signals of (x, aux), its commands ``out[first:last]`` preset to
    NaN; False (and ``Ctl.user_fail`` set) if it failed or left one of them not finite."""
    sig, ref, out, rng = user[2], user[3], user[4], user[7]
    gathered(SIG_FROM, x, aux, sig)
    for k in range(first, last):
        out[k] = math.nan
    if law(t, sig, ref, prm, mem, rng, out) != 0:
        c[Ctl.user_fail] = FAILED
        return False
    for k in range(first, last):
        if not math.isfinite(out[k]):
            c[Ctl.user_fail] = NON_FINITE
            return False
    return True


@njit
def _guidance_refs(ref, tel, phase, airborne):
    """The entries of ``ref`` both channels read: the phase and the guidance's nominal."""
    ref[Ref.phase], ref[Ref.airborne] = phase, 1.0 if airborne else 0.0
    ref[Ref.V_ref], ref[Ref.H_ref] = tel[Tel.V_ref], tel[Tel.H_ref]
    ref[Ref.H_dot_ref] = tel[Tel.H_dot_ref]


@njit
def user_pitch(t, x, aux, phase, pitch_refs, model, tab, p, c, tel, user):
    """Elevator command [rad] of the user pitch law: ``pitch_refs`` (alpha_cmd, throttle_cmd,
    tau, alpha_nom, alpha_nom_rate, delta_e_nom) and ``model`` (M_F0, E, G) into ``ref``; the
    elevator held where it is if the law failed (the loop then ends the run)."""
    ref = user[3]
    _guidance_refs(ref, tel, phase, phase == Phase.AIRBORNE)
    (
        ref[Ref.alpha_cmd],
        ref[Ref.throttle_cmd],
        ref[Ref.tau],
        ref[Ref.alpha_nom],
        ref[Ref.alpha_nom_rate],
        ref[Ref.delta_e_nom],
    ) = pitch_refs
    ref[Ref.M_F0], ref[Ref.M_E], ref[Ref.M_G] = model
    ref[Ref.K_F] = c[Ctl.K_F]
    prm = _parameters(tab, p, Par.user_pitch_prm_off, Par.user_pitch_prm_n)
    first = Out.delta_e_cmd
    if _call(user[0], t, x, aux, prm, user[5], user, first, first + 1, c):
        return user[4][Out.delta_e_cmd]
    return x[State.delta_e]  # held


@njit
def user_lateral(t, x, aux, phase, channel, known, tab, p, c, tel, user):
    """The user lateral law: ``channel`` (y, y_dot, y_cmd, gamma_V_dot) and the known thrust
    yaw moment into ``ref``; returns (1 if it commands the surfaces, (yaw, roll) accelerations
    or (rudder, aileron, nose wheel) commands, padded); zero commands if the law failed."""
    ref = user[3]
    _guidance_refs(ref, tel, phase, phase == Phase.AIRBORNE)
    ref[Ref.beta_cmd] = c[Ctl.beta_cmd]
    ref[Ref.y_lat], ref[Ref.y_lat_dot], ref[Ref.y_lat_cmd], ref[Ref.gamma_V_dot] = channel
    ref[Ref.M_y_thrust] = known
    prm = _parameters(tab, p, Par.user_lat_prm_off, Par.user_lat_prm_n)
    surfaces = p[Par.user_lat_surfaces] != 0
    if surfaces:
        first, last = LATERAL_SURFACES[0], LATERAL_SURFACES[-1] + 1
    else:
        first, last = LATERAL_ACC[0], LATERAL_ACC[-1] + 1
    out = user[4]
    if not _call(user[1], t, x, aux, prm, user[6], user, first, last, c):
        return surfaces, 0.0, 0.0, 0.0
    if surfaces:
        return True, out[Out.delta_r_cmd], out[Out.delta_a_cmd], out[Out.delta_nw_cmd]
    return False, out[Out.yaw_acc], out[Out.roll_acc], 0.0
