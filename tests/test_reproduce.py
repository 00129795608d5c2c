"""`rlv-takeoff reproduce` and `plot`: every figure and the report, drawn from the files."""

import shutil

import numpy as np
import pandas as pd
import pytest
from typer.testing import CliRunner

import rlv_takeoff.cli as cli
from rlv_takeoff.cli import app
from rlv_takeoff.paper import PAPER_SCENARIOS
from rlv_takeoff.plots import FIGURES, draw
from rlv_takeoff.reproduce import load_folder

runner = CliRunner()


@pytest.fixture(scope="module")
def reproduced(tmp_path_factory):
    out = tmp_path_factory.mktemp("reproduce")
    result = runner.invoke(app, ["reproduce", "--out", str(out)])
    assert result.exit_code == 0, result.output
    return out, result


def test_every_figure_and_the_report_are_written(reproduced):
    out, result = reproduced
    for number in FIGURES:
        assert (out / "figures" / f"fig{number:02d}.png").stat().st_size > 10_000
    report = (out / "report.html").read_text()
    for number in FIGURES:
        assert f"<h2>Fig. {number}:" in report
    assert report.count("data:image/png;base64,") == len(FIGURES)
    assert "not available" not in report             # every finding had its data
    assert "Deviations from the paper" in report and "CL_alpha" in report
    for name in PAPER_SCENARIOS:
        assert (out / name / "metrics.json").is_file()
        assert name in result.output                  # the summary table


def test_drawn_data_equals_the_results_files(reproduced):
    out, _ = reproduced
    runs = load_folder(out)
    for number, spec in FIGURES.items():
        fig = draw(spec, runs)
        for ax, panel in zip(fig.axes, spec.panels, strict=True):
            lines = ax.get_lines()
            assert len(lines) == len(panel.series)
            for line, series in zip(lines, panel.series, strict=True):
                name = "nominal.csv" if series.nominal else "timeseries.csv"
                frame = pd.read_csv(out / series.scenario / name)
                t = np.asarray(line.get_xdata())
                rows = frame[(frame["t_s"] >= t[0] - 1e-6) & (frame["t_s"] <= t[-1] + 1e-6)]
                np.testing.assert_allclose(t, rows["t_s"].to_numpy(), rtol=0, atol=1e-6)
                scale = 1e-3 if series.column.endswith("_N") else 1.0
                np.testing.assert_allclose(np.asarray(line.get_ydata()),
                                           rows[series.column].to_numpy() * scale,
                                           rtol=1e-8, atol=1e-9, err_msg=f"{number} {series}")


def test_plot_redraws_without_simulating(reproduced, tmp_path, monkeypatch):
    out, _ = reproduced
    copy = tmp_path / "copy"
    shutil.copytree(out, copy)
    shutil.rmtree(copy / "figures")
    (copy / "report.html").unlink()

    def no_simulation(*args, **kwargs):
        raise AssertionError("plot must not simulate")

    monkeypatch.setattr(cli, "simulate", no_simulation)
    monkeypatch.setattr("rlv_takeoff.reproduce.simulate", no_simulation)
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


def test_plot_of_something_else_is_a_user_error(tmp_path):
    result = runner.invoke(app, ["plot", str(tmp_path)])
    assert result.exit_code == 2 and "not a results folder" in result.stderr


def test_reduced_reproduce_still_draws_everything(tmp_path):
    result = runner.invoke(app, ["reproduce", "--out", str(tmp_path), "--t-end", "20"])
    assert result.exit_code == 0, result.output
    assert len(list((tmp_path / "figures").glob("fig*.png"))) == len(FIGURES)
    assert (tmp_path / "report.html").is_file()
