"""Reading vehicle and scenario TOML files into validated models; every user mistake becomes
one ``ConfigError`` line naming the file, the keys, the values and what is allowed."""

from __future__ import annotations

import difflib
import tomllib
from collections.abc import Iterable, Mapping
from importlib import resources
from pathlib import Path
from typing import Any

from rlv_takeoff.config.base import merge_tables
from rlv_takeoff.config.consistency import check_faults, initial_phase
from rlv_takeoff.config.errors import ConfigError
from rlv_takeoff.config.keys import nest
from rlv_takeoff.config.scenario import Scenario
from rlv_takeoff.config.user import absolute
from rlv_takeoff.config.vehicle import Vehicle, VehicleSpec, vehicle_table

DEFAULT_VEHICLE = "defaults/vehicle.toml"
Overrides = Mapping[str, Any] | Iterable[tuple[str, Any]]


def _read_toml(text: str, origin: str) -> dict[str, Any]:
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        hint = (  # what some Windows editors put first
            "; the file starts with a UTF-8 byte-order mark: save it without one"
            if text.startswith("\ufeff")
            else ""
        )
        raise ConfigError(f"{origin}: invalid TOML: {exc}{hint}") from None


def _read_file(path: Path, what: str) -> str:
    try:
        return path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ConfigError(f"{path}: no such file") from None
    except IsADirectoryError:
        raise ConfigError(f"{path}: is a folder, not a {what} file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ConfigError(f"{path}: cannot read: {exc}") from None


def default_vehicle_text() -> str:
    """The shipped default vehicle file, with its source notes."""
    return resources.files("rlv_takeoff.config").joinpath(DEFAULT_VEHICLE).read_text()


def load_vehicle(
    ref: str | VehicleSpec = "default", base_dir: Path | None = None, *, origin: str = "scenario"
) -> Vehicle:
    """A scenario's vehicle (``Scenario.vehicle``, or its ``base``): the default vehicle, or a
    vehicle file laid over it (a relative path is taken from ``base_dir``, the scenario file's
    folder), with the scenario's vehicle keys laid over that (their errors name ``origin`` and
    the ``vehicle.`` keys)."""
    if not isinstance(ref, VehicleSpec):
        ref = VehicleSpec(base=ref if ref == "default" or base_dir is None else str(base_dir / ref))
    data, where = _read_toml(default_vehicle_text(), DEFAULT_VEHICLE), DEFAULT_VEHICLE
    if ref.base != "default":
        where = ref.base
        data = merge_tables(data, _read_toml(_read_file(Path(where), "vehicle"), where))
    vehicle = Vehicle.checked(data, where)
    tables = ref.model_dump(exclude={"base"})
    if not tables:
        return vehicle
    return Vehicle.checked(merge_tables(data, tables), origin, prefix=("vehicle",))


SCENARIOS_PACKAGE = "rlv_takeoff.scenarios"


def builtins(package: str) -> list[str]:
    """Names of the built-in TOML files of ``package`` (its ``NAME.toml`` data files)."""
    folder = resources.files(package)
    return sorted(p.name[:-5] for p in folder.iterdir() if p.name.endswith(".toml"))


def builtin_or_file(source: str, package: str, what: str) -> tuple[str, str, Path | None]:
    """The TOML text of ``source``, a built-in name of ``package`` or a TOML file, where it
    comes from (for messages) and the file's folder (None for a built-in); ``what`` (a
    "scenario", a "campaign") names it in the ``ConfigError`` of a missing file or an unknown
    name, which offers the close built-in names."""
    names = builtins(package)
    if source in names:
        text = resources.files(package).joinpath(f"{source}.toml").read_text()
        return text, f"built-in {what} '{source}'", None
    path = Path(source)
    if path.suffix == ".toml" and path.stem in names and not path.exists():
        raise ConfigError(
            f"{path}: no such file; for the built-in {what}, give its name: {path.stem}"
        )
    if path.suffix == ".toml" or path.exists():
        return _read_file(path, what), str(path), path.parent
    close = difflib.get_close_matches(source, names, n=3)
    hint = f"; did you mean {', '.join(repr(c) for c in close)}?" if close else ""
    raise ConfigError(
        f"unknown {what} '{source}': not a built-in {what} (rlv-takeoff list) "
        f"nor a .toml file{hint}"
    )


def builtin_names() -> list[str]:
    """Names of the built-in scenarios (files in the package's ``scenarios`` folder)."""
    return builtins(SCENARIOS_PACKAGE)


def load_scenario(
    source: str | Path, overrides: Overrides = (), *, via: str = "overrides"
) -> tuple[Scenario, Vehicle]:
    """A scenario and its vehicle from a built-in name or a TOML path, with dotted-key
    ``overrides`` (a mapping or (key, value) pairs, e.g. ``{"uncertainty.lift": 0.9}``) laid
    over the file before it is validated; errors name the overrides ``via`` (the CLI: "--set").
    A vehicle path in the file is taken from the file's folder, one in an override from the
    current folder; the Scenario keeps it absolute. So is a user law's file
    (``control.user.pitch``, ``control.user.lateral``)."""
    data, origin = _scenario_data(str(source), ())
    pairs = _pairs(overrides, via)
    for key, value in pairs:
        data = merge_tables(_vehicle_base(data), nest({key: value}))
    if pairs:
        data = _law_files(data, Path.cwd())
    if pairs:
        origin += f" with {via} " + ", ".join(f"{k}={v!r}" for k, v in pairs)
    return _checked(Scenario.checked(_vehicle_base(data), origin), None, origin)


def validate_scenario(
    scenario: Scenario, vehicle: Vehicle | None = None
) -> tuple[Scenario, Vehicle]:
    """``scenario`` validated again however it was made (``model_copy(update=...)`` skips
    validation), with the start checks, and ``vehicle`` validated again (by default the
    scenario's own, ``load_vehicle(scenario.vehicle)``); ``ConfigError`` names the key."""
    origin = f"scenario '{scenario.name}'"
    return _checked(Scenario.checked(scenario.model_dump(warnings=False), origin), vehicle, origin)


def override(scenario: Scenario, **sections: Any) -> Scenario:
    """``scenario`` with ``sections`` (nested tables, as in the TOML file) laid over it key by
    key and validated again, e.g. ``override(sc, run={"t_end_s": 20.0})``."""
    data = merge_tables(scenario.model_dump(warnings=False), sections)
    return Scenario.checked(data, f"scenario '{scenario.name}' with overrides")


def _checked(scenario: Scenario, vehicle: Vehicle | None, origin: str) -> tuple[Scenario, Vehicle]:
    """``scenario`` with its vehicle (or ``vehicle`` validated again), once the start checks
    (``consistency.initial_phase``, ``consistency.check_faults``) pass."""
    if vehicle is None:
        vehicle = load_vehicle(scenario.vehicle, origin=origin)
    else:
        vehicle = Vehicle.checked(vehicle.model_dump(warnings=False), f"vehicle '{vehicle.name}'")
    try:
        initial_phase(scenario, vehicle)
        check_faults(scenario, vehicle)
    except ConfigError as exc:
        raise ConfigError(f"{origin}: {exc}") from None
    return scenario, vehicle


def _vehicle_base(data: dict[str, Any], base_dir: Path | None = None) -> dict[str, Any]:
    """``data`` with its vehicle as a table (so that vehicle keys merge into it), a relative
    ``base`` taken from ``base_dir``."""
    table = vehicle_table(data.get("vehicle"))
    if not isinstance(table, dict):
        return data
    base = table.get("base")
    if base_dir is not None and isinstance(base, str) and base != "default":
        table = {**table, "base": str(base_dir / base)}
    return {**data, "vehicle": table}


def _law_files(data: dict[str, Any], folder: Path) -> dict[str, Any]:
    """``data`` with the relative file paths of its user laws taken from ``folder``."""
    user = data.get("control", {}).get("user") if isinstance(data.get("control"), dict) else None
    if not isinstance(user, dict):
        return data
    user = {
        plane: absolute(ref, folder)
        if plane in ("pitch", "lateral") and isinstance(ref, str)
        else ref
        for plane, ref in user.items()
    }
    return {**data, "control": {**data["control"], "user": user}}


def _pairs(overrides: Overrides, via: str) -> list[tuple[str, Any]]:
    items = overrides.items() if isinstance(overrides, Mapping) else overrides
    pairs = []
    for item in items:
        if not (isinstance(item, tuple | list) and len(item) == 2):
            raise ConfigError(f"{via} {item!r}: expected a (key, value) pair")
        key, value = item
        if not isinstance(key, str) or not all(key.split(".")):
            raise ConfigError(f"{via} key {key!r}: expected a dotted key, e.g. uncertainty.lift")
        pairs.append((key, value))
    return pairs


def _scenario_data(source: str, chain: tuple[str, ...]) -> tuple[dict[str, Any], str]:
    """The tables of the scenario ``source`` (a built-in name or a TOML path) and where they
    come from: a file's ``base`` (a built-in name or a scenario file, relative to the file's
    folder) first, the file's own tables laid over it key by key; a based file without a
    ``name`` is named after itself. ``chain``: the files on the way here (a loop is refused)."""
    text, origin, base_dir = builtin_or_file(source, SCENARIOS_PACKAGE, "scenario")
    data = _vehicle_base(_read_toml(text, origin), base_dir)
    if base_dir is not None:
        data = _law_files(data, base_dir)
    base = data.pop("base", None)
    if base is None:
        return data, origin
    if not isinstance(base, str) or not base:
        raise ConfigError(f"{origin}: base = {base!r}: expects a built-in scenario name or a file")
    path = base  # a built-in name, or a file relative to this one
    if base_dir is not None and base not in builtin_names():
        if base.endswith(".toml") or (base_dir / base).exists():
            path = str((base_dir / base).resolve())
    here = str(Path(source).resolve()) if base_dir is not None else source
    if path in (*chain, here):
        raise ConfigError(f"{origin}: base = {base!r}: the scenario is its own base")
    try:
        under, where = _scenario_data(path, (*chain, here))
    except ConfigError as exc:
        raise ConfigError(f"{origin}: base: {exc}") from None
    Scenario.checked(under, where)  # a mistake in the base names the base's file
    own = {"name": Path(source).stem, "description": ""} if base_dir is not None else {}
    return merge_tables(merge_tables(under, own), data), origin
