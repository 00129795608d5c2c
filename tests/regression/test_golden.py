"""Behaviour unchanged: every built-in scenario's measured metrics equal the golden file made from
the release before the shell was reworked (tests/data/golden_metrics.json), to 1e-9 relative or
1e-8 absolute in the metric's unit. The absolute floor is for small residuals (H_rms_error_m,
Y_final_m): on another CPU the same code can differ in the last bits (the vector code paths of
numpy and of the maths library follow the instruction set), and a takeoff carries that to about
1e-9 m there (at most 1.3e-9 m measured on an AMD EPYC with AVX2 against the file); a change of
behaviour moves them by far more. Four values of the NESC case were 0.0 for quantities it never
had (the on-ground offset, the sideslip of a brick with no airflow, and the point where it
crossed the 35 ft screen: it never lifted off a runway); they are null now. The lift-off of
lift-10 and of turbulence-moderate, which touch the runway again after their first lift-off, is
their last one since issue 20 (item 3): those five values were made again then. The knot is
exactly 1852/3600 m/s since issue 21 (FAR 25.109(c)'s wet braking polynomial had it rounded to
0.514444, 9e-7 low): seven values of wet-runway-rto moved by at most 1.1e-6 relative (its stop
by 1.2 mm) and were made again. Regenerate the file only for a change of the physics or the
control laws, or of what a metric means, and say so."""

import json
import math
from pathlib import Path

import pytest

from rlv_takeoff import simulate
from rlv_takeoff.config import builtin_names

GOLDEN = json.loads((Path(__file__).parents[1] / "data" / "golden_metrics.json").read_text())


def test_the_golden_file_covers_every_builtin():
    assert sorted(GOLDEN) == builtin_names()


@pytest.mark.parametrize("name", sorted(GOLDEN))
def test_metrics_equal_the_golden_file(name):
    metrics = simulate(name).metrics
    for key, want in GOLDEN[name].items():
        assert key in metrics, f"{name}: no metric {key}"
        assert same(metrics[key], want), f"{name}: {key} = {metrics[key]!r}, golden {want!r}"


def same(got: object, want: object) -> bool:
    """A float to 1e-9 relative or 1e-8 absolute; anything else (a boolean, a count, a status
    or an outcome, a reason, null) exactly, of the same JSON type."""
    if isinstance(want, float):
        return isinstance(got, float) and math.isclose(got, want, rel_tol=1e-9, abs_tol=1e-8)
    return type(got) is type(want) and got == want


@pytest.mark.parametrize(
    ("got", "want"),
    [(True, False), (1, True), ("tail strike", "runway overrun"), (None, 0.0), (2, 3), (0, 0.0)],
)
def test_a_changed_boolean_count_or_string_fails(got, want):
    assert not same(got, want)
