"""The controllers side by side (docs/controllers.md, "Baselines"): every pitch and lateral law
flies the paper's cases, the ends of every envelope row and the first cases of the
paper-dispersion campaign, and the same metrics are measured on each: success, the tracking
errors, the largest deflections, the control effort and the loop's time per step."""

from __future__ import annotations

import time
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from rlv_takeoff.config import Scenario, Vehicle, load_scenario, override
from rlv_takeoff.core.layout import BETA_MIN_AIRSPEED_MPS
from rlv_takeoff.design.controllers import registered
from rlv_takeoff.files.results import staged
from rlv_takeoff.scenarios import PAPER_SCENARIOS
from rlv_takeoff.simulation.flight import Result, simulate
from rlv_takeoff.studies import Entry, Plan
from rlv_takeoff.studies.campaign import DISPERSION
from rlv_takeoff.studies.envelope import ROWS, values
from rlv_takeoff.studies.progress import Progress, Tick

PAPER_LAWS = ("impc", "mpc")  # the paper's pitch law and lateral law (control.lateral's default)
DISPERSION_RUNS = 50  # cases of the campaign per controller
SETS = ("paper", "envelope", "dispersion")
TABLE, SUMMARY, FIGURE = "baselines.parquet", "summary.md", "baselines.png"
FOLDER = "baselines"  # the folder of the controllers side by side in a reproduce output
REPRODUCE_RUNS = 20  # paper-dispersion cases per controller there


@dataclass(frozen=True)
class Controller:
    """A pair of laws by name: ``control.pitch`` and ``control.lateral``."""

    pitch: str
    lateral: str

    @property
    def name(self) -> str:
        return f"{self.pitch}/{self.lateral}"

    def settings(self) -> dict[str, Any]:
        """The scenario tables that select it."""
        return {"control": {"pitch": self.pitch, "lateral": self.lateral}}


def controllers() -> tuple[Controller, ...]:
    """The paper's pair, then every other built-in pitch law with the paper's lateral law,
    then every other built-in lateral law with the paper's pitch law (``design.controllers``;
    a user's law is not the comparison's to fly)."""
    paper = Controller(*PAPER_LAWS)
    pitch = [
        Controller(c.name, paper.lateral)
        for c in registered("pitch")
        if c.name != paper.pitch and c.builtin
    ]
    lateral = [
        Controller(paper.pitch, c.name)
        for c in registered("lateral")
        if c.name != paper.lateral and c.builtin
    ]
    return (paper, *pitch, *lateral)


def select(names: str | None) -> tuple[Controller, ...]:
    """The controllers named "pitch/lateral" (comma separated, each once); all of them for
    None."""
    known = {c.name: c for c in controllers()}
    if names is None:
        return tuple(known.values())
    chosen = [n.strip() for n in names.split(",") if n.strip()]
    unknown = [n for n in chosen if n not in known]
    if unknown or not chosen:
        raise ValueError(
            f"--controllers {names}: unknown {', '.join(unknown) or 'empty list'}; "
            f"known: {', '.join(known)}"
        )
    twice = sorted({n for n in chosen if chosen.count(n) > 1})
    if twice:  # it would fly every case twice and count each success twice
        raise ValueError(f"--controllers {names}: {', '.join(twice)} named more than once")
    return tuple(known[n] for n in chosen)


def _cases(dispersion_runs: int) -> Iterator[tuple[str, str, dict[str, Any]]]:
    """(set, case, overrides of the base): the paper's scenarios by name, then the two ends of
    every envelope row from ``nominal``, then the first cases of the dispersion campaign."""
    for name in PAPER_SCENARIOS:
        yield "paper", name, {"scenario": name}
    for row in ROWS:
        if not isinstance(row.low, float | int):
            continue  # a range end measured on a base run (the runway length): not an edge here
        for end, value in zip(("low", "high"), values(row.low, row.high, 3)[::2], strict=True):
            yield "envelope", f"{row.name}:{end}", {row.key: value, **row.extra}
    if dispersion_runs > 0:
        from rlv_takeoff.studies.campaign import load_spec  # scipy, SALib: only when needed
        from rlv_takeoff.studies.campaign.sampling import case_inputs

        campaign = load_spec(DISPERSION)
        inputs = case_inputs(campaign, np.arange(dispersion_runs))
        for i in range(dispersion_runs):
            yield "dispersion", str(i), {k: v[i].item() for k, v in inputs.items()}


def _flown(
    controller: Controller, overrides: dict[str, Any], t_end_s: float | None
) -> tuple[Scenario, Vehicle]:
    source = overrides.pop("scenario", "nominal")
    scenario, vehicle = load_scenario(source, overrides)
    extra = controller.settings()
    if t_end_s is not None:
        extra["run"] = {"t_end_s": min(t_end_s, scenario.run.t_end_s)}
    return override(scenario, **extra), vehicle


def measure(result: Result, wall_s: float) -> dict[str, Any]:
    """The comparison's metrics of one run: those of metrics.json it compares, the sideslip's
    rms (airspeed above 20 m/s), the rms rates of the elevator and the rudder (the control
    effort), and the wall time per integration step."""
    m = result.metrics
    out = {
        k: m.get(k)
        for k in (
            "success",
            "outcome",
            "failure_reason",
            "H_rms_error_m",
            "alpha_rms_error_deg",
            "max_abs_delta_e_deg",
            "max_abs_delta_r_deg",
            "max_abs_Y_ground_m",
        )
    }
    if not result.data.shape[0]:
        unmeasured = ("beta_rms_deg", "delta_e_rate_rms_deg_s", "delta_r_rate_rms_deg_s")
        return {**out, **dict.fromkeys((*unmeasured, "us_per_step"))}
    t = result.column("t_s")
    flowing = result.column("V_air_mps") > BETA_MIN_AIRSPEED_MPS
    beta = result.column("beta_deg")[flowing]
    rates = {}
    for name in ("delta_e", "delta_r"):
        keep = np.concatenate([[True], np.diff(t) > 0.0])  # event rows repeat a time
        rate = np.gradient(result.column(f"{name}_deg")[keep], t[keep])
        rates[f"{name}_rate_rms_deg_s"] = float(np.sqrt(np.mean(rate**2)))
    steps = t[-1] / result.scenario.run.dt_s
    return {
        **out,
        "beta_rms_deg": float(np.sqrt(np.mean(beta**2))) if beta.size else None,
        **rates,
        "us_per_step": 1e6 * wall_s / steps if steps > 0 else None,
    }


def compare(
    chosen: Sequence[Controller] | None = None,
    *,
    dispersion_runs: int = DISPERSION_RUNS,
    t_end_s: float | None = None,
    progress: Progress | None = None,
) -> pd.DataFrame:
    """Fly every case for every controller in this process; one row per run (``controller``,
    ``set``, ``case`` and ``measure``'s metrics). A run that fails is a row with its reason;
    a case a controller cannot even be set up for (a configuration error) too."""
    chosen = tuple(chosen or controllers())
    cases = list(_cases(dispersion_runs))
    rows: list[dict[str, Any]] = []
    total = len(chosen) * len(cases)
    for controller in chosen:
        for subset, case, overrides in cases:
            row: dict[str, Any] = {"controller": controller.name, "set": subset, "case": case}
            try:
                scenario, vehicle = _flown(controller, dict(overrides), t_end_s)
            except ValueError as exc:  # a ConfigError: this law cannot fly this case
                row.update(success=False, outcome="failure", failure_reason=str(exc))
            else:
                start = time.perf_counter()
                result = simulate(scenario, vehicle)
                row.update(measure(result, time.perf_counter() - start))
            rows.append(row)
            if progress is not None:
                progress(Tick("runs", len(rows), total))
    return pd.DataFrame(rows)


NUMBERS = (
    ("H_rms_error_m", "H rms [m]"),
    ("alpha_rms_error_deg", "α rms [deg]"),
    ("beta_rms_deg", "β rms [deg]"),
    ("max_abs_delta_e_deg", "max |δe| [deg]"),
    ("max_abs_delta_r_deg", "max |δr| [deg]"),
    ("delta_e_rate_rms_deg_s", "δe rate rms [deg/s]"),
    ("us_per_step", "loop [µs/step]"),
)


def summary(table: pd.DataFrame) -> pd.DataFrame:
    """One row per controller and set: successes of cases, then the median of each metric
    over the runs that measured it (the worst case of the deflections)."""
    out = []
    for (controller, subset), part in table.groupby(["controller", "set"], sort=False):
        row: dict[str, Any] = {
            "controller": controller,
            "set": subset,
            "success": f"{int(part['success'].eq(True).sum())}/{len(part)}",
        }
        for key, _ in NUMBERS:
            col = pd.to_numeric(part[key], errors="coerce").dropna() if key in part else None
            worst = key.startswith("max_")
            row[key] = None if col is None or col.empty else (col.max() if worst else col.median())
        out.append(row)
    return pd.DataFrame(out)


def summary_markdown(table: pd.DataFrame) -> str:
    """summary.md: the summary as a Markdown table, and what each column is."""
    s = summary(table)
    header = ["controller", "cases", "success", *(label for _, label in NUMBERS)]
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for _, r in s.iterrows():
        cells = [r["controller"], r["set"], r["success"]]
        cells += ["–" if pd.isna(r[k]) else f"{r[k]:.3g}" for k, _ in NUMBERS]
        lines.append("| " + " | ".join(cells) + " |")
    note = (
        "Medians over the runs that measured each metric; the largest deflections are the "
        "worst run's. The loop's time per step is the whole run's wall time (plant and "
        "laws) over its integration steps."
    )
    return "# The controllers side by side\n\n" + "\n".join(lines) + f"\n\n{note}\n"


def figure(table: pd.DataFrame) -> Figure:
    """Success per set, and the spread of the height error and the largest elevator, per
    controller."""
    names = list(dict.fromkeys(table["controller"]))
    fig = Figure(figsize=(12, 3.8))
    ax_s, ax_h, ax_e = fig.subplots(1, 3)
    width = 0.8 / len(SETS)
    for k, subset in enumerate(SETS):
        part = table[table["set"] == subset]
        rate = [part[part["controller"] == n]["success"].eq(True).mean() for n in names]
        ax_s.bar(np.arange(len(names)) + k * width, rate, width, label=subset)
    ax_s.set(xticks=np.arange(len(names)) + width, ylabel="success fraction", ylim=(0, 1.05))
    ax_s.set_xticklabels(names, rotation=30, ha="right")
    ax_s.legend(fontsize=8)
    for ax, key, label in (
        (ax_h, "H_rms_error_m", "H rms error [m]"),
        (ax_e, "max_abs_delta_e_deg", "max |δe| [deg]"),
    ):
        data = [
            pd.to_numeric(table[table["controller"] == n][key], errors="coerce").dropna()
            for n in names
        ]
        ax.boxplot([d.to_numpy() if len(d) else np.array([np.nan]) for d in data])
        ax.set_xticks(range(1, len(names) + 1), names, rotation=30, ha="right")
        ax.set(ylabel=label)
        ax.grid(True, alpha=0.3)
    ax_h.set_yscale("log")
    fig.suptitle("The controllers on the paper's cases, the envelope's ends and the dispersion")
    fig.tight_layout()
    return fig


def write_baselines(table: pd.DataFrame, out: Path | str, *, force: bool = False) -> Path:
    """The folder ``out``: the runs (baselines.parquet), summary.md and baselines.png."""
    out = Path(out)
    with staged(out, "baselines", force=force) as stage:
        table.to_parquet(stage / TABLE, index=False)
        (stage / SUMMARY).write_text(summary_markdown(table))
        figure(table).savefig(stage / FIGURE, dpi=90)
    return out


def load_baselines(folder: Path | str) -> pd.DataFrame:
    """The runs of a baselines folder."""
    return pd.read_parquet(Path(folder) / TABLE)


def _reproduce(out: Path, plan: Plan, progress: Progress) -> None:
    """The controllers side by side, ``REPRODUCE_RUNS`` dispersion cases each, into
    ``out/FOLDER`` (none for a reduced run)."""
    if not plan.reduced:
        write_baselines(compare(dispersion_runs=REPRODUCE_RUNS), out / FOLDER)
    progress(Tick("no baselines" if plan.reduced else "compared the controllers", 1, 1))


STUDY = Entry("baselines", "baselines", 60, _reproduce)
