"""The report's section of a baselines folder: what it compares, the summary, the figure."""

from __future__ import annotations

from pathlib import Path

from rlv_takeoff.studies.comparison import FIGURE, FOLDER, NUMBERS, load_baselines, summary
from rlv_takeoff.views.html import html_table, png_file
from rlv_takeoff.views.sections import Section


def baselines_section(folder: Path | str) -> str:
    """The baselines folder ``folder`` as an HTML fragment."""
    folder = Path(folder)
    s = summary(load_baselines(folder))
    rows = [
        [r["controller"], r["set"], r["success"], *(r[k] for k, _ in NUMBERS)]
        for _, r in s.iterrows()
    ]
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
            png_file(folder / FIGURE, "the controllers side by side"),
        ]
    )


def _render(out: Path) -> str | None:
    return baselines_section(out / FOLDER) if (out / FOLDER).is_dir() else None


SECTION = Section("baselines", "Beyond the paper: baselines", _render)
