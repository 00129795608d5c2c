"""Results folders: timeseries.csv and .parquet, events.json, metrics.json, config.json and, for
the closed loop, nominal.csv. A folder is written into a temporary sibling and moved into place,
so a failed run never leaves a half-written folder; ``load_results`` reads one back."""

from __future__ import annotations

import json
import shutil
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import pandas as pd

from .core import layout as lay

if TYPE_CHECKING:
    from .nominal import Nominal
    from .simulate import Result

class ResultsError(ValueError):
    """A folder that is not a readable results folder; the message is one line."""


@dataclass(frozen=True)
class RunResults:
    """A results folder read back: the time series, events, metrics, configuration, and the
    nominal trajectory of a closed-loop run (else None)."""

    timeseries: pd.DataFrame
    events: list[dict[str, Any]]
    metrics: dict[str, Any]
    config: dict[str, Any]
    nominal: pd.DataFrame | None


def nominal_frame(nominal: Nominal) -> pd.DataFrame:
    """The nominal trajectory as a table with units in the column names."""
    scale = dict(lay.LOG_COLUMNS)
    data = {"t_s": nominal.t}
    for name, column in zip(lay.NOMINAL_NAMES, lay.NOMINAL_LOG_COLUMNS, strict=True):
        data[column] = nominal.column(name) * scale[column]
    return pd.DataFrame(data)


def write_results(result: Result, out: Path | str) -> Path:
    """Write ``result`` to the folder ``out`` (replaced if it exists)."""
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{out.name}.", dir=out.parent))
    try:
        frame = pd.DataFrame(result.data, columns=list(result.columns))
        frame.to_csv(tmp / "timeseries.csv", index=False, float_format="%.10g")
        frame.to_parquet(tmp / "timeseries.parquet", index=False)
        if result.nominal is not None:
            nominal_frame(result.nominal).to_csv(tmp / "nominal.csv", index=False,
                                                 float_format="%.10g")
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


def load_results(folder: Path | str) -> RunResults:
    """Read a results folder written by ``write_results`` (``rlv-takeoff run``)."""
    folder = Path(folder)
    needed = ("timeseries.parquet", "events.json", "metrics.json", "config.json")
    missing = [n for n in needed if not (folder / n).is_file()]
    if missing:
        raise ResultsError(f"{folder}: not a results folder (missing {', '.join(missing)})")
    try:
        nominal = (pd.read_csv(folder / "nominal.csv") if (folder / "nominal.csv").is_file()
                   else None)
        return RunResults(timeseries=pd.read_parquet(folder / "timeseries.parquet"),
                          events=json.loads((folder / "events.json").read_text()),
                          metrics=json.loads((folder / "metrics.json").read_text()),
                          config=json.loads((folder / "config.json").read_text()),
                          nominal=nominal)
    except (OSError, ValueError) as exc:
        raise ResultsError(f"{folder}: cannot read the results: {exc}") from None
