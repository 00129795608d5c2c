"""Takeoff field length as FAR 25.109 and 25.113 define it, flown in the 6-DOF with the guidance
and control on (docs/field-length.md): for an engine failing at V_EF, the accelerate-stop and
the accelerate-go distances against the decision speed V1, the all-engines distance x 1.15,
the balanced V1 and field length, and the V_MCG check of FAR 25.149(e); dry and wet."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from matplotlib.figure import Figure
from scipy.optimize import brentq

from rlv_takeoff.config import Scenario, Vehicle, load_scenario, override
from rlv_takeoff.core.layout import SCREEN_HEIGHT_M, Phase
from rlv_takeoff.files.results import staged
from rlv_takeoff.simulation.flight import Result, simulate
from rlv_takeoff.studies import Entry, Plan
from rlv_takeoff.studies.progress import Progress, Tick

SCREEN_WET_M = 4.57  # 15 ft: the screen of a wet runway's one-engine-out distance, FAR 25.113(b)
ALLOWANCE_S = 2.0  # FAR 25.109(a)(1)(iv): a distance of 2 s at V1 is added to the stop
AEO_FACTOR = 1.15  # FAR 25.113(a)(2): the all-engines distance to 35 ft times 1.15
V_MCG_DEVIATION_M = 9.1  # FAR 25.149(e): 30 ft off the centreline at most, no nose-wheel steering
BALANCE_TOL_M = 1.0  # the balanced V1 is solved until accelerate-stop and -go differ by less
CONDITIONS = ("dry", "wet")
DEFAULT_POINTS = 9
V_EF_LOW = 0.4  # the sweep starts at this fraction of V_R
# The sweep ends at the highest V_EF whose failure is still recognised before V_R (the stop
# rejects any failure recognised below V_R): V_R less the airspeed gained while the failure is
# recognised, measured on one run failing at V_EF_PROBE x V_R; the gain grows a little as V_EF
# moves up from the probe, hence GAIN_MARGIN, and the top stays TOP_MARGIN_MPS below V_R.
V_EF_PROBE = 0.8
GAIN_MARGIN = 1.05
TOP_MARGIN_MPS = 0.5
TABLE, SUMMARY, FIGURE = "field-length.parquet", "field-length.json", "field-length.png"
FOLDER = "field-length"  # the field-length folder of a reproduce output, of the nominal


def screen_distance(result: Result, height: float) -> float | None:
    """X [m] where the CG first climbs ``height`` above its rest height after the (last)
    lift-off, interpolated between log rows (a row per step: ``_Runs.fly``); None if it never
    does."""
    col = {n: result.data[:, i] for i, n in enumerate(result.columns)}
    lof = next((e for e in reversed(result.events) if e["event"] == "liftoff"), None)
    if lof is None:
        return None
    after = np.nonzero((col["t_s"] >= lof["t_s"]) & (col["H_m"] >= height))[0]
    if not after.size or after[0] == 0:
        return None
    i = int(after[0])
    H0, H1, X0, X1 = col["H_m"][i - 1], col["H_m"][i], col["X_m"][i - 1], col["X_m"][i]
    return float(X0 + (X1 - X0) * (height - H0) / (H1 - H0)) if H1 > H0 else float(X1)


def _deviation(result: Result) -> float | None:
    """The largest lateral deviation [m] on the runway after the engine failure, from where
    the vehicle was when it failed; None without a failure."""
    failed = next((e for e in result.events if e["event"] == "engine_failure"), None)
    if failed is None:
        return None
    col = {n: result.data[:, i] for i, n in enumerate(result.columns)}
    on_ground = (col["t_s"] >= failed["t_s"]) & (col["phase"] != Phase.AIRBORNE)
    return float(np.abs(col["Y_m"][on_ground] - failed["Y_m"]).max(initial=0.0))


@dataclass
class FieldLength:
    """The sweep (one row per V_EF and runway condition) and what follows from it."""

    scenario: str
    table: pd.DataFrame
    summary: dict[str, Any] = field(default_factory=dict)


class _Runs:
    """The runs of one scenario: a stop and an all-engines stop at V1 by V_EF and runway
    condition, and a go by V_EF (it is flown on the scenario's runway whatever the condition
    of the stop), each flown once."""

    def __init__(self, scenario: Scenario, vehicle: Vehicle, progress: Progress | None) -> None:
        self.base, self.vehicle, self.progress, self.count = scenario, vehicle, progress, 0
        self._points: dict[tuple[float, str], dict[str, Any]] = {}
        self._go: dict[float, Result] = {}
        self.aeo = self.fly(scenario)
        self.V_R = self.aeo.metrics["V_R_nominal_mps"]

    def fly(self, scenario: Scenario, **sections: Any) -> Result:
        # the distances are read off the rows: a row per step, whatever the scenario logs
        sections["run"] = {"log_every_steps": 1}
        result = simulate(override(scenario, **sections), self.vehicle)
        self.count += 1
        if self.progress is not None:
            self.progress(Tick("runs", self.count))
        return result

    def go(self, V_EF: float) -> Result:
        """The continued takeoff after a failure at V_EF (V1 = 0), flown once."""
        if V_EF not in self._go:
            self._go[V_EF] = self.fly(
                self.base, faults={"engine_out_V_mps": V_EF}, decision={"V1_mps": 0.0}
            )
        return self._go[V_EF]

    def field_row(self, V_EF: float, condition: str) -> dict[str, Any]:
        """``point`` with the distances the field length compares: ``ASD_m`` (FAR 25.109(a);
        wet, the greater of the wet and the dry one, (b)) and ``AGD_field_m`` (``_agd``);
        None where a run did not stop or did not climb."""
        row = dict(self.point(V_EF, condition))
        asd = _asd(row)
        if condition == "wet":
            dry = _asd(self.point(V_EF, "dry"))
            asd = None if asd is None or dry is None else max(asd, dry)
        row["ASD_m"], row["AGD_field_m"] = asd, _agd(row, condition)
        return row

    def point(self, V_EF: float, condition: str) -> dict[str, Any]:
        """One V_EF on a runway ``condition``, flown once and then remembered: the engine
        fails, is recognised, and the takeoff is rejected (V1 = V_R: any failure recognised
        before it stops) or continued (V1 = 0); the all-engines stop of FAR 25.109(a)(2)
        rejects at the same V1 with no failure."""
        if (V_EF, condition) in self._points:
            return self._points[V_EF, condition]
        fault = {"engine_out_V_mps": V_EF}
        runway = {"condition": condition}
        stop = self.fly(self.base, faults=fault, decision={"V1_mps": self.V_R}, runway=runway)
        go = self.go(V_EF)
        m, g = stop.metrics, go.metrics
        V1 = m["V_recognition_mps"]
        row: dict[str, Any] = {
            "condition": condition,
            "V_EF_mps": V_EF,
            "V1_mps": V1,
            "stop_outcome": m["outcome"],
            "go_outcome": g["outcome"],
            "ASD_oei_m": None,
            "ASD_aeo_m": None,
            "AGD_m": screen_distance(go, SCREEN_HEIGHT_M),
            "AGD_15ft_m": screen_distance(go, SCREEN_WET_M),
            "max_abs_Y_go_m": _deviation(go),
        }
        if m["outcome"] == "stopped":
            allowance = ALLOWANCE_S * _ground_speed(stop, "recognition")
            row["ASD_oei_m"] = m["X_stop_m"] + allowance
            aeo = self.fly(
                self.base,
                faults={"engine_out_V_mps": V1, "engine_thrust_left": 1.0},
                decision={"V1_mps": self.V_R, "recognition_s": 0.0},
                runway=runway,
            ).metrics
            if aeo["outcome"] == "stopped":
                row["ASD_aeo_m"] = aeo["X_stop_m"] + allowance
        self._points[V_EF, condition] = row
        return row


def _ground_speed(result: Result, event: str) -> float:
    return float(next(e["V_mps"] for e in result.events if e["event"] == event))


def _asd(row: dict[str, Any]) -> float | None:
    """FAR 25.109(a): the greater of the engine-out and the all-engines accelerate-stop."""
    values = [v for v in (row["ASD_oei_m"], row["ASD_aeo_m"]) if v is not None]
    return max(values) if len(values) == 2 else None


def _agd(row: dict[str, Any], condition: str) -> float | None:
    """FAR 25.113: the engine-out distance to 35 ft; wet, the greater of it and 15 ft's."""
    if condition == "wet" and row["AGD_15ft_m"] is not None and row["AGD_m"] is not None:
        return max(row["AGD_m"], row["AGD_15ft_m"])
    return row["AGD_m"]


def field_length(
    scenario: Scenario,
    vehicle: Vehicle,
    *,
    conditions: tuple[str, ...] = CONDITIONS,
    points: int = DEFAULT_POINTS,
    progress: Progress | None = None,
) -> FieldLength:
    """Sweep V_EF from 0.4 V_R to the highest V_EF recognised before V_R (``points`` values)
    on each runway condition; solve the balanced V1 where the accelerate-stop and the
    accelerate-go distances cross; bisect V_MCG. A wet accelerate-stop is the greater of the
    dry and the wet one (FAR 25.109(b))."""
    if scenario.control.mode != "closed-loop":
        raise ValueError(
            f'{scenario.name}: control.mode = "{scenario.control.mode}"; the field length is '
            'flown by the closed loop (control.mode = "closed-loop"), whose guidance carries '
            "the takeoff on after an engine failure"
        )
    runs = _Runs(scenario, vehicle, progress)
    if runs.aeo.metrics["outcome"] != "success":
        raise ValueError(
            f"{scenario.name}: the all-engines takeoff does not succeed "
            f"({runs.aeo.metrics['failure_reason']}); there is no field length to compute"
        )
    aeo_35 = screen_distance(runs.aeo, SCREEN_HEIGHT_M)
    assert aeo_35 is not None  # a successful takeoff climbs past the screen
    probe = V_EF_PROBE * runs.V_R
    grid = np.linspace(
        V_EF_LOW * runs.V_R, top_V_EF(runs.V_R, probe, runs.point(probe, "dry")["V1_mps"]), points
    )
    rows: list[dict[str, Any]] = []
    summary: dict[str, Any] = {
        "scenario": scenario.name,
        "V_R_mps": runs.V_R,
        "AEO_screen_m": aeo_35,
        "TOD_aeo_m": AEO_FACTOR * aeo_35,
        "recognition_s": scenario.decision.recognition_s,
    }
    for condition in conditions:
        part = [runs.field_row(float(V), condition) for V in grid]
        rows += part
        summary[condition] = _balance(runs, part, condition, summary["TOD_aeo_m"])
    summary["V_MCG"] = _v_mcg(runs, float(grid[0]), float(grid[-1]))
    summary["runs"] = runs.count
    return FieldLength(scenario.name, pd.DataFrame(rows), summary)


def top_V_EF(V_R: float, V_EF: float, V1: float | None) -> float:
    """The highest V_EF the sweep flies: V_R less ``GAIN_MARGIN`` times the airspeed gained
    while a failure at ``V_EF`` was recognised (``V1`` the airspeed at the recognition; None
    if it was not recognised: no gain), and ``TOP_MARGIN_MPS`` below that."""
    gain = 0.0 if V1 is None else V1 - V_EF
    return V_R - GAIN_MARGIN * gain - TOP_MARGIN_MPS


def _balance(
    runs: _Runs, rows: list[dict[str, Any]], condition: str, tod_aeo: float
) -> dict[str, Any]:
    """The balanced V1 of one condition (brentq on ASD - AGD over V_EF), its field length,
    and the field length required at the best V1 when the two distances never cross."""
    V = [r["V_EF_mps"] for r in rows]
    diff = [
        None if r["ASD_m"] is None or r["AGD_field_m"] is None else r["ASD_m"] - r["AGD_field_m"]
        for r in rows
    ]
    out: dict[str, Any] = {"balanced": False, "V1_balanced_mps": None, "BFL_m": None}
    bracket = next(
        (
            (V[i], V[i + 1])
            for i in range(len(V) - 1)
            if diff[i] is not None and diff[i + 1] is not None and diff[i] * diff[i + 1] <= 0.0  # type: ignore[operator]
        ),
        None,
    )
    if bracket is not None:
        cache: dict[float, dict[str, Any]] = {}

        def f(v: float) -> float:
            row = cache[v] = runs.field_row(v, condition)
            if row["ASD_m"] is None or row["AGD_field_m"] is None:
                raise ValueError(f"at V_EF = {v:.2f} m/s a run did not stop or did not climb")
            return float(row["ASD_m"] - row["AGD_field_m"])

        V_EF = brentq(f, *bracket, xtol=1e-4)
        row = cache[min(cache, key=lambda v: abs(v - V_EF))]
        out.update(
            balanced=True,
            V_EF_balanced_mps=float(V_EF),
            V1_balanced_mps=row["V1_mps"],
            BFL_m=row["ASD_m"],
            AGD_at_balance_m=row["AGD_field_m"],
            balance_residual_m=float(row["ASD_m"] - row["AGD_field_m"]),
        )
        required = max(row["ASD_m"], row["AGD_field_m"], tod_aeo)
        out["field_length_m"], out["V1_mps"] = required, row["V1_mps"]
        return out
    # no crossing: the best V1 is an end of the range
    valid = [
        (max(r["ASD_m"], r["AGD_field_m"], tod_aeo), r["V1_mps"], r["ASD_m"] < r["AGD_field_m"])
        for r in rows
        if r["ASD_m"] is not None and r["AGD_field_m"] is not None
    ]
    if valid:  # the shortest; of equals, the highest V1 (the fewest go decisions)
        best = min(valid, key=lambda v: (round(v[0], 6), -v[1]))
        out["field_length_m"], out["V1_mps"] = best[0], best[1]
        out["limited_by"] = (
            "accelerate-go: the stop is shorter at every V1 up to V_R"
            if all(v[2] for v in valid)
            else "accelerate-stop: the stop is longer at every V1 swept"
        )
    return out


def _v_mcg(runs: _Runs, low: float, high: float) -> dict[str, Any]:
    """FAR 25.149(e): the lowest V_EF at which the continued takeoff, with the nose wheel
    castoring from the failure (no nose-wheel steering), stays within 9.1 m of where it was
    when the engine failed; bisected to 0.5 m/s between the ends of the sweep."""

    def deviation(V_EF: float) -> float:
        result = runs.fly(
            runs.base,
            faults={
                "engine_out_V_mps": V_EF,
                "nose_wheel": {"mode": "free", "with_engine_failure": True},
            },
            decision={"V1_mps": 0.0},
        )
        d = _deviation(result)  # a runway excursion ends it at the excursion distance
        return math.inf if d is None else d

    lo, hi = low, high
    d_lo, d_hi = deviation(lo), deviation(hi)
    out: dict[str, Any] = {"deviation_limit_m": V_MCG_DEVIATION_M, "V_MCG_mps": None}
    if d_lo <= V_MCG_DEVIATION_M:
        out.update(V_MCG_mps=None, V_MCG_below_mps=lo, deviation_at_low_m=d_lo)
        return out
    if d_hi > V_MCG_DEVIATION_M:
        out.update(V_MCG_above_mps=hi, deviation_at_high_m=d_hi)
        return out
    while hi - lo > 0.5:
        mid = 0.5 * (lo + hi)
        d_mid = deviation(mid)
        if d_mid <= V_MCG_DEVIATION_M:
            hi, d_hi = mid, d_mid
        else:
            lo = mid
    out.update(V_MCG_mps=hi, deviation_m=d_hi)
    return out


# ------------------------------------------------------------------------------ outputs ----
def figure(fl: FieldLength) -> Figure:
    """Distances against V1, one panel per runway condition: accelerate-stop, accelerate-go,
    the all-engines distance x 1.15, and the balanced point."""
    conditions = list(dict.fromkeys(fl.table["condition"]))
    fig = Figure(figsize=(6 * len(conditions), 4.2))
    axes = fig.subplots(1, len(conditions), squeeze=False)
    for ax, condition in zip(axes[0], conditions, strict=True):
        part = fl.table[fl.table["condition"] == condition].sort_values("V1_mps")
        ax.plot(part["V1_mps"], part["ASD_m"], "o-", label="accelerate-stop")
        ax.plot(part["V1_mps"], part["AGD_field_m"], "s-", label="accelerate-go (one engine out)")
        ax.axhline(fl.summary["TOD_aeo_m"], color="k", ls="--", label="all engines × 1.15")
        s = fl.summary[condition]
        if s["balanced"]:
            ax.plot(s["V1_balanced_mps"], s["BFL_m"], "r*", ms=14, label="balanced")
        ax.set(xlabel="V1 [m/s] (airspeed)", ylabel="distance [m]", title=f"{condition} runway")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(f"{fl.scenario}: field length against V1")
    fig.tight_layout()
    return fig


def summary_lines(fl: FieldLength) -> list[str]:
    """The findings, one sentence each, for the CLI, the report and summary files."""
    s, lines = fl.summary, []
    lines.append(
        f"All engines: {s['AEO_screen_m']:.0f} m to 35 ft, × 1.15 = {s['TOD_aeo_m']:.0f} m; "
        f"V_R = {s['V_R_mps']:.1f} m/s."
    )
    for condition in CONDITIONS:
        c = s.get(condition)
        if c is None:
            continue
        if c["balanced"]:
            lines.append(
                f"{condition.capitalize()}: balanced V1 = {c['V1_balanced_mps']:.2f} m/s, balanced "
                f"field length {c['BFL_m']:.0f} m (stop − go = {c['balance_residual_m']:+.2f} m); "
                f"field length required {c['field_length_m']:.0f} m."
            )
        elif "field_length_m" in c:
            lines.append(
                f"{condition.capitalize()}: no balanced V1 below V_R ({c['limited_by']}); field "
                f"length required {c['field_length_m']:.0f} m at V1 = {c['V1_mps']:.1f} m/s."
            )
    v = s["V_MCG"]
    if v["V_MCG_mps"] is not None:
        lines.append(
            f"V_MCG = {v['V_MCG_mps']:.1f} m/s: from there up the continued takeoff without "
            f"nose-wheel steering stays within {V_MCG_DEVIATION_M} m (FAR 25.149(e))."
        )
    elif "V_MCG_below_mps" in v:
        lines.append(
            f"V_MCG is below {v['V_MCG_below_mps']:.1f} m/s, the lowest V_EF swept "
            f"({v['deviation_at_low_m']:.1f} m of deviation there)."
        )
    else:
        lines.append(
            f"V_MCG is above {v['V_MCG_above_mps']:.1f} m/s: the deviation exceeds "
            f"{V_MCG_DEVIATION_M} m at every V_EF swept."
        )
    return lines


def write_field_length(fl: FieldLength, out: Path | str, *, force: bool = False) -> Path:
    """The field-length folder ``out``: the sweep (field-length.parquet), the summary
    (field-length.json), the figure (field-length.png)."""
    out = Path(out)
    with staged(out, "field-length", force=force) as stage:
        fl.table.to_parquet(stage / TABLE, index=False)
        (stage / SUMMARY).write_text(
            json.dumps({**fl.summary, "findings": summary_lines(fl)}, indent=1) + "\n"
        )
        figure(fl).savefig(stage / FIGURE, dpi=90)
    return out


def load_field_length(folder: Path | str) -> FieldLength:
    """A field-length folder read back."""
    folder = Path(folder)
    summary = json.loads((folder / SUMMARY).read_text())
    summary.pop("findings", None)
    return FieldLength(summary["scenario"], pd.read_parquet(folder / TABLE), summary)


def _reproduce(out: Path, plan: Plan, progress: Progress) -> None:
    """The field length of the nominal into ``out/FOLDER`` (none for a reduced run)."""
    if not plan.reduced:
        nominal, vehicle = load_scenario("nominal")
        write_field_length(field_length(nominal, vehicle), out / FOLDER)
    progress(Tick("no field length" if plan.reduced else "computed the field length", 1, 1))


STUDY = Entry("field-length", "field-length", 50, _reproduce)
