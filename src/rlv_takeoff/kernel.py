"""The boundary to the compiled loop: allocate the recorder, make the call, trim the arrays;
and say so when the loop is about to be compiled (a first run after a change of the core)."""

from __future__ import annotations

import functools
import sys
from pathlib import Path

import numba
import numpy as np

from .config import Packed
from .core import layout as lay
from .core.loop import fly

EVENTS_FIRST = 64  # room for the events of a run; doubled while a run fills it, up to
EVENTS_MAX = 4096  # a run with more events than this chatters: it ends ``log_full``


def _cached_loop() -> bool:
    """Whether numba's cache holds the compiled loop for this Python: its index file in the
    folder where numba looks for ``fly`` (one per checkout, as numba keys it on the source
    path), or anywhere in the cache if numba's private layout hides that folder."""
    tag = f"py{sys.version_info.major}{sys.version_info.minor}.nbi"
    folder = getattr(getattr(fly, "_cache", None), "_cache_path", None)
    if folder is None:
        return any(Path(numba.config.CACHE_DIR).rglob(f"loop.fly-*.{tag}"))
    here = Path(folder)
    return any(here.glob(f"loop.fly-*.{tag}")) or any(here.glob(f"fly-*.{tag}"))


@functools.cache
def announce_compilation() -> None:
    """One line on stderr, once per process, when numba's cache holds no compiled loop kernel
    for this Python and this checkout yet (nothing when the JIT is disabled)."""
    if numba.config.DISABLE_JIT:
        return
    if not _cached_loop():
        print(
            "compiling the numerical core, once, about 1.5 min on 2 cores "
            f"(cache: {numba.config.CACHE_DIR})",
            file=sys.stderr,
            flush=True,
        )


def run_packed(packed: Packed) -> tuple[np.ndarray, np.ndarray, int, np.ndarray]:
    """Fly ``packed`` (``config.pack``): (log rows in SI and radians, event rows, status code,
    a ``layout.Status``, the running statistics of every row, ``layout.Stat``). The recorder
    holds a row per logged step plus room for the events; a run that fills it is flown again
    with twice the room, up to ``EVENTS_MAX`` events (the same run: it is deterministic)."""
    announce_compilation()
    n_steps = int(packed.p[lay.Par.t_end] / packed.p[lay.Par.dt] + 0.5)
    every = int(packed.p[lay.Par.log_every])
    rows = (n_steps // every if every > 0 else 0) + 2
    room = EVENTS_FIRST
    while True:
        # event rows (each event's row, and up to four events a row) come on top of the steps
        log = np.empty((rows + 4 * room, lay.N_L))
        events = np.empty((room, lay.N_EV_COL))
        stats = lay.STAT_INITIAL.copy()
        n_log, n_ev, status = fly(packed.x0, packed.d0, packed.p, packed.tab, log, events, stats)
        if status != lay.Status.log_full or room >= EVENTS_MAX:
            return log[:n_log], events[:n_ev], int(status), stats
        room *= 2
