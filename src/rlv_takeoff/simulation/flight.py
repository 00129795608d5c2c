"""Running a scenario: validate it, find its user laws, design the nominal if the loop needs
one, pack the configuration, call the compiled loop, unpack the recorder into a ``Result``."""

from __future__ import annotations

import difflib
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from rlv_takeoff.config import Scenario, Vehicle, load_scenario, validate_scenario
from rlv_takeoff.core import layout as lay
from rlv_takeoff.core.entry import UserLawError, announce_compilation, run_packed
from rlv_takeoff.core.layout.state import FAILURES
from rlv_takeoff.core.layout.user import Out
from rlv_takeoff.design.flown_laws import NO_USER_LAWS, FlownLaws, flown_laws, with_laws
from rlv_takeoff.design.nominal import DesignError, cached_design
from rlv_takeoff.design.pack import Packed, baseline_laws, pack
from rlv_takeoff.design.schedules import cached_schedules
from rlv_takeoff.design.trajectory import Nominal, Schedules
from rlv_takeoff.simulation.metrics import (
    DESIGN_FAILED,
    USER_LAW_FAILURES,
    no_rows,
    takeoff_metrics,
)

COLUMNS = tuple(column.name for column in lay.Log)
_SCALE = np.array(lay.LOG_SCALE)
# with perfect sensors the measured columns are the truth's: such a run leaves them out, so its
# time series is the one it was before sensors, and no bigger
_TRUE_ONLY = [c for c in lay.Log if not str(c.key).startswith("meas.")]
# a user law's commands as columns: named with the unit shown (as the core's), scaled from SI
_SHOWN = {**lay.SHOWN, "rad/s^2": ("deg/s^2", "deg_s2")}


def user_out_column(out: Out) -> tuple[str, float]:
    """(column name, scale from SI) of the command ``out`` of a user law: ``user_<name>_<unit>``,
    radians shown in degrees."""
    scale = math.degrees(1.0) if out.unit.startswith("rad") else 1.0
    return f"user_{out.name}_{_SHOWN[out.unit][1]}", scale


@dataclass(frozen=True)
class Result:
    """One run: the time series (SI + degrees, columns of layout.Log; the measured ones only
    when a sensor is not perfect), the events and the takeoff metrics, with the configuration
    (nominal trajectory and baseline gain tables) that produced them.
    A closed-loop case whose nominal cannot be designed is a Result too: no rows, status
    ``nominal_design_failed``, its reason in ``metrics["failure_reason"]``."""

    scenario: Scenario
    vehicle: Vehicle
    columns: tuple[str, ...]
    data: np.ndarray
    events: list[dict[str, Any]]
    metrics: dict[str, Any]
    status: str
    nominal: Nominal | None
    schedules: Schedules | None = None

    def column(self, name: str) -> np.ndarray:
        """One time-series column by its output name (e.g. ``"H_m"``)."""
        if name not in self.columns:
            lower = {c.lower(): c for c in self.columns}  # a match but for case comes first
            close = [
                lower[c] for c in difflib.get_close_matches(name.lower(), lower, n=3, cutoff=0.3)
            ]
            hint = f"; did you mean {', '.join(close)}?" if close else ""
            raise KeyError(f"no column {name!r} in the time series{hint}")
        return self.data[:, self.columns.index(name)]


def simulate(
    scenario: Scenario | str | Path,
    vehicle: Vehicle | None = None,
    *,
    pitch_law: Any = None,
    lateral_law: Any = None,
) -> Result:
    """Run a scenario and return its ``Result``.

    Parameters
    ----------
    scenario : Scenario, str or Path
        A scenario object (validated again however it was made: ``ConfigError`` names the
        key), a built-in name or a TOML file.
    vehicle : Vehicle, optional
        The vehicle; by default the scenario's own.
    pitch_law, lateral_law : optional
        A user law that flies the channel (docs/open-loop.md), in place of what the scenario
        says: a ``rlv_takeoff.laws.law``, a numba function of the law signature, a plain
        Python function (the slow path) or a reference ("package.module:function",
        "path/to/file.py:function"); ``control.pitch`` (``lateral``) becomes "user" and
        ``control.user.pitch`` (``lateral``) its name. A closed loop only.

    Returns
    -------
    Result
        The time series (SI, angles in degrees; a user law's memory and commands as
        ``user_*`` columns), events and metrics. A takeoff that fails, whose nominal cannot be
        designed, or whose user law fails or raises, is a Result too, not an error; a user
        law that cannot fly at all is a ``ConfigError``.
    """
    if not isinstance(scenario, Scenario):
        scenario, loaded = load_scenario(scenario)
        vehicle = vehicle or loaded
    given = {"pitch": pitch_law, "lateral": lateral_law}
    scenario, vehicle = validate_scenario(with_laws(scenario, given), vehicle)
    announce_compilation()
    laws = flown_laws(scenario, given)
    try:
        packed, nominal, schedules = prepare(scenario, vehicle, laws)
    except DesignError as exc:
        return _design_failure(scenario, vehicle, str(exc))
    laws.ended(lay.Status.RUNNING)  # nothing a law raised before this run
    try:
        log, ev, status, stats = run_packed(packed, laws.functions, laws.columns)
    except UserLawError as exc:  # the run ends where the law raised, with what it flew
        status = int(lay.Status.user_law_error)
        flown = (exc.log, exc.events, status, exc.stats)
        return result_of(
            scenario, vehicle, packed, flown, nominal, schedules, laws=laws, raised=str(exc)
        )
    status, error = laws.ended(status)  # a Python law's exception
    raised = None if error is None else f"{type(error).__name__}: {error}"
    flown = (log, ev, status, stats)
    return result_of(scenario, vehicle, packed, flown, nominal, schedules, laws=laws, raised=raised)


def result_of(
    scenario: Scenario,
    vehicle: Vehicle,
    packed: Packed,
    flown: tuple[np.ndarray, np.ndarray, int, np.ndarray],
    nominal: Nominal | None,
    schedules: Schedules | None,
    *,
    laws: FlownLaws | None = None,
    raised: str | None = None,
) -> Result:
    """The ``Result`` of ``packed`` (``prepare``) flown: ``flown`` is (log rows, event rows,
    status code, running statistics) as ``core.entry.run_packed`` gives them; ``laws`` the
    user laws it flew (by default the scenario's, found again), whose memory and commands the
    log holds after the core's columns; ``raised`` what a user law raised, if it did."""
    log, ev, status, stats = flown
    if laws is None:
        laws = flown_laws(scenario) if log.shape[1] > lay.N_L else NO_USER_LAWS
    core = log[:, : lay.N_L]
    data = core * _SCALE
    columns = COLUMNS
    if packed.p[lay.Par.sens_on] == 0:
        data, columns = data[:, _TRUE_ONLY], tuple(c.name for c in _TRUE_ONLY)
    if laws.flying:
        names, user = _user_columns(log, laws)
        data, columns = np.hstack([data, user]), (*columns, *names)
    events = [_event_dict(row) for row in ev]
    status_name = lay.Status(status).name
    closed_loop = scenario.control.mode == "closed-loop"
    metrics = takeoff_metrics(
        stats,
        events,
        status_name,
        takeoff=bool(packed.d0[lay.Disc.phase] != lay.Phase.AIRBORNE),
        closed_loop=closed_loop,
    )
    if status_name in USER_LAW_FAILURES and laws.flying:
        said = f"{raised} ({laws.named()})" if raised else laws.named()
        metrics["failure_reason"] = f"{FAILURES[status_name]}: {said}"
    if closed_loop:
        metrics.update(nominal_metrics(nominal))
    return Result(
        scenario, vehicle, columns, data, events, metrics, status_name, nominal, schedules
    )


def prepare(
    scenario: Scenario, vehicle: Vehicle, laws: FlownLaws | None = None
) -> tuple[Packed, Nominal | None, Schedules | None]:
    """The arrays ``simulate`` flies for a validated ``scenario``, with the nominal (designed
    for the closed loop) and a baseline law's gain tables, both cached, and the user ``laws``'
    parameters and memory (by default the scenario's laws, found: ``flown_laws``): the run is
    a function of these arrays and the laws alone. ``DesignError`` if no nominal can be
    designed."""
    nominal = schedules = None
    laws = flown_laws(scenario) if laws is None else laws
    if scenario.control.mode == "closed-loop":
        nominal = cached_design(scenario, vehicle)
        if baseline_laws(scenario):  # designed on the nominal as flown by ``simulate``
            schedules = cached_schedules(scenario, vehicle, nominal, simulate)
    packed = pack(scenario, vehicle, nominal=nominal, schedules=schedules, laws=laws)
    return packed, nominal, schedules


def _user_columns(log: np.ndarray, laws: FlownLaws) -> tuple[list[str], np.ndarray]:
    """The user laws' columns of ``log`` (``core.sim.loop._record_user``) as shown: their
    memory as it is (``user_<name>``), then the commands of the flown channels
    (``user_out_column``)."""
    memory = laws.memory_names()
    n = lay.N_L + len(memory)
    names = [f"user_{name}" for name in memory]
    parts = [log[:, lay.N_L : n]]
    for out in laws.outputs():
        name, scale = user_out_column(out)
        names.append(name)
        parts.append(log[:, n + out : n + out + 1] * scale)
    return names, np.hstack(parts)


def _design_failure(scenario: Scenario, vehicle: Vehicle, reason: str) -> Result:
    """The Result of a closed-loop case whose nominal cannot be designed: nothing was flown."""
    data = np.empty((0, len(COLUMNS)))
    metrics = takeoff_metrics(no_rows(), [], DESIGN_FAILED, closed_loop=True)
    metrics["failure_reason"] = f"nominal design: {reason}"
    metrics.update(nominal_metrics(None))
    return Result(scenario, vehicle, COLUMNS, data, [], metrics, DESIGN_FAILED, None)


def nominal_metrics(nominal: Nominal | None) -> dict[str, float | None]:
    """What a closed-loop run's metrics say of its nominal (null when none was designed)."""
    return {
        "V_R_nominal_mps": None if nominal is None else nominal.V_R,
        "t_liftoff_nominal_s": None if nominal is None else nominal.t_liftoff,
        "V_nose_lift_authority_mps": None if nominal is None else nominal.V_authority,
    }


def _event_dict(row: np.ndarray) -> dict[str, Any]:
    """One recorded event (a row of ``layout.EvCol``) in SI and degrees."""
    c = lay.EvCol
    return {
        "event": lay.Ev(int(row[c.code])).name,
        "t_s": float(row[c.t]),
        "V_mps": float(row[c.V]),
        "V_air_mps": float(row[c.V_air]),
        "X_m": float(row[c.X]),
        "Y_m": float(row[c.Y]),
        "H_m": float(row[c.H]),
        "pitch_deg": math.degrees(row[c.pitch]),
        "yaw_deg": math.degrees(row[c.yaw]),
    }
