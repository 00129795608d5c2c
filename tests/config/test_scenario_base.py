"""A scenario file names what differs from its base (issue 20, item 16): ``base = "nominal"``
lays the file over a built-in scenario or another file, and a run says how it is flown."""

import pytest
from typer.testing import CliRunner

from helpers import packed_bytes
from rlv_takeoff import load_scenario
from rlv_takeoff.cli.main import app

runner = CliRunner()


@pytest.mark.compiled
def test_a_file_based_on_nominal_is_nominal_with_its_changes(tmp_path):
    (tmp_path / "case.toml").write_text('base = "nominal"\n[uncertainty]\nlift = 0.95\n')
    sc, vehicle = load_scenario(tmp_path / "case.toml")
    assert sc.name == "case" and sc.control.mode == "closed-loop"
    assert packed_bytes(sc, vehicle) == packed_bytes(
        *load_scenario("nominal", {"uncertainty.lift": 0.95})
    )


def test_a_base_may_be_another_file_relative_to_this_one(tmp_path):
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "wet.toml").write_text('base = "nominal"\n[runway]\ncondition = "wet"\n')
    (tmp_path / "case.toml").write_text(
        'base = "sub/wet.toml"\nname = "wet-light"\n[uncertainty]\nmass = 0.9\n'
    )
    sc, _ = load_scenario(tmp_path / "case.toml")
    assert sc.name == "wet-light" and sc.runway.condition == "wet" and sc.uncertainty.mass == 0.9
    assert sc.control.mode == "closed-loop"


@pytest.mark.compiled
def test_run_says_in_its_first_line_how_the_scenario_is_flown(tmp_path):
    (tmp_path / "empty.toml").write_text("")
    result = runner.invoke(
        app,
        [
            "run",
            str(tmp_path / "empty.toml"),
            "--out",
            str(tmp_path / "o"),
            "--set",
            "run.t_end_s=1.0",
        ],
    )
    first = result.stdout.splitlines()[0]
    assert first.startswith("scenario: open loop") and 'base = "nominal"' in first, first
    (tmp_path / "based.toml").write_text('base = "nominal"\n[run]\nt_end_s = 1.0\n')
    result = runner.invoke(app, ["run", str(tmp_path / "based.toml"), "--out", str(tmp_path / "b")])
    first = result.stdout.splitlines()[0]
    assert first == "based: closed loop, TLC guidance, pitch impc, lateral mpc", first
