"""The recorder: one log row from the loop's arrays, column by column as ``layout.Log``
declares where each comes from."""

from rlv_takeoff.core._jit import njit
from rlv_takeoff.core.layout import (
    LOG_FROM_AUX,
    LOG_FROM_C,
    LOG_FROM_D,
    LOG_FROM_MEAS,
    LOG_FROM_P,
    LOG_FROM_TEL,
    LOG_FROM_U,
    LOG_FROM_X,
    Cmd,
    Log,
    Par,
)
from rlv_takeoff.core.plant.ideal import elevator


@njit
def record(log, n, t, x, u, d, aux, c, tel, p, y):
    """Write log row n as ``layout.Log`` declares it: each column from its array, the measured
    ones from the measurements ``y`` (``layout.Sens``); SI and radians, the shell converts
    units."""
    r = log[n]
    r[Log.t_s] = t
    for k in range(LOG_FROM_X.shape[0]):
        r[LOG_FROM_X[k, 0]] = x[LOG_FROM_X[k, 1]]
    for k in range(LOG_FROM_U.shape[0]):
        r[LOG_FROM_U[k, 0]] = u[LOG_FROM_U[k, 1]]
    for k in range(LOG_FROM_D.shape[0]):
        r[LOG_FROM_D[k, 0]] = d[LOG_FROM_D[k, 1]]
    for k in range(LOG_FROM_AUX.shape[0]):
        r[LOG_FROM_AUX[k, 0]] = aux[LOG_FROM_AUX[k, 1]]
    for k in range(LOG_FROM_C.shape[0]):
        r[LOG_FROM_C[k, 0]] = c[LOG_FROM_C[k, 1]]
    for k in range(LOG_FROM_TEL.shape[0]):
        r[LOG_FROM_TEL[k, 0]] = tel[LOG_FROM_TEL[k, 1]]
    for k in range(LOG_FROM_P.shape[0]):
        r[LOG_FROM_P[k, 0]] = p[LOG_FROM_P[k, 1]]
    for k in range(LOG_FROM_MEAS.shape[0]):
        r[LOG_FROM_MEAS[k, 0]] = y[LOG_FROM_MEAS[k, 1]]
    r[Log.delta_e_deg] = elevator(x, u, p)
    r[Log.thrust_cmd_N] = u[Cmd.throttle_cmd] * p[Par.T_max]
