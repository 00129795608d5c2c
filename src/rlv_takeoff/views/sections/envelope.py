"""The report's section of the envelope folder: what it sweeps, its findings, the verdict of
every row and its figures, all from the folder's files."""

from __future__ import annotations

import html
from pathlib import Path

from rlv_takeoff.studies.envelope import (
    BASE,
    FOLDER,
    VERDICT_HEADER,
    findings,
    load_envelope,
    verdict_cells,
)
from rlv_takeoff.studies.envelope_figures import ENVELOPE_FIGURES, figure_path
from rlv_takeoff.views.html import html_table, png_file
from rlv_takeoff.views.sections import Section


def envelope_section(folder: Path | str) -> str:
    """The envelope folder ``folder`` as an HTML fragment."""
    folder = Path(folder)
    table = load_envelope(folder)
    points = table.groupby("row", sort=False)["point"].count()
    return "\n".join(
        [
            f"<p>Each of {len(points)} rows varies one scenario key alone from the "
            f"<code>{BASE}</code> scenario over the range the takeoff must succeed over, at "
            f"{points.max()} points from end to end, both ends and the middle included "
            "(docs/envelope.md says what each row and margin is).</p>",
            *(f"<p class='ours'>{html.escape(line)}</p>" for line in findings(table)),
            html_table(VERDICT_HEADER, verdict_cells(table)),
            *(
                png_file(figure_path(folder, spec), f"envelope: {spec.ylabel}")
                for spec in ENVELOPE_FIGURES
            ),
        ]
    )


def _render(out: Path) -> str | None:
    return envelope_section(out / FOLDER) if (out / FOLDER).is_dir() else None


SECTION = Section("envelope", "Beyond the paper: the envelope", _render)
