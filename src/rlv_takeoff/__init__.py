"""rlv-takeoff: 6-DOF simulation, guidance and control of the autonomous horizontal takeoff of a
reusable launch vehicle (TLC guidance, MPC/IMPC attitude control).

The public names are imported on first use, so that ``import rlv_takeoff`` (and the start of the
command line) stays light: nothing is imported here at run time, not even ``typing`` (a Ctrl-C
while the console script imports this package, before it can catch one, would be a traceback)."""

from __future__ import annotations

TYPE_CHECKING = False  # typing.TYPE_CHECKING, without importing typing
if TYPE_CHECKING:
    from typing import Any

__version__ = "0.1.0"

# public name -> the submodule that defines it
_EXPORTS = {
    "ConfigError": "config",
    "Scenario": "config",
    "Vehicle": "config",
    "load_scenario": "config",
    "load_vehicle": "config",
    "RunResults": "files.results",
    "load_results": "files.results",
    "write_results": "files.results",
    "Result": "simulation.flight",
    "simulate": "simulation.flight",
    "law": "laws",  # a user's control law (docs/open-loop.md)
    "Simulator": "simulation.stepper",
    "run_campaign": "views.campaign",  # the campaign, with its report written
    "linearize": "analysis.linear",
    "iosystem": "analysis.linear",
    "controller_lti": "analysis.lti",
}

__all__ = [
    "ConfigError",
    "Result",
    "RunResults",
    "Scenario",
    "Vehicle",
    "__version__",
    "controller_lti",
    "iosystem",
    "law",
    "linearize",
    "load_results",
    "load_scenario",
    "load_vehicle",
    "run_campaign",
    "simulate",
    "write_results",
]

if TYPE_CHECKING:
    from rlv_takeoff.analysis.linear import iosystem, linearize
    from rlv_takeoff.analysis.lti import controller_lti
    from rlv_takeoff.config import ConfigError, Scenario, Vehicle, load_scenario, load_vehicle
    from rlv_takeoff.files.results import RunResults, load_results, write_results
    from rlv_takeoff.laws import law
    from rlv_takeoff.simulation.flight import Result, simulate
    from rlv_takeoff.views.campaign import run_campaign


def __getattr__(name: str) -> Any:
    """A public name, imported from its submodule the first time it is asked for."""
    if name not in _EXPORTS:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    from importlib import import_module

    value = getattr(import_module(f".{_EXPORTS[name]}", __name__), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    """The public names and the module's own dunders (``__version__``, ``__all__``...), not
    the helpers of this file nor the submodules imported so far."""
    return sorted({*__all__, *(n for n in globals() if n.startswith("__") and n.endswith("__"))})
