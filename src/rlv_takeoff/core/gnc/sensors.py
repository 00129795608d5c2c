"""What the controllers measure (docs/disturbances.md, Sensors): each channel of
``layout.Sens`` is its truth of a latency ago plus a first-order Gauss-Markov bias and white
noise, sampled at the control ticks. The standard normals come packed in ``tab`` (drawn in the
shell from ``sensors.seed``), so a run is a pure function of its arrays."""

import math

from rlv_takeoff.core._jit import njit
from rlv_takeoff.core.layout import N_S, N_SC, N_SM, SENS_TRUTH, Aux, Par, Sens, SensCoef, SensMem


@njit
def gauss_markov(b, phi, drive, w):
    """One sample of the first-order Gauss-Markov bias, the exact discretisation of
    db/dt = -b/tau + white noise: b_{k+1} = e^{-T/tau} b_k + sigma_b sqrt(1 - e^{-2T/tau}) w_k."""
    return phi * b + drive * w


@njit
def truth(k, x, aux):
    """The true value of sensed channel ``k`` (``layout.Sens``)."""
    return x[SENS_TRUTH[k, 1]] if SENS_TRUTH[k, 0] == 0 else aux[SENS_TRUTH[k, 1]]


@njit
def gathered(index, x, aux, out):
    """``out`` filled with the values of (x, aux) at the rows of ``index`` (``layout.
    x_aux_index``: the truths of the sensed channels, a user law's signals); returns out."""
    for k in range(index.shape[0]):
        out[k] = x[index[k, 1]] if index[k, 0] == 0 else aux[index[k, 1]]
    return out


@njit
def truths(x, aux, y):
    """y filled with the true value of every sensed channel; returns y."""
    return gathered(SENS_TRUTH, x, aux, y)


@njit
def sample(tick, x, aux, p, tab, mem):
    """The sensors at control tick ``tick`` (0 at the start): each bias one step on (at tick 0
    drawn from its stationary distribution), a white-noise sample, and the truth into the
    latency buffer, from which the truth of a latency ago is read (the first truth before
    that). ``mem`` holds ``layout.SensMem``'s rows, then the buffer."""
    n_buf = mem.shape[0] - N_SM
    # the rows cover run.t_end (config.pack); a longer run repeats the last, never reads past
    row = int(p[Par.rand_off]) + min(tick, int(p[Par.rand_n]) - 1) * 2 * N_S
    for k in range(N_S):
        co = int(p[Par.sens_off]) + k * N_SC
        w_noise, w_bias = tab[row + k], tab[row + N_S + k]
        if tick == 0:
            b = tab[co + SensCoef.bias_sd] * w_bias
        else:
            phi, drive = tab[co + SensCoef.bias_phi], tab[co + SensCoef.bias_drive]
            b = gauss_markov(mem[SensMem.bias, k], phi, drive, w_bias)
        mem[SensMem.bias, k] = b
        mem[SensMem.error, k] = b + tab[co + SensCoef.noise_sd] * w_noise
        mem[N_SM + tick % n_buf, k] = truth(k, x, aux)
        lag = int(tab[co + SensCoef.lag])
        mem[SensMem.delayed, k] = mem[N_SM + max(tick - lag, 0) % n_buf, k]


@njit
def measure(x, aux, p, tab, mem, y):
    """The measurements y (``layout.Sens``) at the state x, aux: the errors of the last tick on
    the truth of a latency ago, or on the truth now where there is no latency (an update off
    the tick grid, at lift-off, reads them so)."""
    for k in range(N_S):
        lag = tab[int(p[Par.sens_off]) + k * N_SC + SensCoef.lag]
        y[k] = (truth(k, x, aux) if lag == 0 else mem[SensMem.delayed, k]) + mem[SensMem.error, k]


@njit
def measured_arrays(x, aux, y, xm, am):
    """Copies xm, am of x, aux with the sensed channels replaced by their measurements y, and
    what the laws derive from them made consistent: the flight-path angle from H' and V, the
    dynamic pressure from V_air, the sideslip against the ground track from the yaw. The
    rest (attitude, loads, rates of the aerodynamic angles, mass) stays true."""
    xm[:] = x
    am[:] = aux
    for k in range(N_S):
        if SENS_TRUTH[k, 0] == 0:
            xm[SENS_TRUTH[k, 1]] = y[k]
        else:
            am[SENS_TRUTH[k, 1]] = y[k]
    V, H_dot = y[Sens.V], y[Sens.H_dot]
    am[Aux.theta] = math.atan2(H_dot, math.sqrt(max(V * V - H_dot * H_dot, 0.0)))
    am[Aux.q_bar] = 0.5 * aux[Aux.rho] * y[Sens.V_air] ** 2
    # beta_g is the yaw less the ground track's heading, to first order
    am[Aux.beta_g] = aux[Aux.beta_g] + y[Sens.yaw] - aux[Aux.yaw]
