"""The built-in campaign specs (``rlv-takeoff list``, ``campaign run NAME``): their names, and
what each says it is, read from its file without resolving it (so that listing them imports
neither scipy nor the compiled core)."""

from __future__ import annotations

import tomllib

from rlv_takeoff.config.load import builtin_or_file, builtins

SPECS_PACKAGE = "rlv_takeoff.studies.campaign.specs"


def builtin_specs() -> list[str]:
    """Names of the built-in campaign specs."""
    return builtins(SPECS_PACKAGE)


def description(name: str) -> str:
    """The ``description`` a built-in spec gives itself ("" if none, as ``CampaignSpec``)."""
    text, _, _ = builtin_or_file(name, SPECS_PACKAGE, "campaign")
    return str(tomllib.loads(text).get("description", ""))
