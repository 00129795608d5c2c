"""The inputs of case i, a pure function of (seed, i, key) and the spec: the same for any
number of workers, any chunking and any resume order.

Each dispersed key gets a uniform u_k(i) in (0, 1): ``random`` draws it from a generator
seeded by ``SeedSequence(seed, spawn_key=(hash(key), i))``, so adding a key leaves the others'
draws alone; ``lhs`` stratifies each key on its own over all N cases (a permutation seeded by
(seed, key), jittered as ``random``); ``sobol`` takes dimension j of a Sobol sequence for the
j-th key of [dispersions], each dimension scrambled (linear matrix scramble and digital shift)
by (seed, key), so appending a key leaves the others alone; ``saltelli`` is SALib's sample for
Sobol indices. A Gaussian copula correlates the keys of each [[correlations]] group through
their normal scores; u is then mapped by the inverse CDF, truncated to [F(min), F(max)]."""

from __future__ import annotations

import hashlib
import warnings
from functools import lru_cache
from typing import Any

import numpy as np
from scipy import special
from scipy.stats import qmc

from rlv_takeoff.studies.campaign.spec import SEED_RANGE, Campaign, CampaignSpec, Choice, Seed

_U_OPEN = 2.0**-53  # u stays inside (0, 1): the inverse CDF of 0 or 1 may be infinite
_SOBOL_BITS = 30


def stable_hash(key: str) -> int:
    """A hash of ``key`` that is the same in every process and Python version."""
    return int.from_bytes(hashlib.sha256(key.encode()).digest()[:8], "little")


def case_inputs(campaign: Campaign, cases: np.ndarray) -> dict[str, np.ndarray]:
    """The value of every varied key (grid keys, then dispersed keys) for ``cases``."""
    spec = campaign.spec
    cases = np.asarray(cases, dtype=np.int64)
    out = _grid_values(spec, cases // campaign.runs_per_point)
    u = {key: uniforms(spec, key, cases, campaign.n_cases) for key in spec.dispersions}
    for group in spec.correlations:
        z = [special.ndtri(u[key]) for key in group.keys]
        L = group.cholesky()
        for r, key in enumerate(group.keys):  # elementwise, in a fixed order: no BLAS blocking
            acc = L[r, 0] * z[0]
            for c in range(1, r + 1):
                acc = acc + L[r, c] * z[c]
            u[key] = special.ndtr(acc)
    for key, dist in spec.dispersions.items():
        out[key] = transform(dist, u[key])
    return out


def uniforms(spec: CampaignSpec, key: str, cases: np.ndarray, n_cases: int) -> np.ndarray:
    """u_k(i) in (0, 1) of one dispersed key for ``cases`` (of ``n_cases`` in all)."""
    h = stable_hash(key)
    if spec.sampling == "random":
        u = np.array([_draw(spec.seed, h, int(i)) for i in cases])
    elif spec.sampling == "lhs":
        strata = _permutation(spec.seed, h, n_cases)[cases]
        u = (strata + np.array([_draw(spec.seed, h, int(i)) for i in cases])) / n_cases
    elif spec.sampling == "sobol":
        u = _sobol_column(spec.seed, h, list(spec.dispersions).index(key), n_cases)[cases]
    else:
        keys = tuple(spec.dispersions)
        u = _saltelli(spec.seed, len(keys), n_cases)[cases, keys.index(key)]
    return np.clip(u, _U_OPEN, 1.0 - _U_OPEN)


def transform(dist: Any, u: np.ndarray) -> np.ndarray:
    """Uniforms to values: the discrete inverse CDF of a choice, floor(u 2^31) for a seed,
    else F^-1 of u laid into the truncation [F(min), F(max)] (never a clip)."""
    if isinstance(dist, Choice):
        index = np.searchsorted(np.cumsum(dist.probabilities()), u, side="right")
        return np.array(dist.values)[np.minimum(index, len(dist.values) - 1)]
    if isinstance(dist, Seed):  # an int64 column, hence Python ints in the case's inputs
        return np.floor(u * SEED_RANGE).astype(np.int64)
    lo, hi = dist.cdf_bounds()
    return dist.distribution().ppf(lo + u * (hi - lo))


def _grid_values(spec: CampaignSpec, points: np.ndarray) -> dict[str, np.ndarray]:
    """Grid point p as one value per grid key, full factorial, the last key fastest."""
    out = {}
    stride = 1
    for key, values in reversed(spec.grid.items()):
        out[key] = np.array(values)[(points // stride) % len(values)]
        stride *= len(values)
    return {key: out[key] for key in spec.grid}


def _draw(seed: int, h: int, i: int) -> float:
    return float(np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(h, i))).random())


@lru_cache(maxsize=64)
def _permutation(seed: int, h: int, n: int) -> np.ndarray:
    return np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(h,))).permutation(n)


@lru_cache(maxsize=64)
def _sobol_column(seed: int, h: int, dim: int, n: int) -> np.ndarray:
    """Dimension ``dim`` of the first ``n`` Sobol points, scrambled by (seed, key): a random
    lower-triangular binary matrix with a unit diagonal on the digits, then a digital shift."""
    m = max(1, int(np.ceil(np.log2(n))))
    points = qmc.Sobol(dim + 1, scramble=False, bits=_SOBOL_BITS).random_base2(m)[:n, dim]
    x = (points * 2**_SOBOL_BITS).astype(np.int64)
    rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(h, 2**64 - 1)))
    ltm = np.tril(rng.integers(0, 2, (_SOBOL_BITS, _SOBOL_BITS)), -1) + np.eye(
        _SOBOL_BITS, dtype=np.int64
    )
    digits = [(x >> (_SOBOL_BITS - 1 - c)) & 1 for c in range(_SOBOL_BITS)]  # most significant
    y = np.zeros_like(x)
    for r in range(_SOBOL_BITS):
        bit = np.zeros_like(x)
        for c in np.flatnonzero(ltm[r]):
            bit ^= digits[c]
        y |= bit << (_SOBOL_BITS - 1 - r)
    y ^= int(rng.integers(0, 2**_SOBOL_BITS))
    return (y + 0.5) / 2**_SOBOL_BITS


@lru_cache(maxsize=8)
def _saltelli(seed: int, d: int, n_cases: int) -> np.ndarray:
    """SALib's Saltelli sample on the unit cube, N (D + 2) rows for first and total indices."""
    from SALib.sample import sobol as salib_sobol

    problem = {"num_vars": d, "names": [f"x{j}" for j in range(d)], "bounds": [[0.0, 1.0]] * d}
    with warnings.catch_warnings():  # SALib asks for N a power of two; docs/campaigns.md too
        warnings.simplefilter("ignore")
        return salib_sobol.sample(
            problem, n_cases // (d + 2), calc_second_order=False, scramble=True, seed=seed % 2**32
        )
