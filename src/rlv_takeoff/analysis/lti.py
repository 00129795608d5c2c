"""The laws as LTI systems at a point of a run (docs/analysis.md), found by name: the LTI form
of every law of the controller registry (``design.controllers``; the lateral ones named
``lateral-<name>``), and laws a user registers for analysis alone (``register``).
"""

from __future__ import annotations

import difflib
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from rlv_takeoff.analysis.linear import as_result, with_point
from rlv_takeoff.config import Scenario
from rlv_takeoff.design.controllers import REGISTRY
from rlv_takeoff.design.linearize import operating_points
from rlv_takeoff.design.point import Linearized, RunPoint
from rlv_takeoff.simulation.flight import Result


@dataclass(frozen=True)
class Law:
    """A law by its analysis name: the plane it closes, and its LTI system at a point."""

    name: str
    plane: str
    at: Callable[[RunPoint], Any]
    doc: str


def _doc(function: Callable[..., Any]) -> str:
    return (function.__doc__ or "").strip().split("\n")[0]


# the registry's laws with an LTI form, then any registered here
LAWS: dict[str, Law] = {
    c.analysis_name: Law(c.analysis_name, c.plane, c.lti, _doc(c.lti))
    for c in REGISTRY
    if c.lti is not None
}


def register(name: str, plane: str) -> Callable[[Callable[[RunPoint], Any]], Any]:
    """Decorator: register ``function(point) -> control.StateSpace`` as the law ``name`` of
    ``plane`` ("pitch" or "lateral") for analysis (a law the core does not fly: those are the
    registry's); its docstring's first line describes it."""

    def add(function: Callable[[RunPoint], Any]) -> Callable[[RunPoint], Any]:
        LAWS[name] = Law(name, plane, function, _doc(function))
        return function

    return add


def law(name: str) -> Law:
    """The law ``name``; a ValueError names the close ones."""
    if name not in LAWS:
        close = difflib.get_close_matches(name, LAWS, n=3, cutoff=0.3)
        hint = f"; did you mean {', '.join(close)}?" if close else ""
        raise ValueError(f"no controller {name!r} (known: {', '.join(sorted(LAWS))}){hint}")
    return LAWS[name]


def controller_lti(
    source: Result | Scenario | str,
    t: float | np.ndarray,
    *,
    name: str = "mpc",
    overrides: Mapping[str, Any] | None = None,
) -> Any:
    """The law ``name`` at time ``t`` of a run as ``control.StateSpace`` (a list for an array
    of times), each with its ``point``. Arguments as ``linear.linearize``."""
    chosen = law(name)
    result = as_result(source, None if isinstance(source, Result) else overrides)
    times = np.atleast_1d(np.asarray(t, dtype=float))
    model_overrides = overrides if isinstance(source, Result) else None
    points = operating_points(result, times, chosen.plane, model_overrides)
    systems = [with_point(Linearized(chosen.at(op), op)) for op in points]
    return systems[0] if np.ndim(t) == 0 else systems
