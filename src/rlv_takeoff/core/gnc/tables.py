"""Lookups in the tables packed in ``tab``, linear between entries and held beyond the ends: a
table of breakpoints with rows of values (the open-loop schedules, the TLC bandwidth schedules,
the baseline gain tables), and a series on a uniform grid (the nominal trajectory, the MPC
preview)."""

import numpy as np

from rlv_takeoff.core._jit import njit


@njit
def table_at(tab, off, n, row, s):
    """Row ``row`` (1, 2, ...) of the table at tab[off:] (n breakpoints, then a row of n values
    per row) at ``s``."""
    o, k = int(off), int(n)
    return np.interp(s, tab[o : o + k], tab[o + row * k : o + (row + 1) * k])


@njit
def grid_sample(s, dt, n):
    """(i, f): ``s`` lies the fraction f from sample i to sample i + 1 of a grid of n samples
    every dt from 0, clamped to its ends."""
    k = int(n)
    scaled = min(max(s / dt, 0.0), k - 1.0)
    i = min(int(scaled), k - 2)
    return i, scaled - i


@njit
def grid_at(tab, off, n, dt, s):
    """Value at ``s`` of the series tab[off:off+n] sampled every dt from 0."""
    i, f = grid_sample(s, dt, n)
    base = int(off) + i
    return tab[base] + f * (tab[base + 1] - tab[base])
