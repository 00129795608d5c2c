"""The flight envelope: how far each key may move, one at a time, from the base scenario
(``nominal``) and the takeoff still succeed. The rows are declared once (``ROWS``); ``sweep``
flies each at N points as chunks of a campaign (in this process or on its workers) and
returns a tidy table, one row per run, with its verdict and margins; ``write_envelope``
writes it as a folder: the table, the figures and a summary (docs/envelope.md)."""

from __future__ import annotations

import difflib
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import pyarrow as pa

from rlv_takeoff.config import Scenario, Vehicle, load_scenario, override
from rlv_takeoff.config.keys import nest, value_at
from rlv_takeoff.config.scenario import Runway, Wind
from rlv_takeoff.core._jit import core_digest
from rlv_takeoff.files.results import staged
from rlv_takeoff.simulation.flight import simulate
from rlv_takeoff.studies import Entry, Plan
from rlv_takeoff.studies.campaign.effect import check_effect
from rlv_takeoff.studies.campaign.execute import (
    Chunk,
    Job,
    job_scenario,
    run_chunk,
    run_local,
)
from rlv_takeoff.studies.envelope_figures import ENVELOPE_FIGURES, draw_envelope, figure_path
from rlv_takeoff.studies.progress import Progress, Tick
from rlv_takeoff.studies.text import format_value

BASE = "nominal"
DEFAULT_POINTS = 7  # points per row of `rlv-takeoff envelope`
TIME_LIMIT_S = 60.0  # a run still going after this is a row 'timeout' (as in a campaign)
TABLE, SUMMARY = "envelope.parquet", "summary.md"
FOLDER = "envelope"  # the envelope folder of a reproduce output
NOT_SWEPT = "not_swept"  # the status of a row whose range could not be measured


@dataclass(frozen=True)
class Need:
    """A range end measured on the base run: its ``metric`` times ``factor``."""

    metric: str
    factor: float


@dataclass(frozen=True)
class Row:
    """One row of the envelope: ``key`` from ``low`` to ``high`` [``unit``], the other keys as
    in the base but for ``extra``; the takeoff must succeed at every point."""

    name: str
    key: str
    low: float | Need
    high: float
    unit: str
    label: str
    extra: dict[str, Any] = field(default_factory=dict)
    note: str = ""


# the runway the closed loop needs: its ground roll, brake release to lift-off, of the base run
RUNWAY_NEED = Need("X_liftoff_m", 1.05)
ROWS = (
    Row("uncertainty.lift", "uncertainty.lift", 0.78, 1.5, "-", "lift multiplier"),
    Row("uncertainty.drag", "uncertainty.drag", 0.5, 2.0, "-", "drag multiplier"),
    Row(
        "uncertainty.pitch_moment",
        "uncertainty.pitch_moment",
        0.3,
        3.0,
        "-",
        "pitching-moment multiplier",
    ),
    Row("ground_effect.delta", "ground_effect.delta", -0.5, 1.0, "-", "ground-effect factor"),
    Row("uncertainty.mass", "uncertainty.mass", 0.85, 1.15, "-", "mass multiplier"),
    Row("uncertainty.thrust", "uncertainty.thrust", 0.85, 1.1, "-", "thrust multiplier"),
    Row(
        "crosswind-steady",
        "wind.crosswind_mps",
        -15.0,
        15.0,
        "m/s",
        "steady crosswind from brake release",
        extra={"wind.crosswind_onset_H_m": 0.0},
        note="FAR 25.237 asks 10.3 m/s, 20 kt",
    ),
    Row(
        "crosswind-step",
        "wind.crosswind_mps",
        -25.0,
        25.0,
        "m/s",
        f"crosswind step at {Wind().crosswind_onset_H_m:g} m",
    ),
    Row("initial.yaw_deg", "initial.yaw_deg", 0.0, 10.0, "deg", "initial heading"),
    Row("initial.Y_m", "initial.Y_m", 0.0, 15.0, "m", "initial offset from the centreline"),
    Row("runway.mu", "runway.mu", 0.01, 0.2, "-", "runway friction coefficient"),
    Row(
        "runway.length_m",
        "runway.length_m",
        RUNWAY_NEED,
        Runway().length_m,
        "m",
        "runway length",
    ),
)

# The table's columns: (unit, meaning); the metrics keep their names of metrics.json.
COLUMNS: dict[str, tuple[str, str]] = {
    "row": ("-", "the envelope row"),
    "key": ("-", "the scenario key it varies"),
    "label": ("-", "what the row varies, in words"),
    "unit": ("-", "the unit of `value`, `low`, `high` and `base_value`"),
    "point": ("-", "the point's index along the row, 0 at `low`"),
    "value": ("`unit`", "the key's value in this run (null: the row was not swept)"),
    "low": ("`unit`", "the low end of the range the takeoff must succeed over"),
    "high": ("`unit`", "its high end"),
    "base_value": ("`unit`", "the key's value in the base scenario"),
    "success": ("-", "the takeoff succeeded (reached the safe altitude after a lift-off)"),
    "outcome": ("-", "success or failure"),
    "status": ("-", "how the run ended (`safe_altitude`, `tail_strike`, ..., `invalid`, `error`)"),
    "failure_reason": ("-", "why it failed, in words (null for a success)"),
    "min_tail_clearance_m": ("m", "least height of the tail point above the runway (0: strike)"),
    "max_pitch_deg": ("deg", "largest pitch"),
    "max_abs_Y_ground_m": ("m", "largest distance from the centreline on the gear"),
    "Y_excursion_m": ("m", "the distance at which the main gear leaves the runway"),
    "max_abs_delta_e_deg": ("deg", "largest elevator deflection"),
    "delta_e_limit_fraction": ("-", "`max_abs_delta_e_deg` over the elevator's limit"),
    "max_abs_delta_r_deg": ("deg", "largest rudder deflection"),
    "delta_r_limit_fraction": ("-", "`max_abs_delta_r_deg` over the rudder's limit"),
    "X_liftoff_m": ("m", "distance from brake release to lift-off"),
    "runway_left_m": ("m", "runway left ahead at lift-off"),
    "V_liftoff_mps": ("m/s", "speed at lift-off"),
    "t_H_safe_s": ("s", "time to the safe altitude"),
    "H_rms_error_m": ("m", "rms height error against the nominal"),
    "max_abs_beta_deg": ("deg", "largest sideslip (airspeed above 20 m/s)"),
    "max_abs_roll_deg": ("deg", "largest roll"),
    "min_main_leg_load_N": ("N", "least load on a main leg on the ground"),
    "wall_s": ("s", "the run's wall time"),
}
_TEXT = ("row", "key", "label", "unit", "outcome", "status", "failure_reason")
SCHEMA = pa.schema(
    [
        (
            name,
            pa.string()
            if name in _TEXT
            else pa.int64()
            if name == "point"
            else pa.bool_()
            if name == "success"
            else pa.float64(),
        )
        for name in COLUMNS
    ]
)
_DERIVED = ("Y_excursion_m", "delta_e_limit_fraction", "delta_r_limit_fraction", "runway_left_m")
_PLACED = ("row", "key", "label", "unit", "point", "value", "low", "high", "base_value")
_METRICS = [name for name in COLUMNS if name not in (*_PLACED, *_DERIVED)]


def select(names: str | None) -> tuple[Row, ...]:
    """The rows named in a comma-separated list (all of ``ROWS`` for None); an unknown or
    repeated name is a ``ValueError`` of one line."""
    if names is None:
        return ROWS
    known = {row.name: row for row in ROWS}
    chosen = [name.strip() for name in names.split(",")]
    for name in chosen:
        if name not in known:
            close = difflib.get_close_matches(name, known, n=3, cutoff=0.5)
            hint = f"did you mean {', '.join(close)}?" if close else f"rows: {', '.join(known)}"
            raise ValueError(f"--rows: no row {name!r}; {hint}")
        if chosen.count(name) > 1:
            raise ValueError(f"--rows: {name} is given twice")
    return tuple(known[name] for name in chosen)


def check_points(points: int) -> None:
    """A ``ValueError`` unless ``points`` is odd and at least 3: both ends and the middle."""
    if points < 3 or points % 2 == 0:
        raise ValueError(
            f"--points {points}: give an odd number, at least 3 (the ends and the middle)"
        )


def values(low: float, high: float, points: int) -> list[float]:
    """``points`` evenly spaced values from ``low`` to ``high``, the ends exactly those."""
    x = np.round(np.linspace(low, high, points), 9)
    x[0], x[-1] = low, high
    return [float(v) for v in x]


def sweep(
    rows: Sequence[Row] = ROWS,
    points: int = DEFAULT_POINTS,
    base: str | Path = BASE,
    *,
    workers: int = 0,
    progress: Progress | None = None,
) -> pd.DataFrame:
    """Fly every row at ``points`` values (odd: the ends and the middle included) from the base
    scenario, in this process (``workers`` 0: the fastest for a few hundred runs, as a run
    costs less than a worker's start) or on ``workers`` campaign worker processes (each run
    then stopped at the time limit), and return the table of ``COLUMNS``, one row per run. A
    run that fails, or whose nominal cannot be designed, or whose value is invalid, is a row
    with its reason; a row whose range end is measured on a base run that did not measure it
    is one row ``not_swept``. A row whose key changes nothing the base flies (its ends and
    middle pack the same arrays) is a ``ConfigError`` naming it, before anything flies."""
    check_points(points)
    scenario, vehicle = load_scenario(base)
    reference = simulate(scenario, vehicle).metrics if _needs(rows) else {}
    plan: list[tuple[Row, float, list[float]]] = []
    records: list[dict[str, Any]] = []
    for row in rows:
        low = _end(row.low, reference)
        if low is None:
            records.append(_not_swept(row, scenario, reference))
        else:
            xs = values(low, row.high, points)
            context = override(scenario, **nest(row.extra))
            check_effect(context, {row.key: [low, xs[points // 2], row.high]}, f"row {row.name}")
            plan.append((row, low, xs))
    chunks, first = [], 0
    for row, _, xs in plan:
        columns = {row.key: xs, **{k: [v] * len(xs) for k, v in row.extra.items()}}
        chunks.append(Chunk(list(range(first, first + len(xs))), columns))
        first += len(xs)
    results: dict[int, dict[str, Any]] = {}
    failed = 0

    def done(chunk: Chunk, rows_done: list[dict[str, Any]]) -> None:
        nonlocal failed
        results.update((r["case"], r) for r in rows_done)
        failed += sum(1 for r in rows_done if not r.get("success"))
        if progress is not None:
            progress(Tick("runs", len(results), first, failed))

    if progress is not None:
        progress(Tick("runs", 0, first))
    job = Job(job_scenario(scenario), "envelope", 0, TIME_LIMIT_S, core_digest())
    if workers == 0:
        for chunk in chunks:
            done(chunk, run_chunk(job, chunk))
    elif chunks:
        run_local(job, iter(chunks), min(workers, len(chunks)), done)
    for (row, low, xs), chunk in zip(plan, chunks, strict=True):
        for point, (case, value) in enumerate(zip(chunk.cases, xs, strict=True)):
            records.append(_record(row, point, value, low, results[case], scenario, vehicle))
    order = {row.name: i for i, row in enumerate(rows)}
    records.sort(key=lambda r: (order[r["row"]], r["point"]))
    return pa.Table.from_pylist(records, schema=SCHEMA).to_pandas()


def _needs(rows: Sequence[Row]) -> bool:
    return any(isinstance(row.low, Need) for row in rows)


def _end(end: float | Need, reference: dict[str, Any]) -> float | None:
    """A range end: a number, or measured on the base run (None if it was not measured)."""
    if not isinstance(end, Need):
        return float(end)
    measured = reference.get(end.metric)
    return None if measured is None else float(measured) * end.factor


def _placed(
    row: Row, point: int, value: float | None, low: float | None, sc: Scenario
) -> dict[str, Any]:
    return {
        "row": row.name,
        "key": row.key,
        "label": row.label,
        "unit": row.unit,
        "point": point,
        "value": value,
        "low": low,
        "high": row.high,
        "base_value": float(value_at(sc, row.key)),
    }


def _not_swept(row: Row, scenario: Scenario, reference: dict[str, Any]) -> dict[str, Any]:
    assert isinstance(row.low, Need)
    why = reference.get("failure_reason") or "no reason given"
    return _placed(row, 0, None, None, scenario) | {
        "success": False,
        "outcome": "failure",
        "status": NOT_SWEPT,
        "failure_reason": f"not swept: the base run measured no {row.low.metric} ({why})",
    }


def _record(
    row: Row,
    point: int,
    value: float,
    low: float,
    run: dict[str, Any],
    scenario: Scenario,
    vehicle: Vehicle,
) -> dict[str, Any]:
    """One run's row from its campaign row (``run``): where it is, its verdict, its metrics
    and the margins derived from them against the limits of its runway and vehicle."""
    m = {name: run.get(name) for name in _METRICS}
    m["success"] = bool(m["success"])

    def at(key: str) -> float:
        return float(value if key == row.key else row.extra.get(key, value_at(scenario, key)))

    def fraction(x: float | None, limit: float) -> float | None:
        return None if x is None else x / limit

    acts = vehicle.actuators
    X_lof = m["X_liftoff_m"]
    return (
        _placed(row, point, value, low, scenario)
        | m
        | {
            "Y_excursion_m": 0.5 * (at("runway.width_m") - vehicle.gear.b_w_m),
            "delta_e_limit_fraction": fraction(m["max_abs_delta_e_deg"], acts.elevator.max_deg),
            "delta_r_limit_fraction": fraction(m["max_abs_delta_r_deg"], acts.rudder.max_deg),
            "runway_left_m": None if X_lof is None else at("runway.length_m") - X_lof,
        }
    )


# ------------------------------------------------------------------------------ verdicts ----
@dataclass(frozen=True)
class Verdict:
    """One row of a swept table: its range, its failed points, the first failure going out
    from the base value (None if it passes) and the least margins over its runs."""

    row: str
    unit: str
    low: float | None
    high: float
    base_value: float
    points: int
    failures: int
    first_failure: float | None
    first_failure_reason: str | None
    min_tail_clearance_m: float | None
    max_abs_Y_ground_m: float | None
    delta_e_limit_fraction: float | None

    @property
    def passes(self) -> bool:
        """Every point of the row succeeded."""
        return self.failures == 0


def verdicts(table: pd.DataFrame) -> list[Verdict]:
    """The verdict of every row of ``table``, in its order; ties between failures as far from
    the base value go to the lower value."""
    out = []
    for name, runs in table.groupby("row", sort=False):
        failed = runs[~runs["success"]]
        first = None
        if len(failed):
            distance = (failed["value"] - failed["base_value"]).abs().fillna(np.inf)
            first = failed.loc[distance.sort_values(kind="stable").index[0]]
        out.append(
            Verdict(
                row=str(name),
                unit=str(runs["unit"].iloc[0]),
                low=_number(runs["low"].iloc[0]),
                high=float(runs["high"].iloc[0]),
                base_value=float(runs["base_value"].iloc[0]),
                points=len(runs),
                failures=len(failed),
                first_failure=None if first is None else _number(first["value"]),
                first_failure_reason=None if first is None else str(first["failure_reason"]),
                min_tail_clearance_m=_number(runs["min_tail_clearance_m"].min()),
                max_abs_Y_ground_m=_number(runs["max_abs_Y_ground_m"].max()),
                delta_e_limit_fraction=_number(runs["delta_e_limit_fraction"].max()),
            )
        )
    return out


def _number(x: Any) -> float | None:
    return None if pd.isna(x) else float(x)


def _g(x: float | None, unit: str = "-") -> str:
    """A number as the report writes it, with its unit; "–" if not measured."""
    return format_value(x) + ("" if x is None or unit == "-" else f" {unit}")


def findings(table: pd.DataFrame) -> list[str]:
    """The summary in sentences, every number from the table: which rows pass over their
    whole range, where each other row first fails and why, and the runway the base needs."""
    vs = verdicts(table)
    passing = [v.row for v in vs if v.passes]
    lines = [
        f"{len(passing)} of {len(vs)} rows pass over their whole required range "
        f"({sum(v.points for v in vs)} runs)" + (f": {', '.join(passing)}." if passing else ".")
    ]
    for v in vs:
        if v.passes:
            continue
        where = (
            "was not swept"
            if v.first_failure is None
            else f"fails at {v.failures} of {v.points} points from {_g(v.low, v.unit)} to "
            f"{_g(v.high, v.unit)}; the first failure out from the base value "
            f"{_g(v.base_value, v.unit)} is at {_g(v.first_failure, v.unit)}"
        )
        lines.append(f"{v.row} {where} ({v.first_failure_reason}).")
    runway = next(r for r in ROWS if r.low == RUNWAY_NEED)
    for v in vs:
        if v.row == runway.name and v.low is not None:
            lines.append(
                "The runway the closed loop needs is its ground roll: the base run lifts off "
                f"{_g(v.low / RUNWAY_NEED.factor, v.unit)} from brake release "
                f"({RUNWAY_NEED.metric}), so {v.row} is swept from {_g(v.low, v.unit)} "
                f"({(RUNWAY_NEED.factor - 1) * 100:.0f} % more) to {_g(v.high, v.unit)}."
            )
    return lines


VERDICT_HEADER = (
    "row",
    "range",
    "points",
    "failed",
    "first failure (reason)",
    "min tail clearance [m]",
    "max |Y| ground [m]",
    "max |delta_e| / limit",
)


def verdict_cells(table: pd.DataFrame) -> list[list[str]]:
    """The verdicts as text cells under ``VERDICT_HEADER``, for the summary and the report."""
    return [
        [
            v.row,
            f"{_g(v.low)} to {_g(v.high, v.unit)}",
            str(v.points),
            str(v.failures),
            "–" if v.passes else f"{_g(v.first_failure, v.unit)} ({v.first_failure_reason})",
            _g(v.min_tail_clearance_m),
            _g(v.max_abs_Y_ground_m),
            _g(v.delta_e_limit_fraction),
        ]
        for v in verdicts(table)
    ]


def summary_markdown(table: pd.DataFrame) -> str:
    """summary.md: the findings and the verdict of every row."""
    lines = ["# The envelope", "", *findings(table), ""]
    lines += ["| " + " | ".join(VERDICT_HEADER) + " |", "|" + "---|" * len(VERDICT_HEADER)]
    lines += [
        "| " + " | ".join(c.replace("|", "/") for c in row) + " |" for row in verdict_cells(table)
    ]
    return "\n".join(lines) + "\n"


# ------------------------------------------------------------------------------- folders ----
def write_envelope(table: pd.DataFrame, out: Path | str, *, force: bool = False) -> Path:
    """Write ``table`` as the envelope folder ``out``: envelope.parquet, figures/NAME.png,
    summary.md and manifest.json; an existing ``out`` is replaced only as
    ``results.check_output`` allows."""
    out = Path(out)
    with staged(out, "envelope", force=force) as stage:
        table.to_parquet(stage / TABLE, index=False, compression="zstd")
        (stage / "figures").mkdir()
        for spec in ENVELOPE_FIGURES:
            draw_envelope(spec, table).savefig(figure_path(stage, spec), dpi=90)
        (stage / SUMMARY).write_text(summary_markdown(table))
    return out


def load_envelope(folder: Path | str) -> pd.DataFrame:
    """The table of an envelope folder."""
    return pd.read_parquet(Path(folder) / TABLE)


def markdown_tables() -> tuple[str, str]:
    """The rows and the columns as Markdown tables, for docs/envelope.md."""
    rows = ["| row | key | must succeed over | also set |", "|---|---|---|---|"]
    for r in ROWS:
        unit = "" if r.unit == "-" else f" {r.unit}"
        low = (
            f"{r.low.factor:g} × the base's `{r.low.metric}`"
            if isinstance(r.low, Need)
            else f"{r.low:g}"
        )
        extra = ", ".join(f"`{k} = {v:g}`" for k, v in r.extra.items()) or "–"
        note = f" ({r.note})" if r.note else ""
        rows.append(f"| `{r.name}` | `{r.key}` | {low} to {r.high:g}{unit}{note} | {extra} |")
    columns = ["| column | unit | meaning |", "|---|---|---|"]
    columns += [f"| `{name}` | {unit} | {doc} |" for name, (unit, doc) in COLUMNS.items()]
    return "\n".join(rows), "\n".join(columns)


def _reproduce(out: Path, plan: Plan, progress: Progress) -> None:
    """The envelope at ``plan.envelope_points`` per row into ``out/FOLDER`` (none for a
    reduced run or 0 points), in this process: its core is loaded and its nominal designed."""
    points = 0 if plan.reduced else plan.envelope_points
    if points > 0:
        write_envelope(sweep(points=points), out / FOLDER)
    progress(Tick(f"swept the envelope at {points} points per row", 1, 1))


STUDY = Entry("envelope", "envelope", 30, _reproduce)
