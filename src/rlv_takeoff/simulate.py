"""Running a scenario: pack the configuration, call the compiled loop, unpack the recorder."""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .config import Packed, Scenario, Vehicle, load_scenario, load_vehicle, pack
from .core import layout as lay
from .core.loop import simulate as _simulate_kernel
from .metrics import takeoff_metrics

MAX_EVENTS = 64
_EXTRA_ROWS = 4 * MAX_EVENTS  # event rows come on top of one row per step


@dataclass(frozen=True)
class Result:
    """One run: the time series (SI + degrees, columns of layout.LOG_COLUMNS), the events and
    the takeoff metrics, with the configuration that produced them."""

    scenario: Scenario
    vehicle: Vehicle
    columns: tuple[str, ...]
    data: np.ndarray
    events: list[dict[str, Any]]
    metrics: dict[str, Any]
    status: str

    def column(self, name: str) -> np.ndarray:
        """One time-series column by its output name (e.g. ``"H_m"``)."""
        return self.data[:, self.columns.index(name)]


def run_packed(packed: Packed) -> tuple[np.ndarray, np.ndarray, int]:
    """The raw kernel call: (log rows in SI, event rows, status code)."""
    n_steps = int(packed.p[lay.P_T_END] / packed.p[lay.P_DT] + 0.5)
    log = np.empty((n_steps + 1 + _EXTRA_ROWS, lay.N_L))
    events = np.empty((MAX_EVENTS, lay.N_EV_COL))
    n_log, n_ev, status = _simulate_kernel(packed.x0, packed.d0, packed.p, packed.tab, log,
                                           events)
    return log[:n_log], events[:n_ev], int(status)


def simulate(scenario: Scenario | str | Path, vehicle: Vehicle | None = None) -> Result:
    """Run a scenario (a model, a built-in name or a TOML path) and return its ``Result``."""
    if not isinstance(scenario, Scenario):
        scenario, loaded = load_scenario(scenario)
        vehicle = vehicle or loaded
    elif vehicle is None:
        vehicle = load_vehicle(scenario.vehicle)
    packed = pack(scenario, vehicle)
    log, ev, status = run_packed(packed)
    scale = np.array([s for _, s in lay.LOG_COLUMNS])
    data = log * scale
    columns = tuple(n for n, _ in lay.LOG_COLUMNS)
    events = [_event_dict(row) for row in ev]
    status_name = lay.STATUS_NAMES[status]
    metrics = takeoff_metrics(columns, data, events, status_name,
                              H_safe=scenario.run.stop_at_H_m)
    return Result(scenario, vehicle, columns, data, events, metrics, status_name)


def _event_dict(row: np.ndarray) -> dict[str, Any]:
    return {"event": lay.EVENT_NAMES[int(row[0])], "t_s": float(row[1]), "V_mps": float(row[2]),
            "X_m": float(row[3]), "Y_m": float(row[4]), "H_m": float(row[5]),
            "pitch_deg": math.degrees(row[6])}
