"""OUT/report.html of a campaign, made from its files alone: success probability, failure
reasons, tolerance bounds and distributions of the key metrics, inputs against metrics,
sensitivities, the success map of a grid and the convergence of the success estimate. The
body is also an HTML fragment (``report_section``) for other reports to embed."""

from __future__ import annotations

import html
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from rlv_takeoff.files.results import OutputPathError, write_atomic
from rlv_takeoff.studies.campaign import runner, stats
from rlv_takeoff.studies.campaign.cases import NOT_SIMULATED
from rlv_takeoff.studies.campaign.spec import Campaign, CampaignSpec, stored_campaign
from rlv_takeoff.studies.campaign.store import (
    KIND,
    REPORT,
    case_folder,
    read_document,
    read_table,
)
from rlv_takeoff.studies.progress import Progress, Tick, quiet
from rlv_takeoff.views.html import html_table, png_figure

_CSS = """body{font-family:system-ui,sans-serif;max-width:1100px;margin:2em auto;color:#222}
table{border-collapse:collapse;font-size:0.85em;margin:0.5em 0}td,th{border:1px solid #ccc;
padding:3px 6px;text-align:right}th{background:#f0f0f0}td:first-child{text-align:left}
img{max-width:100%}.note{color:#555;font-size:0.9em}"""
_SCATTER_KEYS, _SCATTER_METRICS = 8, 6
REPORT_STEP = "report"  # the step of the report's parts in a campaign's ``Tick``s


def _measured(table: pd.DataFrame) -> list[tuple[str, str]]:
    return [(m, label) for m, label in stats.KEY_METRICS if m in table.columns]


def report_section(out: Path | str, progress: Progress = quiet) -> str:
    """The campaign report of the folder ``out`` as an HTML fragment (headings, tables and
    embedded figures), computed from its files; ``progress`` hears of each part made
    (``Tick("report", done, total)``)."""
    out = Path(out)
    campaign = stored_campaign(out)
    table = read_table(out)
    spec = campaign.spec
    parts = [
        f"<h2>Campaign '{html.escape(spec.name)}': {len(table):,} cases run</h2>",
        f"<p>{html.escape(spec.description)}</p>" if spec.description else "",
        _setup(campaign, table),
    ]
    if table.empty:
        progress(Tick(REPORT_STEP, 1, 1))
        return "\n".join([*parts, "<p>No case has finished yet.</p>"])
    makers: list[Callable[[], str]] = [
        lambda: _success(table),
        lambda: _metrics(table),
        lambda: png_figure(_distributions(table), "distributions"),
        lambda: _sensitivity(campaign, table),
        *([lambda: _grid(campaign, table)] if campaign.spec.grid else []),
        lambda: _kept(out, table) + _assumptions(),
    ]
    progress(Tick(REPORT_STEP, 0, len(makers)))
    for done, make in enumerate(makers, 1):
        parts.append(make())
        progress(Tick(REPORT_STEP, done, len(makers)))
    return "\n".join(p for p in parts if p)


def run_campaign(
    spec: Campaign | CampaignSpec | str | Path,
    out: Path | str | None = None,
    *,
    workers: int | None = None,
    scheduler: str | None = None,
    resume: bool = False,
    chunk_size: int | None = None,
    progress: Progress | None = None,
) -> pd.DataFrame:
    """Run a campaign (a built-in spec name, a TOML file or a spec) into the campaign folder
    ``out`` (a temporary one if None), write its report.html, and return its table, one row
    per case: ``studies.campaign.runner.run_campaign`` (its options, errors and ``progress``)
    with this report as its last step."""
    return runner.run_campaign(
        spec,
        out,
        workers=workers,
        scheduler=scheduler,
        resume=resume,
        chunk_size=chunk_size,
        progress=progress,
        report=write_report,
    )


def write_report(out: Path | str, progress: Progress = quiet) -> Path:
    """Write OUT/report.html (self-contained) from the campaign folder's files, telling
    ``progress`` of its parts (``report_section``)."""
    out = Path(out)
    read_document(out)
    name = html.escape(stored_campaign(out).spec.name)
    page = (
        f"<!doctype html><html><head><meta charset='utf-8'><title>rlv-takeoff {KIND}: "
        f"{name}</title><style>{_CSS}</style></head><body>\n{report_section(out, progress)}\n"
        "</body></html>\n"
    )
    path = out / REPORT
    try:
        write_atomic(path, page)
    except OSError as exc:  # a read-only folder, a full disk: one line, nothing left
        raise OutputPathError(f"{path}: cannot write it: {exc.strerror or exc}") from None
    return path


def _setup(campaign: Campaign, table: pd.DataFrame) -> str:
    spec = campaign.spec
    rows = [[key, _dispersion_text(d)] for key, d in spec.dispersions.items()]
    rows += [[key, f"grid: {', '.join(map(str, values))}"] for key, values in spec.grid.items()]
    rows += [
        [" & ".join(c.keys), f"Gaussian copula, correlation {c.matrix}"] for c in spec.correlations
    ]
    return (
        f"<p>{len(table)} of {campaign.n_cases} cases finished; base scenario "
        f"<code>{html.escape(spec.base)}</code>; sampling <code>{spec.sampling}</code>, "
        f"seed {spec.seed}; time limit {spec.time_limit_s:g} s per case.</p>"
        + html_table(["varied key", "how"], rows)
    )


def _dispersion_text(d: Any) -> str:
    fields = d.model_dump(exclude={"dist"}, exclude_none=True)
    return f"{d.dist}(" + ", ".join(f"{k}={v}" for k, v in fields.items()) + ")"


def _success(table: pd.DataFrame) -> str:
    flags = stats.success_flags(table)
    p = stats.proportion(int(flags.sum()), flags.size)
    reasons = stats.failure_reasons(table)
    text = (
        f"<h3>Success</h3><p><b>{p['k']} of {p['n']} takeoffs succeeded: "
        f"P = {p['p']:.4f}</b>; 95 % Wilson interval [{p['wilson'][0]:.4f}, "
        f"{p['wilson'][1]:.4f}], Clopper-Pearson (exact) [{p['exact'][0]:.4f}, "
        f"{p['exact'][1]:.4f}]. Cases that gave no simulation result "
        f"({', '.join(NOT_SIMULATED)}) count as failures.</p>"
    )
    if len(reasons):
        text += html_table(
            ["failure reason", "cases", "share"],
            [[r, int(c), c / flags.size] for r, c in reasons.items()],
        )
    return text + png_figure(_convergence(flags), "convergence of the success estimate")


def _convergence(flags: np.ndarray) -> Figure:
    c = stats.convergence(flags)
    fig = Figure(figsize=(7, 3))
    fig.subplots_adjust(left=0.1, right=0.98, bottom=0.17, top=0.9)  # no layout engine: slow
    ax = fig.add_subplot()
    ax.fill_between(c["n"], c["low"], c["high"], alpha=0.3, label="Wilson 95 %")
    ax.plot(c["n"], c["p"], label="estimate")
    ax.set(
        xscale="log",
        xlabel="cases N (in case order)",
        ylabel="success probability",
        title="Convergence of the success estimate",
    )
    ax.legend(loc="lower right")
    return fig


def _metrics(table: pd.DataFrame) -> str:
    header = [
        "metric",
        "n measured",
        "mean",
        "std",
        "min",
        *(f"p{q}" for q in stats.PERCENTILES),
        "max",
        "95/95 lower",
        "95/95 upper",
        "order m",
    ]
    rows = []
    for metric, label in stats.KEY_METRICS:
        if metric not in table.columns:
            rows.append([label, "not measured (no such metric yet)"] + [None] * (len(header) - 2))
            continue
        d = stats.describe_metric(table[metric].to_numpy(float))
        rows.append(
            [
                label,
                d["n"],
                *(d.get(k) for k in ["mean", "std", "min"]),
                *(d.get(f"p{q}") for q in stats.PERCENTILES),
                d.get("max"),
                d.get("lower_95_95"),
                d.get("upper_95_95"),
                d.get("wilks_order"),
            ]
        )
    return (
        "<h3>Key metrics</h3><p class='note'>Over the cases that measured each metric (a "
        "run that never lifted off has no lift-off distance): conditional on that. The "
        "95/95 bounds are distribution-free (Wilks): the m-th smallest and m-th largest "
        "value each bound 95 % of the population with 95 % confidence; none below 59 "
        "values.</p>" + html_table(header, rows)
    )


def _distributions(table: pd.DataFrame) -> Figure:
    """A histogram (failures stacked in red) over the empirical CDF of each key metric, the
    two on one scale, shown once below (every axis's ticks cost more than its bars)."""
    measured = _measured(table)
    flags = stats.success_flags(table)
    fig = Figure(figsize=(3.2 * len(measured), 5.2))
    fig.subplots_adjust(left=0.04, right=0.99, bottom=0.09, top=0.9, wspace=0.2, hspace=0.1)
    axes = fig.subplots(2, len(measured), squeeze=False)
    for j, (metric, label) in enumerate(measured):
        x = table[metric].to_numpy(float)
        ok = np.isfinite(x)
        if not ok.any():
            axes[0, j].set_title(f"{label}\n(not measured)", fontsize=8)
            continue
        bins = bin_edges(x[ok])
        axes[0, j].hist(
            [x[ok & flags], x[ok & ~flags]],
            bins=bins,
            stacked=True,
            color=["tab:blue", "tab:red"],
            label=["success", "failure"],
        )
        axes[0, j].set_title(label, fontsize=8)
        axes[0, j].set(xlim=(bins[0], bins[-1]), xticks=[])
        xs = np.sort(x[ok])
        axes[1, j].step(xs, np.arange(1, xs.size + 1) / xs.size, where="post")
        lower, upper, m = stats.tolerance_bounds(xs)
        if m:
            for bound in (lower, upper):
                axes[1, j].axvline(bound, color="k", ls="--", lw=0.8)
        axes[1, j].set(xlim=(bins[0], bins[-1]), xlabel=label, ylim=(0.0, 1.02))
        axes[1, j].locator_params(axis="x", nbins=4)
        if j:
            axes[1, j].set_yticks([])
    axes[1, 0].set_ylabel("CDF")
    axes[0, 0].legend(fontsize=6, loc="upper left")
    fig.suptitle(
        "Distributions (top, failures in red) and empirical CDFs with the 95/95 bounds (dashed)",
        fontsize=9,
    )
    return fig


def bin_edges(x: np.ndarray, bins: int = 30) -> np.ndarray:
    """``bins`` equal bins over the values ``x``, over at least a millionth of their size
    about their middle: a metric constant but for its last digits (a failure the same in every
    case) has a range too narrow for finite bins."""
    lo, hi = float(x.min()), float(x.max())
    least = 1e-6 * max(abs(lo), abs(hi)) or 1.0
    if hi - lo < least:
        middle = 0.5 * (lo + hi)
        lo, hi = middle - 0.5 * least, middle + 0.5 * least
    return np.linspace(lo, hi, bins + 1)


def _sensitivity(campaign: Campaign, table: pd.DataFrame) -> str:
    keys = stats.numeric_inputs(table, tuple(campaign.spec.dispersions))
    metrics = [m for m, _ in _measured(table)]
    if not keys:
        return ""
    rho = stats.rank_correlations(table, keys, metrics)
    ranked = rho.abs().max(axis=1).sort_values(ascending=False).index
    text = (
        "<h3>Sensitivity</h3><p class='note'>Spearman rank correlation of each dispersed "
        "key with success (1/0) and each metric, over the cases that measured it; keys "
        "ranked by their largest |rho|.</p>"
        + html_table(["key", *rho.columns], [[k, *rho.loc[k].tolist()] for k in ranked])
    )
    if campaign.spec.sampling == "saltelli":
        for name, s in stats.sobol_indices(table, keys, metrics, campaign.spec.seed).items():
            text += (
                f"<p>Sobol indices of <code>{html.escape(name)}</code> (SALib, first "
                "order S1 and total ST, 95 % bootstrap half-widths):</p>"
                + html_table(["key", *s.columns], [[k, *s.loc[k].tolist()] for k in s.index])
            )
    return text + png_figure(
        _scatter(table, keys[:_SCATTER_KEYS], metrics[:_SCATTER_METRICS]),
        "dispersed keys against the key metrics",
    )


def _scatter(table: pd.DataFrame, keys: list[str], metrics: list[str]) -> Figure:
    """The key metrics (rows, y) against the dispersed keys (columns, x): a panel each, the
    scales shared along a row and a column and shown once, at the left and at the bottom
    (every axis's ticks cost more than its points)."""
    flags = stats.success_flags(table)
    rows, cols = max(1, len(metrics)), len(keys)
    height, width = 1.9 * rows + 1.0, 2.2 * cols + 0.8
    fig = Figure(figsize=(width, height))
    axes = fig.subplots(rows, cols, squeeze=False)
    fig.subplots_adjust(
        left=0.6 / width,
        right=1 - 0.1 / width,
        bottom=0.55 / height,
        top=1 - 0.55 / height,
        wspace=0.08,
        hspace=0.08,
    )  # a constrained layout of many axes is slow
    for j, key in enumerate(keys):
        x = table[key].to_numpy(float)
        for i, metric in enumerate(metrics):
            ax, y = axes[i, j], table[metric].to_numpy(float)
            ok = np.isfinite(y)
            ax.plot(x[ok & flags], y[ok & flags], ".", ms=2, alpha=0.5, color="tab:blue")
            ax.plot(x[ok & ~flags], y[ok & ~flags], "x", ms=3, color="tab:red")
            ax.plot(
                x[~ok & ~flags],
                np.zeros((~ok & ~flags).sum()),
                "|",
                color="tab:red",
                transform=ax.get_xaxis_transform(),
            )  # failures without the metric
            ax.set(xlim=_limits(x), ylim=_limits(y))
            ax.tick_params(labelsize=6)
            if i == rows - 1:
                ax.locator_params(axis="x", nbins=3)
                ax.set_xlabel(key, fontsize=6, labelpad=1)
            else:
                ax.set_xticks([])
            if j == 0:
                ax.locator_params(axis="y", nbins=4)
                ax.set_ylabel(metric, fontsize=6, labelpad=1)
            else:
                ax.set_yticks([])
    fig.suptitle(
        "The key metrics (rows, y axis) against each dispersed key (columns, x axis): "
        "successes blue, failures red (ticks at the bottom: failures that did not "
        "measure the metric)",
        fontsize=8,
        y=1 - 0.1 / height,
        va="top",
    )
    return fig


def _limits(values: np.ndarray) -> tuple[float, float]:
    """The range of the finite ``values`` with a margin of 5 % (1 about a constant value)."""
    finite = values[np.isfinite(values)]
    if finite.size == 0:
        return 0.0, 1.0
    lo, hi = float(finite.min()), float(finite.max())
    margin = 0.05 * (hi - lo) or 0.5 * max(1.0, abs(lo))
    return lo - margin, hi + margin


def _grid(campaign: Campaign, table: pd.DataFrame) -> str:
    keys = list(campaign.spec.grid)
    points = stats.success_map(table, keys)
    rows = [
        [*(points.loc[i, k] for k in keys), points.loc[i, "success"], int(points.loc[i, "cases"])]
        for i in points.index
    ]
    return (
        "<h3>Grid</h3>"
        + png_figure(_success_maps(points, keys), "success map")
        + html_table([*keys, "success fraction", "cases"], rows)
    )


def _success_maps(points: pd.DataFrame, keys: list[str]) -> Figure:
    """The success fraction over the first two grid keys, one panel per combination of the
    others (their mean beyond six panels); a bar chart for one key."""
    if len(keys) == 1:
        fig = Figure(figsize=(7, 3.5), layout="constrained")
        ax = fig.add_subplot()
        ax.bar([str(v) for v in points[keys[0]]], points["success"])
        ax.set(xlabel=keys[0], ylabel="success fraction", ylim=(0, 1))
        return fig
    rest = keys[2:]
    panels = (
        [
            (", ".join(f"{k} = {v}" for k, v in zip(rest, values, strict=True)), part)
            for values, part in points.groupby(rest)
        ]
        if rest
        else [("", points)]
    )
    if len(panels) > 6:
        panels = [("mean over " + ", ".join(rest), points)]
    fig = Figure(figsize=(5.2 * len(panels), 4.2), layout="constrained")
    for ax, (title, part) in zip(
        fig.subplots(1, len(panels), squeeze=False)[0], panels, strict=True
    ):
        pivot = part.groupby(keys[:2])["success"].mean().unstack(keys[1])
        values = pivot.to_numpy(float)
        image = ax.imshow(values, origin="lower", vmin=0, vmax=1, cmap="RdYlGn", aspect="auto")
        ax.set_xticks(range(pivot.shape[1]), [str(v) for v in pivot.columns], fontsize=7)
        ax.set_yticks(range(pivot.shape[0]), [str(v) for v in pivot.index], fontsize=7)
        ax.set(xlabel=keys[1], ylabel=keys[0])
        ax.set_title(title, fontsize=8)
        for (r, c), v in np.ndenumerate(values):
            if np.isfinite(v):
                ax.text(c, r, f"{v:.2f}", ha="center", va="center", fontsize=6)
    fig.colorbar(image, ax=fig.axes, label="success fraction")
    fig.suptitle("Success map of the grid", fontsize=9)
    return fig


def _kept(out: Path, table: pd.DataFrame) -> str:
    kept = [c for c in table["case"] if case_folder(out, int(c)).is_dir()]
    if not kept:
        return ""
    links = ", ".join(
        f"<a href='{case_folder(out, int(c)).relative_to(out)}'>{int(c)}</a>" for c in kept
    )
    return (
        f"<h3>Time series kept</h3><p>Cases {links}: results folders "
        "(<code>rlv-takeoff plot</code> draws them).</p>"
    )


def _assumptions() -> str:
    return (
        "<h3>How to read this</h3><p class='note'>The cases are independent draws of the "
        "dispersions (random sampling; lhs, sobol and saltelli are stratified, so the "
        "binomial intervals are then usually conservative). The intervals and bounds say "
        "nothing about what the model leaves out. Rank correlations measure monotonic "
        "association one key at a time; Sobol indices need the Saltelli sample and "
        "apportion the variance under independent inputs. Every number here is computed "
        "from the files of this folder (<code>rlv-takeoff campaign report</code> makes it "
        "again).</p>"
    )
