"""A task of the environments: the scenario made ready for episodes (no log kept, the time limit
of an episode), which commands the agent gives in place of the laws' and how an action in
[-1, 1] maps onto each, and the dispersions of its resets."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from rlv_takeoff.config import Scenario, Vehicle, load_scenario, override, validate_scenario
from rlv_takeoff.config.keys import nest
from rlv_takeoff.core import layout as lay
from rlv_takeoff.design.flown_laws import flown_laws
from rlv_takeoff.design.pack import Packed
from rlv_takeoff.envs.dispersion import SPREADS, Dispersal, Spread
from rlv_takeoff.simulation.flight import prepare

C = lay.Cmd
# the commands each task's agent gives, in the order of its action; the configured laws fly
# every other one (the pitch task: the guidance's throttle and the lateral law's surfaces)
TASKS = {
    "pitch": (C.delta_e_cmd,),
    "full": (C.delta_e_cmd, C.delta_r_cmd, C.delta_a_cmd, C.delta_nw_cmd, C.throttle_cmd),
}
# a surface's action times its limit (vehicle.actuators.NAME.max_deg) is its command; the
# throttle's maps [-1, 1] onto [0, 1]
LIMITS = {
    C.delta_e_cmd: lay.Par.de_max,
    C.delta_r_cmd: lay.Par.dr_max,
    C.delta_a_cmd: lay.Par.da_max,
    C.delta_nw_cmd: lay.Par.dnw_max,
}


@dataclass(frozen=True, eq=False)
class Task:
    """What the environments of one task fly: the scenario ready for episodes, its arrays, the
    commands of the action (``channels``, indices of ``layout.Cmd``) with their mapping
    ``command = offset + gain * action``, the dispersions of a reset, and the user laws the
    scenario flies (``laws``: the core's (pitch, lateral) functions, ``gnc.user.no_law`` for
    a built-in's channel)."""

    name: str
    scenario: Scenario
    vehicle: Vehicle
    packed: Packed
    laws: tuple[object, object]
    channels: np.ndarray
    gain: np.ndarray
    offset: np.ndarray
    dispersal: Dispersal


def make_task(
    task: str = "pitch",
    scenario: Scenario | str | Path = "nominal",
    vehicle: Vehicle | None = None,
    dispersions: Sequence[Spread] = SPREADS,
    max_episode_steps: int | None = None,
) -> Task:
    """The ``Task`` of ``task`` ("pitch" or "full") on ``scenario`` (a built-in name, a TOML
    file or a ``Scenario``), each reset drawing ``dispersions``; an episode ends at the
    scenario's ``run.t_end_s`` or after ``max_episode_steps`` steps (control periods).
    ``ValueError`` for an unknown task, ``ConfigError`` for a scenario (or a dispersion's
    bound) it does not accept, ``DesignError`` if its nominal cannot be designed."""
    if task not in TASKS:
        raise ValueError(f"no task {task!r}; the tasks: {', '.join(TASKS)}")
    if not isinstance(scenario, Scenario):
        scenario, loaded = load_scenario(scenario)
        vehicle = vehicle or loaded
    run: dict[str, float] = {"log_every_steps": 0}  # no log: an environment reads the state
    if max_episode_steps is not None:
        if max_episode_steps < 1:
            raise ValueError(f"max_episode_steps = {max_episode_steps}: at least 1")
        run["t_end_s"] = max_episode_steps * scenario.control.period_s
    scenario, vehicle = validate_scenario(override(scenario, run=run), vehicle)
    for bound in ("low", "high"):  # the scenario at each end of its dispersions is valid
        values = {s.key: getattr(s, bound) for s in dispersions}
        validate_scenario(override(scenario, **nest(values)), vehicle)
    laws = flown_laws(scenario)
    packed = prepare(scenario, vehicle, laws)[0]
    channels = np.array(TASKS[task], np.int64)
    gain = np.array([packed.p[LIMITS[c]] if c in LIMITS else 0.5 for c in TASKS[task]])
    offset = np.array([0.0 if c in LIMITS else 0.5 for c in TASKS[task]])
    dispersal = Dispersal(scenario, vehicle, packed, dispersions)
    return Task(task, scenario, vehicle, packed, laws.functions, channels, gain, offset, dispersal)
