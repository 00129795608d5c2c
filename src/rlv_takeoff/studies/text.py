"""How a value reads in a table cell or a sentence: the one formatter of the studies' summaries
and of every report (views/html.py escapes it for HTML)."""

from __future__ import annotations

import math
from numbers import Integral, Real

import numpy as np

NOISE = 1e-9  # below this a float is the rounding noise of a symmetric run: written 0


def format_value(value: object) -> str:
    """A value as text: "–" when not measured (None, NaN), yes/NO for a flag (a failure
    stands out), a float to 3 significant digits (one decimal from 100 up), else as is."""
    if value is None:
        return "–"
    if isinstance(value, bool | np.bool_):
        return "yes" if value else "NO"
    if isinstance(value, Integral):
        return str(value)
    if isinstance(value, Real):
        x = float(value)
        if not math.isfinite(x):
            return "–"
        if abs(x) < NOISE:
            return "0"
        return f"{x:.3g}" if abs(x) < 100 else f"{x:.1f}"
    return str(value)
