"""Running a scenario: design the nominal if the loop needs one, pack the configuration, call
the compiled loop, unpack the recorder into a ``Result``."""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .config import Scenario, Vehicle, load_scenario, load_vehicle, pack
from .core import layout as lay
from .kernel import run_packed
from .metrics import takeoff_metrics
from .nominal import Nominal, design_nominal


@dataclass(frozen=True)
class Result:
    """One run: the time series (SI + degrees, columns of layout.LOG_COLUMNS), the events and
    the takeoff metrics, with the configuration (and nominal trajectory) that produced them."""

    scenario: Scenario
    vehicle: Vehicle
    columns: tuple[str, ...]
    data: np.ndarray
    events: list[dict[str, Any]]
    metrics: dict[str, Any]
    status: str
    nominal: Nominal | None

    def column(self, name: str) -> np.ndarray:
        """One time-series column by its output name (e.g. ``"H_m"``)."""
        return self.data[:, self.columns.index(name)]


def simulate(scenario: Scenario | str | Path, vehicle: Vehicle | None = None) -> Result:
    """Run a scenario (a model, a built-in name or a TOML path) and return its ``Result``."""
    if not isinstance(scenario, Scenario):
        scenario, loaded = load_scenario(scenario)
        vehicle = vehicle or loaded
    elif vehicle is None:
        vehicle = load_vehicle(scenario.vehicle)
    nominal = design_nominal(scenario, vehicle) if scenario.control.mode == "closed-loop" else None
    log, ev, status = run_packed(pack(scenario, vehicle, nominal=nominal))
    data = log * np.array([s for _, s in lay.LOG_COLUMNS])
    columns = tuple(n for n, _ in lay.LOG_COLUMNS)
    events = [_event_dict(row) for row in ev]
    status_name = lay.STATUS_NAMES[status]
    metrics = takeoff_metrics(columns, data, events, status_name,
                              closed_loop=nominal is not None,
                              tlc_violation=bool(np.any(log[:, lay.L_TLC_VIOLATION] > 0.5)))
    if nominal is not None:
        metrics.update(V_R_nominal_mps=nominal.V_R, t_liftoff_nominal_s=nominal.t_liftoff,
                       V_nose_lift_authority_mps=nominal.V_authority)
    return Result(scenario, vehicle, columns, data, events, metrics, status_name, nominal)


def _event_dict(row: np.ndarray) -> dict[str, Any]:
    return {"event": lay.EVENT_NAMES[int(row[0])], "t_s": float(row[1]), "V_mps": float(row[2]),
            "X_m": float(row[3]), "Y_m": float(row[4]), "H_m": float(row[5]),
            "pitch_deg": math.degrees(row[6])}
