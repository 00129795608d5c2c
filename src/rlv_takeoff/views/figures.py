"""The paper's figures 7-17 and the overview of runs, drawn from results folders only (never
from a live simulation): each figure is data — panels of series, each series a column of one
scenario's time series or nominal trajectory — so a test can check that what is drawn is what
the files hold. The events of the runs drawn are marked on the time axis."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import pandas as pd
from matplotlib.figure import Figure

from rlv_takeoff.files.results import RunResults


@dataclass(frozen=True)
class Series:
    """One line: ``column`` of ``scenario``'s time series (or of its nominal trajectory)."""

    scenario: str
    column: str
    label: str
    nominal: bool = False
    style: str = "-"


@dataclass(frozen=True)
class Panel:
    """One panel of a figure: its y-axis label and the series drawn in it."""

    ylabel: str
    series: tuple[Series, ...]


@dataclass(frozen=True)
class FigureSpec:
    """One of the paper's figures as data: number, title, panels, and the time window shown."""

    number: int
    title: str
    panels: tuple[Panel, ...]
    t_window: str = "all"  # "all", "ground" (until lift-off) or "rotation"


def _nom(scenario: str, column: str) -> Series:
    return Series(scenario, column, "nominal", nominal=True, style="k--")


def _cases(column: str, cases: tuple[tuple[str, str], ...]) -> tuple[Series, ...]:
    return tuple(Series(name, column, label) for name, label in cases)


LIFT = (("lift-10", "lift -10 %"), ("lift+10", "lift +10 %"))
DRAG = (("drag-10", "drag -10 %"), ("drag+10", "drag +10 %"))
GE = (("ground-effect-mpc", "MPC"), ("ground-effect-impc", "IMPC"))


def _perturbed(
    number: int, title: str, cases: tuple[tuple[str, str], ...], extra: tuple[Panel, ...]
) -> FigureSpec:
    ref = cases[0][0]
    return FigureSpec(
        number,
        title,
        (
            Panel("H [m]", (_nom(ref, "H_m"), *_cases("H_m", cases))),
            Panel("V [m/s]", (_nom(ref, "V_mps"), *_cases("V_mps", cases))),
            Panel("alpha [deg]", (_nom(ref, "alpha_deg"), *_cases("alpha_deg", cases))),
            *extra,
        ),
    )


FIGURES: dict[int, FigureSpec] = {
    7: FigureSpec(
        7,
        "Nominal trajectory: altitude, speed, flight-path angle",
        (
            Panel("H [m]", (_nom("nominal", "H_m"), Series("nominal", "H_m", "closed loop"))),
            Panel("V [m/s]", (_nom("nominal", "V_mps"), Series("nominal", "V_mps", "closed loop"))),
            Panel(
                "theta [deg]",
                (_nom("nominal", "theta_deg"), Series("nominal", "theta_deg", "closed loop")),
            ),
        ),
    ),
    8: FigureSpec(
        8,
        "Nominal trajectory: angle of attack, elevator, pitch",
        (
            Panel(
                "alpha [deg]",
                (_nom("nominal", "alpha_deg"), Series("nominal", "alpha_deg", "closed loop")),
            ),
            Panel(
                "delta_e [deg]",
                (_nom("nominal", "delta_e_deg"), Series("nominal", "delta_e_deg", "closed loop")),
            ),
            Panel(
                "pitch [deg]",
                (_nom("nominal", "pitch_deg"), Series("nominal", "pitch_deg", "closed loop")),
            ),
        ),
    ),
    9: _perturbed(
        9,
        "TLC guidance with lift errors of 10 % (ideal attitude)",
        LIFT,
        (
            Panel("theta [deg]", (_nom("lift-10", "theta_deg"), *_cases("theta_deg", LIFT))),
            Panel("thrust [kN]", _cases("thrust_N", LIFT)),
        ),
    ),
    10: _perturbed(
        10,
        "TLC guidance with drag errors of 10 % (ideal attitude)",
        DRAG,
        (
            Panel("theta [deg]", (_nom("drag-10", "theta_deg"), *_cases("theta_deg", DRAG))),
            Panel("thrust [kN]", _cases("thrust_N", DRAG)),
        ),
    ),
    11: _perturbed(
        11,
        "TLC + IMPC with the pitching moment 20 % low",
        (("pitch-moment-20", "pitch moment -20 %"),),
        (
            Panel(
                "delta_e [deg]",
                (
                    _nom("pitch-moment-20", "delta_e_deg"),
                    Series("pitch-moment-20", "delta_e_deg", "pitch moment -20 %"),
                ),
            ),
        ),
    ),
    12: _perturbed(
        12,
        "TLC + IMPC with the pitching moment 20 % high",
        (("pitch-moment+20", "pitch moment +20 %"),),
        (
            Panel(
                "delta_e [deg]",
                (
                    _nom("pitch-moment+20", "delta_e_deg"),
                    Series("pitch-moment+20", "delta_e_deg", "pitch moment +20 %"),
                ),
            ),
        ),
    ),
    13: FigureSpec(
        13,
        "Lateral guidance from 1 m off the centreline (ideal attitude)",
        (
            Panel("Y [m]", (Series("lateral-offset-1m", "Y_m", "Y"),)),
            Panel(
                "beta [deg]",
                (
                    Series("lateral-offset-1m", "beta_cmd_deg", "beta_c", style="--"),
                    Series("lateral-offset-1m", "beta_deg", "beta"),
                ),
            ),
            Panel(
                "yaw [deg]",
                (
                    Series("lateral-offset-1m", "yaw_deg", "psi"),
                    Series("lateral-offset-1m", "psi_V_deg", "psi_V", style="--"),
                ),
            ),
        ),
    ),
    14: FigureSpec(
        14,
        "Crosswind: lateral-heading angles (2 m offset, a 5 m/s crosswind step at 20 m)",
        (
            Panel(
                "beta [deg]",
                (
                    Series("crosswind", "beta_cmd_deg", "beta_c", style="--"),
                    Series("crosswind", "beta_deg", "beta"),
                ),
            ),
            Panel(
                "yaw [deg]",
                (
                    Series("crosswind", "yaw_deg", "psi"),
                    Series("crosswind", "psi_V_deg", "psi_V", style="--"),
                ),
            ),
            Panel(
                "roll [deg]",
                (
                    Series("crosswind", "roll_deg", "gamma"),
                    Series("crosswind", "gamma_V_deg", "gamma_V", style="--"),
                ),
            ),
        ),
    ),
    15: FigureSpec(
        15,
        "Crosswind: lateral position and controls",
        (
            Panel("Y [m]", (Series("crosswind", "Y_m", "Y"),)),
            Panel(
                "deflection [deg]",
                (
                    Series("crosswind", "delta_nw_deg", "nose wheel"),
                    Series("crosswind", "delta_r_deg", "rudder"),
                    Series("crosswind", "delta_a_deg", "aileron"),
                ),
            ),
            Panel("k_l [-]", (Series("crosswind", "k_l", "nose-wheel share k_l"),)),
        ),
    ),
    16: FigureSpec(
        16,
        "Main landing gear support forces on the runway (crosswind case)",
        (
            Panel(
                "load [kN]",
                (
                    Series("crosswind", "P_ml_N", "P_ml (left)"),
                    Series("crosswind", "P_mr_N", "P_mr (right)"),
                    Series("crosswind", "P_n_N", "P_n (nose)", style=":"),
                ),
            ),
        ),
        t_window="ground",
    ),
    17: FigureSpec(
        17,
        "Rotation in ground effect (+15 %): IMPC against MPC",
        (
            Panel(
                "alpha [deg]", (_nom("ground-effect-impc", "alpha_deg"), *_cases("alpha_deg", GE))
            ),
            Panel("delta_e [deg]", _cases("delta_e_deg", GE)),
            Panel("H [m]", (_nom("ground-effect-impc", "H_m"), *_cases("H_m", GE))),
            Panel(
                "K_F [-]",
                (
                    Series("ground-effect-impc", "k_ge_true", "true k(H)", style="k--"),
                    Series("ground-effect-impc", "K_F_hat", "IMPC estimate"),
                ),
            ),
        ),
        t_window="rotation",
    ),
}
SCALE = {"thrust_N": 1e-3, "P_ml_N": 1e-3, "P_mr_N": 1e-3, "P_n_N": 1e-3}
MARKED_EVENTS = {
    "nose_wheel_liftoff": "nose wheel off",
    "liftoff": "lift-off",
    "gear_retracted": "gear up",
    "crosswind_onset": "crosswind",
}
_OVERVIEW = (
    ("H [m]", (("H_m", "H"),)),
    ("V [m/s]", (("V_mps", "V"),)),
    ("angles [deg]", (("alpha_deg", "alpha"), ("pitch_deg", "pitch"), ("theta_deg", "theta"))),
    ("Y [m]", (("Y_m", "Y"),)),
    (
        "deflection [deg]",
        (
            ("delta_e_deg", "elevator"),
            ("delta_r_deg", "rudder"),
            ("delta_a_deg", "aileron"),
            ("delta_nw_deg", "nose wheel"),
        ),
    ),
    ("gear load [kN]", (("P_n_N", "P_n"), ("P_ml_N", "P_ml"), ("P_mr_N", "P_mr"))),
)


def overview(runs: dict[str, RunResults]) -> FigureSpec:
    """The overview of one run, or of several overlaid with their keys in the legend: H, V,
    angles, Y, deflections and gear loads."""
    names = list(runs)
    if len(names) == 1:
        title = f"{runs[names[0]].config['scenario']['name']}: overview"
    else:
        title = f"overview: {', '.join(names)}"
    return FigureSpec(
        0,
        title,
        tuple(
            Panel(
                ylabel,
                tuple(
                    Series(name, column, label if len(names) == 1 else f"{name}: {label}")
                    for name in names
                    for column, label in columns
                ),
            )
            for ylabel, columns in _OVERVIEW
        ),
    )


def required_scenarios() -> list[str]:
    """Every scenario some figure draws."""
    return sorted({s.scenario for f in FIGURES.values() for p in f.panels for s in p.series})


def time_window(spec: FigureSpec, runs: dict[str, RunResults]) -> tuple[float, float] | None:
    """The time span ``spec`` draws (None: all of it)."""
    if spec.t_window == "all":
        return None
    first = spec.panels[0].series[0].scenario
    events = {e["event"]: e["t_s"] for e in runs[first].events}
    if spec.t_window == "ground":
        return 0.0, events.get("liftoff", runs[first].timeseries["t_s"].iloc[-1])
    t_rot = events.get("nose_wheel_liftoff", 0.0)
    return t_rot - 2.0, t_rot + 30.0


def series_data(
    series: Series, runs: dict[str, RunResults], window: tuple[float, float] | None
) -> tuple[pd.Series, pd.Series]:
    """(t, y) exactly as drawn, in the units of the axis."""
    run = runs[series.scenario]
    frame = run.nominal if series.nominal else run.timeseries
    if frame is None:
        raise KeyError(f"{series.scenario} has no nominal trajectory")
    if window is not None:
        frame = frame[(frame["t_s"] >= window[0]) & (frame["t_s"] <= window[1])]
    return frame["t_s"], frame[series.column] * SCALE.get(series.column, 1.0)


def event_marks(
    spec: FigureSpec, runs: dict[str, RunResults], window: tuple[float, float] | None
) -> list[tuple[float, str]]:
    """(t, label) of the MARKED_EVENTS of the runs ``spec`` draws, inside the window."""
    names = {s.scenario for p in spec.panels for s in p.series}
    return sorted(
        {
            (e["t_s"], MARKED_EVENTS[e["event"]])
            for name in names
            for e in runs[name].events
            if e["event"] in MARKED_EVENTS
            and (window is None or window[0] <= e["t_s"] <= window[1])
        }
    )


def draw(spec: FigureSpec, runs: dict[str, RunResults]) -> Figure:
    """One figure from the runs it needs (matplotlib's object API: no global state); the event
    marks are thin vertical lines with the gid "event", labelled in the top panel."""
    window = time_window(spec, runs)
    marks = event_marks(spec, runs, window)
    fig = Figure(figsize=(9.0, 2.3 * len(spec.panels) + 0.6))
    axes = fig.subplots(len(spec.panels), 1, sharex=True, squeeze=False)
    for ax, panel in zip(axes[:, 0], spec.panels, strict=True):
        for series in panel.series:
            t, y = series_data(series, runs, window)
            ax.plot(t, y, series.style, label=series.label, linewidth=1.3)
        for t_event, _ in marks:
            ax.axvline(t_event, color="0.55", linewidth=0.6, linestyle=":", gid="event")
        ax.set_ylabel(panel.ylabel)
        ax.grid(True, alpha=0.3)
        ax.legend(loc="best", fontsize=8)
    top = axes[0, 0]
    for t_event, label in marks:
        top.text(
            t_event,
            0.97,
            label,
            transform=top.get_xaxis_transform(),
            rotation=90,
            ha="right",
            va="top",
            fontsize=6,
            color="0.4",
        )
    axes[-1, 0].set_xlabel("t [s]")
    fig.suptitle(f"Fig. {spec.number}: {spec.title}" if spec.number else spec.title, fontsize=11)
    fig.tight_layout()
    return fig


def draw_all(runs: dict[str, RunResults], out: Path) -> list[Path]:
    """Every paper figure into ``out`` as fig07.png ... fig17.png."""
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for number, spec in FIGURES.items():
        fig = draw(spec, runs)
        path = out / f"fig{number:02d}.png"
        fig.savefig(path, dpi=100)
        paths.append(path)
    return paths
