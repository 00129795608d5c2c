"""The table lookups (``gnc.tables``): ``table_at`` is ``np.interp`` to the bit, its edge cases
included (ends, breakpoints hit exactly, repeated breakpoints, NaN and infinite values)."""

import numpy as np

from rlv_takeoff.core.gnc.tables import table_at


def _same(a: float, b: float) -> bool:
    return np.float64(a).tobytes() == np.float64(b).tobytes()


def test_table_at_is_np_interp_to_the_bit():
    rng = np.random.default_rng(7)
    for n in (2, 3, 4, 5, 9, 40):
        for _ in range(40):
            xp = np.sort(rng.choice(np.round(rng.uniform(-5, 5, 3 * n), 1), n))  # repeats
            rows = rng.normal(size=(2, n)) * 10.0 ** rng.integers(-3, 4)
            if rng.uniform() < 0.3:
                rows[1, rng.integers(n)] = rng.choice([np.inf, -np.inf, np.nan])
            tab = np.concatenate(([0.0] * 3, xp, rows.ravel()))  # at an offset, as packed
            queries = np.concatenate(
                (xp, rng.uniform(-6, 6, 30), [np.nan, -np.inf, np.inf, xp[0], xp[-1]])
            )
            for row in (1, 2):
                for s in queries:
                    want = np.interp(s, xp, rows[row - 1])
                    got = table_at(tab, 3.0, float(n), row, s)
                    assert _same(got, want), (xp, rows[row - 1], s, got, want)


def test_table_at_holds_the_ends_and_is_linear_between():
    tab = np.array([0.0, 10.0, 20.0, 1.0, 3.0, 2.0])
    assert table_at(tab, 0, 3, 1, -5.0) == 1.0 and table_at(tab, 0, 3, 1, 25.0) == 2.0
    assert table_at(tab, 0, 3, 1, 5.0) == 2.0 and table_at(tab, 0, 3, 1, 15.0) == 2.5
