"""The boundary to the compiled loop: allocate the recorder, make the call, trim the arrays;
say so when the loop is about to be compiled (a first run after a change of the core); and a
Ctrl-C during a compiled call is a KeyboardInterrupt again."""

from __future__ import annotations

import contextlib
import functools
import shutil
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Protocol

import numba
import numpy as np

from rlv_takeoff.core import layout as lay
from rlv_takeoff.core._jit import CACHE_DIR, CACHE_FALLBACK
from rlv_takeoff.core.sim.loop import fly

# how long the first compilation takes: 94 s by `make bench` on the project's 2-core machine
COMPILE_TIME = "about 1.5 min on 2 cores"
EVENTS_FIRST = 64  # room for the events of a run; doubled while a run fills it, up to
EVENTS_MAX = 4096  # a run with more events than this chatters: it ends ``log_full``


class Packed(Protocol):
    """The arrays of a run (``design.pack.Packed``): initial state, discrete state, parameters
    and tables."""

    @property
    def x0(self) -> np.ndarray: ...
    @property
    def d0(self) -> np.ndarray: ...
    @property
    def p(self) -> np.ndarray: ...
    @property
    def tab(self) -> np.ndarray: ...


def _cached_loop() -> bool:
    """Whether this checkout's cache folder holds the compiled loop for this Python (numba
    names its index file after the module and the function)."""
    tag = f"py{sys.version_info.major}{sys.version_info.minor}.nbi"
    return any(Path(CACHE_DIR).rglob(f"loop.fly-*.{tag}"))


def remove_caches() -> list[Path]:
    """Remove this checkout's compiled core from the cache (``make clean``), of every core and
    numba version, and return the folder removed (none if there was none). Other checkouts'
    folders are kept."""
    checkout = Path(CACHE_DIR).parent
    if not checkout.is_dir():
        return []
    shutil.rmtree(checkout, ignore_errors=True)
    return [checkout]


@contextlib.contextmanager
def interruptible() -> Iterator[None]:
    """Raise a Ctrl-C that came during a compiled call as the KeyboardInterrupt it is: numba
    hands back the call's result with the interrupt pending, and CPython replaces that by a
    SystemError caused by the interrupt. A decorator too, and the boundary of every command."""
    try:
        yield
    except SystemError as exc:
        if isinstance(exc.__cause__, KeyboardInterrupt):
            raise exc.__cause__ from None
        raise


@functools.cache
def announce_compilation() -> None:
    """One line on stderr, once per process, when the cache holds no compiled loop kernel for
    this Python and this checkout yet (nothing when the JIT is disabled): where it will be
    kept, and why not where ``NUMBA_CACHE_DIR`` says if it could not be."""
    if numba.config.DISABLE_JIT:
        return
    if not _cached_loop():
        why = f"; {CACHE_FALLBACK}" if CACHE_FALLBACK else ""
        print(
            f"compiling the numerical core, once, {COMPILE_TIME} (cache: {CACHE_DIR}{why})",
            file=sys.stderr,
            flush=True,
        )


@interruptible()
def run_packed(packed: Packed) -> tuple[np.ndarray, np.ndarray, int, np.ndarray]:
    """Fly ``packed`` (``design.pack``): (log rows in SI and radians, event rows, status code,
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
