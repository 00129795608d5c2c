"""The numba decorator used by every core kernel, and where its compiled code is cached.

``cache=True`` keeps compiled kernels on disk between processes. Numba invalidates a cached
kernel only when its own file changes, not when a kernel it calls (and inlines) from another
file does; so the cache lives in a folder named by a hash of the whole core's source, and any
edit to the core starts a fresh one. ``NUMBA_CACHE_DIR`` still chooses the parent folder; if
nothing can be written there, the default one is used (``CACHE_FALLBACK`` says so) rather than
numba's own fallback, the source's ``__pycache__``, where a kernel would not be compiled again
after an edit of another file of the core. With ``NUMBA_DISABLE_JIT=1`` numba hands back the
plain Python functions, so the core can be debugged and covered.
"""

import hashlib
import os
import tempfile
from pathlib import Path

import numba


def core_digest() -> str:
    """A hash of the whole core's source (every file below ``core/``, this one included, by its
    path there): it names the cache folder, and a campaign's manifest records it."""
    core = Path(__file__).parent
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
    """(the cache folder of this core and numba, under ``NUMBA_CACHE_DIR`` if that is set and
    writable, else under ~/.cache/rlv_takeoff or $XDG_CACHE_HOME/rlv_takeoff; why not under
    ``NUMBA_CACHE_DIR``, or None)."""
    name = f"numba-{numba.__version__}-{core_digest()}"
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


numba.config.CACHE_DIR, CACHE_FALLBACK = _core_cache_dir()
njit = numba.njit(cache=True, nogil=True, error_model="numpy")
# inlined into its callers by numba itself (its IR), where LLVM declines to and the call, with
# its array's reference counts, costs measurably: the aerodynamics, once per derivative
njit_inline = numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
# for the QP's dot products and triangular solves only: they may be summed in any order, so
# they vectorise; the QP's optimum is to 1e-9 (its tests), not to the bit
njit_reassoc = numba.njit(
    cache=True, nogil=True, error_model="numpy", fastmath={"reassoc", "contract"}
)
