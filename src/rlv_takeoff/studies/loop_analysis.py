"""Loop analysis of the paper's laws along a run (docs/analysis.md): the loop gain at each
actuator input, L = -K G with the control period's delay as a Padé approximation and the
other loops closed; its gain, phase and delay margins at every crossing; Bode plots, step
responses of the closed loops and the margins along the run. Pure functions: tables and
figures; ``write_analysis`` writes an analysis folder."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from rlv_takeoff.analysis.lti import law
from rlv_takeoff.core import layout as lay
from rlv_takeoff.design.linearize import linearized
from rlv_takeoff.design.point import Linearized, RunPoint
from rlv_takeoff.files.results import staged
from rlv_takeoff.simulation.flight import Result
from rlv_takeoff.studies import Entry
from rlv_takeoff.studies.progress import Progress, Tick

PADE_ORDER = 2
EVERY_S = 1.0  # spacing of the points along the run
STEP_S = 10.0  # length of the step responses
# rad/s: crossings are kept in [W_MIN, W_MAX]: none of these loops lies above (the delay's
# Padé poles are at 2e2), and below a frozen-time model of a run of minutes means nothing
W_MIN, W_MAX = 1e-3, 1e4
OMEGA = np.logspace(-2, 3, 400)  # rad/s: Bode plots (a Padé delay needs a finite range)
TABLE, SUMMARY = "margins.parquet", "summary.json"
BODE, STEP, MARGINS = "bode.png", "step.png", "margins.png"
# the reference each law's closed loop is stepped in, and the output that follows it
_STEP = {"alpha_cmd": ("alpha",), "beta_cmd": ("beta", "beta_g")}
# the states of the guidance's slower loops, held for the attitude loops' step responses and
# damping: TLC's speed and height (airborne also the pitch, so that alpha, omega_z and the
# elevator are the short period; on the runway the pitch is the attitude itself), the lateral
# guidance's heading and offset
HELD = {("pitch", True): ("V", "H", "pitch"), ("pitch", False): ("V",)}
HELD_LATERAL = ("yaw", "Y")


@dataclass(frozen=True)
class Loops:
    """One law closed on the linearised plant at one point: the plant outputs the law
    measures and its references, the plant from the commands (with the delay) to those
    outputs, the same with the outer loops' states held (``HELD``), the law's feedback and
    reference parts, and each loop's gain L by the actuator command it is broken at."""

    point: RunPoint
    controller: str
    measured: list[str]
    references: list[str]
    plant: Any
    held: Any
    feedback: Any
    reference: Any
    gains: dict[str, Any]

    def closed(self, held: bool = False) -> Any:
        """The closed loop from the law's references to the plant's outputs (``held``: with
        the outer loops' states held)."""
        import control as ct  # on use: python-control takes 1 s to import

        plant = self.held if held else self.plant
        return ct.feedback(plant, self.feedback, sign=1) * self.reference


def delay(period_s: float, channels: list[str]) -> Any:
    """A Padé approximation (order ``PADE_ORDER``) of a delay of ``period_s`` on each channel
    (the command computed at a tick acts up to one control period later)."""
    import control as ct

    num, den = ct.pade(period_s, PADE_ORDER)
    one = ct.tf2ss(ct.tf(num, den))
    return ct.append(*[one] * len(channels)) if len(channels) > 1 else one


def broken_at(plant: Any, feedback: Any, i: int) -> Any:
    """The loop gain (negative feedback) of the law ``feedback`` on ``plant`` broken at
    command i, the other commands' loops closed: L_i = -K_i S_i with S_i the plant from
    command i to the outputs while the other rows of K act."""
    import control as ct

    others = np.ones(feedback.noutputs)
    others[i] = 0.0
    closed = ct.feedback(plant, ct.ss([], [], [], np.diag(others)) * feedback, sign=1)
    return -feedback[[i], :] * closed[:, [i]]


def holding(G: Any, names: tuple[str, ...]) -> Any:
    """``G`` with the states ``names`` held at the point (their rows and columns removed)."""
    import control as ct

    keep = [k for k, name in enumerate(G.state_labels) if name not in names]
    return ct.ss(
        G.A[np.ix_(keep, keep)],
        G.B[keep],
        G.C[:, keep],
        G.D,
        inputs=G.input_labels,
        outputs=G.output_labels,
        states=[G.state_labels[k] for k in keep],
    )


def loops(linear: Linearized, K: Any, controller: str) -> Loops:
    """The loops of the law ``K`` on the linearised plant ``linear`` (both at its point)."""
    G, point = linear.system, linear.point
    measured = [name for name in K.input_labels if name in G.output_labels]
    references = [name for name in K.input_labels if name not in G.output_labels]
    commands = list(K.output_labels)
    lag = delay(point.p[lay.Par.control_period], commands)
    plant = G[measured, commands] * lag
    airborne = point.phase == lay.Phase.AIRBORNE
    held_states = HELD.get((point.plane, airborne), HELD_LATERAL)
    held = holding(G, held_states)[measured, commands] * lag
    feedback, reference = K[commands, measured], K[commands, references]
    live = [i for i in range(len(commands)) if np.any(feedback[[i], :].dcgain() != 0.0)]
    gains = {commands[i]: broken_at(plant, feedback, i) for i in live}
    return Loops(point, controller, measured, references, plant, held, feedback, reference, gains)


def margins(L: Any) -> dict[str, Any]:
    """Gain, phase and delay margins of the SISO loop gain L at every crossing
    (``control.stability_margins(returnall=True)``) and their extremes: GM_lower is the
    largest gain margin below 1 (a conditionally stable loop goes unstable when its gain
    falls by that factor), GM_upper the smallest above 1; PM the phase margin of the
    crossing nearest to -180 deg (signed), DM the smallest delay margin (PM mod 360) /
    omega_gc."""
    import control as ct

    with np.errstate(invalid="ignore"):  # a loop with integrators is infinite at omega = 0
        gm, pm, _, w_pc, w_gc, _ = ct.stability_margins(L, returnall=True)
    gm, w_pc, pm, w_gc = (np.atleast_1d(np.asarray(v, float)) for v in (gm, w_pc, pm, w_gc))
    # crossings far above the delay's band are the polynomials' rounding, not the loop's
    keep = np.isfinite(gm) & (gm > 0.0) & (W_MIN <= w_pc) & (w_pc < W_MAX)
    gm, w_pc = gm[keep], w_pc[keep]
    keep = (W_MIN <= w_gc) & (w_gc < W_MAX)
    pm, w_gc = pm[keep], w_gc[keep]
    below = np.flatnonzero(gm < 1.0)
    above = np.flatnonzero(gm > 1.0)
    lower = below[np.argmax(gm[below])] if below.size else None
    upper = above[np.argmin(gm[above])] if above.size else None
    # the delay that brings a crossing to -180 deg adds the lag omega tau: PM mod 360 there
    dm = np.radians(np.mod(pm, 360.0)) / w_gc
    nearest = int(np.argmin(np.abs(pm))) if pm.size else None

    def at(values: np.ndarray, k: Any) -> float:
        return math.nan if k is None else float(values[k])

    return {
        "GM_lower": at(gm, lower),
        "GM_upper": at(gm, upper),
        "w_pc_lower_rad_s": at(w_pc, lower),
        "w_pc_upper_rad_s": at(w_pc, upper),
        "PM_deg": at(pm, nearest),
        "w_gc_rad_s": at(w_gc, nearest),
        "DM_s": float(dm.min()) if dm.size else math.nan,
        "GM_all": gm.tolist(),
        "w_pc_all_rad_s": w_pc.tolist(),
        "PM_all_deg": pm.tolist(),
        "w_gc_all_rad_s": w_gc.tolist(),
        "DM_all_s": dm.tolist(),
    }


def least_damping(sys: Any) -> tuple[float, float]:
    """(zeta, omega_n) of the least damped pole of ``sys``, poles at the origin left out (the
    outer loops' integrators: height, heading, lateral offset)."""
    poles = np.asarray(sys.poles())
    poles = poles[np.abs(poles) > 1e-9]
    zeta = -poles.real / np.abs(poles)
    k = int(np.argmin(zeta))
    return float(zeta[k]), float(np.abs(poles[k]))


def step_of(loop: Loops) -> tuple[str, str, Any]:
    """(reference, output, closed loop) of the law's step, the outer loops' states held:
    alpha_cmd -> alpha, beta_cmd -> beta (on the runway the ground sideslip)."""
    reference = loop.references[0]
    output = next(name for name in _STEP[reference] if name in loop.measured)
    closed = loop.closed(held=True)  # outputs in the order measured, inputs as the references
    return reference, output, closed[[loop.measured.index(output)], [0]]


def at_points(
    result: Result, times: np.ndarray, controller: str, overrides: dict[str, Any] | None = None
) -> list[Loops]:
    """The loops of ``controller`` at the log rows nearest to ``times``."""
    chosen = law(controller)
    plants = linearized(result, times, chosen.plane, overrides)
    return [loops(plant, chosen.at(plant.point), controller) for plant in plants]


def analysis_times(result: Result, every_s: float = EVERY_S) -> np.ndarray:
    """Points every ``every_s`` from the rotation (the first row off three wheels) to the end
    of the run."""
    t, phase = result.column("t_s"), result.column("phase")
    free = t[phase != lay.Phase.THREE_WHEEL]
    if free.size == 0:
        raise ValueError("the run never leaves three wheels: no pitch loop to analyse")
    return np.arange(free[0], t[-1], every_s)


def key_times(result: Result) -> dict[str, float]:
    """The three points of the Bode plots: rotation (the middle of the run on two wheels),
    lift-off (the first airborne row) and climb (halfway from lift-off to the end)."""
    t, phase = result.column("t_s"), result.column("phase")
    two, air = t[phase == lay.Phase.TWO_WHEEL], t[phase == lay.Phase.AIRBORNE]
    if two.size == 0 or air.size == 0:
        raise ValueError("the run does not rotate and lift off: no rotation, lift-off, climb")
    return {"rotation": float(two.mean()), "lift-off": air[0], "climb": (air[0] + t[-1]) / 2}


def margins_table(loops_along: list[Loops]) -> pd.DataFrame:
    """One row per point and loop: t, V, phase, the margins (``margins``), the least damped
    pole of the closed loop with the outer loops' states held, and the largest real part of
    the closed loop's poles with none held."""
    rows = []
    for loop in loops_along:
        zeta, w_n = least_damping(step_of(loop)[2])
        unstable = float(np.max(np.asarray(loop.closed().poles()).real))
        for command, L in loop.gains.items():
            rows.append(
                {
                    "t_s": loop.point.t,
                    "V_mps": loop.point.V,
                    "phase": int(loop.point.phase),
                    "controller": loop.controller,
                    "loop": command,
                    **margins(L),
                    "zeta_min": zeta,
                    "omega_n_least_damped_rad_s": w_n,
                    "pole_max_real_1_s": unstable,
                }
            )
    return pd.DataFrame(rows)


def _response(L: Any) -> tuple[np.ndarray, np.ndarray]:
    response = L.frequency_response(OMEGA)
    h = np.asarray(response.complex).reshape(-1)
    phase = np.degrees(np.unwrap(np.angle(h)))
    # the branch that starts in (-360, 0]: -180 is the critical line of every curve
    return 20.0 * np.log10(np.abs(h)), phase - 360.0 * np.ceil(phase[0] / 360.0)


def bode_figure(points: dict[str, list[Loops]]) -> Figure:
    """Bode plots of every loop gain at the named points (one column per law and loop)."""
    panels = sorted({(lp.controller, c) for lps in points.values() for lp in lps for c in lp.gains})
    fig = Figure(figsize=(4.5 * len(panels), 6.5))
    axes = fig.subplots(2, len(panels), squeeze=False, sharex=True)
    for k, (controller, command) in enumerate(panels):
        for label, lps in points.items():
            for lp in lps:
                if lp.controller == controller and command in lp.gains:
                    mag, phase = _response(lp.gains[command])
                    tag = f"{label} (t = {lp.point.t:.1f} s)"
                    axes[0, k].semilogx(OMEGA, mag, label=tag)
                    axes[1, k].semilogx(OMEGA, phase, label=tag)
        axes[0, k].axhline(0.0, color="k", lw=0.6)
        axes[1, k].axhline(-180.0, color="k", lw=0.6)
        axes[0, k].set(title=f"{controller}: L at {command}", ylabel="|L| [dB]")
        axes[1, k].set(xlabel="omega [rad/s]", ylabel="phase [deg]")
        axes[0, k].legend(fontsize=7)
        for ax in axes[:, k]:
            ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    return fig


def step_figure(points: dict[str, list[Loops]]) -> Figure:
    """Step responses of each law's closed loop (reference -> the output it controls)."""
    import control as ct

    controllers = sorted({lp.controller for lps in points.values() for lp in lps})
    fig = Figure(figsize=(5.0 * len(controllers), 4.0))
    axes = fig.subplots(1, len(controllers), squeeze=False)[0]
    for ax, controller in zip(axes, controllers, strict=True):
        for label, lps in points.items():
            for lp in lps:
                if lp.controller == controller:
                    reference, output, closed = step_of(lp)
                    response = ct.step_response(closed, T=np.linspace(0.0, STEP_S, 1001))
                    ax.plot(response.time, np.ravel(response.outputs), label=f"{label}: {output}")
        ax.set(title=f"{controller}: a unit step of {reference}", xlabel="t [s]", ylabel="[-]")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    return fig


def margins_figure(table: pd.DataFrame) -> Figure:
    """GM (both ends), PM and DM along the run, one line per law and loop."""
    fig = Figure(figsize=(11, 7))
    axes = fig.subplots(2, 2, sharex=True).ravel()
    for (controller, command), part in table.groupby(["controller", "loop"]):
        label = f"{controller}: {command}"
        axes[0].plot(part["t_s"], 20 * np.log10(part["GM_upper"]), label=label)
        axes[1].plot(part["t_s"], 20 * np.log10(part["GM_lower"]), label=label)
        axes[2].plot(part["t_s"], part["PM_deg"], label=label)
        axes[3].plot(part["t_s"], part["DM_s"], label=label)
    titles = (
        "upper gain margin [dB]",
        "lower gain margin [dB] (conditionally stable)",
        "phase margin [deg]",
        "delay margin [s]",
    )
    for ax, title in zip(axes, titles, strict=True):
        ax.set(title=title)
        ax.grid(True, alpha=0.3)
    for ax in axes[2:]:
        ax.set(xlabel="t [s]")
    axes[0].legend(fontsize=8)
    fig.tight_layout()
    return fig


@dataclass(frozen=True)
class Analysis:
    """What ``analyse`` found: the margins table, the loops at the key points, a summary."""

    table: pd.DataFrame
    points: dict[str, list[Loops]]
    summary: dict[str, Any]


def _step_summary(loop: Loops) -> dict[str, float]:
    import control as ct

    _, _, closed = step_of(loop)
    info = ct.step_info(closed, T=np.linspace(0.0, STEP_S, 2001))
    return {key: float(info[key]) for key in ("RiseTime", "SettlingTime", "Overshoot", "Peak")}


def analyse(
    result: Result,
    controllers: list[str],
    *,
    every_s: float = EVERY_S,
    progress: Progress | None = None,
) -> Analysis:
    """Every loop of ``controllers`` along ``result`` (``analysis_times``) and at its key
    points (``key_times``); ``progress`` told after each law."""
    times, keys = analysis_times(result, every_s), key_times(result)
    tables: list[pd.DataFrame] = []
    points: dict[str, list[Loops]] = {label: [] for label in keys}
    for k, controller in enumerate(controllers):
        tables.append(margins_table(at_points(result, times, controller)))
        key_loops = at_points(result, np.array(list(keys.values())), controller)
        for label, loop in zip(keys, key_loops, strict=True):
            points[label].append(loop)
        if progress is not None:
            progress(Tick(controller, k + 1, len(controllers)))
    table = pd.concat(tables, ignore_index=True)
    summary = {
        "scenario": result.scenario.name,
        "controllers": controllers,
        "delay": f"control period {result.scenario.control.period_s} s, Padé order {PADE_ORDER}",
        "points": int(times.size),
        "key_times_s": keys,
        "worst": _worst(table),
        "steps": {
            label: {lp.controller: _step_summary(lp) for lp in lps} for label, lps in points.items()
        },
    }
    return Analysis(table, points, summary)


def _worst(table: pd.DataFrame) -> dict[str, dict[str, float | None]]:
    """Per law and loop, the least margins along the run (null where none was found): the
    phase margin nearest to 0 deg (signed)."""

    def clean(value: float) -> float | None:
        return None if not math.isfinite(value) else float(value)

    worst = {}
    for (controller, command), part in table.groupby(["controller", "loop"]):
        worst[f"{controller}:{command}"] = {
            "GM_upper_min": clean(part["GM_upper"].min()),
            "GM_lower_max": clean(part["GM_lower"].max()),
            "PM_deg_min": clean(part["PM_deg"].loc[part["PM_deg"].abs().idxmin()])
            if part["PM_deg"].notna().any()
            else None,
            "DM_s_min": clean(part["DM_s"].min()),
        }
    return worst


def write_analysis(analysis: Analysis, out: Path | str, *, force: bool = False) -> Path:
    """The analysis folder ``out``: margins.parquet, summary.json, bode.png, step.png,
    margins.png."""
    out = Path(out)
    with staged(out, "analysis", force=force) as stage:
        analysis.table.to_parquet(stage / TABLE, index=False)
        (stage / SUMMARY).write_text(json.dumps(analysis.summary, indent=1) + "\n")
        bode_figure(analysis.points).savefig(stage / BODE, dpi=90)
        step_figure(analysis.points).savefig(stage / STEP, dpi=90)
        margins_figure(analysis.table).savefig(stage / MARGINS, dpi=90)
    return out


STUDY = Entry("analysis", "analysis", 70)  # its own command only (rlv-takeoff analyse)
