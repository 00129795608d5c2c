"""Speed of the closed loop, measured side by side with JSBSim in one invocation.

Times are wall-clock medians over repeated runs after a warm-up; speeds are reported as
real-time factors (simulated seconds per wall second) and as ratios, never as pass/fail."""

from __future__ import annotations

import contextlib
import functools
import itertools
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from rlv_takeoff.config import Scenario, Vehicle, load_scenario, override
from rlv_takeoff.core import layout as lay
from rlv_takeoff.core.entry import run_packed
from rlv_takeoff.design.nominal import design_nominal
from rlv_takeoff.design.pack import Packed, pack
from rlv_takeoff.files.results import OutputPathError, unwritable
from rlv_takeoff.simulation.flight import simulate
from rlv_takeoff.studies.progress import Progress, Tick, quiet

WRITTEN_BY = "rlv-takeoff bench"  # the mark of a results.json that `bench` may replace
JSBSIM_SCRIPTS = ("scripts/c1723.xml", "scripts/B737_Runway.xml")
FIRST_RESULT = (
    "import rlv_takeoff as rt, resource; rt.simulate('nominal'); "
    "print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)"
)
# the console script beside this Python, and issue 23's targets for what a user waits for
COMMAND = Path(sys.executable).parent / "rlv-takeoff"
HELP_TARGET_S = 0.3  # `rlv-takeoff --help`
RUN_TARGET_S = 1.5  # `rlv-takeoff run nominal --no-csv`, the whole command, warm cache


@dataclass(frozen=True)
class Timing:
    """Wall-clock times of repeated calls: median, fastest and slowest, and how many."""

    median_s: float
    min_s: float
    max_s: float
    runs: int


def time_it(fn: Callable[[], Any], runs: int, warmup: int = 1) -> Timing:
    """Wall-clock times of ``runs`` calls of ``fn`` after ``warmup`` untimed ones."""
    for _ in range(warmup):
        fn()
    samples = []
    for _ in range(runs):
        t0 = time.perf_counter()
        fn()
        samples.append(time.perf_counter() - t0)
    return Timing(statistics.median(samples), min(samples), max(samples), runs)


def _packed_run(scenario: Scenario, vehicle: Vehicle) -> tuple[Packed, np.ndarray]:
    """(the packed run, its log)."""
    packed = pack(scenario, vehicle, nominal=design_nominal(scenario, vehicle))
    log = run_packed(packed)[0]
    return packed, log


def closed_loop(scenario: Scenario, vehicle: Vehicle, runs: int) -> tuple[Timing, float, int]:
    """(timing of the compiled run alone, simulated seconds, integration steps)."""
    packed, log = _packed_run(scenario, vehicle)
    timing = time_it(lambda: run_packed(packed), runs)
    t_sim = float(log[-1, 0])
    return timing, t_sim, round(t_sim / scenario.run.dt_s)


CMPC_CASES = {"nominal": {}, "pitch_moment_0.3": {"uncertainty": {"pitch_moment": 0.3}}}


def constrained_mpc_cost(scenario: Scenario, vehicle: Vehicle, runs: int) -> dict[str, Any]:
    """The constrained MPC (``cmpc``) against the closed form (``impc``), the whole takeoff
    each, run alternately so that the machine's load weighs on both alike: nominal, and with
    30 % of the pitching moment, where the QP binds often. Per case the medians and minima,
    their ratios, the ticks whose QP had active rows and the extra of the minima per such tick
    (all the extra charged to them: an upper bound of a tick that solves)."""
    out: dict[str, Any] = {}
    for case, extra in CMPC_CASES.items():
        closed, _ = _packed_run(override(scenario, control={"pitch": "impc"}, **extra), vehicle)
        qp, log = _packed_run(override(scenario, control={"pitch": "cmpc"}, **extra), vehicle)
        samples: dict[str, list[float]] = {"impc": [], "cmpc": []}
        for _ in range(runs):
            for name, packed in (("impc", closed), ("cmpc", qp)):
                t0 = time.perf_counter()
                run_packed(packed)
                samples[name].append(time.perf_counter() - t0)
        median = {k: statistics.median(v) for k, v in samples.items()}
        least = {k: min(v) for k, v in samples.items()}
        solved = int(np.count_nonzero(log[:, lay.Log.qp_active_rows] > 0))
        out[case] = {
            "impc_wall_s_median": median["impc"],
            "cmpc_wall_s_median": median["cmpc"],
            "ratio": median["cmpc"] / median["impc"],
            "ratio_of_minima": least["cmpc"] / least["impc"],
            "ticks_solved": solved,
            "extra_s_per_tick_solved": (least["cmpc"] - least["impc"]) / max(solved, 1),
        }
    return out


def startup(runs: int = 3) -> tuple[Timing, float]:
    """(time of a new process to its first closed-loop result with a warm cache, its peak
    resident memory in MiB)."""
    out: list[str] = []

    def once() -> None:
        out.append(
            subprocess.run(
                [sys.executable, "-c", FIRST_RESULT], check=True, capture_output=True, text=True
            ).stdout
        )

    timing = time_it(once, runs)
    return timing, int(out[-1].strip().splitlines()[-1]) / 1024.0


def command_line(help_runs: int = 5, run_runs: int = 3) -> tuple[Timing, Timing]:
    """(wall time of ``rlv-takeoff --help``, of ``rlv-takeoff run nominal --no-csv`` into a
    scratch folder, the whole command with a warm cache), each a new process of the console
    script after a warm-up."""
    with tempfile.TemporaryDirectory() as scratch:

        def command(*args: str) -> Callable[[], Any]:
            run = [str(COMMAND), *args]
            return functools.partial(
                subprocess.run, run, check=True, capture_output=True, cwd=scratch
            )

        shown = time_it(command("--help"), help_runs)
        flown = time_it(command("run", "nominal", "--out", "run", "--no-csv"), run_runs)
    return shown, flown


def first_compilation() -> float:
    """Time of a new process to its first result with an empty compilation cache [s]."""
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        t0 = time.perf_counter()
        subprocess.run(
            [sys.executable, "-c", FIRST_RESULT], check=True, capture_output=True, env=env
        )
        return time.perf_counter() - t0


@contextlib.contextmanager
def _quiet_stdout() -> Iterator[None]:
    """JSBSim's script events print from C++: send file descriptor 1 to /dev/null."""
    sys.stdout.flush()
    saved = os.dup(1)
    with open(os.devnull, "w") as null:
        os.dup2(null.fileno(), 1)
        try:
            yield
        finally:
            os.dup2(saved, 1)
            os.close(saved)


def jsbsim_runs(runs: int) -> dict[str, dict[str, float]] | None:
    """Real-time factor of JSBSim's shipped takeoff scripts, output disabled; None when the
    ``bench`` extra (jsbsim) is not installed."""
    try:
        import jsbsim
    except ImportError:
        return None
    root = jsbsim.get_default_root_dir()
    results = {}
    for script in JSBSIM_SCRIPTS:
        t_sim: list[float] = []

        def once(script: str = script, t_sim: list[float] = t_sim) -> None:
            fdm = jsbsim.FGFDMExec(root)
            fdm.set_debug_level(0)
            fdm.disable_output()
            fdm.load_script(script)
            fdm.run_ic()
            while fdm.run():
                pass
            t_sim.append(fdm.get_sim_time())

        with _quiet_stdout():
            timing = time_it(once, runs)
        results[Path(script).stem] = {
            "wall_s_median": timing.median_s,
            "sim_time_s": t_sim[-1],
            "real_time_factor": t_sim[-1] / timing.median_s,
        }
    return results


def run_benchmark(
    runs: int = 20, *, cold: bool = True, progress: Progress = quiet
) -> dict[str, Any]:
    """Every measurement of docs/performance.md, as a dict (the keys of results.json);
    ``progress`` is told of each measurement as it starts (``Tick.done``: those done)."""
    scenario, vehicle = load_scenario("nominal")
    count, total = itertools.count(), 9 if cold else 8

    def tell(what: str) -> None:
        progress(Tick(what, next(count), total))

    tell("nominal closed loop")
    timing, t_sim, steps = closed_loop(scenario, vehicle, runs)
    res: dict[str, Any] = {
        "nominal_wall_s_median": timing.median_s,
        "nominal_wall_s_min": timing.min_s,
        "nominal_wall_s_max": timing.max_s,
        "nominal_runs": timing.runs,
        "nominal_sim_time_s": t_sim,
        "nominal_steps": steps,
        "nominal_real_time_factor": t_sim / timing.median_s,
        "nominal_steps_per_s": steps / timing.median_s,
    }
    tell("end-to-end simulate()")
    res["simulate_wall_s_median"] = time_it(
        lambda: simulate(scenario, vehicle), max(5, runs // 4)
    ).median_s
    tell("logging off")
    off, _, _ = closed_loop(override(scenario, run={"log_every_steps": 0}), vehicle, runs)
    res["log_off_wall_s_median"] = off.median_s
    res["logging_overhead"] = timing.median_s / off.median_s - 1.0
    tell("constrained MPC against the closed form")
    res["cmpc"] = constrained_mpc_cost(scenario, vehicle, runs)
    tell("scaling")
    res["scaling"] = scaling(scenario, vehicle, max(5, runs // 4))
    tell("start-up with a warm cache")
    start, rss = startup()
    res["startup_s"], res["peak_memory_MiB"] = start.median_s, rss
    tell("the command line: --help and run")
    shown, flown = command_line()
    res["help_wall_s_median"], res["help_target_s"] = shown.median_s, HELP_TARGET_S
    res["run_command_wall_s_median"], res["run_command_target_s"] = flown.median_s, RUN_TARGET_S
    if cold:
        tell("first compilation (empty cache)")
        res["first_compilation_s"] = first_compilation()
    tell("JSBSim")
    jsb = jsbsim_runs(max(3, runs // 4))
    res["jsbsim"] = jsb
    if jsb:
        rtf = statistics.median(r["real_time_factor"] for r in jsb.values())
        res["jsbsim_real_time_factor"] = rtf
        res["ratio_vs_jsbsim"] = res["nominal_real_time_factor"] / rtf
    else:
        res["jsbsim_real_time_factor"] = None
        res["ratio_vs_jsbsim"] = None
    return res


def scaling(scenario: Scenario, vehicle: Vehicle, runs: int) -> dict[str, list[list[float]]]:
    """Wall time against simulated time, MPC horizon and log rate (one line each)."""
    out: dict[str, list[list[float]]] = {"t_end_s": [], "horizon_steps": [], "log_every_steps": []}
    for t_end in (25.0, 50.0, 75.0, 200.0):
        timing, t_sim, _ = closed_loop(override(scenario, run={"t_end_s": t_end}), vehicle, runs)
        out["t_end_s"].append([t_sim, timing.median_s])
    for n in (50, 100, 200, 400):
        timing, _, _ = closed_loop(override(scenario, mpc={"horizon_steps": n}), vehicle, runs)
        out["horizon_steps"].append([n, timing.median_s])
    for every in (1, 10, 100, 0):
        timing, _, _ = closed_loop(
            override(scenario, run={"log_every_steps": every}), vehicle, runs
        )
        out["log_every_steps"].append([every, timing.median_s])
    return out


def _written_by_bench(path: Path) -> bool:
    try:
        data = json.loads(path.read_text())
    except (OSError, ValueError):
        return False
    return isinstance(data, dict) and data.get("written_by") == WRITTEN_BY


def check_output(path: Path, *, force: bool = False) -> None:
    """Raise OutputPathError unless ``path`` may be written: a new file that can be made, or a
    previous output of ``bench`` (any file with ``force``), never a folder."""
    if path.is_dir():
        raise OutputPathError(f"{path}: is a folder; give a file for --out")
    if (path.exists() or path.is_symlink()) and not (force or _written_by_bench(path)):
        raise OutputPathError(
            f"{path}: exists and is not an output of rlv-takeoff bench; "
            "choose another --out or add --force to replace it"
        )
    why = unwritable(path)
    if why is not None:
        raise OutputPathError(f"{path}: {why}")


def write_json(results: dict[str, Any], path: Path) -> None:
    """Write the measurements to ``path`` as JSON, marked as written by ``bench``."""
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps({"written_by": WRITTEN_BY, **results}, indent=2) + "\n")


TABLE_TITLE = (
    "rlv-takeoff speed (nominal: brake release to 500 m, TLC + IMPC + lateral MPC, logging on)"
)


def table_rows(r: dict[str, Any]) -> list[tuple[str, str]]:
    """The rows of the one table of ``bench`` from its measurements ``r`` (``run_benchmark``):
    (measurement, value) in words, the CMPC cost and JSBSim where they were measured."""
    ms = 1e3
    rows = [
        (
            "closed-loop run, median [ms]",
            f"{r['nominal_wall_s_median'] * ms:.2f} "
            f"(min {r['nominal_wall_s_min'] * ms:.2f}, max {r['nominal_wall_s_max'] * ms:.2f}, "
            f"{r['nominal_runs']} runs)",
        ),
        ("simulated time [s] / steps", f"{r['nominal_sim_time_s']:.1f} / {r['nominal_steps']}"),
        ("real-time factor", f"{r['nominal_real_time_factor']:.0f}"),
        ("integration steps per second", f"{r['nominal_steps_per_s']:.3g}"),
        ("simulate() incl. nominal design [ms]", f"{r['simulate_wall_s_median'] * ms:.1f}"),
        ("logging at every step vs off", f"+{r['logging_overhead'] * 100:.0f} %"),
        ("new process to first result, warm cache [s]", f"{r['startup_s']:.2f}"),
        ("peak memory of that process [MiB]", f"{r['peak_memory_MiB']:.0f}"),
        (
            "`rlv-takeoff --help`, median of 5 [s]",
            f"{r['help_wall_s_median']:.2f} (target <= {r['help_target_s']})",
        ),
        (
            "`rlv-takeoff run nominal --no-csv`, warm, median of 3 [s]",
            f"{r['run_command_wall_s_median']:.2f} (target <= {r['run_command_target_s']})",
        ),
    ]
    for case, c in r.get("cmpc", {}).items():
        rows.append(
            (
                f"cmpc / impc, {case}",
                f"{c['ratio']:.2f}, minima {c['ratio_of_minima']:.2f} "
                f"({c['cmpc_wall_s_median'] * ms:.1f} / "
                f"{c['impc_wall_s_median'] * ms:.1f} ms; {c['ticks_solved']} ticks solved, "
                f"{c['extra_s_per_tick_solved'] * 1e6:.1f} us more each)",
            )
        )
    if "first_compilation_s" in r:
        rows.append(("first result with an empty cache [s]", f"{r['first_compilation_s']:.1f}"))
    if r.get("jsbsim"):
        for name, j in r["jsbsim"].items():
            rows.append(
                (
                    f"JSBSim {name}: real-time factor",
                    f"{j['real_time_factor']:.0f} ({j['sim_time_s']:.0f} s in "
                    f"{j['wall_s_median'] * ms:.0f} ms)",
                )
            )
        rows.append(("ours / JSBSim real-time factor", f"{r['ratio_vs_jsbsim']:.1f}"))
    else:
        rows.append(("JSBSim", "not installed (pip install -e '.[bench]')"))
    return rows
