"""The flight envelope (envelope.py, docs/envelope.md): every row succeeds at its ends and its
middle, the table has the documented columns, failures are rows with their reasons, and the
command line refuses a mistake with one line."""

import json
import re
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from typer.testing import CliRunner

import rlv_takeoff.cli.main as cli
import rlv_takeoff.studies.envelope as envelope
from rlv_takeoff import simulate
from rlv_takeoff.files.results import MANIFEST
from rlv_takeoff.studies.envelope import (
    BASE,
    COLUMNS,
    ROWS,
    RUNWAY_NEED,
    Need,
    Row,
    check_points,
    load_envelope,
    markdown_tables,
    select,
    sweep,
    values,
    write_envelope,
)
from rlv_takeoff.studies.envelope_figures import ENVELOPE_FIGURES, draw_envelope
from rlv_takeoff.views.sections.envelope import envelope_section

DOC = Path(__file__).parents[2] / "docs" / "envelope.md"
runner = CliRunner()


@pytest.fixture(scope="module")
def table():
    """Every row at its two ends and its middle: the issue's acceptance sweep."""
    return sweep(ROWS, points=3)


def test_every_row_succeeds_at_its_ends_and_middle(table):
    """The acceptance test of the envelope: it fails while a control law cannot hold a row."""
    failed = table[~table["success"]]
    listing = "; ".join(f"{r.row} = {r.value:g}: {r.failure_reason}" for r in failed.itertuples())
    assert failed.empty, f"{len(failed)} of {len(table)} points fail: {listing}"


def test_the_points_are_the_ends_the_middle_and_the_measured_runway(table):
    need = simulate(BASE).metrics[RUNWAY_NEED.metric] * RUNWAY_NEED.factor
    for row in ROWS:
        runs = table[table["row"] == row.name]
        assert runs["point"].tolist() == [0, 1, 2] and (runs["key"] == row.key).all()
        low = need if isinstance(row.low, Need) else row.low
        assert (runs["low"] == low).all() and (runs["high"] == row.high).all()
        assert runs["value"].tolist() == [low, values(low, row.high, 3)[1], row.high]
        assert runs["value"].iloc[1] == pytest.approx(0.5 * (low + row.high))
    steady = table[table["row"] == "crosswind-steady"]
    assert steady["value"].tolist() == [-15.0, 0.0, 15.0]


def test_the_table_has_the_documented_columns_and_units(table, tmp_path):
    rows_doc, columns_doc = markdown_tables()
    text = DOC.read_text()
    for name, block in (("ROWS", rows_doc), ("COLUMNS", columns_doc)):
        found = re.search(
            rf"<!-- generated from envelope.py: {name} -->\n(.*?)\n<!-- end", text, re.S
        )
        assert found and found.group(1) == block, f"docs/envelope.md: regenerate {name}"
    assert list(table.columns) == list(COLUMNS)
    for name, (unit, _) in COLUMNS.items():
        suffix = {"m": "_m", "deg": "_deg", "m/s": "_mps", "s": "_s", "N": "_N"}.get(unit)
        assert suffix is None or name.endswith(suffix), name
    units = dict(zip((r.name for r in ROWS), (r.unit for r in ROWS), strict=True))
    assert (table["unit"] == table["row"].map(units)).all()
    write_envelope(table, tmp_path / "env")
    back = load_envelope(tmp_path / "env")
    pd.testing.assert_frame_equal(back, table)
    assert back["min_tail_clearance_m"].dtype == np.float64 and back["success"].dtype == bool


def test_failures_are_rows_with_their_reasons(tmp_path):
    rows = [
        Row("heavy", "uncertainty.mass", 2.0, 3.5, "-", "far too heavy"),  # 3.5: invalid
        Row("sticky", "runway.mu", 0.9, 1.0, "-", "a runway of glue"),  # no nominal
    ]
    table = sweep(rows, points=3, workers=1)
    assert not table["success"].any() and table["failure_reason"].notna().all()
    heavy, sticky = table[table["row"] == "heavy"], table[table["row"] == "sticky"]
    assert (
        heavy["status"].iloc[-1] == "invalid"
        and "uncertainty.mass" in heavy["failure_reason"].iloc[-1]
    )
    assert heavy["status"].iloc[0] != "invalid"  # flown, and failed
    assert pd.isna(heavy["min_tail_clearance_m"].iloc[-1])  # not measured: null
    assert (sticky["status"] == "nominal_design_failed").all()
    assert sticky["failure_reason"].str.startswith("nominal design:").all()
    assert sticky["X_liftoff_m"].isna().all()  # not measured: null
    out = write_envelope(table, tmp_path / "env")
    summary = (out / "summary.md").read_text()
    assert "0 of 2 rows pass" in summary and "heavy fails at 3 of 3 points" in summary
    for spec in ENVELOPE_FIGURES:
        assert (out / "figures" / f"{spec.name}.png").stat().st_size > 5_000


def test_a_row_whose_end_is_not_measured_is_not_swept():
    row = Row("short", "runway.length_m", Need("no_such_metric", 1.0), 5000.0, "m", "runway")
    table = sweep([row], points=3)
    assert len(table) == 1 and table["status"].iloc[0] == "not_swept"
    assert "measured no no_such_metric" in table["failure_reason"].iloc[0]
    assert [v.passes for v in envelope.verdicts(table)] == [False]
    draw_envelope(ENVELOPE_FIGURES[0], table)  # the panel says why


def test_the_figures_draw_the_table(table):
    for spec in ENVELOPE_FIGURES:
        fig = draw_envelope(spec, table)
        visible = [ax for ax in fig.axes if ax.get_visible()]
        assert len(visible) == len(ROWS)
        for ax, row in zip(visible, ROWS, strict=True):
            runs = table[table["row"] == row.name]
            drawn = [line for line in ax.get_lines() if line.get_gid() in ("success", "failure")]
            x = np.concatenate([line.get_xdata() for line in drawn])
            assert sorted(x) == sorted(runs["value"])
            assert [p.get_gid() for p in ax.patches] == ["required"]


def test_bad_rows_and_points_are_refused():
    assert select("uncertainty.lift,runway.mu") == (ROWS[0], ROWS[10])
    with pytest.raises(ValueError, match=r"did you mean uncertainty\.lift"):
        select("uncertainty.lfit")
    with pytest.raises(ValueError, match="given twice"):
        select("runway.mu,runway.mu")
    for n in (1, 4):
        with pytest.raises(ValueError, match="odd number"):
            check_points(n)


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--rows", "uncertainty.lfit"], "error: --rows: no row 'uncertainty.lfit'; did you mean"),
        (["--points", "4"], "error: --points 4: give an odd number"),
    ],
)
def test_the_command_refuses_a_mistake_with_one_line(tmp_path, monkeypatch, args, message):
    def never(*args, **kwargs):
        pytest.fail("swept after a mistake")

    monkeypatch.setattr("rlv_takeoff.studies.envelope.sweep", never)
    result = runner.invoke(cli.app, ["envelope", "--out", str(tmp_path / "e"), *args])
    lines = result.stderr.strip().splitlines()
    assert result.exit_code == 2 and len(lines) == 1 and lines[0].startswith(message), lines
    assert not (tmp_path / "e").exists()


def test_the_command_writes_its_folder_and_replaces_only_its_own(tmp_path):
    out = tmp_path / "env"
    args = ["envelope", "--out", str(out), "--rows", "initial.Y_m,runway.length_m", "--points", "3"]
    result = runner.invoke(cli.app, [*args, "--workers", "2"])  # on the campaign's workers
    assert result.exit_code in (0, 1), result.output
    manifest = json.loads((out / MANIFEST).read_text())
    assert manifest["kind"] == "envelope"
    assert set(manifest["files"]) == {
        "envelope.parquet",
        "summary.md",
        *(f"figures/{s.name}.png" for s in ENVELOPE_FIGURES),
    }
    table = load_envelope(out)
    assert table["row"].unique().tolist() == ["initial.Y_m", "runway.length_m"]
    assert (result.exit_code == 0) == bool(table["success"].all())
    assert "initial.Y_m" in result.stdout and "runway.length_m" in result.stdout
    assert runner.invoke(cli.app, args).exit_code in (0, 1)  # its own folder: replaced
    (out / "notes.txt").write_text("mine")
    again = runner.invoke(cli.app, args)
    assert again.exit_code == 2 and "did not write (notes.txt)" in again.stderr
    assert (out / "notes.txt").read_text() == "mine"


def test_the_report_section_is_computed_from_the_folder(table, tmp_path):
    out = write_envelope(table, tmp_path / "env")
    section = envelope_section(out)
    passing = sum(v.passes for v in envelope.verdicts(table))
    assert f"{passing} of {len(ROWS)} rows pass" in section
    assert section.count("data:image/png;base64,") == len(ENVELOPE_FIGURES)
    for row in ROWS:
        assert row.name in section
