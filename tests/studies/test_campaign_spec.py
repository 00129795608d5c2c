"""Campaign specs are validated like scenarios: a mistake is one line on stderr naming the key,
exit code 2, nothing written; the built-in specs load."""

from __future__ import annotations

from pathlib import Path

import pytest
from typer.testing import CliRunner

from rlv_takeoff.cli.main import app
from rlv_takeoff.studies.campaign.builtin import builtin_specs, description
from rlv_takeoff.studies.campaign.spec import load_spec

runner = CliRunner()
HEAD = 'name = "bad"\nbase = "nominal"\nruns = 12\n'
LIFT = '"uncertainty.lift" = { dist = "normal", mean = 1.0, std = 0.05 }\n'

BAD = {  # spec text, what the one line must name
    "unknown key": (HEAD + "runz = 3\n[dispersions]\n" + LIFT, "runz: unknown key"),
    "unknown parameter": (
        HEAD + '[dispersions]\n"uncertainty.lift" = { dist = "normal", '
        "mean = 1.0, std = 0.1, sd = 1.0 }\n",
        '"uncertainty.lift".sd',
    ),
    "negative std": (
        HEAD + '[dispersions]\n"uncertainty.lift" = { dist = "normal", mean = 1.0, std = -0.1 }\n',
        '"uncertainty.lift".std',
    ),
    "unknown distribution": (
        HEAD + '[dispersions]\n"uncertainty.lift" = { dist = "gauss", mean = 1.0 }\n',
        "unknown distribution",
    ),
    "bad scipy parameter": (
        HEAD + '[dispersions]\n"uncertainty.lift" = { dist = "lognorm", q = 1.0 }\n',
        '"uncertainty.lift"',
    ),
    "min above max": (
        HEAD + '[dispersions]\n"uncertainty.lift" = { dist = "normal", '
        "mean = 1.0, std = 0.1, min = 1.2, max = 0.8 }\n",
        "must be below max",
    ),
    "empty truncation": (
        HEAD + '[dispersions]\n"uncertainty.lift" = { dist = "normal", '
        "mean = 1.0, std = 0.01, min = 5.0, max = 6.0 }\n",
        "holds no probability",
    ),
    "unknown scenario key": (
        HEAD + '[dispersions]\n"uncertainty.lfit" = { dist = "normal", mean = 1.0, std = 0.1 }\n',
        "uncertainty.lfit",
    ),
    "a table dispersed": (
        HEAD + '[dispersions]\n"run" = { dist = "uniform", min = 0.0, max = 1.0 }\n',
        "run = 0.5",
    ),
    "invalid choice value": (
        HEAD + '[dispersions]\n"runway.mu" = { dist = "choice", values = [0.02, -1.0] }\n',
        "runway.mu = -1.0",
    ),
    "choice weights": (
        HEAD + '[dispersions]\n"runway.mu" = { dist = "choice", '
        "values = [0.02, 0.05], weights = [1.0] }\n",
        '"runway.mu"',
    ),
    "invalid grid value": (
        HEAD + '[grid]\n"uncertainty.lift" = [0.9, 0.0]\n',
        "uncertainty.lift = 0.0",
    ),
    "invalid TOML": (HEAD + "[dispersions\n", "invalid TOML"),
    "unknown sampling": (HEAD + 'sampling = "halton"\n[dispersions]\n' + LIFT, "sampling"),
    "no runs": ('base = "nominal"\n[dispersions]\n' + LIFT, "runs: missing"),
    "zero runs": ('base = "nominal"\nruns = 0\n[dispersions]\n' + LIFT, "runs = 0"),
    "negative seed": (HEAD + "seed = -1\n[dispersions]\n" + LIFT, "seed = -1"),
    "nothing varies": (HEAD, "nothing varies"),
    "unknown base": ('base = "nominall"\nruns = 3\n[dispersions]\n' + LIFT, "base"),
    "correlated key not dispersed": (
        HEAD + "[dispersions]\n" + LIFT + "[[correlations]]\n"
        'keys = ["uncertainty.lift", "uncertainty.drag"]\n'
        "matrix = [[1.0, 0.5], [0.5, 1.0]]\n",
        "'uncertainty.drag' is not a dispersed key",
    ),
    "correlation not positive definite": (
        HEAD + "[dispersions]\n" + LIFT + LIFT.replace("lift", "drag") + "[[correlations]]\n"
        'keys = ["uncertainty.lift", "uncertainty.drag"]\nmatrix = [[1.0, 1.5], [1.5, 1.0]]\n',
        "positive definite",
    ),
    "saltelli runs": (
        'base = "nominal"\nruns = 13\nsampling = "saltelli"\n[dispersions]\n' + LIFT,
        "multiple of D + 2 = 3",
    ),
    "unknown keep metric": (
        HEAD + "[dispersions]\n" + LIFT + '[keep]\nworst = 2\nby = "X_lift_m"\n',
        "keep.by",
    ),
    "grid and dispersion": (
        HEAD + "[dispersions]\n" + LIFT + '[grid]\n"uncertainty.lift" = [1.0]\n',
        "both dispersed and on the grid",
    ),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_a_bad_spec_is_one_line_and_exit_2(case, tmp_path):
    text, named = BAD[case]
    spec = tmp_path / "bad.toml"
    spec.write_text(text)
    out = tmp_path / "out"
    result = runner.invoke(app, ["campaign", "run", str(spec), "--out", str(out)])
    assert result.exit_code == 2, result.output
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), result.stderr
    assert named in lines[0], lines[0]
    assert "Traceback" not in result.output
    assert not out.exists()


def test_an_unknown_spec_name_suggests_the_built_ins(tmp_path):
    result = runner.invoke(
        app, ["campaign", "run", "paper-dispersio", "--out", str(tmp_path / "o")]
    )
    assert result.exit_code == 2 and "did you mean 'paper-dispersion'" in result.stderr


def test_the_built_in_specs_load_and_are_listed():
    assert {"paper-dispersion", "lift-envelope", "joint-dispersion"} <= set(builtin_specs())
    paper = load_spec("paper-dispersion")
    assert paper.n_cases == 2000 and "wind.crosswind_mps" in paper.keys
    assert load_spec("lift-envelope").n_cases == 90
    for name in builtin_specs():  # what `rlv-takeoff list` says of it, read without resolving
        assert description(name) == load_spec(name).spec.description != ""
    listed = runner.invoke(app, ["list"])
    assert listed.exit_code == 0 and "paper-dispersion" in listed.output


def test_a_base_file_is_taken_from_the_spec_folder(tmp_path):
    (tmp_path / "mine.toml").write_text('name = "mine"\n[control]\nmode = "closed-loop"\n')
    (tmp_path / "spec.toml").write_text('base = "mine.toml"\nruns = 2\n[dispersions]\n' + LIFT)
    campaign = load_spec(tmp_path / "spec.toml")
    assert campaign.base.name == "mine" and campaign.base.control.mode == "closed-loop"


def test_the_spec_in_the_docs_is_valid(tmp_path):
    doc = (Path(__file__).parents[2] / "docs" / "campaigns.md").read_text()
    example = doc.split("## The spec", 1)[1].split("```text\n", 1)[1].split("```", 1)[0]
    (tmp_path / "example.toml").write_text(example)
    campaign = load_spec(tmp_path / "example.toml")
    assert campaign.n_cases == 2000 and "vehicle.propulsion.T_max_N" in campaign.keys
    assert campaign.base.control.pitch == "mpc"
