"""The envelope's figures (envelope.py): one per margin, each a panel per row of the
envelope, its runs against the row's key; drawn into the envelope folder with its table."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
from matplotlib.figure import Figure


@dataclass(frozen=True)
class EnvelopeFigure:
    """One figure of the envelope: ``column`` of its table against each row's
    key, one panel per row; ``limit`` is a line at the failure: a value, or a column of the
    table that holds it."""

    name: str
    column: str
    ylabel: str
    limit: float | str | None = None


ENVELOPE_FIGURES = (
    EnvelopeFigure("success", "success", "takeoff"),
    EnvelopeFigure("tail_clearance", "min_tail_clearance_m", "min tail clearance [m]", 0.0),
    EnvelopeFigure("lateral", "max_abs_Y_ground_m", "max |Y| on the ground [m]", "Y_excursion_m"),
    EnvelopeFigure("elevator", "delta_e_limit_fraction", "max |delta_e| / limit", 1.0),
)
ENVELOPE_COLUMNS = 4  # panels per line


def draw_envelope(spec: EnvelopeFigure, table: pd.DataFrame) -> Figure:
    """``spec`` for the envelope ``table``: per row, the runs against the key (successes
    blue, failures red crosses, a failure that did not measure the column a red tick at the
    bottom), the required range shaded, the base value dashed, the limit dotted."""
    groups = list(table.groupby("row", sort=False))
    ncols = min(ENVELOPE_COLUMNS, len(groups))
    nrows = -(-len(groups) // ncols)
    height = 2.3 * nrows + 0.7
    fig = Figure(figsize=(3.3 * ncols, height))
    axes = fig.subplots(nrows, ncols, squeeze=False)
    fig.subplots_adjust(
        left=0.07, right=0.98, bottom=0.45 / height, top=1 - 0.7 / height, wspace=0.35, hspace=0.7
    )  # a constrained layout of many axes is slow
    for ax in axes.flat[len(groups) :]:
        ax.set_visible(False)
    for i, (ax, (_, runs)) in enumerate(zip(axes.flat, groups, strict=False)):
        unit = runs["unit"].iloc[0]
        if i % ncols == 0:
            ax.set_ylabel(spec.ylabel, fontsize=7)
        ax.set_title(str(runs["label"].iloc[0]), fontsize=8)
        ax.set_xlabel(f"{runs['key'].iloc[0]}" + ("" if unit == "-" else f" [{unit}]"), fontsize=7)
        ax.tick_params(labelsize=7)
        ax.grid(True, alpha=0.3)
        if runs["value"].isna().all():
            reason = str(runs["failure_reason"].iloc[0])
            ax.text(
                0.5,
                0.5,
                reason,
                ha="center",
                va="center",
                wrap=True,
                fontsize=6,
                transform=ax.transAxes,
            )
            continue
        low, high = runs["low"].iloc[0], runs["high"].iloc[0]
        ax.axvspan(low, high, color="tab:green", alpha=0.08, lw=0, gid="required")
        ax.axvline(runs["base_value"].iloc[0], color="0.5", ls="--", lw=0.7, gid="base")
        x, y = runs["value"].to_numpy(float), runs[spec.column].to_numpy(float)  # success: 1/0
        ok, measured = runs["success"].to_numpy(bool), np.isfinite(y)
        ax.plot(x, y, "-", color="0.7", lw=0.8)
        ax.plot(x[ok & measured], y[ok & measured], "o", ms=4, color="tab:blue", gid="success")
        ax.plot(x[~ok & measured], y[~ok & measured], "x", ms=6, color="tab:red", gid="failure")
        ax.plot(
            x[~ok & ~measured],
            np.zeros((~ok & ~measured).sum()),
            "|",
            ms=10,
            color="tab:red",
            transform=ax.get_xaxis_transform(),
            gid="failure",
        )
        limit = runs[spec.limit].astype(float).max() if isinstance(spec.limit, str) else spec.limit
        if limit is not None and np.isfinite(limit):
            ax.axhline(limit, color="tab:red", ls=":", lw=0.8, gid="limit")
        pad = 0.05 * (high - low)
        ax.set_xlim(low - pad, high + pad)
        if spec.column == "success":
            ax.set_ylim(-0.3, 1.3)
            ax.set_yticks([0, 1], ["failed", "succeeded"])
    fig.suptitle(
        f"The envelope: {spec.ylabel} against each key, one at a time from the base "
        "(successes blue, failures red; required range shaded, base value dashed)",
        fontsize=9,
    )
    return fig


def figure_path(folder: Path, spec: EnvelopeFigure) -> Path:
    """Where an envelope folder holds the figure ``spec``."""
    return folder / "figures" / f"{spec.name}.png"
