"""Numerical core: pure numba kernels on flat float64 arrays (indices in ``layout``)."""
