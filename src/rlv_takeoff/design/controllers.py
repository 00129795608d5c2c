"""The controller registry (docs/controllers.md, "Adding a controller"): every pitch and lateral
law the core flies, declared once by its core code (``layout.Pitch``, ``layout.Lateral``), with
the scenario table it reads, its gain-table design and its LTI form for analysis. The scenario's
names (``control.pitch``, ``control.lateral``), the packing, the gain design, the analysis
and the controller comparison all derive from it; the core dispatches each code
(``gnc.control``), and a test checks that every code is registered, packed and dispatched.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from rlv_takeoff.config import Scenario
from rlv_takeoff.core import layout as lay
from rlv_takeoff.design import baseline_gains as bl
from rlv_takeoff.design import lti_forms as forms
from rlv_takeoff.design.point import RunPoint

PLANES = ("pitch", "lateral")  # the order of a scenario's laws (``flown``)


@dataclass(frozen=True)
class ControllerSpec:
    """One law: its core code (its name in lower case is the scenario's value, its enum the
    plane), the scenario table it reads beside ``control`` (None: none), the design of its
    gain tables (None: it has none) and its LTI form at a point of a run (None: none)."""

    code: lay.Pitch | lay.Lateral
    section: str | None
    design: Callable[[bl.Basis], bl.Tables] | None
    lti: Callable[[RunPoint], Any] | None

    @property
    def builtin(self) -> bool:
        """A law of the core, not the user's (``USER``: a law through the ABI of
        ``core.gnc.user``, found by the scenario's ``control.user``, docs/open-loop.md)."""
        return self.code.name != "USER"

    @property
    def name(self) -> str:
        """The scenario's value (``control.pitch`` or ``control.lateral``)."""
        return self.code.name.lower()

    @property
    def plane(self) -> str:
        """ "pitch" or "lateral"."""
        return "pitch" if isinstance(self.code, lay.Pitch) else "lateral"

    @property
    def analysis_name(self) -> str:
        """Its name in the analysis (``controller_lti``): a lateral law's is "lateral-<name>"."""
        return self.name if self.plane == "pitch" else f"lateral-{self.name}"


REGISTRY: tuple[ControllerSpec, ...] = (
    ControllerSpec(lay.Pitch.MPC, "mpc", None, forms.mpc),
    ControllerSpec(lay.Pitch.IMPC, "mpc", None, forms.impc),
    ControllerSpec(lay.Pitch.LQR, None, bl.design_pitch_lqr, forms.lqr),
    ControllerSpec(lay.Pitch.PID, None, bl.design_pitch_pid, forms.pid),
    ControllerSpec(lay.Pitch.CMPC, "mpc", None, forms.cmpc),
    ControllerSpec(lay.Lateral.MPC, "lateral", None, forms.lateral_mpc),
    ControllerSpec(lay.Lateral.PID, "lateral", bl.design_lateral_pid, forms.lateral_pid),
    ControllerSpec(lay.Lateral.LQR, "lateral", bl.design_lateral_lqr, forms.lateral_lqr),
    # the user's laws ([control.user], found by ``flown_laws``): no gain design, no LTI form
    ControllerSpec(lay.Pitch.USER, None, None, None),
    ControllerSpec(lay.Lateral.USER, None, None, None),
)


def registered(plane: str) -> tuple[ControllerSpec, ...]:
    """The laws of ``plane``, in the order of their codes."""
    return tuple(c for c in REGISTRY if c.plane == plane)


def spec(plane: str, name: str) -> ControllerSpec:
    """The law ``name`` of ``plane`` (a KeyError if none: the scenario's names are the
    registry's, so this is a programming error)."""
    for c in registered(plane):
        if c.name == name:
            return c
    raise KeyError(f"no {plane} law {name!r} in the registry")


def flown(scenario: Scenario) -> tuple[ControllerSpec, ControllerSpec]:
    """The (pitch, lateral) laws ``scenario`` flies."""
    return spec("pitch", scenario.control.pitch), spec("lateral", scenario.control.lateral)
