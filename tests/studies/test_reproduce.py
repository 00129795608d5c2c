"""`rlv-takeoff reproduce` and `plot`: every figure and the report, drawn from the files."""

import json
import re
import shutil
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from typer.testing import CliRunner

from rlv_takeoff.cli.main import app
from rlv_takeoff.cli.reproduce import ENVELOPE_POINTS, load_folder
from rlv_takeoff.files.results import check_output, load_results
from rlv_takeoff.scenarios import BEYOND_SCENARIOS, PAPER_SCENARIOS
from rlv_takeoff.studies.envelope import ROWS, load_envelope
from rlv_takeoff.studies.envelope_figures import ENVELOPE_FIGURES
from rlv_takeoff.views.figures import (
    FIGURES,
    MARKED_EVENTS,
    draw,
    overview,
    time_window,
)

pytestmark = pytest.mark.slow  # whole reproduces and campaigns

runner = CliRunner()
CLI_DOC = re.sub(r"\s+", " ", (Path(__file__).parents[2] / "docs" / "cli.md").read_text())


def quoted(pattern: str) -> float:
    """The number docs/cli.md quotes in ``pattern`` (its one group)."""
    found = re.findall(pattern, CLI_DOC)
    assert len(found) == 1, pattern
    return float(found[0])


@pytest.fixture(scope="module")
def reproduced(tmp_path_factory):
    out = tmp_path_factory.mktemp("reproduce")
    result = runner.invoke(app, ["reproduce", "--out", str(out), "--campaign-runs", "24"])
    assert result.exit_code == 0, result.output
    return out, result


def test_every_figure_and_the_report_are_written(reproduced):
    out, result = reproduced
    for number in FIGURES:
        assert (out / "figures" / f"fig{number:02d}.png").stat().st_size > 10_000
    report = (out / "report.html").read_text()
    assert "<h1>rlv-takeoff: the paper's results reproduced</h1>" in report
    for number in FIGURES:
        assert f"<h2>Fig. {number}:" in report
    figures = report.split("Beyond the paper")[0]
    assert figures.count("data:image/png;base64,") == len(FIGURES)
    assert "<h2>Beyond the paper: a Monte Carlo campaign</h2>" in report
    assert "24 cases" in report and "Wilson" in report  # the campaign's own numbers
    assert "not available" not in report  # every finding had its data
    assert "<h2>Beyond the paper: the envelope</h2>" in report
    envelope = report.split("the envelope</h2>")[1].split("<h2>")[0]
    assert "rows pass over their whole required range" in envelope  # computed from its runs
    assert envelope.count("data:image/png;base64,") == len(ENVELOPE_FIGURES)
    assert len(load_envelope(out / "envelope")) == len(ROWS) * ENVELOPE_POINTS
    assert "<h2>Beyond the paper: failures and disturbances</h2>" in report
    beyond = report.split("failures and disturbances</h2>")[1].split("<h2>")[0]
    for name in BEYOND_SCENARIOS:
        assert name in beyond and (out / name / "metrics.json").is_file()
    assert beyond.count("stopped") >= 2  # the two rejected takeoffs
    assert "<h2>Beyond the paper: takeoff field length</h2>" in report
    fl = report.split("takeoff field length</h2>")[1].split("<h2>")[0]
    assert "All engines:" in fl and "V_MCG" in fl and fl.count("data:image/png;base64,") == 1
    assert (
        json.loads((out / "field-length" / "manifest.json").read_text())["kind"] == "field-length"
    )
    assert "<h2>Beyond the paper: baselines</h2>" in report
    assert "impc/mpc" in report.split("baselines</h2>")[1].split("<h2>")[0]
    assert "Deviations from the paper" in report and "CL_alpha" in report
    for name in PAPER_SCENARIOS:
        assert (out / name / "metrics.json").is_file()
        assert json.loads((out / name / "manifest.json").read_text())["kind"] == "run"
        assert not (out / name / "timeseries.csv").exists()  # Parquet only, unless --csv
        assert name in result.output  # the summary table
    manifest = json.loads((out / "manifest.json").read_text())
    assert manifest["tool"] == "rlv-takeoff" and manifest["kind"] == "reproduce"
    assert manifest["runs"] == sorted(
        [
            *PAPER_SCENARIOS,
            *BEYOND_SCENARIOS,
            "baselines",
            "envelope",
            "field-length",
            "paper-dispersion",
        ]
    )
    assert manifest["files"] == [*(f"figures/fig{n:02d}.png" for n in FIGURES), "report.html"]
    assert not list(out.parent.glob(f".{out.name}.*"))  # no staging left beside it
    size = sum(p.stat().st_size for p in out.rglob("*") if p.is_file()) / 1e6
    # the runs (about 2.7 MB each), the campaign, the envelope: docs/cli.md's size, within 10 %
    # (make demo's 500 campaign cases against these 24 add rows to a table, and no run folder)
    said = quoted(r"It takes about (\d+) MB")
    assert abs(size - said) <= 0.1 * said, f"{size:.1f} MB, docs/cli.md says about {said:g}"


def series_lines(ax):
    return [line for line in ax.get_lines() if line.get_gid() != "event"]


def assert_events_marked(fig, runs, names, window=None):
    """Every marked event of the runs ``names`` inside the window, on every panel."""
    expected = sorted(
        {
            e["t_s"]
            for name in names
            for e in runs[name].events
            if e["event"] in MARKED_EVENTS
            and (window is None or window[0] <= e["t_s"] <= window[1])
        }
    )
    for ax in fig.axes:
        marks = [line.get_xdata() for line in ax.get_lines() if line.get_gid() == "event"]
        assert all(x[0] == x[1] for x in marks)
        assert sorted(x[0] for x in marks) == expected


def test_drawn_data_equals_the_results_files(reproduced):
    out, _ = reproduced
    runs = load_folder(out)
    for number, spec in FIGURES.items():
        fig = draw(spec, runs)
        assert_events_marked(
            fig, runs, {s.scenario for p in spec.panels for s in p.series}, time_window(spec, runs)
        )
        for ax, panel in zip(fig.axes, spec.panels, strict=True):
            lines = series_lines(ax)
            assert len(lines) == len(panel.series)
            for line, series in zip(lines, panel.series, strict=True):
                name = "nominal.parquet" if series.nominal else "timeseries.parquet"
                frame = pd.read_parquet(out / series.scenario / name)
                t = np.asarray(line.get_xdata())
                rows = frame[(frame["t_s"] >= t[0] - 1e-6) & (frame["t_s"] <= t[-1] + 1e-6)]
                np.testing.assert_allclose(t, rows["t_s"].to_numpy(), rtol=0, atol=1e-6)
                scale = 1e-3 if series.column.endswith("_N") else 1.0
                np.testing.assert_allclose(
                    np.asarray(line.get_ydata()),
                    rows[series.column].to_numpy() * scale,
                    rtol=1e-8,
                    atol=1e-9,
                    err_msg=f"{number} {series}",
                )


def test_plot_redraws_without_simulating(reproduced, tmp_path, monkeypatch):
    out, _ = reproduced
    copy = tmp_path / "copy"
    shutil.copytree(out, copy)
    shutil.rmtree(copy / "figures")
    (copy / "report.html").unlink()

    def no_simulation(*args, **kwargs):
        raise AssertionError("plot must not simulate")

    monkeypatch.setattr("rlv_takeoff.simulation.flight.simulate", no_simulation)
    monkeypatch.setattr("rlv_takeoff.studies.paper.simulate", no_simulation)  # the scenarios
    result = runner.invoke(app, ["plot", str(copy)])
    assert result.exit_code == 0, result.output
    for number in FIGURES:
        name = f"fig{number:02d}.png"
        assert (copy / "figures" / name).read_bytes() == (out / "figures" / name).read_bytes()
    assert (copy / "report.html").is_file()


def test_plot_of_a_single_run_draws_an_overview(reproduced):
    out, _ = reproduced
    result = runner.invoke(app, ["plot", str(out / "crosswind")])
    assert result.exit_code == 0, result.output
    assert (out / "crosswind" / "overview.png").stat().st_size > 10_000


def test_plot_overlays_several_runs(reproduced, tmp_path):
    out, _ = reproduced
    folders = [out / "nominal", out / "crosswind"]
    target = tmp_path / "compare.png"
    args = ["plot", *map(str, folders), "--out", str(target)]
    result = runner.invoke(app, args)
    assert result.exit_code == 0, result.output
    assert target.stat().st_size > 10_000 and not (out / "nominal" / "overview.png").exists()
    again = runner.invoke(app, args)  # an existing file needs --force
    assert again.exit_code == 2 and "--force" in again.stderr
    assert runner.invoke(app, [*args, "--force"]).exit_code == 0
    runs = {f.name: load_results(f) for f in folders}
    spec = overview(runs)
    fig = draw(spec, runs)
    assert_events_marked(fig, runs, runs)
    for ax, panel in zip(fig.axes, spec.panels, strict=True):
        lines = series_lines(ax)
        assert {s.scenario for s in panel.series} == set(runs)
        for line, series in zip(lines, panel.series, strict=True):
            assert line.get_label() == series.label and series.label.startswith(series.scenario)
            frame = pd.read_parquet(out / series.scenario / "timeseries.parquet")
            scale = 1e-3 if series.column.endswith("_N") else 1.0
            np.testing.assert_array_equal(line.get_xdata(), frame["t_s"].to_numpy())
            np.testing.assert_array_equal(line.get_ydata(), frame[series.column].to_numpy() * scale)
    several = runner.invoke(app, ["plot", *map(str, folders)])
    assert several.exit_code == 2 and "--out" in several.stderr


def test_plot_of_something_else_is_a_user_error(tmp_path):
    result = runner.invoke(app, ["plot", str(tmp_path)])
    assert result.exit_code == 2 and "not a results folder" in result.stderr
    result = runner.invoke(app, ["plot", str(tmp_path / "does-not-exist")])
    assert result.exit_code == 2 and "no such folder" in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1


def test_reduced_reproduce_still_draws_everything(tmp_path):
    out = tmp_path / "reduced"
    result = runner.invoke(app, ["reproduce", "--out", str(out), "--t-end", "20", "--csv"])
    assert result.exit_code == 0, result.output
    assert len(list((out / "figures").glob("fig*.png"))) == len(FIGURES)
    assert (out / "report.html").is_file() and not (out / "envelope").exists()
    assert {"timeseries.csv", "nominal.csv"} <= {p.name for p in (out / "nominal").iterdir()}
    csv = sum(p.stat().st_size for p in out.glob("*/*.csv"))
    parquet = sum(
        p.stat().st_size for p in out.glob("*/*.parquet") if p.with_suffix(".csv").exists()
    )
    said = quoted(r"about (\d+) times the size of their Parquet")
    assert abs(csv / parquet - said) <= 0.5, f"CSV {csv / parquet:.2f} times, docs/cli.md: {said:g}"
    again = runner.invoke(app, ["reproduce", "--out", str(out), "--t-end", "5"])
    assert again.exit_code == 0, again.output  # its own folder: replaced as a whole
    assert not (out / "nominal" / "timeseries.csv").exists()


def test_a_file_of_yours_in_the_campaign_folder_stops_a_new_reproduce(reproduced, tmp_path):
    out, _ = reproduced
    copy = tmp_path / "results"
    shutil.copytree(out, copy)
    check_output(copy, kind="reproduce")  # the tool's own: may be replaced
    (copy / "paper-dispersion" / "notes.txt").write_text("mine")
    result = runner.invoke(app, ["reproduce", "--out", str(copy)])
    assert result.exit_code == 2
    assert "paper-dispersion/notes.txt" in result.stderr
    assert (copy / "paper-dispersion" / "notes.txt").read_text() == "mine"
