"""The report's section of the built-in scenarios beyond the paper: one row each, from their
results folders."""

from __future__ import annotations

from pathlib import Path

from rlv_takeoff.files.results import load_results
from rlv_takeoff.scenarios import BEYOND_SCENARIOS
from rlv_takeoff.studies.text import format_value
from rlv_takeoff.views.html import html_table
from rlv_takeoff.views.sections import Section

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


def beyond_section(folders: dict[str, Path]) -> str:
    """The scenarios ``folders`` (name: results folder) as an HTML fragment."""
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


def _render(out: Path) -> str | None:
    folders = {name: out / name for name in BEYOND_SCENARIOS if (out / name).is_dir()}
    return beyond_section(folders) if folders else None


SECTION = Section("beyond", "Beyond the paper: failures and disturbances", _render)
