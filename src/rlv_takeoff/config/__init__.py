"""Configuration: pydantic models, TOML loading and the checks of a scenario against its vehicle."""

from rlv_takeoff.config.errors import ConfigError
from rlv_takeoff.config.load import (
    builtin_names,
    load_scenario,
    load_vehicle,
    override,
    validate_scenario,
)
from rlv_takeoff.config.scenario import Scenario
from rlv_takeoff.config.vehicle import Vehicle

__all__ = [
    "ConfigError",
    "Scenario",
    "Vehicle",
    "builtin_names",
    "load_scenario",
    "load_vehicle",
    "override",
    "validate_scenario",
]
