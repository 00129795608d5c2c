"""One case of a campaign as a table row, whatever happens to it: its inputs, the metrics of its
run (or why there are none) and its wall time.

A worker flies its cases with no time series: the log keeps the first row, the events and the
last row (``run.log_every_steps = 0``), since the metrics come from the running statistics of
every step, the same at any log rate. A case that varies only ``pack.ARRAY_KEYS`` flies the
arrays of the base, packed once in the process, with its values written in
(``pack.Overrides``): no scenario is validated, designed or packed for it. Any other case
(a key that changes the design or the arrays' sizes, a user law, a value the overrides refuse)
is ``simulate``d as a scenario of its own. Both give the same row, bit for bit
(tests/studies/test_campaign_fast.py).

Each case is one ``run_packed`` call: flying a chunk in one call of ``loop.advance_many``
measured the same per case (the kernel is all of it) and needs the chunk's tables stacked,
0.9 MB a case."""

from __future__ import annotations

import json
import time
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

from rlv_takeoff.config import ConfigError, Scenario, load_vehicle, override
from rlv_takeoff.config import validate_scenario as validated
from rlv_takeoff.config.keys import nest
from rlv_takeoff.core.entry import run_packed
from rlv_takeoff.design.flown_laws import NO_USER_LAWS, flown_laws
from rlv_takeoff.design.nominal import DesignError
from rlv_takeoff.design.pack import ARRAY_KEYS, Overrides
from rlv_takeoff.simulation.flight import Result, prepare, result_of, simulate

# row statuses of cases that did not give a simulation result
INVALID, ERROR, TIMEOUT, CRASHED = "invalid", "error", "timeout", "crashed"
NOT_SIMULATED = (INVALID, ERROR, TIMEOUT, CRASHED)
METRICS_ONLY = {"log_every_steps": 0}  # the run table of a case flown for its metrics


@dataclass(frozen=True)
class Job:
    """What every worker needs: the resolved base scenario (JSON tables), the campaign's name
    and seed, the per-case time limit and the core the cases must run on."""

    scenario: dict[str, Any]
    name: str
    seed: int
    time_limit_s: float
    core: str


def job_scenario(scenario: Scenario) -> dict[str, Any]:
    """``scenario`` as the JSON tables a worker rebuilds it from (``base_of``), its vehicle
    written out, so that it runs the same in any folder and on any machine."""
    tables = scenario.model_dump(mode="json", exclude_none=True)
    vehicle = load_vehicle(scenario.vehicle).model_dump(mode="json")
    return {**tables, "vehicle": {"base": "default", **vehicle}}


def _key(job: Job) -> str:
    return json.dumps(job.scenario, sort_keys=True)


@lru_cache(maxsize=4)
def _base(scenario_json: str) -> Scenario:
    return Scenario.model_validate(json.loads(scenario_json))


def base_of(job: Job) -> Scenario:
    """The job's base scenario, validated once per process."""
    return _base(_key(job))


def metrics_base(job: Job) -> Scenario:
    """The job's base scenario flown for its metrics alone (``METRICS_ONLY``)."""
    return _metrics_base(_key(job))


@lru_cache(maxsize=4)
def _metrics_base(scenario_json: str) -> Scenario:
    return override(_base(scenario_json), run=METRICS_ONLY)


def case_scenario(base: Scenario, name: str, case: int, inputs: dict[str, Any]) -> Scenario:
    """Case ``case`` of campaign ``name``: ``base`` with its varied keys, validated."""
    return override(base, **nest({"name": f"{name} case {case}", **inputs}))


def outcome_row(status: str, message: str) -> dict[str, Any]:
    """The metrics of a case that gave no simulation result."""
    return {"outcome": "failure", "success": False, "status": status, "failure_reason": message}


def row(
    job: Job, case: int, inputs: dict[str, Any], metrics: dict[str, Any], wall_s: float | None
) -> dict[str, Any]:
    """A table row: the case, the campaign seed, the inputs, the metrics, the wall time."""
    return {"case": case, "seed": job.seed, **inputs, **metrics, "wall_s": wall_s}


def timeout(job: Job) -> dict[str, Any]:
    """The metrics of a case past the time limit."""
    return outcome_row(TIMEOUT, f"ran past the time limit of {job.time_limit_s:g} s")


def _timed(
    job: Job, case: int, inputs: dict[str, Any], metrics: dict[str, Any], t0: float
) -> dict[str, Any]:
    """The row of a case whose run began at ``t0``: 'timeout' past the time limit."""
    wall_s = time.perf_counter() - t0
    return row(job, case, inputs, timeout(job) if wall_s > job.time_limit_s else metrics, wall_s)


def series(job: Job, case: int, inputs: dict[str, Any]) -> Result:
    """Case ``case`` flown again with its whole time series: the ``Result`` of its own
    scenario (the same metrics as its row, bit for bit)."""
    return simulate(case_scenario(base_of(job), job.name, case, inputs))


def run_case(job: Job, base: Scenario, case: int, inputs: dict[str, Any]) -> dict[str, Any]:
    """One case ``simulate``d as a scenario of its own (``base`` with its inputs) as a table
    row: its inputs, the metrics of its run (or why there are none: 'invalid' for a
    configuration error, 'error' for an exception, 'timeout' past the time limit) and its wall
    time."""
    t0 = time.perf_counter()
    try:
        metrics = simulate(case_scenario(base, job.name, case, inputs)).metrics
    except ConfigError as exc:
        metrics = outcome_row(INVALID, str(exc))
    except Exception as exc:  # a case that raises is a row; the campaign goes on
        metrics = outcome_row(ERROR, f"{type(exc).__name__}: {exc}")
    return _timed(job, case, inputs, metrics, t0)


class PackedBase:
    """The metrics-only base of a job packed once in this process (``simulate.prepare``),
    with its ``Overrides`` for each set of varied keys; ``prepared`` is None where no case
    can fly from it (a user law flies: ``simulate`` handles its exceptions and columns; the
    nominal cannot be designed; the base is not valid)."""

    def __init__(self, job: Job) -> None:
        self.prepared: Any = None  # (packed, nominal, schedules)
        self._overrides: dict[tuple[str, ...], Overrides | None] = {}
        try:
            self.scenario, self.vehicle = validated(metrics_base(job))
            if flown_laws(self.scenario) is NO_USER_LAWS:
                self.prepared = prepare(self.scenario, self.vehicle, NO_USER_LAWS)
        except (ConfigError, DesignError):  # each case's own scenario says why
            pass

    def overrides(self, keys: tuple[str, ...]) -> Overrides | None:
        """The overrides of ``keys``, None if a key is not an array key."""
        if keys not in self._overrides:
            fast = self.prepared is not None and all(key in ARRAY_KEYS for key in keys)
            self._overrides[keys] = (
                Overrides(self.scenario, self.vehicle, self.prepared[0], keys) if fast else None
            )
        return self._overrides[keys]

    def metrics(self, inputs: dict[str, Any]) -> dict[str, Any] | None:
        """The metrics of the base flown with ``inputs`` written into its arrays; None if the
        overrides do not take them (a key or a value: the case's own scenario flies)."""
        overrides = self.overrides(tuple(inputs))
        if overrides is None:
            return None
        try:
            packed = overrides.arrays(inputs)
        except ConfigError:  # the case's own scenario says it in its words
            return None
        _, nominal, schedules = self.prepared
        flown = run_packed(packed)
        result = result_of(self.scenario, self.vehicle, packed, flown, nominal, schedules)
        return result.metrics


_BASES: dict[str, PackedBase] = {}


def packed_base(job: Job) -> PackedBase:
    """The job's ``PackedBase`` in this process, made once (the last job's is kept)."""
    key = _key(job)
    if key not in _BASES:
        _BASES.clear()
        _BASES[key] = PackedBase(job)
    return _BASES[key]


def case_row(job: Job, case: int, inputs: dict[str, Any]) -> dict[str, Any]:
    """Case ``case`` with ``inputs`` as a table row (``run_case``'s), flown from the packed
    base where it can be, else as a scenario of its own."""
    t0 = time.perf_counter()
    try:
        metrics = packed_base(job).metrics(inputs)
    except Exception as exc:  # as run_case: a case that raises is a row
        metrics = outcome_row(ERROR, f"{type(exc).__name__}: {exc}")
    if metrics is None:
        return run_case(job, metrics_base(job), case, inputs)
    return _timed(job, case, inputs, metrics, t0)
