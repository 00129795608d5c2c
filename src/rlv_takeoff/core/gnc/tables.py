"""Lookups in the tables packed in ``tab``, linear between entries and held beyond the ends: a
table of breakpoints with rows of values (the open-loop schedules, the TLC bandwidth schedules,
the baseline gain tables), and a series on a uniform grid (the nominal trajectory, the MPC
preview)."""

import math

from rlv_takeoff.core._jit import njit


@njit
def table_at(tab, off, n, row, s):
    """Row ``row`` (1, 2, ...) of the table at tab[off:] (n breakpoints, then a row of n values
    per row) at ``s``: ``np.interp``'s arithmetic to the bit (its edge cases included), on the
    scalar and the table in place, with none of the arrays it would allocate every call."""
    o, k = int(off), int(n)
    v = o + row * k
    if math.isnan(s):
        return s
    if s < tab[o]:
        return tab[v]
    if s > tab[o + k - 1]:
        return tab[v + k - 1]
    lo, hi = 0, k - 1  # the last breakpoint j with x_j <= s, by bisection
    while lo < hi:
        mid = (lo + hi + 1) // 2
        if tab[o + mid] <= s:
            lo = mid
        else:
            hi = mid - 1
    j = lo
    if j == k - 1 or tab[o + j] == s:
        return tab[v + j]
    slope = (tab[v + j + 1] - tab[v + j]) / (tab[o + j + 1] - tab[o + j])
    r = slope * (s - tab[o + j]) + tab[v + j]
    if math.isnan(r):  # as numpy: try from the other end, then a flat segment's value
        r = slope * (s - tab[o + j + 1]) + tab[v + j + 1]
        if math.isnan(r) and tab[v + j] == tab[v + j + 1]:
            r = tab[v + j]
    return r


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
