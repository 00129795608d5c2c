"""Points of a run as plain data: the run a design or an analysis reads (any object shaped like
``simulation.Result``), the operating point at one of its rows, and a python-control system
paired with the point it was made at (so that no attribute is attached to the system)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

from rlv_takeoff.config import Scenario, Vehicle
from rlv_takeoff.core import layout as lay
from rlv_takeoff.design.trajectory import Nominal, Schedules


class RunLike(Protocol):
    """What a design or an analysis reads of a flown run (``simulation.flight.Result`` is
    one): its configuration and designs, its log (``columns``, ``data``) and its events."""

    @property
    def scenario(self) -> Scenario: ...
    @property
    def vehicle(self) -> Vehicle: ...
    @property
    def columns(self) -> tuple[str, ...]: ...
    @property
    def data(self) -> np.ndarray: ...
    @property
    def events(self) -> list[dict[str, Any]]: ...
    @property
    def status(self) -> str: ...
    @property
    def nominal(self) -> Nominal | None: ...
    @property
    def schedules(self) -> Schedules | None: ...

    def column(self, name: str) -> np.ndarray:
        """One time-series column by its output name."""
        ...


@dataclass(frozen=True)
class RunPoint:
    """Where a system was linearised: the log row's time t [s], ground speed V [m/s] and
    contact phase, the core's full state x0 (``layout.State``), commands u0 (``Cmd``),
    discrete state d (``Disc``) and parameters p (``Par``); the plane and its coordinates z0
    (the system's states) and inputs v0 at the point; the auxiliary outputs aux0 (``Aux``)
    there, the log row (``Log``, SI and radians) and the run's tables ``tab`` (the laws' gain
    schedules among them). Not ``control.OperatingPoint``, python-control's own."""

    t: float
    V: float
    phase: lay.Phase
    x0: np.ndarray
    u0: np.ndarray
    d: np.ndarray
    p: np.ndarray
    plane: str
    z0: np.ndarray
    v0: np.ndarray
    aux0: np.ndarray
    log: np.ndarray
    tab: np.ndarray


@dataclass(frozen=True)
class Linearized:
    """A python-control system (a plant's linearisation, or a law's LTI form) and the point
    of the run it was made at: the pair travels together, whatever is done to the system."""

    system: Any
    point: RunPoint
