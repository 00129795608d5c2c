"""docs/open-loop.md's tables of what a user law reads and writes are the generated ones, and it
names every key of ``[control.user]``."""

import re
from pathlib import Path

import pytest

from rlv_takeoff.config.user import UserLaws
from rlv_takeoff.core.layout import markdown_table
from rlv_takeoff.core.layout.user import Out, Ref, Sig

DOC = Path(__file__).parents[2] / "docs" / "open-loop.md"


@pytest.mark.parametrize("table", [Sig, Ref, Out], ids=lambda t: t.__name__)
def test_the_signal_reference_and_command_tables_are_the_generated_ones(table):
    text = DOC.read_text()
    block = re.search(
        rf"<!-- generated from core/layout: {table.__name__} -->\n(.*?)\n<!-- end", text, re.S
    )
    assert block and block.group(1) == markdown_table(table), (
        f"docs/open-loop.md: its {table.__name__} table is out of date: regenerate it (see there)"
    )


def test_every_key_of_control_user_is_documented():
    text = DOC.read_text().split("### In a scenario")[1].split("### ")[0]
    for key in UserLaws.model_fields:
        assert f"`{key}`" in text, key
