"""The scenario reference documents every key a scenario file accepts, and its example runs."""

import json
import re
from pathlib import Path

import pytest
from pydantic import BaseModel
from typer.testing import CliRunner

from rlv_takeoff.cli.main import app
from rlv_takeoff.config import Scenario

DOC = Path(__file__).parents[2] / "docs" / "scenario.md"


def _leaves(model: type[BaseModel], prefix: str = ""):
    for name, field in model.model_fields.items():
        kind = field.annotation
        if isinstance(kind, type) and issubclass(kind, BaseModel):
            yield from _leaves(kind, f"{prefix}{name}.")
        else:
            yield prefix, name


def test_every_scenario_key_is_documented():
    text = DOC.read_text()
    for section, key in _leaves(Scenario):
        assert f"`{key}`" in text, f"{section}{key}"
        if section:
            assert f"[{section[:-1]}]" in text, section


@pytest.mark.compiled
def test_the_example_scenario_takes_off(tmp_path):
    example = re.search(r"```toml\n(.*?)```", DOC.read_text(), re.S).group(1)
    (tmp_path / "my-case.toml").write_text(example)
    out = tmp_path / "out"
    result = CliRunner().invoke(app, ["run", str(tmp_path / "my-case.toml"), "--out", str(out)])
    assert result.exit_code == 0, result.output
    metrics = json.loads((out / "metrics.json").read_text())
    config = json.loads((out / "config.json").read_text())["scenario"]
    assert config["control"]["mode"] == "closed-loop" and config["initial"]["Y_m"] == 2.0
    assert metrics["success"] and abs(metrics["Y_liftoff_m"]) < 0.5  # back on the centreline
