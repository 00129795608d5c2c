"""The running statistics of the log rows (``layout.Stat``): every row the loop makes,
logged or not, folded into extremes, sums and the screen crossing, so that the metrics do not
depend on the log rate."""

import math

from rlv_takeoff.core._jit import njit
from rlv_takeoff.core.layout import (
    BETA_MIN_AIRSPEED_MPS,
    N_STAT,
    SCREEN_HEIGHT_M,
    STAT_COLUMN,
    STAT_MINUS,
    STAT_REDUCE,
    STAT_SPEC,
    STAT_WHERE,
    Log,
    Phase,
    Reduce,
    Stat,
)

# the log's phase column holds the Phase as a float
AIRBORNE, THREE_WHEEL = float(Phase.AIRBORNE), float(Phase.THREE_WHEEL)


@njit
def accumulate(s, r):
    """Fold one row ``r`` (SI and radians) into the statistics ``s`` (``layout.Stat``), every
    row the loop produces whether it is logged or not; a lift-off (a row airborne after one
    that was not) starts the screen anew."""
    phase = r[Log.phase]
    air = phase == AIRBORNE
    seen = (  # by ``Where``
        True,
        phase != AIRBORNE,
        air,
        phase != THREE_WHEEL,
        r[Log.V_air_mps] > BETA_MIN_AIRSPEED_MPS,
    )
    lifted = air and s[Stat.phase_last] != AIRBORNE
    at_screen = air and r[Log.H_m] >= SCREEN_HEIGHT_M
    for k in range(N_STAT):
        if not seen[STAT_SPEC[k, STAT_WHERE]]:
            continue
        v = r[STAT_SPEC[k, STAT_COLUMN]]
        if STAT_SPEC[k, STAT_MINUS] >= 0:
            v -= r[STAT_SPEC[k, STAT_MINUS]]
        reduce = STAT_SPEC[k, STAT_REDUCE]
        if reduce == Reduce.MAX:
            s[k] = max(s[k], v)
        elif reduce == Reduce.MIN:
            s[k] = min(s[k], v)
        elif reduce == Reduce.MAX_ABS:
            s[k] = max(s[k], abs(v))
        elif reduce == Reduce.SUM_SQ:
            s[k] += v * v
        elif reduce == Reduce.COUNT:
            s[k] += 1.0
        elif reduce == Reduce.FIRST:
            if math.isnan(s[k]):
                s[k] = v
        elif reduce == Reduce.LAST:
            s[k] = v
        else:  # Reduce.SCREEN
            if lifted:
                s[k] = math.nan
            if at_screen and math.isnan(s[k]):
                s[k] = v
