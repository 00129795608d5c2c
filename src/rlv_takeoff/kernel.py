"""The boundary to the compiled loop: allocate the recorder, make the call, trim the arrays."""

from __future__ import annotations

import numpy as np

from .config import Packed
from .core import layout as lay
from .core.loop import simulate as _simulate_kernel

MAX_EVENTS = 64
_EXTRA_ROWS = 4 * MAX_EVENTS  # event rows come on top of one row per step


def run_packed(packed: Packed) -> tuple[np.ndarray, np.ndarray, int]:
    """(log rows in SI and radians, event rows, status code) of one run."""
    n_steps = int(packed.p[lay.P_T_END] / packed.p[lay.P_DT] + 0.5)
    every = int(packed.p[lay.P_LOG_EVERY])
    rows = (n_steps // every if every > 0 else 0) + 2
    log = np.empty((rows + _EXTRA_ROWS, lay.N_L))
    events = np.empty((MAX_EVENTS, lay.N_EV_COL))
    n_log, n_ev, status = _simulate_kernel(packed.x0, packed.d0, packed.p, packed.tab, log,
                                           events)
    return log[:n_log], events[:n_ev], int(status)
