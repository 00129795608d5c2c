"""rlv-takeoff: 6-DOF simulation, guidance and control of the autonomous horizontal takeoff of
a reusable launch vehicle (TLC guidance, MPC/IMPC attitude control).

The public names are imported on first use, so that ``import rlv_takeoff`` (and the start of
the command line) stays light: nothing is imported here at run time but ``sys``, not even
``typing`` (a Ctrl-C while the console script imports this package, before it can catch one,
would be a traceback)."""

from __future__ import annotations

import sys

TYPE_CHECKING = False  # typing.TYPE_CHECKING, without importing typing
if TYPE_CHECKING:
    from typing import Any
_Module = type(sys)  # types.ModuleType, without importing types

__version__ = "0.1.0"

# public name -> the submodule that defines it
_EXPORTS = {
    "ConfigError": "config",
    "Scenario": "config",
    "Vehicle": "config",
    "load_scenario": "config",
    "load_vehicle": "config",
    "RunResults": "results",
    "load_results": "results",
    "write_results": "results",
    "Result": "simulate",
    "simulate": "simulate",
    "run_campaign": "campaign",
    "linearize": "linear",
    "iosystem": "linear",
    "controller_lti": "laws",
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
    "linearize",
    "load_results",
    "load_scenario",
    "load_vehicle",
    "run_campaign",
    "simulate",
    "write_results",
]

if TYPE_CHECKING:
    from .campaign import run_campaign
    from .config import ConfigError, Scenario, Vehicle, load_scenario, load_vehicle
    from .laws import controller_lti
    from .linear import iosystem, linearize
    from .results import RunResults, load_results, write_results
    from .simulate import Result, simulate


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


class _Package(_Module):  # type: ignore[misc,valid-type]
    """This package: importing the submodule ``simulate`` does not hide the function
    ``simulate`` (the import system sets the package's attribute to the submodule)."""

    def __setattr__(self, name: str, value: Any) -> None:
        if isinstance(value, _Module) and _EXPORTS.get(name) == name:
            value = getattr(value, name)
        super().__setattr__(name, value)


sys.modules[__name__].__class__ = _Package
