"""The public linearisation of a run (docs/analysis.md): ``linearize`` and ``iosystem`` take a
``Result`` or a scenario to fly, and hand back python-control systems with their ``point``
(``design.linearize`` makes them, paired with their point, below the simulation).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from rlv_takeoff.config import Scenario, load_scenario, override
from rlv_takeoff.config.keys import nest
from rlv_takeoff.design.linearize import evaluate, linearized, named, operating_points
from rlv_takeoff.design.point import Linearized
from rlv_takeoff.simulation.flight import Result, simulate


def as_result(source: Result | Scenario | str, overrides: Mapping[str, Any] | None) -> Result:
    """A run: ``source`` itself, or a scenario (object, built-in name or file) with the
    dotted-key ``overrides`` simulated."""
    if isinstance(source, Result):
        return source
    if isinstance(source, Scenario):
        return simulate(override(source, **nest(overrides or {})))
    scenario, vehicle = load_scenario(source, overrides or {})
    return simulate(scenario, vehicle)


def _run(
    source: Result | Scenario | str, overrides: Mapping[str, Any] | None
) -> tuple[Result, Mapping[str, Any] | None]:
    """(the run, the overrides of the model at its points): a scenario is flown with
    ``overrides``; a ``Result``'s own run is kept and the overrides change the model there."""
    if isinstance(source, Result):
        return source, overrides
    return as_result(source, overrides), None


def with_point(pair: Linearized) -> Any:
    """The system of ``pair`` with its point as its ``point`` attribute: the public functions'
    documented form (an attribute python-control does not carry through an operation, so
    the project itself passes the ``Linearized`` pair)."""
    pair.system.point = pair.point
    return pair.system


def linearize(
    source: Result | Scenario | str,
    t: float | np.ndarray,
    *,
    plane: str = "pitch",
    overrides: Mapping[str, Any] | None = None,
) -> Any:
    """The linearisation of (1) at time ``t`` of a run, as ``control.StateSpace`` with named
    signals (SI units, radians); an array of times gives a list. Its ``point`` attribute is the
    ``RunPoint`` (``design.point``).

    ``source`` is a ``Result``, or a scenario (object, built-in name or file) that is simulated
    first, with ``overrides`` (dotted keys as ``--set``); for a ``Result`` the overrides change
    the model at the run's own operating point (a what-if truth, e.g.
    ``{"uncertainty.pitch_moment": 0.35}``)."""
    result, model_overrides = _run(source, overrides)
    times = np.atleast_1d(np.asarray(t, dtype=float))
    systems = [with_point(pair) for pair in linearized(result, times, plane, model_overrides)]
    return systems[0] if np.ndim(t) == 0 else systems


def iosystem(
    source: Result | Scenario | str,
    t: float,
    *,
    plane: str = "pitch",
    overrides: Mapping[str, Any] | None = None,
) -> Any:
    """The full model frozen at time ``t`` of a run, in ``plane``'s coordinates, as
    ``control.NonlinearIOSystem`` (its update function is the plane-coordinate derivative that
    ``linearize`` differentiates), so that ``control.linearize(io, io.point.z0, io.point.v0)``
    can be compared. Arguments as ``linearize``."""
    result, model_overrides = _run(source, overrides)
    op = operating_points(result, np.array([t]), plane, model_overrides)[0]

    def update(_t: float, z: np.ndarray, v: np.ndarray, _params: Any) -> np.ndarray:
        return evaluate(op, np.asarray(z, float), np.atleast_1d(np.asarray(v, float)))[0]

    def output(_t: float, z: np.ndarray, v: np.ndarray, _params: Any) -> np.ndarray:
        return evaluate(op, np.asarray(z, float), np.atleast_1d(np.asarray(v, float)))[1]

    import control as ct  # on use: python-control takes 1 s to import

    sys = ct.nlsys(update, output, **named(op, f"{plane}_nl_t{op.t:.2f}".replace(".", "_")))
    return with_point(Linearized(sys, op))
