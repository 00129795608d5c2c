"""The gain tables of the laws a scenario flies (``Schedules``): each registered law's design
(``controllers``) made on the nominal program as designed, flown and linearised with the
attitude controlled (the plant the laws fly, at the nominal's own operating point). The
flight is handed in (``fly``: ``simulation.flight.simulate``, which calls this), so the design
sits below the simulation.

Designed once per nominal design (``nominal.design_key``) in a process, as the nominal is:
a campaign pays for one design, not one per case.
"""

from __future__ import annotations

import functools
from collections import OrderedDict
from collections.abc import Callable

import numpy as np

from rlv_takeoff.config import Scenario, Vehicle
from rlv_takeoff.core import layout as lay
from rlv_takeoff.design.baseline_gains import Tables
from rlv_takeoff.design.controllers import flown
from rlv_takeoff.design.linearize import linearized
from rlv_takeoff.design.nominal import design_key, design_scenario, kept
from rlv_takeoff.design.point import Linearized, RunLike
from rlv_takeoff.design.trajectory import Nominal, Schedules

POINTS = 8  # table points per contact regime, evenly spaced in the nominal's time
EMPTY = np.zeros((1, 0))  # the tables of a law without gains
Fly = Callable[[Scenario, Vehicle], RunLike]


def nominal_run(scenario: Scenario, vehicle: Vehicle, nominal: Nominal, fly: Fly) -> RunLike:
    """The nominal program as designed (ideal attitude, rotation at the nominal's V_R), flown
    by ``fly``, logged at every step."""
    return fly(design_scenario(scenario, nominal.V_R), vehicle)


def points(run: RunLike, airborne: bool, V_from: float = 0.0) -> np.ndarray:
    """POINTS times of ``run`` in one contact regime (airborne, or on the runway once the
    speed reaches V_from; the pitch plane exists there only on two wheels): evenly spaced,
    inside the regime's rows."""
    t, phase, V = run.column("t_s"), run.column("phase"), run.column("V_mps")
    if airborne:
        inside = phase == lay.Phase.AIRBORNE
    elif V_from > 0.0:
        inside = (phase != lay.Phase.AIRBORNE) & (V >= V_from)
    else:
        inside = phase == lay.Phase.TWO_WHEEL
    span = t[inside]
    return np.linspace(span[0], span[-1], POINTS + 2)[1:-1]


class Basis:
    """What the laws' designs read (``baseline_gains.Basis``): the scenario, the vehicle and
    the plants of the nominal run, flown the first time a design asks for one."""

    def __init__(self, scenario: Scenario, vehicle: Vehicle, nominal: Nominal, fly: Fly):
        self.scenario, self.vehicle = scenario, vehicle
        self._nominal, self._fly = nominal, fly

    @functools.cached_property
    def run(self) -> RunLike:
        """The nominal run (``nominal_run``)."""
        return nominal_run(self.scenario, self.vehicle, self._nominal, self._fly)

    def plants(self, plane: str, airborne: bool, V_from: float = 0.0) -> list[Linearized]:
        """The linearisations of the nominal run in ``plane`` at ``points``, its attitude
        controlled."""
        times = points(self.run, airborne, V_from)
        return linearized(self.run, times, plane, overrides={"control.attitude": "controlled"})


def design_schedules(scenario: Scenario, vehicle: Vehicle, nominal: Nominal, fly: Fly) -> Schedules:
    """The gain tables of the laws ``scenario`` flies (empty for a law without a design, the
    paper's)."""
    basis = Basis(scenario, vehicle, nominal, fly)
    tables: list[Tables] = [
        (EMPTY, EMPTY) if c.design is None else c.design(basis) for c in flown(scenario)
    ]
    (pitch_ground, pitch_air), (lateral_ground, lateral_air) = tables
    return Schedules(pitch_ground, pitch_air, lateral_ground, lateral_air)


_SCHEDULES: OrderedDict[str, Schedules] = OrderedDict()


def cached_schedules(scenario: Scenario, vehicle: Vehicle, nominal: Nominal, fly: Fly) -> Schedules:
    """``design_schedules``, made once per nominal design (its key covers the control
    settings) in this process and reused."""
    return kept(
        _SCHEDULES,
        design_key(scenario, vehicle),
        lambda: design_schedules(scenario, vehicle, nominal, fly),
    )
