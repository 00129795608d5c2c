"""The environments' arithmetic of a step, compiled, one call for all the copies: the actions
into the commands, a run's state into its signals and observation, the default reward. A
vector step's Python side is then a few calls, not a few dozen numpy operations (the loop
itself takes ~3 us a copy: numpy's ~1 us an operation would double it)."""

import math

from rlv_takeoff.core._jit import njit
from rlv_takeoff.core.layout.user import Run
from rlv_takeoff.envs.observation import Obs


@njit
def command(actions, gain, offset, channels, commands, k):
    """Each copy's commands of ``channels`` (indices of ``layout.Cmd``) from its actions:
    ``offset + gain * action``, the action clipped to [-1, 1] (NaN: 0); and its scratch record
    emptied (``Run.n_log``, ``Run.n_ev``: an environment keeps no log, so the recorder never
    fills, whatever the episode's length)."""
    for i in range(actions.shape[0]):
        for j in range(channels.shape[0]):
            a = actions[i, j]
            if a > 1.0:
                a = 1.0
            elif a >= -1.0:
                pass
            elif a < -1.0:
                a = -1.0
            else:
                a = 0.0
            commands[i, channels[j]] = offset[j] + gain[j] * a
        k[i, Run.n_log] = 0
        k[i, Run.n_ev] = 0


@njit
def read_out(m, k, columns, inv_scale, low, high, signals, obs):
    """Each copy's signals (SI, ``observation.Obs``) from its floats ``m`` and integers ``k``
    at ``columns`` (``observation.columns``), and its observation: each signal times
    ``inv_scale``, clipped to [low, high] (NaN: low), as float32."""
    n = columns.shape[0]
    for i in range(m.shape[0]):
        m_i, signals_i, obs_i = m[i], signals[i], obs[i]
        for j in range(n):
            c = columns[j]
            signals_i[j] = m_i[c] if c >= 0 else float(k[i, -1 - c])
        for j in range(n):
            v = signals_i[j] * inv_scale[j]
            obs_i[j] = min(max(v, low[j]), high[j]) if v == v else low[j]


@njit
def ends(status, terminal, time_limit, terminated, truncated):
    """Whether each copy's episode is ``terminated`` (``terminal[status]``) or ``truncated``
    (the status ``time_limit``); returns how many ended."""
    n = 0
    for i in range(status.shape[0]):
        terminated[i] = terminal[status[i]]
        truncated[i] = status[i] == time_limit
        if terminated[i] or truncated[i]:
            n += 1
    return n


@njit
def shaped_reward(signals, status, outcome, weights, out):
    """The default reward of each copy (``reward.Reward``): ``weights`` is (1 / alpha's
    standard deviation, 1 / the airspeed from which its error counts in full, 1 / offset
    scale, lateral weight, tail margin, clearance weight, weight of a step, success bonus,
    failure penalty); ``outcome`` of each status +1 success, -1 failure, 0 neither. Only
    + - * / and comparisons: the same bits for any batch size."""
    inv_sd, inv_V, inv_offset, lateral, margin, clearance, per_step, success, failure = weights
    for i in range(signals.shape[0]):
        s = signals[i]
        e = (s[Obs.alpha] - s[Obs.alpha_cmd]) * inv_sd * min(s[Obs.V_air] * inv_V, 1.0)
        track = 1.0 / (1.0 + e * e)
        off = min(abs(s[Obs.Y]) * inv_offset, 1.0)
        close = min(max(1.0 - s[Obs.tail_clearance] / margin, 0.0), 1.0)
        r = per_step * (track - lateral * off - clearance * close)
        if not math.isfinite(r):  # a non-finite state: its penalty alone
            r = 0.0
        o = outcome[status[i]]
        if o > 0.0:
            r += success
        elif o < 0.0:
            r -= failure
        out[i] = r
