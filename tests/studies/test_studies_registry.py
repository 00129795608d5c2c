"""The studies' registry and what derives from it (reproduce, the report, the folder kinds), and
the helpers written once: the progress, the formatter, the manifest, the metric schema."""

from __future__ import annotations

import inspect
import re
import textwrap
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import rlv_takeoff.files.results as results
import rlv_takeoff.studies as studies_package
import rlv_takeoff.studies.field_length as fl
import rlv_takeoff.views.sections as sections_package
from rlv_takeoff import simulate
from rlv_takeoff.cli.reproduce import reproduce_paper, reproduce_steps
from rlv_takeoff.config import ConfigError, load_scenario
from rlv_takeoff.core.layout import Phase
from rlv_takeoff.files.results import RunResults
from rlv_takeoff.simulation.metrics import SCHEMA
from rlv_takeoff.studies import kinds, studies
from rlv_takeoff.studies.campaign import store
from rlv_takeoff.studies.campaign.spec import load_spec
from rlv_takeoff.studies.envelope import ROWS, sweep
from rlv_takeoff.studies.paper import FINDINGS, K_F_SETTLE_S
from rlv_takeoff.studies.progress import Tick
from rlv_takeoff.views import report
from rlv_takeoff.views.html import html_table
from rlv_takeoff.views.sections import sections
from rlv_takeoff.views.sections.field_length import field_length_section

SRC = Path(studies_package.__file__).parent.parent


def test_every_study_in_reproduce_has_its_section_and_the_kinds_are_the_studies():
    named = [s.name for s in studies()]
    assert len(set(named)) == len(named)
    for study in studies():
        if study.steps():
            assert study.name in sections(), f"study {study.name} has no report section"
    assert set(sections()) <= set(named)  # no section of a study that is not there
    assert kinds() == ("run", "reproduce", "envelope", "field-length", "baselines", "analysis")
    assert not hasattr(results, "KINDS")  # the files floor keeps no list of the studies


TOY_STUDY = """
from rlv_takeoff.studies import Entry
from rlv_takeoff.studies.progress import Tick


def _reproduce(out, plan, progress):
    (out / "toy").mkdir()
    (out / "toy" / "toy.txt").write_text("42")
    progress(Tick("toyed", 1, 1))


STUDY = Entry("toy", "toy", 35, _reproduce)
"""
TOY_SECTION = """
from rlv_takeoff.views.sections import Section


def _render(out):
    folder = out / "toy"
    return f"<p>the toy says {(folder / 'toy.txt').read_text()}</p>" if folder.is_dir() else None


SECTION = Section("toy", "Beyond the paper: a toy", _render)
"""


@pytest.fixture
def toy(tmp_path, monkeypatch):
    """A study and its section in two new files, found as the package's own are."""
    for package, name, text in (
        (studies_package, "toy_study", TOY_STUDY),
        (sections_package, "toy_section", TOY_SECTION),
    ):
        folder = tmp_path / name
        folder.mkdir()
        (folder / f"{name}.py").write_text(textwrap.dedent(text))
        monkeypatch.setattr(package, "__path__", [*package.__path__, str(folder)])
    studies.cache_clear()
    sections.cache_clear()
    yield
    studies.cache_clear()
    sections.cache_clear()


def test_a_new_study_shows_up_in_reproduce_and_the_report(toy, tmp_path):
    """Two files, nothing else edited: reproduce runs it and tells of it, the report shows it
    in its place, the CLI's kinds know its folder. Each tick is a ``Tick``, counted in all."""
    assert "toy" in kinds()
    ticks: list[Tick] = []
    out = tmp_path / "out"
    reproduce_paper(out, t_end_s=0.5, progress=ticks.append)
    assert [t.done for t in ticks] == list(range(1, reproduce_steps() + 1))
    assert {t.total for t in ticks} == {reproduce_steps()} and "toyed" in [t.what for t in ticks]
    page = (out / "report.html").read_text()
    assert "<h2>Beyond the paper: a toy</h2>\n<p>the toy says 42</p>" in page
    # in the studies' order: after the envelope's place (30), before the failures' (40)
    assert page.index("a toy</h2>") < page.index("failures and disturbances</h2>")


def test_the_report_is_written_whole_or_not_at_all(tmp_path, monkeypatch):
    """A write that fails half way (a full disk) leaves the report that was there."""
    (tmp_path / "report.html").write_text("the report before")
    write_text = Path.write_text

    def full_disk(path, text, *args, **kwargs):
        write_text(path, text[:10], *args, **kwargs)
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(Path, "write_text", full_disk)
    monkeypatch.setattr(report, "banner", lambda runs: [])
    monkeypatch.setattr(report, "_table", lambda runs: "")
    monkeypatch.setattr(report, "FIGURES", {})
    monkeypatch.setattr(report, "studies", lambda: ())
    monkeypatch.setattr(report, "deviations", lambda clocks: [])
    monkeypatch.setattr(report, "_controller_settings", lambda runs: "")
    monkeypatch.setattr(report, "_reduced", lambda runs: {})
    with pytest.raises(OSError):
        report.write_report({}, {}, tmp_path)
    monkeypatch.undo()
    assert (tmp_path / "report.html").read_text() == "the report before"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["report.html"]


def _field_length(recognition_s: float) -> fl.FieldLength:
    table = pd.DataFrame(
        {
            "condition": ["dry", "dry"],
            "V_EF_mps": [40.0, 60.0],
            "V1_mps": [42.0, 62.0],
            "ASD_m": [1000.0, 1500.0],
            "AGD_field_m": [1600.0, 1200.0],
            "max_abs_Y_go_m": [1.0, 0.5],
        }
    )
    summary = {
        "scenario": "nominal",
        "V_R_mps": 80.0,
        "AEO_screen_m": 1000.0,
        "TOD_aeo_m": 1150.0,
        "recognition_s": recognition_s,
        "dry": {"balanced": False},
        "V_MCG": {"V_MCG_mps": None, "V_MCG_below_mps": 40.0, "deviation_at_low_m": 1.0},
    }
    return fl.FieldLength("nominal", table, summary)


def test_the_field_length_section_says_the_recognition_time_of_its_runs(tmp_path):
    out = fl.write_field_length(_field_length(0.4), tmp_path / "fl")
    text = field_length_section(out)
    assert "is recognised 0.4 s later" in text and "one second" not in text


def _run(metrics: dict, timeseries: pd.DataFrame | None = None) -> RunResults:
    config = {"scenario": {"ground_effect": {"H_ge_m": 30.0}}}
    frame = timeseries if timeseries is not None else pd.DataFrame()
    return RunResults(frame, [], {"success": True, **metrics}, config, None)


def test_fig17_reads_the_estimate_after_its_settling_time_whatever_the_log_rate():
    """The K_F error is read from ``K_F_SETTLE_S`` of free pitch on, by time: at a row every
    0.1 s that is the 11th row (``.iloc[100:]`` held only at a row every 0.01 s)."""
    t = np.arange(0.0, 20.0, 0.1)
    # 100 % off before it settles, then 5 % for a while, 1 % from 10 s
    K_F = np.select([t < K_F_SETTLE_S, t < 10.0], [2.0, 1.05], 1.01)
    ts = pd.DataFrame(
        {"t_s": t, "phase": float(Phase.AIRBORNE), "H_m": 1.0, "K_F_hat": K_F, "k_ge_true": 1.0}
    )
    metrics = {"max_abs_delta_e_deg": 3.0, "alpha_rms_error_deg": 0.1, "H_rms_error_m": 0.2}
    runs = {"ground-effect-mpc": _run(metrics), "ground-effect-impc": _run(metrics, ts)}
    assert "stays within 5.0 % of the true factor" in FINDINGS[17].text(runs)


def test_the_phase_is_tested_by_its_names():
    """No threshold between the phases' numbers (1.5, 2.5, == 2): the ``Phase`` members."""
    for path in ("simulation/metrics.py", "studies/field_length.py", "studies/paper.py"):
        text = (SRC / path).read_text()
        assert not re.search(r"""\["phase"\]\s*[<>=!]=?\s*[0-9]""", text), path


def test_the_go_of_a_v_ef_is_flown_once_for_both_runways(monkeypatch):
    """The accelerate-go does not depend on the runway condition of the stop: one run each."""
    flown = []
    real = fl.simulate

    def counting(scenario, vehicle):
        if scenario.decision.V1_mps == 0.0 and scenario.faults.engine_out_V_mps is not None:
            flown.append(scenario.faults.engine_out_V_mps)
        return real(scenario, vehicle)

    monkeypatch.setattr(fl, "simulate", counting)
    nominal, vehicle = load_scenario("nominal")
    ticks: list[Tick] = []
    runs = fl._Runs(nominal, vehicle, ticks.append)
    V_EF = 0.6 * runs.V_R
    dry, wet = runs.field_row(V_EF, "dry"), runs.field_row(V_EF, "wet")
    assert flown == [V_EF]
    assert dry["AGD_m"] == wet["AGD_m"]
    assert [t.done for t in ticks] == list(range(1, runs.count + 1))


def test_the_sweep_ends_where_the_failure_is_still_recognised_before_v_r():
    assert fl.top_V_EF(80.0, 64.0, 66.0) == pytest.approx(
        80.0 - fl.GAIN_MARGIN * 2.0 - fl.TOP_MARGIN_MPS
    )
    assert fl.top_V_EF(80.0, 64.0, None) == 80.0 - fl.TOP_MARGIN_MPS  # not recognised: no gain


def test_the_metric_schema_is_every_metric_a_run_carries_with_its_type():
    """Declared once (``metrics.SCHEMA``): a closed-loop run's metrics.json holds exactly its
    names, each value of its type; the campaign's columns are derived from it, no run made."""
    sc, vehicle = load_scenario("nominal")
    metrics = simulate(sc, vehicle).metrics
    assert list(metrics) == list(SCHEMA)
    python = {"float": float, "int": int, "bool": bool, "str": str}
    for name, value in metrics.items():
        assert value is None or type(value) is python[SCHEMA[name].type], name
    assert store.METRIC_COLUMNS == tuple(SCHEMA)
    columns = store.schema({})
    assert str(columns.field("recontacts").type) == "int64"
    assert str(columns.field("tail_strike").type) == "bool"
    assert str(columns.field("decision").type) == "string"
    assert "nominal_metrics" not in inspect.getsource(store)


def test_manifests_are_read_by_one_helper():
    assert store.read_manifest is results.read_manifest
    assert store.write_atomic is results.write_atomic
    assert not hasattr(store, "_manifest_of")


def test_one_formatter_for_every_table():
    """yes/NO and 3 significant digits in the campaign's report as in the paper's."""
    import rlv_takeoff.views.campaign as campaign_view

    page = html_table(["a"] * 5, [[True, False, 0.123456, None, "<"]])
    assert re.findall(r"<td>(.*?)</td>", page) == ["yes", "NO", "0.123", "–", "&lt;"]
    assert not hasattr(campaign_view, "_fmt") and not hasattr(campaign_view, "_table")


def test_a_built_in_campaign_given_as_a_missing_file_names_the_built_in(tmp_path, monkeypatch):
    """Scenarios and campaigns are looked up by one helper (config.load.builtin_or_file)."""
    monkeypatch.chdir(tmp_path)
    with pytest.raises(ConfigError, match="give its name: paper-dispersion"):
        load_spec("paper-dispersion.toml")
    with pytest.raises(ConfigError, match="did you mean 'paper-dispersion'"):
        load_spec("paper-dispersio")


def test_the_envelope_tells_its_progress_in_ticks():
    ticks: list[Tick] = []
    sweep(ROWS[:1], points=3, progress=ticks.append)
    assert all(isinstance(t, Tick) for t in ticks)
    assert (ticks[0].done, ticks[-1].done, ticks[-1].total) == (0, 3, 3)
