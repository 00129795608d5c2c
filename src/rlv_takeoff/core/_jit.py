"""The numba decorators of every core kernel, and where their compiled code is cached.

``cache=True`` keeps compiled kernels on disk between processes. Numba invalidates a cached
kernel only when its own file changes, not when a kernel it calls (and inlines) from another
file does; so the cache lives in a folder named by a hash of the whole core's source, and any
edit to the core starts a fresh one; one folder per checkout, so that ``make clean`` removes
this checkout's compiled code alone. ``NUMBA_CACHE_DIR`` still chooses the parent folder; if
nothing can be written there, the default one is used (``CACHE_FALLBACK`` says so) rather than
numba's own fallback, the source's ``__pycache__``, where a kernel would not be compiled again
after an edit of another file of the core. The folder is numba's ``CACHE_DIR`` only while a
core kernel is decorated (numba fixes a kernel's cache folder then): other libraries' numba
caches stay where the process put them. With ``NUMBA_DISABLE_JIT=1`` numba hands back the
plain Python functions, so the core can be debugged and covered.
"""

import contextlib
import hashlib
import os
import tempfile
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import numba
from numba import types
from numba.extending import intrinsic
from numba.np.arrayobj import make_array

CORE = Path(__file__).parent


def core_digest(core: Path = CORE) -> str:
    """A hash of the whole core's source (every file below ``core``, this one included, by its
    path there): it names the cache folder, and a campaign's manifest records it."""
    digest = hashlib.sha256()
    for path in sorted(core.rglob("*.py")):
        digest.update(path.relative_to(core).as_posix().encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()[:16]


def _writable(folder: str) -> bool:
    """Whether numba can cache in ``folder``, made if need be: numba's own test, a file made."""
    try:
        os.makedirs(folder, exist_ok=True)
        tempfile.TemporaryFile(dir=folder).close()
    except OSError:
        return False
    return True


def _core_cache_dir() -> tuple[str, str | None]:
    """(the cache folder of this checkout's core and numba: CHECKOUT/numba-VERSION-DIGEST under
    ``NUMBA_CACHE_DIR`` if that is set and writable, else under ~/.cache/rlv_takeoff or
    $XDG_CACHE_HOME/rlv_takeoff; why not under ``NUMBA_CACHE_DIR``, or None). CHECKOUT names
    the checkout by a hash of its path."""
    checkout = "checkout-" + hashlib.sha256(str(CORE.resolve()).encode()).hexdigest()[:12]
    name = os.path.join(checkout, f"numba-{numba.__version__}-{core_digest()}")
    default = os.path.join(
        os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache"),
        "rlv_takeoff",
        name,
    )
    chosen = os.environ.get("NUMBA_CACHE_DIR")
    if not chosen:
        return default, None
    if _writable(os.path.join(chosen, name)):
        return os.path.join(chosen, name), None
    return default, f"NUMBA_CACHE_DIR {chosen} is not writable"


CACHE_DIR, CACHE_FALLBACK = _core_cache_dir()


@contextlib.contextmanager
def _caching_here() -> Iterator[None]:
    """numba's ``CACHE_DIR`` is this core's folder while a kernel is decorated, and is given
    back after."""
    before = numba.config.CACHE_DIR
    numba.config.CACHE_DIR = CACHE_DIR
    try:
        yield
    finally:
        numba.config.CACHE_DIR = before


def _compiler(*signature: Any, **options: Any) -> Callable[[Callable[..., Any]], Any]:
    """A decorator: numba.njit with the core's options, cached in ``CACHE_DIR`` (compiled at
    once for ``signature`` alone if one is given)."""
    decorate = numba.njit(*signature, cache=True, nogil=True, error_model="numpy", **options)

    def compiled(function: Callable[..., Any]) -> Any:
        with _caching_here():
            return decorate(function)

    return compiled


njit = _compiler()
# inlined into its callers by numba itself (its IR), where LLVM declines to and the call, with
# its array's reference counts, costs measurably: the aerodynamics, once per derivative
njit_inline = _compiler(inline="always")
# for the QP's dot products and triangular solves only: they may be summed in any order, so
# they vectorise; the QP's optimum is to 1e-9 (its tests), not to the bit
njit_reassoc = _compiler(fastmath={"reassoc", "contract"})


def njit_signature(signature: Any) -> Callable[[Callable[..., Any]], Any]:
    """The core's njit compiled at once for ``signature`` alone (a user law's, ``gnc.user``)."""
    return _compiler(signature)


def _as_given(array: Any) -> Any:
    """``borrowed`` in plain Python (``NUMBA_DISABLE_JIT``): the array itself."""
    return array


@intrinsic
def _borrowed(typingctx: Any, array: Any) -> Any:
    """A view of ``array``'s data that holds no reference to it: numba counts no references to
    it (nothing to count), so a compiled call it is handed to costs no atomic operations. Only
    for arrays that outlive the view: an argument, a view of one, or a local kept alive past
    the view's last use."""
    if not isinstance(array, types.Array):
        return None

    def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
        given = make_array(array)(context, builder, value=args[0])
        view = make_array(array)(context, builder)
        context.populate_array(
            view,
            data=given.data,
            shape=given.shape,
            strides=given.strides,
            itemsize=given.itemsize,
            meminfo=None,
            parent=None,
        )
        return view._getvalue()

    return array(array), codegen


borrowed = _as_given if numba.config.DISABLE_JIT else _borrowed
