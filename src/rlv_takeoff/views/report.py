"""report.html: one self-contained page (figures embedded) that sets each of the paper's
results next to ours, with the metrics of every scenario, the parameters and the deviations."""

from __future__ import annotations

import html
import json
from pathlib import Path

from rlv_takeoff import __version__
from rlv_takeoff.config import builtin_names, load_scenario
from rlv_takeoff.config.load import default_vehicle_text
from rlv_takeoff.files.results import RunResults, write_atomic
from rlv_takeoff.scenarios import PAPER_SCENARIOS
from rlv_takeoff.studies import studies
from rlv_takeoff.studies.paper import CLAIMS, PAPER_CITATION, deviations, finding, unsuccessful
from rlv_takeoff.studies.text import format_value
from rlv_takeoff.views.figures import FIGURES
from rlv_takeoff.views.html import html_table, png_file
from rlv_takeoff.views.sections import sections

SUMMARY_KEYS = (
    ("success", "success"),
    ("t_liftoff_s", "t_LOF [s]"),
    ("V_liftoff_mps", "V_LOF [m/s]"),
    ("X_liftoff_m", "X_LOF [m]"),
    ("t_H_safe_s", "t 500 m [s]"),
    ("H_rms_error_m", "H err rms [m]"),
    ("V_rms_error_mps", "V err rms [m/s]"),
    ("max_abs_alpha_correction_deg", "max |d alpha| [deg]"),
    ("max_abs_delta_e_deg", "max |delta_e| [deg]"),
    ("max_abs_Y_ground_m", "max |Y| ground [m]"),
    ("max_abs_beta_deg", "max |beta| [deg]"),
)

_CSS = """body{font-family:system-ui,sans-serif;max-width:1000px;margin:2em auto;color:#222}
table{border-collapse:collapse;font-size:0.85em}td,th{border:1px solid #ccc;padding:3px 6px}
th{background:#f0f0f0}img{max-width:100%}.claim{color:#555}.ours{background:#f6f9ff;
padding:0.4em 0.8em;border-left:3px solid #48c}.banner{background:#fff3e0;padding:0.6em
0.8em;border-left:4px solid #e65100;font-weight:bold}pre{background:#f7f7f7;padding:0.8em;
font-size:0.8em;overflow-x:auto}"""


def summary_rows(runs: dict[str, RunResults]) -> list[list[str]]:
    """One row per scenario: its name, then SUMMARY_KEYS."""
    return [
        [name] + [format_value(run.metrics.get(k)) for k, _ in SUMMARY_KEYS]
        for name, run in runs.items()
    ]


def write_report(runs: dict[str, RunResults], figures: dict[int, Path], out: Path) -> Path:
    """Write report.html into ``out`` (whole or not at all) from the runs and their drawn
    figures, then each study's section (views/sections/) in the studies' order where the
    study wrote into ``out``; a reduced run (``--t-end``) is titled as one."""
    title = (
        "a reduced run of the paper's scenarios, not a reproduction"
        if _reduced(runs)
        else "the paper's results reproduced"
    )
    parts = [
        f"<!doctype html><html><head><meta charset='utf-8'><title>rlv-takeoff: {title}"
        f"</title><style>{_CSS}</style></head><body>",
        f"<h1>rlv-takeoff: {title}</h1>",
        *(f"<p class='banner'>{html.escape(line)}</p>" for line in banner(runs)),
        f"<p>Made by <code>rlv-takeoff reproduce</code> (version {__version__}). Source: "
        f"{html.escape(PAPER_CITATION)}. The paper prints no data for its figures, so "
        "they cannot be overlaid: for each of its figures 7-17 this page quotes what the "
        "paper claims, draws the same quantities from our runs, and states what our runs "
        "measure. Every number below is computed from the results folders beside this "
        "file.</p>",
        "<h2>Scenarios</h2>",
        _table(runs),
    ]
    for number, spec in FIGURES.items():
        parts += [
            f"<h2>Fig. {number}: {html.escape(spec.title)}</h2>",
            f"<p class='claim'><b>Paper:</b> {html.escape(CLAIMS[number])}</p>",
            f"<p class='ours'><b>Ours:</b> {html.escape(finding(number, runs))}</p>",
            png_file(figures[number], f"Fig. {number}"),
        ]
    for study in studies():
        section = sections().get(study.name)
        fragment = None if section is None else section.render(out)
        if section is not None and fragment is not None:
            parts += [f"<h2>{html.escape(section.title)}</h2>", fragment]
    parts += ["<h2>Deviations from the paper</h2><ul>"]
    clocks = {name: run.config["scenario"]["guidance"]["clock"] for name, run in runs.items()}
    parts += [f"<li>{html.escape(d)}</li>" for d in deviations(clocks)]
    parts += [
        "</ul>",
        "<h2>Vehicle (default), with sources</h2>",
        f"<pre>{html.escape(default_vehicle_text())}</pre>",
        "<h2>Guidance and control settings (nominal scenario)</h2>",
        f"<pre>{html.escape(_controller_settings(runs))}</pre>",
        "</body></html>",
    ]
    path = out / "report.html"
    write_atomic(path, "\n".join(parts))
    return path


def _reduced(runs: dict[str, RunResults]) -> dict[str, float]:
    """The simulated time of each built-in scenario whose run was cut short (``--t-end``)."""
    builtins = set(builtin_names())
    return {
        name: run.config["scenario"]["run"]["t_end_s"]
        for name, run in runs.items()
        if name in builtins
        and run.config["scenario"]["run"]["t_end_s"] < load_scenario(name)[0].run.t_end_s
    }


def banner(runs: dict[str, RunResults]) -> list[str]:
    """Warnings for the top of the report: runs missing, cut short (``--t-end``) or failed,
    whose findings are withheld below."""
    lines = []
    missing = [name for name in PAPER_SCENARIOS if name not in runs]
    if missing:
        lines.append(f"Incomplete: no results of {', '.join(missing)}.")
    reduced = _reduced(runs)
    if reduced:
        caps = sorted(set(reduced.values()))
        lines.append(
            f"Reduced run: the simulated time of {len(reduced)} of {len(runs)} "
            f"scenarios was capped at {', '.join(f'{c:g}' for c in caps)} s "
            "(--t-end); this is not a reproduction of the paper."
        )
    failed = unsuccessful(runs)
    if failed:
        lines.append(
            f"{len(failed)} of {len(runs)} runs did not succeed ("
            + "; ".join(f"{name}: {why}" for name, why in failed.items())
            + "); the findings that need them are withheld."
        )
    return lines


def _table(runs: dict[str, RunResults]) -> str:
    return html_table(["scenario", *(label for _, label in SUMMARY_KEYS)], summary_rows(runs))


def _controller_settings(runs: dict[str, RunResults]) -> str:
    run = runs.get("nominal") or next(iter(runs.values()))
    sc = run.config["scenario"]
    keys = ("control", "nominal", "guidance", "mpc", "lateral", "ground_effect", "run")
    return json.dumps({k: sc[k] for k in keys}, indent=2)
