"""Reading vehicle and scenario TOML files into validated models; every user mistake becomes
one ``ConfigError`` line naming the file, the key, the value and what is allowed."""

from __future__ import annotations

import difflib
import tomllib
from collections.abc import Sequence
from importlib import resources
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ValidationError

from .errors import ConfigError
from .models import Scenario, Vehicle
from .pack import initial_phase


def _read_toml(text: str, origin: str) -> dict[str, Any]:
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"{origin}: invalid TOML: {exc}") from None


def _validate(model: type[BaseModel], data: dict[str, Any], origin: str) -> Any:
    try:
        return model.model_validate(data)
    except ValidationError as exc:
        errors = exc.errors()
        raise ConfigError(_describe(errors[0], origin, len(errors) - 1)) from None


def _describe(err: Any, origin: str, more: int) -> str:
    loc = [str(part) for part in err["loc"]]
    key = ".".join(loc) or "(top level)"
    extra = f" (and {more} more error{'s' if more > 1 else ''})" if more else ""
    if err["type"] == "extra_forbidden":
        return f"{origin}: unknown key '{key}'{extra}"
    if err["type"] == "missing":
        return f"{origin}: missing key '{key}'{extra}"
    msg = err["msg"].removeprefix("Value error, ")
    if err["type"] in ("value_error", "assertion_error") and isinstance(err.get("input"), dict):
        return f"{origin}: {key}: {msg}{extra}"
    return f"{origin}: {key} = {err.get('input')!r}: {msg}{extra}"


def _nest(keys: list[str], value: Any) -> dict[str, Any]:
    return {keys[0]: value if len(keys) == 1 else _nest(keys[1:], value)}


def merge_tables(base: dict[str, Any], over: dict[str, Any]) -> dict[str, Any]:
    """``over`` laid onto ``base``, table by table (as a file is laid over the defaults)."""
    out = dict(base)
    for key, value in over.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = merge_tables(out[key], value)
        else:
            out[key] = value
    return out


def default_vehicle_text() -> str:
    """The shipped default vehicle file, with its source notes."""
    return resources.files("rlv_takeoff.config").joinpath("defaults/vehicle.toml").read_text()


def load_vehicle(ref: str = "default", base_dir: Path | None = None) -> Vehicle:
    """The default vehicle, or a vehicle file laid over it (a relative path is taken from
    ``base_dir``, the scenario file's folder)."""
    data = _read_toml(default_vehicle_text(), "defaults/vehicle.toml")
    if ref != "default":
        path = Path(ref)
        if not path.is_absolute() and base_dir is not None:
            path = base_dir / path
        data = merge_tables(data, _read_toml(_read_file(path), str(path)))
        return _validate(Vehicle, data, str(path))
    return _validate(Vehicle, data, "defaults/vehicle.toml")


def _read_file(path: Path) -> str:
    try:
        return path.read_text()
    except FileNotFoundError:
        raise ConfigError(f"{path}: no such file") from None
    except (IsADirectoryError, PermissionError, UnicodeDecodeError) as exc:
        raise ConfigError(f"{path}: cannot read: {exc}") from None


def builtin_names() -> list[str]:
    """Names of the built-in scenarios (files in the package's ``scenarios`` folder)."""
    folder = resources.files("rlv_takeoff.scenarios")
    return sorted(p.name[:-5] for p in folder.iterdir() if p.name.endswith(".toml"))


def builtin_text(name: str) -> str:
    return resources.files("rlv_takeoff.scenarios").joinpath(f"{name}.toml").read_text()


def load_scenario(source: str | Path,
                  overrides: Sequence[tuple[str, Any]] = ()) -> tuple[Scenario, Vehicle]:
    """A scenario and its vehicle from a built-in name or a TOML path, with dotted-key
    ``overrides`` (as ``--set``) laid over the file before it is validated."""
    text, origin, base_dir = _scenario_source(str(source))
    data = _read_toml(text, origin)
    for key, value in overrides:
        data = merge_tables(data, _nest(key.split("."), value))
    if overrides:
        origin += " with " + " ".join(f"--set {k}={v!r}" for k, v in overrides)
    scenario = _validate(Scenario, data, origin)
    vehicle = load_vehicle(scenario.vehicle, base_dir)
    try:
        initial_phase(scenario, vehicle)
    except ConfigError as exc:
        raise ConfigError(f"{origin}: {exc}") from None
    return scenario, vehicle


def _scenario_source(source: str) -> tuple[str, str, Path | None]:
    names = builtin_names()
    if source in names:
        return builtin_text(source), f"built-in scenario '{source}'", None
    path = Path(source)
    if path.suffix == ".toml" or path.exists():
        return _read_file(path), str(path), path.parent
    close = difflib.get_close_matches(source, names, n=3)
    hint = f"; did you mean {', '.join(repr(c) for c in close)}?" if close else ""
    raise ConfigError(f"unknown scenario '{source}': not a built-in name "
                      f"(rlv-takeoff list) nor a .toml file{hint}")


def override(scenario: Scenario, **sections: dict[str, Any]) -> Scenario:
    """``scenario`` with ``sections`` (nested tables, as in the TOML file) laid over it and
    validated again, e.g. ``override(sc, run={"t_end_s": 20.0})``."""
    data = merge_tables(scenario.model_dump(), sections)
    return _validate(Scenario, data, f"scenario '{scenario.name}' with overrides")
