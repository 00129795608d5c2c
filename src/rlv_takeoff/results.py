"""Results folders: timeseries.csv, events.json, metrics.json, config.json, written into a
temporary folder and moved into place, so a failed run never leaves a half-written folder."""

from __future__ import annotations

import json
import shutil
import tempfile
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from .simulate import Result


def write_results(result: Result, out: Path) -> Path:
    """Write ``result`` to the folder ``out`` (replaced if it exists)."""
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{out.name}.", dir=out.parent))
    try:
        np.savetxt(tmp / "timeseries.csv", result.data, delimiter=",", fmt="%.10g",
                   header=",".join(result.columns), comments="")
        (tmp / "events.json").write_text(json.dumps(result.events, indent=2) + "\n")
        (tmp / "metrics.json").write_text(json.dumps(result.metrics, indent=2) + "\n")
        config = {"scenario": result.scenario.model_dump(mode="json"),
                  "vehicle": result.vehicle.model_dump(mode="json")}
        (tmp / "config.json").write_text(json.dumps(config, indent=2) + "\n")
        if out.exists():
            shutil.rmtree(out)
        tmp.rename(out)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return out


def read_timeseries(folder: Path) -> tuple[tuple[str, ...], np.ndarray]:
    """(column names, data) of a results folder's timeseries.csv."""
    path = Path(folder) / "timeseries.csv"
    with path.open() as fh:
        columns = tuple(fh.readline().strip().split(","))
    return columns, np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
