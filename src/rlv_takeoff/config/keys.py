"""Dotted configuration keys (``wind.crosswind_mps``, ``gear.mu[0]``): nested into tables, and
looked up in a model or a table."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from rlv_takeoff.config.errors import ConfigError


def nest(values: Mapping[str, Any]) -> dict[str, Any]:
    """Dotted keys as nested tables: {"wind.crosswind_mps": 5} -> {"wind": {"crosswind_mps": 5}};
    a key below one that is given a value is a ``ConfigError``."""
    out: dict[str, Any] = {}
    for key, value in values.items():
        *path, last = key.split(".")
        table = out
        for part in path:
            table = table.setdefault(part, {})
            if not isinstance(table, dict):
                raise ConfigError(f"{key}: {part} is a value, not a table")
        table[last] = value
    return out


def value_at(root: Any, key: str) -> Any:
    """The value of the dotted ``key`` in ``root``, a model (attributes) or a table (items); a
    part ``name[i]`` is the element i of an array."""
    value = root
    for part in key.split("."):
        name, _, index = part.partition("[")
        value = value[name] if isinstance(value, Mapping) else getattr(value, name)
        if index:
            value = value[int(index[:-1])]
    return value
