"""rlv-takeoff: 6-DOF simulation, guidance and control of the autonomous horizontal takeoff of
a reusable launch vehicle (TLC guidance, MPC/IMPC attitude control)."""

__version__ = "0.1.0"

from .config import ConfigError, Scenario, Vehicle, load_scenario, load_vehicle  # noqa: E402
from .results import read_timeseries, write_results  # noqa: E402
from .simulate import Result, simulate  # noqa: E402

__all__ = ["ConfigError", "Result", "Scenario", "Vehicle", "__version__", "load_scenario",
           "load_vehicle", "read_timeseries", "simulate", "write_results"]
