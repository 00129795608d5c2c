"""User control laws (docs/open-loop.md): from what a user gives (a law declared with ``law``, an
njit or cfunc of the law signature, a plain Python function, or a "package.module:function" or
"path/to/file.py:function" reference) to the compiled function the core calls, with the names
and defaults of its parameters and memory, and their values checked against the scenario's
``[control.user]``. A law that cannot fly is one ``LawError`` line naming it."""

from __future__ import annotations

import enum
import inspect
import operator
import re
import weakref
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, ClassVar, cast

import numba
import numpy as np
from numba.core.ccallback import CFunc
from numba.core.dispatcher import Dispatcher
from numba.core.errors import NumbaError

from rlv_takeoff.config.errors import ConfigError
from rlv_takeoff.config.user import Value
from rlv_takeoff.core.gnc.user import SIGNATURE

ARGUMENTS = ("t", "sig", "ref", "prm", "mem", "rng", "out")
LAW_MODULES = "rlv_takeoff_law_"  # the modules of law files (``flown_laws``): named by their file


class LawError(ConfigError):
    """A user law that cannot fly: not found, not importable, not of the law signature or not
    compiling for it; its one line names the law and what is wrong."""


class Names(enum.IntEnum):
    """The names of a law's parameters or memory, each member the offset of its value in
    ``prm`` or ``mem`` (numba reads a member as a constant); ``defaults`` the values by name, in
    order, ``size`` their length. Made by ``names``."""

    defaults: ClassVar[dict[str, Value]]
    size: ClassVar[int]


def names(
    defaults: Mapping[str, float | list[float] | tuple[float, ...]] | None = None, /, **more: Any
) -> type[Names]:
    """The names of a law's parameters or memory, with their default values (a number, or a
    list of numbers: a table) in order: ``P = names(k_p=-2.0, k_d=-0.3)``, then ``prm[P.k_p]``
    in the law; a table's member is the offset of its first value."""
    given = {**(defaults or {}), **more}
    values: dict[str, Value] = {}
    offsets, n = {}, 0
    for name, value in given.items():
        if not name.isidentifier():
            raise LawError(f"names: {name!r} is not an identifier")
        values[name] = _value(name, value)
        offsets[name] = n
        n += np.size(values[name])
    table = cast("type[Names]", enum.EnumType.__call__(Names, "Names", offsets))
    table.defaults, table.size = values, n
    return table


def _value(name: str, value: Any) -> Value:
    """A default as the scenario holds one: a float, or a tuple of floats."""
    if isinstance(value, list | tuple | np.ndarray):
        if len(value) == 0:
            raise LawError(f"names: {name} = []: a table holds at least one number")
        return tuple(float(v) for v in value)
    if isinstance(value, bool) or not isinstance(value, int | float | np.floating):
        raise LawError(f"names: {name} = {value!r}: expects a number or a list of numbers")
    return float(value)


NO_NAMES = names()


@dataclass(frozen=True, eq=False)
class Law:
    """A user law as the core takes it: ``compiled`` (an njit dispatcher or a cfunc of the law
    signature ``SIGNATURE``), how messages and the scenario name it, the names and defaults of
    its parameters and memory, and whether it is Python called through ``objmode`` (slow),
    with what it raised since ``take_raised`` was last asked (a Python law's exception ends
    the run as a failure of the law, ``_python``). Calling it calls the compiled law."""

    compiled: Any
    name: str
    params: type[Names] = NO_NAMES
    memory: type[Names] = NO_NAMES
    python: bool = False
    raised: list[Exception] = field(default_factory=list, repr=False)

    def __call__(self, *args: Any) -> int:
        return int(self.compiled(*args))

    def take_raised(self) -> Exception | None:
        """What the Python law raised since this was last asked (the first, if several), or
        None; forgotten once taken."""
        taken = self.raised[:1]
        self.raised.clear()
        return taken[0] if taken else None


def law(
    function: Callable[..., Any] | None = None,
    /,
    *,
    params: Mapping[str, Any] | type[Names] | None = None,
    memory: Mapping[str, Any] | type[Names] | None = None,
    python: bool = False,
) -> Any:
    """Decorator: ``function(t, sig, ref, prm, mem, rng, out) -> status`` as a user law,
    compiled at once for the law signature (or, ``python=True``, called as Python through
    numba's object mode: microseconds a call, docs/open-loop.md), with its parameters and
    memory declared by name and default (a mapping, or ``names``). ``@law`` alone declares
    none."""

    def declare(fn: Callable[..., Any]) -> Law:
        name = reference_of(fn)
        declared = _names(params), _names(memory)
        if python:
            return _python_law(fn, name, *declared)
        return Law(_compiled(fn, name), name, *declared)

    return declare if function is None else declare(function)


def _names(declared: Mapping[str, Any] | type[Names] | None) -> type[Names]:
    if declared is None:
        return NO_NAMES
    if isinstance(declared, type) and issubclass(declared, Names):
        return declared
    return names(declared)


def reference_of(function: Any) -> str:
    """How a law given from Python is named in its scenario (``control.user.*``): its file's
    path and name for a script's (``__main__``) or a law file's, else "module:name"."""
    function = getattr(function, "_pyfunc", None) or getattr(function, "py_func", function)
    module = getattr(function, "__module__", None) or "__main__"
    name = str(getattr(function, "__qualname__", None) or getattr(function, "__name__", "law"))
    if not all(part.isidentifier() for part in name.split(".")):
        name = str(getattr(function, "__name__", "law"))  # a closure's "f.<locals>.g" is "g"
    code = getattr(function, "__code__", None)
    where = Path(code.co_filename) if code is not None else None
    if (module == "__main__" or module.startswith(LAW_MODULES)) and where and where.is_file():
        return f"{where.resolve()}:{name}"
    return f"{module}:{name}"


def _arity(fn: Callable[..., Any], name: str) -> None:
    """A ``LawError`` if ``fn`` is no function or cannot take the law's seven arguments."""
    if isinstance(fn, type) or not callable(fn):
        raise LawError(f"law {name}: {fn!r} is not a function")
    try:
        signature = inspect.signature(fn)
    except ValueError:  # no signature to inspect (a builtin): a call says what is wrong
        return
    try:
        signature.bind(*ARGUMENTS)
    except TypeError:
        raise LawError(
            f"law {name}: takes {signature}; a law takes 7 arguments ({', '.join(ARGUMENTS)})"
        ) from None


_ANSI = re.compile(r"\x1b\[[0-9;]*m")
_NOISE = ("Failed in nopython mode pipeline", "During:", "Enable logging", "For more information")


def _reason(exc: BaseException) -> str:
    """numba's error as one line: what is wrong and where (the file and line it shows)."""
    text = _ANSI.sub("", str(exc))
    where = re.search(r'File "([^"]+)", line (\d+)', text)
    lines = []
    for line in (raw.strip() for raw in text.splitlines()):
        if line.startswith('File "') or line.startswith("^"):
            break
        if line and not line.startswith(_NOISE) and not line.startswith("- "):
            lines.append(line)
    said = " ".join(lines) or type(exc).__name__
    return f"{said} ({Path(where.group(1)).name}, line {where.group(2)})" if where else said


def shown(signature: Any) -> str:
    """A numba signature as one writes it: ``int64(float64, float64[::1], ...)``."""
    if signature is None:
        return "no signature"

    def one(kind: Any) -> str:
        if isinstance(kind, numba.types.Array):
            axes = ", ".join([":"] * (kind.ndim - 1) + ["::1" if kind.layout == "C" else ":"])
            return f"{kind.dtype}[{axes}]"
        return str(kind)

    return f"{one(signature.return_type)}({', '.join(one(a) for a in signature.args)})"


def _compiled(fn: Callable[..., Any], name: str) -> Any:
    """``fn`` compiled by numba for the law signature alone (no cache: a law compiles in a
    fraction of a second)."""
    if isinstance(fn, Dispatcher | CFunc):
        return _checked(fn, name)
    _arity(fn, name)
    try:
        return numba.njit(SIGNATURE, error_model="numpy", cache=False, nogil=True)(fn)
    except (NumbaError, TypeError) as exc:
        raise LawError(
            f"law {name}: does not compile for the law signature: {_reason(exc)}"
        ) from None


def _checked(fn: Dispatcher | CFunc, name: str) -> Any:
    """A numba function given as it is: a cfunc of the law signature, or a dispatcher compiled
    for it (a lazy one is compiled for it now)."""
    if isinstance(fn, CFunc):
        signature = getattr(fn, "_sig", None)  # what numba compiled it for
        if signature != SIGNATURE:
            raise LawError(
                f"law {name}: a cfunc of {shown(signature)}, not of the law signature "
                f"{shown(SIGNATURE)} (rlv_takeoff.laws.SIGNATURE)"
            )
        return fn
    for args, overload in fn.overloads.items():
        if args == SIGNATURE.args and overload.signature.return_type == SIGNATURE.return_type:
            return fn
    if not getattr(fn, "_can_compile", True):
        compiled = "; ".join(shown(s) for s in fn.nopython_signatures) or "nothing"
        raise LawError(
            f"law {name}: compiled for {compiled}, not the law signature {shown(SIGNATURE)} "
            "(rlv_takeoff.laws.SIGNATURE)"
        )
    _arity(fn.py_func, name)
    try:
        fn.compile(SIGNATURE)
    except (NumbaError, TypeError) as exc:
        raise LawError(
            f"law {name}: does not compile for the law signature: {_reason(exc)}"
        ) from None
    return fn


RAISED = -(2**62)  # the status of a Python law that raised: a failure, the exception kept


def _python(fn: Callable[..., Any], name: str, raised: list[Exception]) -> Any:
    """A compiled law of the signature that calls the Python ``fn`` through numba's object
    mode. What ``fn`` raises is put in ``raised`` and ends the run as a failure of the law
    (``RAISED``), which the shell reports as the exception (``FlownLaws.ended``): an
    exception through the compiled loop would leak its arrays (3.5 MB a run of ``nominal``)."""
    _arity(fn, name)

    def call(t, sig, ref, prm, mem, rng, out):
        try:
            status = fn(t, sig, ref, prm, mem, rng, out)
            try:
                return operator.index(status)
            except TypeError:
                raise TypeError(
                    f"law {name} returned {status!r}: a law returns its status, an integer, "
                    "0 to go on"
                ) from None
        except Exception as exc:  # not a Ctrl-C: that one goes through
            raised.append(exc)
            return RAISED

    @numba.njit(SIGNATURE, cache=False)
    def python_law(t, sig, ref, prm, mem, rng, out):
        with numba.objmode(status="int64"):
            status = call(t, sig, ref, prm, mem, rng, out)
        return status

    return python_law


def _python_law(
    fn: Callable[..., Any],
    name: str,
    params: type[Names] = NO_NAMES,
    memory: type[Names] = NO_NAMES,
) -> Law:
    """The ``Law`` of the Python ``fn`` (``_python``), keeping what it raises."""
    raised: list[Exception] = []
    return Law(_python(fn, name, raised), name, params, memory, True, raised)


# the laws made of plain functions and numba functions given as they are, by the function
_MADE: weakref.WeakKeyDictionary[Any, Law] = weakref.WeakKeyDictionary()


def as_law(given: Any, name: str | None = None) -> Law:
    """``given`` as a ``Law``: a ``Law`` as it is, a numba function of the law signature as it
    is (no names), a plain Python function through the slow path (no names)."""
    if isinstance(given, Law):
        return given
    name = name or reference_of(given)
    if isinstance(given, type) or not callable(given):
        raise LawError(f"law {name}: {given!r} is not a function")
    made = _MADE.get(given)
    if made is None:
        if isinstance(given, Dispatcher | CFunc):
            made = Law(_checked(given, name), name)
        else:
            made = _python_law(given, name)
        _MADE[given] = made
    return made
