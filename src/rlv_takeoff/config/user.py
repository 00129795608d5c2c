"""The ``[control.user]`` table (docs/open-loop.md): which user laws fly the pitch and lateral
channels ("package.module:function" or "path/to/file.py:function"), the values of their
parameters and initial memory by name, their generator's seed and what a lateral law commands.
A name is checked against the laws' declarations when they are resolved (``design.user_laws``);
here, the form of each value."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import AfterValidator, Field, field_serializer, field_validator

from rlv_takeoff.config.base import Strict

LAW_FORMS = '"package.module:function" or "path/to/file.py:function"'
# a value by name: a number, or a list of numbers (a table), in the order the law declares them
Value = float | tuple[float, ...]
Named = tuple[tuple[str, Value], ...]


def split_reference(reference: str) -> tuple[str, str]:
    """(module or file, function) of a law reference; a file is a path ending ".py"."""
    target, _, function = reference.rpartition(":")
    return target, function


def is_file(reference: str) -> bool:
    """Whether ``reference`` names a law in a file ("path/to/file.py:function")."""
    return split_reference(reference)[0].endswith(".py")


def _reference(value: str) -> str:
    target, function = split_reference(value)
    if not target or not function or not all(p.isidentifier() for p in function.split(".")):
        raise ValueError(f"expects {LAW_FORMS}")
    if not target.endswith(".py") and not all(p.isidentifier() for p in target.split(".")):
        raise ValueError(f"expects {LAW_FORMS} (a file's name ends .py)")
    return value


LawReference = Annotated[str, AfterValidator(_reference)]


def _number(name: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise ValueError(f"{name} = {value!r}: expects a finite number or a list of them")
    return float(value)


def _values(name: str, value: Any) -> Value:
    if isinstance(value, list | tuple):
        if not value:
            raise ValueError(f"{name} = []: expects at least one number")
        return tuple(_number(name, v) for v in value)
    return _number(name, value)


def absolute(reference: str, folder: Path) -> str:
    """``reference`` with a relative file path taken from ``folder`` (a module's as it is)."""
    target, function = split_reference(reference)
    if not is_file(reference) or Path(target).is_absolute():
        return reference
    return f"{(folder / target).resolve()}:{function}"


class UserLaws(Strict):
    """The user laws of ``control.pitch = "user"`` and ``control.lateral = "user"``: where each
    is, the values of the parameters and memory they declare (a name no flown law declares is
    an error; one not given takes the law's default), the seed of their random generator and
    whether the lateral law commands the surfaces or the (yaw, roll) accelerations of the
    allocation."""

    pitch: LawReference | None = None
    lateral: LawReference | None = None
    params: Named = ()
    memory: Named = ()
    seed: Annotated[int, Field(ge=0, le=2**53)] = 0  # exact in the float parameters
    lateral_outputs: Literal["accelerations", "surfaces"] = "accelerations"

    @field_validator("params", "memory", mode="before")
    @classmethod
    def _named(cls, value: Any) -> Any:
        """A table name -> value (TOML), kept as (name, value) pairs in its order."""
        if isinstance(value, tuple):  # as kept: (name, value) pairs, or not a table at all
            try:
                value = dict(value)
            except (TypeError, ValueError):
                pass
        if not isinstance(value, dict):
            raise ValueError(f"= {value!r}: expects a table of name = value")
        for name in value:
            if not isinstance(name, str) or not name.isidentifier():
                raise ValueError(f"{name!r}: a name is an identifier (letters, digits, _)")
        return tuple((name, _values(name, v)) for name, v in value.items())

    @field_serializer("params", "memory")
    def _tables(self, value: Named) -> dict[str, Value]:
        return dict(value)
