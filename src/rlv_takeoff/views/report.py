"""report.html: one self-contained page (figures embedded) that sets each of the paper's
results next to ours, with the metrics of every scenario, the parameters and the deviations."""

from __future__ import annotations

import base64
import html
import json
from collections.abc import Sequence
from pathlib import Path

from rlv_takeoff import __version__
from rlv_takeoff.config import builtin_names, load_scenario
from rlv_takeoff.config.load import default_vehicle_text
from rlv_takeoff.files.results import RunResults, load_results
from rlv_takeoff.studies.paper import (
    CLAIMS,
    PAPER_CITATION,
    PAPER_SCENARIOS,
    deviations,
    finding,
    unsuccessful,
)
from rlv_takeoff.views.figures import ENVELOPE_FIGURES, FIGURES

DISPERSION = "paper-dispersion"  # the campaign folder of a reproduce output (reproduce.py)
ENVELOPE = "envelope"  # the envelope folder of a reproduce output (reproduce.py)
FIELD_LENGTH = "field-length"  # its field-length folder, of the nominal
BASELINES = "baselines"  # its folder of the controllers side by side
# the built-in scenarios beyond the paper that a reproduce output runs: failures, disturbances
BEYOND_SCENARIOS = (
    "engine-out-before-v1",
    "engine-out-after-v1",
    "wet-runway-rto",
    "gust-at-rotation",
    "turbulence-moderate",
)
BEYOND_KEYS = (
    ("outcome", "outcome"),
    ("decision", "decision"),
    ("V_EF_mps", "V_EF [m/s]"),
    ("V_recognition_mps", "V at decision [m/s]"),
    ("X_stop_m", "X stop [m]"),
    ("X_liftoff_m", "X_LOF [m]"),
    ("max_abs_Y_ground_m", "max |Y| ground [m]"),
    ("H_rms_error_m", "H err rms [m]"),
    ("min_tail_clearance_m", "min tail clearance [m]"),
)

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


def format_value(value: object) -> str:
    """A metric as a table cell: "–" when not measured, yes/NO, 3 significant digits."""
    if value is None:  # not measured
        return "–"
    if isinstance(value, bool):
        return "yes" if value else "NO"
    if isinstance(value, float):
        if abs(value) < 1e-9:  # rounding noise of a symmetric run
            return "0"
        return f"{value:.3g}" if abs(value) < 100 else f"{value:.1f}"
    return str(value)


def summary_rows(runs: dict[str, RunResults]) -> list[list[str]]:
    """One row per scenario: its name, then SUMMARY_KEYS."""
    return [
        [name] + [format_value(run.metrics.get(k)) for k, _ in SUMMARY_KEYS]
        for name, run in runs.items()
    ]


def write_report(runs: dict[str, RunResults], figures: dict[int, Path], out: Path) -> Path:
    """Write report.html into ``out`` from the runs and their drawn figures; a reduced run
    (``--t-end``) is titled as one."""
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
        png = base64.b64encode(figures[number].read_bytes()).decode()
        parts += [
            f"<h2>Fig. {number}: {html.escape(spec.title)}</h2>",
            f"<p class='claim'><b>Paper:</b> {html.escape(CLAIMS[number])}</p>",
            f"<p class='ours'><b>Ours:</b> {html.escape(finding(number, runs))}</p>",
            f"<img alt='Fig. {number}' src='data:image/png;base64,{png}'>",
        ]
    if (out / DISPERSION).is_dir():
        from rlv_takeoff.views.campaign import report_section  # scipy and the campaign figures

        parts += [
            "<h2>Beyond the paper: a Monte Carlo campaign</h2>",
            report_section(out / DISPERSION),
        ]
    if (out / ENVELOPE).is_dir():
        parts += ["<h2>Beyond the paper: the envelope</h2>", envelope_section(out / ENVELOPE)]
    beyond = {name: out / name for name in BEYOND_SCENARIOS if (out / name).is_dir()}
    if beyond:
        parts += [
            "<h2>Beyond the paper: failures and disturbances</h2>",
            beyond_section(beyond),
        ]
    if (out / FIELD_LENGTH).is_dir():
        parts += [
            "<h2>Beyond the paper: takeoff field length</h2>",
            field_length_section(out / FIELD_LENGTH),
        ]
    if (out / BASELINES).is_dir():
        parts += ["<h2>Beyond the paper: baselines</h2>", baselines_section(out / BASELINES)]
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
    path.write_text("\n".join(parts))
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


def html_table(header: Sequence[str], rows: Sequence[Sequence[str]]) -> str:
    """Text cells under ``header`` as an HTML table."""
    head = "".join(f"<th>{html.escape(label)}</th>" for label in header)
    body = "".join(
        "<tr>" + "".join(f"<td>{html.escape(c)}</td>" for c in row) + "</tr>" for row in rows
    )
    return f"<table><tr>{head}</tr>{body}</table>"


def envelope_section(folder: Path | str) -> str:
    """The envelope folder ``folder`` as an HTML fragment: what it sweeps, its findings, the
    verdict of every row and its figures, all from the folder's files."""
    from rlv_takeoff.studies.envelope import (  # here: envelope.py imports this module
        BASE,
        VERDICT_HEADER,
        figure_path,
        findings,
        load_envelope,
        verdict_cells,
    )

    folder = Path(folder)
    table = load_envelope(folder)
    points = table.groupby("row", sort=False)["point"].count()
    parts = [
        f"<p>Each of {len(points)} rows varies one scenario key alone from the "
        f"<code>{BASE}</code> scenario over the range the takeoff must succeed over, at "
        f"{points.max()} points from end to end, both ends and the middle included "
        "(docs/envelope.md says what each row and margin is).</p>",
        *(f"<p class='ours'>{html.escape(line)}</p>" for line in findings(table)),
        html_table(VERDICT_HEADER, verdict_cells(table)),
    ]
    for spec in ENVELOPE_FIGURES:
        png = base64.b64encode(figure_path(folder, spec).read_bytes()).decode()
        parts.append(
            f"<img alt='envelope: {html.escape(spec.ylabel)}' src='data:image/png;base64,{png}'>"
        )
    return "\n".join(parts)


def beyond_section(folders: dict[str, Path]) -> str:
    """The built-in scenarios beyond the paper, one row each, from their results folders."""
    rows = []
    for name, folder in folders.items():
        run = load_results(folder)
        description = run.config["scenario"]["description"]
        cells = [format_value(run.metrics.get(k)) for k, _ in BEYOND_KEYS]
        rows.append([name, description, *cells])
    return (
        "<p>Built-in scenarios with an engine failure, a rejected takeoff, a wet runway, a "
        "gust and turbulence, flown with the guidance and control on (docs/field-length.md, "
        "docs/disturbances.md). A rejected takeoff that stops on the runway is a safe "
        "outcome, <code>stopped</code>.</p>"
        + html_table(["scenario", "what", *(label for _, label in BEYOND_KEYS)], rows)
    )


def field_length_section(folder: Path | str) -> str:
    """A field-length folder as an HTML fragment: its findings, the sweep and the figure."""
    from rlv_takeoff.studies.field_length import FIGURE, load_field_length, summary_lines

    folder = Path(folder)
    fl = load_field_length(folder)
    columns = ("condition", "V_EF_mps", "V1_mps", "ASD_m", "AGD_field_m", "max_abs_Y_go_m")
    rows = [[format_value(v) for v in row] for row in fl.table[list(columns)].itertuples(False)]
    png = base64.b64encode((folder / FIGURE).read_bytes()).decode()
    return "\n".join(
        [
            f"<p>The takeoff field length of <code>{html.escape(fl.scenario)}</code> as FAR "
            "25.109 and 25.113 define it, flown in the 6-DOF: an outboard engine fails at "
            "V_EF, is recognised one second later, and the takeoff is rejected "
            "(accelerate-stop, with 2 s at V1 added) or continued to 35 ft "
            "(accelerate-go); docs/field-length.md.</p>",
            *(f"<p class='ours'>{html.escape(line)}</p>" for line in summary_lines(fl)),
            html_table(
                ["runway", "V_EF [m/s]", "V1 [m/s]", "ASD [m]", "AGD [m]", "max |Y| go [m]"], rows
            ),
            f"<img alt='field length against V1' src='data:image/png;base64,{png}'>",
        ]
    )


def baselines_section(folder: Path | str) -> str:
    """A baselines folder as an HTML fragment: what it compares, the summary, the figure."""
    from rlv_takeoff.studies.comparison import FIGURE, NUMBERS, load_baselines, summary

    folder = Path(folder)
    table = load_baselines(folder)
    s = summary(table)
    rows = [
        [r["controller"], r["set"], r["success"], *(format_value(r[k]) for k, _ in NUMBERS)]
        for _, r in s.iterrows()
    ]
    png = base64.b64encode((folder / FIGURE).read_bytes()).decode()
    return "\n".join(
        [
            "<p>Every pitch law (<code>control.pitch</code>) with the paper's lateral law, and "
            "every lateral law (<code>control.lateral</code>) with the paper's pitch law, on "
            "the paper's cases, the two ends of every envelope row and the first cases of "
            "<code>paper-dispersion</code>: the same cases, the same metrics "
            "(docs/controllers.md). Medians over the runs that measured a metric; the largest "
            "deflections are the worst run's; the loop's time per step is the whole run's "
            "wall time over its integration steps.</p>",
            html_table(["controller", "cases", "success", *(label for _, label in NUMBERS)], rows),
            f"<img alt='the controllers side by side' src='data:image/png;base64,{png}'>",
        ]
    )


def _controller_settings(runs: dict[str, RunResults]) -> str:
    run = runs.get("nominal") or next(iter(runs.values()))
    sc = run.config["scenario"]
    keys = ("control", "nominal", "guidance", "mpc", "lateral", "ground_effect", "run")
    return json.dumps({k: sc[k] for k in keys}, indent=2)
