"""The boundary to the compiled loop: compile it once for the user-law signature, allocate a
run's state and recorder, make the call, trim the arrays; say so when the loop is about to be
compiled (a first run after a change of the core); a user law's exception is the run's end,
and a Ctrl-C during a compiled call is a KeyboardInterrupt again."""

from __future__ import annotations

import contextlib
import functools
import os
import shutil
import subprocess
import sys
import warnings
from collections.abc import Iterator
from pathlib import Path
from typing import Any, Protocol

import numba
import numpy as np
from numba import types
from numba.core.errors import NumbaExperimentalFeatureWarning

from rlv_takeoff.core import layout as lay
from rlv_takeoff.core._jit import CACHE_DIR, CACHE_FALLBACK
from rlv_takeoff.core.gnc.control import CONTROLLER, controller
from rlv_takeoff.core.gnc.laws import LATERAL, LATERAL_LAWS, PITCH, PITCH_LAWS, no_lateral, no_pitch
from rlv_takeoff.core.gnc.user import LAW, no_law
from rlv_takeoff.core.layout.user import N_RUN, Run, Seg
from rlv_takeoff.core.sim.loop import advance, advance_many, segments, start

# how long the first result takes with an empty cache (`make bench`, benchmarks/results.json:
# first_compilation_s, on the project's 2-core machine, a test holds them equal), and a law a
# run flies for the first time
COMPILE_TIME = "about 110 s on 2 cores"
LAW_COMPILE_TIME = "a few seconds"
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


def _cached(kernel: numba.core.dispatcher.Dispatcher) -> bool:
    """Whether this checkout's cache folder holds ``kernel`` compiled for this Python (numba
    names its index file after the module and the function)."""
    tag = f"py{sys.version_info.major}{sys.version_info.minor}.nbi"
    module = kernel.py_func.__module__.rpartition(".")[2]
    return any(Path(CACHE_DIR).rglob(f"{module}.{kernel.py_func.__qualname__}-*.{tag}"))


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
    if not _cached(advance):
        why = f"; {CACHE_FALLBACK}" if CACHE_FALLBACK else ""
        print(
            f"compiling the numerical core, once, {COMPILE_TIME} (cache: {CACHE_DIR}{why})",
            file=sys.stderr,
            flush=True,
        )


_F, _I = types.float64, types.int64
_V, _VI, _M, _MI, _B = _F[::1], _I[::1], _F[:, ::1], _I[:, ::1], _F[:, :, ::1]
# the one signature each entry is compiled for: any user law of ``LAW``'s signature is then an
# argument, not a new specialisation of the loop
with warnings.catch_warnings():  # numba calls first-class function types "experimental"
    warnings.simplefilter("ignore", NumbaExperimentalFeatureWarning)
    _P, _L = types.FunctionType(PITCH), types.FunctionType(LATERAL)
    _C = types.FunctionType(CONTROLLER)
_SIGNATURES = (
    (start, _I(_V, _VI, _V, _V, _V, _VI, _M, _M, LAW, LAW, _P, _L, _C, _V)),
    (advance, _I(_V, _VI, _V, _V, _M, _M, LAW, LAW, _P, _L, _C, _V, _I)),
)
_BATCH_SIGNATURE = _VI(_M, _MI, _M, _M, _B, _B, LAW, LAW, _P, _L, _C, _M, _I)
NO_COMMANDS = np.full(lay.N_U, np.nan)  # every command the laws' own
NO_LAWS = (no_law, no_law)


def _compiled(kernel: numba.core.dispatcher.Dispatcher, signature: types.Type) -> None:
    """``kernel`` compiled (or loaded from the cache) for ``signature`` alone, and no other:
    a user law is then converted to the signature's function type, never compiled in."""
    if numba.config.DISABLE_JIT or kernel.signatures:
        return
    with warnings.catch_warnings():  # the first-class function type is "experimental"
        warnings.simplefilter("ignore", NumbaExperimentalFeatureWarning)
        kernel.compile(signature.args)
    kernel.disable_compile()


def compile_controller() -> None:
    """``gnc.control.controller`` compiled (or loaded from the cache) for its signature: an
    argument of the loop, not a part of it, so another process may compile it meanwhile."""
    _compiled(controller, CONTROLLER)


def _compiling_beside() -> subprocess.Popen[bytes] | None:
    """A process that compiles the controller into the cache while this one compiles the loop
    (the two are independent, and a first compilation is most of a first run), if there is
    more than one core and the cache lacks it; None otherwise."""
    if numba.config.DISABLE_JIT or controller.signatures or _cached(controller):
        return None
    if (os.cpu_count() or 1) < 2:
        return None
    package = str(Path(__file__).resolve().parents[2])  # the rlv_takeoff this process runs
    path = os.pathsep.join(p for p in (package, os.environ.get("PYTHONPATH")) if p)
    code = "from rlv_takeoff.core.entry import compile_controller; compile_controller()"
    try:
        return subprocess.Popen(
            [sys.executable, "-c", code],
            env=dict(os.environ, PYTHONPATH=path),
            stdin=subprocess.DEVNULL,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
    except OSError:  # no process to spare: this one compiles both
        return None


def kernels() -> tuple[numba.core.dispatcher.Dispatcher, numba.core.dispatcher.Dispatcher]:
    """(``loop.start``, ``loop.advance``), compiled for the signature of their function
    arguments; the controller too (``compile_controller``), in another process at the same
    time when both must be compiled."""
    announce_compilation()
    compiled = numba.config.DISABLE_JIT or all(k.signatures for k, _ in _SIGNATURES)
    beside = None if compiled else _compiling_beside()
    try:
        for kernel, signature in _SIGNATURES:
            _compiled(kernel, signature)
        if beside is not None:
            beside.wait()
    finally:
        if beside is not None and beside.poll() is None:  # interrupted: it stops too
            beside.kill()
            beside.wait()
    compile_controller()  # from the cache the other process filled, or here if it failed
    return start, advance


def batch_kernel() -> numba.core.dispatcher.Dispatcher:
    """``loop.advance_many``, compiled for the user-law signature (on first use: the vector
    environments alone need it)."""
    kernels()
    _compiled(advance_many, _BATCH_SIGNATURE)
    return advance_many


def builtin_laws(p: np.ndarray) -> tuple[Any, Any]:
    """The built-in (pitch, lateral) law of the codes of ``p`` (``gnc.laws``: ``no_pitch``,
    ``no_lateral`` for a code with none), each compiled on its first use: a run compiles the
    laws of its codes, whichever of them its mode calls (``gnc.control.controller`` alone
    decides that)."""
    pitch = PITCH_LAWS.get(int(p[lay.Par.pitch_ctrl]), no_pitch)
    lateral = LATERAL_LAWS.get(int(p[lay.Par.lat_ctrl]), no_lateral)
    for law, signature in ((pitch, PITCH), (lateral, LATERAL)):
        if not numba.config.DISABLE_JIT and not law.signatures and not _cached(law):
            message = f"compiling {law.__name__}, once, {LAW_COMPILE_TIME}"
            print(message, file=sys.stderr, flush=True)
        _compiled(law, signature)
    return pitch, lateral


def flown(p: np.ndarray, laws: tuple[object, object] = NO_LAWS) -> tuple[Any, ...]:
    """The functions a run of ``p`` passes to ``start`` and ``advance``: the user ``laws``
    (pitch, lateral), the built-in laws of its codes (``builtin_laws``) and the controller."""
    compile_controller()
    return (*laws, *builtin_laws(p), controller)


@functools.lru_cache(maxsize=32)
def _bound(kernel: Any, *laws: Any) -> Any:
    """``kernel`` (``advance`` or ``advance_many``) with the functions of ``flown`` bound in,
    compiled on its first call: a function passed at each call costs numba ~30-80 us to type,
    where the arrays alone cost ~1 us (``stepper``)."""
    pitch, lateral, builtin_pitch, builtin_lateral, control = laws

    @numba.njit(nogil=True)
    def bound(m, k, p, tab, log, events, commands, stop):
        # fmt: off
        return kernel(
            m, k, p, tab, log, events, pitch, lateral, builtin_pitch, builtin_lateral, control,
            commands, stop,
        )
        # fmt: on

    return bound


def stepper(p: np.ndarray, laws: tuple[object, object] = NO_LAWS) -> Any:
    """``loop.advance`` with the user ``laws`` and the built-in laws of ``p`` bound in, for a
    run flown a tick a call: (m, k, p, tab, log, events, commands, i_stop) -> status. Its
    first call compiles the binding (about 3 s; once per process and set of laws)."""
    return _bound(kernels()[1], *flown(p, laws))


def batch_stepper(p: np.ndarray, laws: tuple[object, object] = NO_LAWS) -> Any:
    """``loop.advance_many`` with the user ``laws`` and the built-in laws of ``p`` (one run's
    parameters: the runs of a batch fly the same laws) bound in (``stepper``): (m, k, p, tab,
    log, events, commands, n_ticks) -> statuses."""
    return _bound(batch_kernel(), *flown(p, laws))


def state_size(p: np.ndarray) -> tuple[int, int]:
    """(floats, integers) of the state of a run with parameters ``p`` (``loop.segments``)."""
    return int(segments(p)[-1]), N_RUN + lay.N_D


def log_rows(p: np.ndarray, room: int) -> int:
    """Rows of a recorder of a run of ``p`` with room for ``room`` events: a row per logged
    step, the first and the last, and each event's row (up to four events a row)."""
    n_steps = int(p[lay.Par.t_end] / p[lay.Par.dt] + 0.5)
    every = int(p[lay.Par.log_every])
    return (n_steps // every if every > 0 else 0) + 2 + 4 * room


class UserLawError(Exception):
    """A user law raised ``cause``: the run ends there (``layout.Status.user_law_error``),
    with what it had flown (``log``, ``events``, ``stats``)."""

    def __init__(
        self, cause: BaseException, log: np.ndarray, events: np.ndarray, stats: np.ndarray
    ) -> None:
        super().__init__(f"{type(cause).__name__}: {cause}")
        self.cause, self.log, self.events, self.stats = cause, log, events, stats


@interruptible()
def run_packed(
    packed: Packed, laws: tuple[object, object] = NO_LAWS, user_columns: int = 0
) -> tuple[np.ndarray, np.ndarray, int, np.ndarray]:
    """Fly ``packed`` (``design.pack``) with the user ``laws`` (pitch, lateral: ``gnc.user``
    signature): (log rows in SI and radians, the ``user_columns`` of the user laws after the
    core's, event rows, status code, a ``layout.Status``, the running statistics of every row,
    ``layout.Stat``). The recorder holds a row per logged step plus room for the events; a run
    that fills it is flown again with twice the room, up to ``EVENTS_MAX`` events (the same
    run: it is deterministic). A user law's exception raises ``UserLawError``."""
    run_start, run_advance = kernels()
    p, tab = packed.p, packed.tab
    functions = flown(p, laws)
    n_steps = int(p[lay.Par.t_end] / p[lay.Par.dt] + 0.5)
    o = segments(p)
    stats = slice(o[Seg.stats], o[Seg.stats + 1])
    room = EVENTS_FIRST
    while True:
        m, k = np.empty(o[-1]), np.empty(N_RUN + lay.N_D, np.int64)
        log = np.empty((log_rows(p, room), lay.N_L + user_columns))
        events = np.empty((room, lay.N_EV_COL))
        try:
            status = run_start(
                packed.x0, packed.d0, p, tab, m, k, log, events, *functions, NO_COMMANDS
            )
            if status == lay.Status.RUNNING:
                status = run_advance(m, k, p, tab, log, events, *functions, NO_COMMANDS, n_steps)
        except (KeyboardInterrupt, SystemError):
            raise
        except Exception as exc:  # a user law's: nothing else of the core raises
            if laws is NO_LAWS:
                raise
            n_log, n_ev = k[Run.n_log], k[Run.n_ev]
            raise UserLawError(exc, log[:n_log], events[:n_ev], m[stats].copy()) from exc
        if status != lay.Status.log_full or room >= EVENTS_MAX:
            return log[: k[Run.n_log]], events[: k[Run.n_ev]], int(status), m[stats].copy()
        room *= 2
