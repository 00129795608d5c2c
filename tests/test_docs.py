"""The scenario reference documents every key a scenario file accepts."""

from pathlib import Path

from pydantic import BaseModel

from rlv_takeoff.config import Scenario

DOC = Path(__file__).parent.parent / "docs" / "scenario.md"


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
