"""rlv-takeoff: 6-DOF simulation, guidance and control of the autonomous horizontal takeoff of
a reusable launch vehicle (TLC guidance, MPC/IMPC attitude control)."""

__version__ = "0.1.0"

from .config import ConfigError, Scenario, Vehicle, load_scenario, load_vehicle
from .results import RunResults, load_results, write_results
from .simulate import Result, simulate

__all__ = ["ConfigError", "Result", "RunResults", "Scenario", "Vehicle", "__version__",
           "load_results", "load_scenario", "load_vehicle", "simulate", "write_results"]
