"""The report's section of a field-length folder: its findings, the sweep and the figure."""

from __future__ import annotations

import html
from pathlib import Path

from rlv_takeoff.studies.field_length import FIGURE, FOLDER, load_field_length, summary_lines
from rlv_takeoff.views.html import html_table, png_file
from rlv_takeoff.views.sections import Section

COLUMNS = (
    ("condition", "runway"),
    ("V_EF_mps", "V_EF [m/s]"),
    ("V1_mps", "V1 [m/s]"),
    ("ASD_m", "ASD [m]"),
    ("AGD_field_m", "AGD [m]"),
    ("max_abs_Y_go_m", "max |Y| go [m]"),
)


def field_length_section(folder: Path | str) -> str:
    """The field-length folder ``folder`` as an HTML fragment."""
    folder = Path(folder)
    fl = load_field_length(folder)
    rows = fl.table[[name for name, _ in COLUMNS]].itertuples(index=False)
    return "\n".join(
        [
            f"<p>The takeoff field length of <code>{html.escape(fl.scenario)}</code> as FAR "
            "25.109 and 25.113 define it, flown in the 6-DOF: an outboard engine fails at "
            f"V_EF, is recognised {fl.summary['recognition_s']:g} s later "
            "(<code>decision.recognition_s</code>), and the takeoff is rejected "
            "(accelerate-stop, with 2 s at V1 added) or continued to 35 ft "
            "(accelerate-go); docs/field-length.md.</p>",
            *(f"<p class='ours'>{html.escape(line)}</p>" for line in summary_lines(fl)),
            html_table([label for _, label in COLUMNS], [list(row) for row in rows]),
            png_file(folder / FIGURE, "field length against V1"),
        ]
    )


def _render(out: Path) -> str | None:
    return field_length_section(out / FOLDER) if (out / FOLDER).is_dir() else None


SECTION = Section("field-length", "Beyond the paper: takeoff field length", _render)
