"""The user laws a scenario flies (docs/open-loop.md): each imported from its reference in
``[control.user]`` ("package.module:function", or "path/to/file.py:function" loaded from the
file) or given from Python, with the values of its parameters and initial memory from the
scenario by name (a name no flown law declares is an error, one not given its default)."""

from __future__ import annotations

import dataclasses
import difflib
import hashlib
import importlib
import importlib.util
import sys
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from types import ModuleType
from typing import Any

import numpy as np

from rlv_takeoff.config.errors import ConfigError
from rlv_takeoff.config.load import override
from rlv_takeoff.config.scenario import Scenario
from rlv_takeoff.config.user import Named, is_file, split_reference
from rlv_takeoff.core.gnc.user import no_law
from rlv_takeoff.core.layout import Status
from rlv_takeoff.core.layout.user import LATERAL_ACC, LATERAL_SURFACES, Out
from rlv_takeoff.design.controllers import PLANES
from rlv_takeoff.design.user_laws import (
    LAW_MODULES,
    Law,
    LawError,
    Names,
    as_law,
    reference_of,
)

EMPTY = np.zeros(0)


@dataclass(frozen=True, eq=False)
class FlownLaws:
    """The user laws of a run, (pitch, lateral), None where a built-in law flies the channel,
    with the values of their parameters and initial memory (``prm``, ``mem``) as packed, and
    whether the lateral law commands the surfaces."""

    laws: tuple[Law | None, Law | None]
    prm: tuple[np.ndarray, np.ndarray]
    mem: tuple[np.ndarray, np.ndarray]
    surfaces: bool = False

    @property
    def functions(self) -> tuple[Any, Any]:
        """The compiled laws the core calls (``core.gnc.user.no_law`` for a built-in's
        channel)."""
        pitch, lateral = (no_law if law is None else law.compiled for law in self.laws)
        return pitch, lateral

    @property
    def flying(self) -> bool:
        """Whether a user law flies a channel."""
        return any(law is not None for law in self.laws)

    def memory_names(self) -> list[str]:
        """A name per value of the memory as the core logs it, the pitch law's then the lateral
        law's: a number's name, or ``name_i`` for each value of a table."""
        out: list[str] = []
        for law in self.laws:
            for name, value in (law.memory.defaults if law else {}).items():
                out += (
                    [name]
                    if isinstance(value, float)
                    else [f"{name}_{i}" for i in range(len(value))]
                )
        return out

    def outputs(self) -> tuple[Out, ...]:
        """The commands the flown laws write (``layout.Out``), in its order."""
        pitch, lateral = self.laws
        out = [Out.delta_e_cmd] if pitch else []
        if lateral:
            out += LATERAL_SURFACES if self.surfaces else LATERAL_ACC
        return tuple(out)

    def ended(self, status: int) -> tuple[int, Exception | None]:
        """The status of a run the core ended with ``status``, and what a Python law raised
        in it: such a law ends the core's run as ``user_law_failed`` (``user_laws._python``),
        which is ``user_law_error`` with its exception. Forgets what the laws raised: ask once
        at the end of a run (and before, to start clean)."""
        raised = [r for r in (law.take_raised() for law in self.laws if law) if r is not None]
        if raised and status == Status.user_law_failed:
            return int(Status.user_law_error), raised[0]
        return status, None

    @property
    def columns(self) -> int:
        """The log columns the core writes after its own (``sim.loop._record_user``): the
        memory of both laws, then every command out; none if no user law flies."""
        return sum(m.size for m in self.mem) + len(Out) if self.flying else 0

    def named(self) -> str:
        """The flown laws in words ("pitch law NAME, lateral law NAME"), for a failure reason
        (the core does not say which of two failed)."""
        pairs = zip(PLANES, self.laws, strict=True)
        return ", ".join(f"{plane} law {law.name}" for plane, law in pairs if law)


NO_USER_LAWS = FlownLaws((None, None), (EMPTY, EMPTY), (EMPTY, EMPTY))


def with_laws(scenario: Scenario, given: Mapping[str, Any]) -> Scenario:
    """``scenario`` flying the laws ``given`` by channel ("pitch", "lateral"; None: as the
    scenario says): the channel set to "user" and ``control.user.<channel>`` naming the law
    (a reference as it is, a function by ``reference_of``). A user law flies the closed loop
    only: a ``ConfigError`` otherwise."""
    control: dict[str, Any] = {}
    for plane in PLANES:
        law = given.get(plane)
        if law is None:
            continue
        if scenario.control.mode != "closed-loop":
            raise ConfigError(
                f"{plane}_law: a user law flies the closed loop; scenario '{scenario.name}' "
                f'has control.mode = "{scenario.control.mode}"'
            )
        name = law if isinstance(law, str) else law.name if isinstance(law, Law) else None
        control[plane] = "user"
        control.setdefault("user", {})[plane] = name or reference_of(law)
    return override(scenario, control=control) if control else scenario


def flown_laws(scenario: Scenario, given: Mapping[str, Any] | None = None) -> FlownLaws:
    """The user laws ``scenario`` flies (in the closed loop, on a channel set to "user"): the
    law ``given`` for a channel (a ``Law``, a numba or plain Python function), else its
    ``control.user`` reference imported; ``LawError`` if one cannot fly, ``ConfigError`` for
    a parameter or memory value that does not fit the laws' declarations."""
    c = scenario.control
    if c.mode != "closed-loop" or "user" not in (c.pitch, c.lateral):
        return NO_USER_LAWS
    laws: list[Law | None] = []
    for plane in PLANES:
        key = f"control.user.{plane}"
        mine = (given or {}).get(plane)
        if getattr(c, plane) != "user":
            laws.append(None)
        elif mine is not None and not isinstance(mine, str):
            laws.append(as_law(mine, getattr(c.user, plane)))
        else:
            laws.append(resolve(getattr(c.user, plane), key))
    pair = (laws[0], laws[1])
    _one_column_each(pair)
    prm = _values(c.user.params, pair, "params")
    mem = _values(c.user.memory, pair, "memory")
    return FlownLaws(pair, prm, mem, c.user.lateral_outputs == "surfaces")


def _one_column_each(laws: tuple[Law | None, Law | None]) -> None:
    """Each memory name is a column (``user_<name>``): the two laws may not share one."""
    pitch, lateral = laws
    if pitch and lateral:
        shared = set(pitch.memory.defaults) & set(lateral.memory.defaults)
        if shared:
            raise ConfigError(
                f"control.user.memory: {', '.join(sorted(shared))} declared by both the pitch "
                f"law {pitch.name} and the lateral law {lateral.name}: a memory name is one "
                "log column, rename one"
            )


def _values(
    given: Named, laws: tuple[Law | None, Law | None], kind: str
) -> tuple[np.ndarray, np.ndarray]:
    """The values of ``kind`` ("params" or "memory") of each law, as packed: the scenario's
    by name where it gives one (a name declared by both laws is one value), else the law's
    default; a name no flown law declares is an error."""
    declared = [getattr(law, kind) if law else None for law in laws]
    known = {name for d in declared if d for name in d.defaults}
    values = dict(given)
    for name in values:
        if name not in known:
            flown = [f"the {p} law {law.name}" for p, law in zip(PLANES, laws, strict=True) if law]
            close = difflib.get_close_matches(name, known, n=3)
            hint = f"; did you mean {', '.join(repr(c) for c in close)}?" if close else ""
            who = "it declares" if len(flown) == 1 else "they declare"
            what = "a parameter of" if kind == "params" else "in the memory of"
            raise ConfigError(
                f"control.user.{kind}.{name}: not {what} {' nor '.join(flown)} ({who} "
                f"{', '.join(sorted(known)) or 'none'}){hint}"
            )
    return tuple(_packed(d, values, kind) for d in declared)  # type: ignore[return-value]


def _packed(declared: type[Names] | None, values: dict[str, Any], kind: str) -> np.ndarray:
    if declared is None:
        return EMPTY
    out = []
    for name, default in declared.defaults.items():
        value = values.get(name, default)
        if isinstance(default, float) != isinstance(value, float) or np.size(value) != np.size(
            default
        ):
            shape = (
                "a number" if isinstance(default, float) else f"a list of {len(default)} numbers"
            )
            raise ConfigError(
                f"control.user.{kind}.{name} = {_shown(value)}: expects {shape}, as the law "
                f"declares it ({_shown(default)})"
            )
        out.append(np.atleast_1d(np.asarray(value, float)))
    return np.concatenate(out) if out else EMPTY


def _shown(value: Any) -> str:
    return repr(list(value)) if isinstance(value, tuple) else repr(value)


# --- finding a law by its reference -------------------------------------------------------------
_FILES: dict[tuple[str, int, int], ModuleType] = {}


def resolve(reference: str, key: str) -> Law:
    """The law ``reference`` names ("package.module:function" or "path/to/file.py:function",
    a relative file taken from the current folder), imported; ``LawError`` (naming ``key``) if
    it cannot be found, imported, or is not a law."""
    target, function = split_reference(reference)
    said = f"{key} = {reference!r}"
    module = _file_module(target, said) if is_file(reference) else _module(target, said)
    found: Any = module
    for part in function.split("."):
        if not hasattr(found, part):
            close = difflib.get_close_matches(
                part, [n for n in dir(found) if not n.startswith("_")], n=3
            )
            hint = f"; did you mean {', '.join(repr(c) for c in close)}?" if close else ""
            raise LawError(f"{said}: {target} has no {part!r}{hint}")
        found = getattr(found, part)
    try:
        found = as_law(found, reference)
    except LawError as exc:  # named once
        raise LawError(f"{said}: {str(exc).removeprefix(f'law {reference}: ')}") from None
    return found if found.name == reference else dataclasses.replace(found, name=reference)


def _module(name: str, said: str) -> ModuleType:
    try:
        return importlib.import_module(name)
    except ConfigError as exc:  # a law of the module that cannot fly (``law`` compiles it)
        raise LawError(f"{said}: {exc}") from None
    except ModuleNotFoundError as exc:
        if exc.name and name.startswith(exc.name):
            raise LawError(
                f"{said}: no module {exc.name!r} (a law in a file of its own: "
                '"path/to/file.py:function")'
            ) from None
        raise LawError(f"{said}: cannot import {name}: {type(exc).__name__}: {exc}") from None
    except Exception as exc:
        raise LawError(f"{said}: cannot import {name}: {type(exc).__name__}: {exc}") from None


def _file_module(target: str, said: str) -> ModuleType:
    """The module of the law file ``target``, loaded once per version of the file (its path,
    modification time and size): a changed file is loaded again."""
    path = Path(target).resolve()
    if not path.is_file():
        raise LawError(f"{said}: no such file {path}")
    stat = path.stat()
    version = (str(path), stat.st_mtime_ns, stat.st_size)
    if version not in _FILES:
        name = f"{LAW_MODULES}{hashlib.sha256(str(path).encode()).hexdigest()[:12]}_{path.stem}"
        spec = importlib.util.spec_from_file_location(name, path)
        assert spec is not None and spec.loader is not None
        module = importlib.util.module_from_spec(spec)
        sys.modules[name] = module  # numba and inspect find the module of its functions
        try:
            spec.loader.exec_module(module)
        except ConfigError as exc:
            del sys.modules[name]
            raise LawError(f"{said}: {exc}") from None
        except Exception as exc:
            del sys.modules[name]
            raise LawError(
                f"{said}: cannot import {path.name}: {type(exc).__name__}: {exc}"
            ) from None
        _FILES[version] = module
    return _FILES[version]
