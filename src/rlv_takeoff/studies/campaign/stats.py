"""The statistics of a campaign table: the success probability with Wilson and Clopper-Pearson
intervals, failure reasons, percentiles and distribution-free (Wilks) tolerance bounds of the
key metrics, rank-correlation sensitivities, Sobol indices (SALib) of a Saltelli sample, the
convergence of the success estimate and the success map of a grid. Pure functions."""

from __future__ import annotations

import warnings
from typing import Any

import numpy as np
import pandas as pd
from scipy import stats

# the metrics a takeoff is judged by, with their labels; one that metrics.json does not hold
# is reported as not measured
KEY_METRICS = (
    ("X_liftoff_m", "lift-off distance [m]"),
    ("V_liftoff_mps", "lift-off speed [m/s]"),
    ("t_H_safe_s", "time to the safe altitude [s]"),
    ("H_rms_error_m", "H rms error [m]"),
    ("max_abs_Y_ground_m", "max |Y| on the ground [m]"),
    ("max_abs_delta_e_deg", "max |elevator| [deg]"),
    ("min_tail_clearance_m", "tail clearance [m]"),
)
PERCENTILES = (1, 5, 50, 95, 99)


def success_flags(table: pd.DataFrame) -> np.ndarray:
    """True where a case is a successful takeoff (no verdict, or no run, is no success)."""
    return table["success"].eq(True).to_numpy(dtype=bool)


def wilson(k: Any, n: Any, confidence: float = 0.95) -> tuple[Any, Any]:
    """Wilson's score interval of k successes in n trials (arrays work too)."""
    k, n = np.asarray(k, float), np.asarray(n, float)
    z = stats.norm.ppf(0.5 + confidence / 2)
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * np.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return centre - half, centre + half


def proportion(k: int, n: int, confidence: float = 0.95) -> dict[str, Any]:
    """k successes in n: the estimate, its Wilson score interval and the exact
    (Clopper-Pearson) interval."""
    if n == 0:
        return {"k": 0, "n": 0, "p": None, "wilson": (None, None), "exact": (None, None)}
    exact = stats.binomtest(k, n).proportion_ci(confidence, method="exact")
    low, high = wilson(k, n, confidence)
    return {
        "k": k,
        "n": n,
        "p": k / n,
        "wilson": (float(low), float(high)),
        "exact": (float(exact.low), float(exact.high)),
    }


def wilks_order(n: int, coverage: float = 0.95, confidence: float = 0.95) -> int:
    """The largest m such that the m-th largest of n samples bounds the ``coverage`` quantile
    from above with ``confidence`` (Wilks: P(at least m of n exceed it) >= confidence); 0 when
    n is too small for any (n < 59 at 95 %/95 %). The same m-th smallest bounds from below."""
    if n < 1:
        return 0
    m = np.arange(1, n + 1)
    at_least = stats.binom.sf(m - 1, n, 1.0 - coverage)  # P(B >= m), decreasing in m
    ok = m[at_least >= confidence]
    return int(ok[-1]) if ok.size else 0


def tolerance_bounds(
    x: np.ndarray, coverage: float = 0.95, confidence: float = 0.95
) -> tuple[float | None, float | None, int]:
    """(lower, upper, m): one-sided distribution-free bounds, each covering ``coverage`` of
    the population with ``confidence``: the m-th smallest and m-th largest sample."""
    x = np.sort(np.asarray(x, float))
    m = wilks_order(x.size, coverage, confidence)
    if m == 0:
        return None, None, 0
    return float(x[m - 1]), float(x[-m]), m


def describe_metric(x: np.ndarray) -> dict[str, Any]:
    """n, mean, std, min, percentiles, max and the 95/95 tolerance bounds of the measured
    values of one metric."""
    x = np.asarray(x, float)
    x = x[np.isfinite(x)]
    if x.size == 0:
        return {"n": 0}
    lower, upper, m = tolerance_bounds(x)
    out = {
        "n": int(x.size),
        "mean": float(x.mean()),
        "std": float(x.std(ddof=1)) if x.size > 1 else None,
        "min": float(x.min()),
        "max": float(x.max()),
        "lower_95_95": lower,
        "upper_95_95": upper,
        "wilks_order": m,
    }
    out.update({f"p{q}": float(np.percentile(x, q)) for q in PERCENTILES})
    return out


def failure_reasons(table: pd.DataFrame) -> pd.Series:
    """How many cases failed for each reason, most frequent first."""
    failed = table.loc[~success_flags(table), "failure_reason"].fillna("no verdict")
    return failed.value_counts()


def numeric_inputs(table: pd.DataFrame, keys: tuple[str, ...]) -> list[str]:
    """The varied keys whose values are numbers (text choices have no rank)."""
    return [
        k
        for k in keys
        if pd.api.types.is_numeric_dtype(table[k]) or pd.api.types.is_bool_dtype(table[k])
    ]


def rank_correlations(table: pd.DataFrame, keys: list[str], outputs: list[str]) -> pd.DataFrame:
    """Spearman's rank correlation of each key (rows) with each output (columns: "success"
    and metrics), over the cases that measured the output; None where either is constant."""
    data = {"success": success_flags(table).astype(float)}
    data.update({m: table[m].to_numpy(float) for m in outputs if m != "success"})
    result = pd.DataFrame(index=keys, columns=list(data), dtype=float)
    for key in keys:
        x = table[key].to_numpy(float)
        for name, y in data.items():
            ok = np.isfinite(x) & np.isfinite(y)
            if ok.sum() > 2 and np.ptp(x[ok]) > 0 and np.ptp(y[ok]) > 0:
                result.loc[key, name] = stats.spearmanr(x[ok], y[ok]).statistic
    return result


def sobol_indices(
    table: pd.DataFrame, keys: list[str], outputs: list[str], seed: int
) -> dict[str, pd.DataFrame]:
    """First-order and total Sobol indices (SALib) of each output that every case measured and
    that varies, from a Saltelli sample in case order."""
    from SALib.analyze import sobol as salib_sobol

    problem = {"num_vars": len(keys), "names": keys, "bounds": [[0.0, 1.0]] * len(keys)}
    data = {"success": success_flags(table).astype(float)}
    data.update({m: table[m].to_numpy(float) for m in outputs if m != "success"})
    out = {}
    for name, y in data.items():
        if not np.all(np.isfinite(y)) or np.ptp(y) == 0:
            continue
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            s = salib_sobol.analyze(problem, y, calc_second_order=False, seed=seed % 2**32)
        out[name] = pd.DataFrame(
            {"S1": s["S1"], "S1_conf": s["S1_conf"], "ST": s["ST"], "ST_conf": s["ST_conf"]},
            index=keys,
        )
    return out


def convergence(success: np.ndarray, points: int = 200) -> pd.DataFrame:
    """The success estimate after the first n cases, with its Wilson 95 % interval, at about
    ``points`` values of n spaced logarithmically."""
    n_all = np.unique(np.geomspace(1, max(1, success.size), points).astype(int))
    k_all = np.cumsum(success)[n_all - 1] if success.size else np.zeros(0, int)
    low, high = wilson(k_all, n_all)
    return pd.DataFrame({"n": n_all, "p": k_all / n_all, "low": low, "high": high})


def success_map(table: pd.DataFrame, grid_keys: list[str]) -> pd.DataFrame:
    """The success fraction and the number of cases at each grid point."""
    flags = pd.Series(success_flags(table), index=table.index, name="success")
    grouped = flags.groupby([table[k] for k in grid_keys])
    return pd.DataFrame({"success": grouped.mean(), "cases": grouped.size()}).reset_index()
