"""The numba decorator used by every core kernel.

``cache=True`` keeps compiled kernels on disk between processes; with ``NUMBA_DISABLE_JIT=1``
numba hands back the plain Python functions, so the core can be debugged and covered.
"""

import numba

njit = numba.njit(cache=True, nogil=True, error_model="numpy")
