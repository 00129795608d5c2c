"""Open-loop benchmark: `python benchmarks/open_loop_bench.py [--runs N]` (part of `make bench`).

What a user's own code costs, each measured side by side with the built-in path in this one
process (the machine is shared: ratios, not absolute times, are what the numbers say):
- a user numba law flying ``nominal`` (the built-in pitch PID rewritten as a user law,
  examples/laws/pitch_pid.py, the same run to the bit) against the built-in ``pid``, the runs
  alternated, medians and minima;
- a new user law: from its definition to its first result, in a warm process (the core is not
  compiled again: its dispatcher keeps one signature);
- ``Simulator.step()`` one tick from Python, against the compiled loop's tick alone;
- the native vector environment of 64 copies, env-steps per second on one core, against
  Gymnasium's ``SyncVectorEnv`` of the single environment.
Writes benchmarks/open_loop_results.json and the table of docs/open-loop.md, "Costs, measured",
made from it (a test holds the two equal)."""

from __future__ import annotations

import argparse
import importlib.util
import json
import statistics
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np
from threadpoolctl import threadpool_limits

import rlv_takeoff as rt
from rlv_takeoff.config import load_scenario, override
from rlv_takeoff.core import layout as lay
from rlv_takeoff.core.entry import (
    EVENTS_MAX,
    NO_COMMANDS,
    flown,
    kernels,
    log_rows,
    run_packed,
    state_size,
    stepper,
)
from rlv_takeoff.core.sim.loop import advance
from rlv_takeoff.design.flown_laws import flown_laws, with_laws
from rlv_takeoff.simulation.flight import prepare

ROOT = Path(__file__).parents[1]
OUT = Path(__file__).parent / "open_loop_results.json"
DOC = ROOT / "docs" / "open-loop.md"
BEGIN, END = "<!-- generated from benchmarks/open_loop_results.json -->\n", "\n<!-- end -->"


def _example(name: str) -> Any:
    """A module of examples/laws by its file name."""
    spec = importlib.util.spec_from_file_location(name, ROOT / "examples" / "laws" / f"{name}.py")
    assert spec and spec.loader
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def user_law_against_builtin(runs: int) -> dict[str, float]:
    """The pitch PID as a user law against the built-in one, the whole takeoff each, the two
    alternated run by run; the compiled calls alone (packing once each)."""
    pid = _example("pitch_pid")
    scenario, vehicle = load_scenario("nominal")
    builtin_scenario = override(scenario, control={"pitch": "pid"})
    builtin = rt.simulate(builtin_scenario, vehicle)
    user_scenario = with_laws(
        override(scenario, control={"user": {"params": pid.params_of(builtin)}}),
        {"pitch": pid.pitch_pid},
    )
    laws = flown_laws(user_scenario, {"pitch": pid.pitch_pid})
    packed_builtin = prepare(builtin_scenario, vehicle)[0]
    packed_user = prepare(user_scenario, vehicle, laws)[0]
    log_builtin = run_packed(packed_builtin)[0]
    log_user = run_packed(packed_user, laws.functions, laws.columns)[0]
    same = np.array_equal(log_builtin, log_user[:, : log_builtin.shape[1]])
    samples: dict[str, list[float]] = {"builtin": [], "user": []}
    for _ in range(runs):
        for name, call in (
            ("builtin", lambda: run_packed(packed_builtin)),
            ("user", lambda: run_packed(packed_user, laws.functions, laws.columns)),
        ):
            t0 = time.perf_counter()
            call()
            samples[name].append(time.perf_counter() - t0)
    median = {k: statistics.median(v) for k, v in samples.items()}
    least = {k: min(v) for k, v in samples.items()}
    return {
        "builtin_pid_wall_s_median": median["builtin"],
        "user_pid_wall_s_median": median["user"],
        "ratio": median["user"] / median["builtin"],
        "ratio_of_minima": least["user"] / least["builtin"],
        "same_run": bool(same),
    }


NEW_LAW = """
from rlv_takeoff.laws import Out, Ref, Sig, law, names

P = names(k_p={k_p}, k_d=0.8)


@law(params=P)
def pd(t, sig, ref, prm, mem, rng, out):
    e = sig[Sig.alpha] - ref[Ref.alpha_cmd]
    e_dot = sig[Sig.omega_z] - sig[Sig.theta_dot] - ref[Ref.alpha_nom_rate]
    out[Out.delta_e_cmd] = ref[Ref.delta_e_nom] - prm[P.k_p] * e - prm[P.k_d] * e_dot
    return 0
"""


def new_law_first_result(folder: Path) -> dict[str, float]:
    """A process already warm (one user law flown): a new law written to a file, imported,
    compiled and flown to its first Result; the core's dispatcher signatures before and
    after (one each: no core recompilation)."""
    scenario, vehicle = load_scenario("nominal")
    rt.simulate(scenario, vehicle)  # warm: the core loaded, the nominal designed
    times = []
    for j, k_p in enumerate((2.0, 3.0)):
        path = folder / f"new_law_{j}.py"
        path.write_text(NEW_LAW.format(k_p=k_p))
        before = len(advance.signatures)
        t0 = time.perf_counter()
        result = rt.simulate(scenario, vehicle, pitch_law=f"{path}:pd")
        times.append(time.perf_counter() - t0)
        assert result.status, result
    return {
        "first_law_s": times[0],
        "second_law_s": times[1],
        "core_signatures_before": before,
        "core_signatures_after": len(advance.signatures),
    }


def _loop_ticks(ticks: int) -> float:
    """Ticks per second of the bound compiled stepper alone, one tick a call, on ``nominal``
    from brake release (what ``Simulator.step`` calls)."""
    scenario, vehicle = load_scenario("nominal")
    packed = prepare(scenario, vehicle)[0]
    start, _ = kernels()
    step = stepper(packed.p)
    n_m, n_k = state_size(packed.p)
    m, k = np.empty(n_m), np.empty(n_k, np.int64)
    log = np.empty((log_rows(packed.p, EVENTS_MAX), lay.N_L))
    events = np.empty((EVENTS_MAX, lay.N_EV_COL))
    p, tab = packed.p, packed.tab
    start(packed.x0, packed.d0, p, tab, m, k, log, events, *flown(p), NO_COMMANDS)
    t0 = time.perf_counter()
    n = 0
    while n < ticks and step(m, k, p, tab, log, events, NO_COMMANDS, n + 1) == 0:
        n += 1
    return n / (time.perf_counter() - t0)


def simulator_ticks(ticks: int = 9000) -> dict[str, float]:
    """``Simulator.step()`` of one tick on ``nominal`` from brake release, and the bound
    compiled stepper alone; ticks per second, the best of three windows each, alternated."""
    sim = rt.Simulator("nominal")
    best = {"step": 0.0, "loop": 0.0}
    for _ in range(3):
        sim.reset()
        n = 0
        t0 = time.perf_counter()
        while not sim.done and n < ticks:
            sim.step()
            n += 1
        best["step"] = max(best["step"], n / (time.perf_counter() - t0))
        best["loop"] = max(best["loop"], _loop_ticks(ticks))
    return {
        "simulator_step_ticks_per_s": best["step"],
        "loop_ticks_per_s": best["loop"],
        "python_share": 1.0 - best["step"] / best["loop"],
    }


def vector_env(n_envs: int = 64, steps: int = 2000) -> dict[str, float]:
    """The native vector env of ``n_envs`` copies of the pitch task, random actions, against
    ``SyncVectorEnv`` of the single env (fewer steps: it is slower), env-steps per second."""
    import gymnasium as gym

    from rlv_takeoff.envs.single import TakeoffEnv
    from rlv_takeoff.envs.vector import TakeoffVectorEnv

    def rate(env: Any, n: int) -> float:
        env.reset(seed=0)
        actions = np.random.default_rng(0).uniform(-1, 1, (n, *env.action_space.shape))
        actions = actions.astype(np.float32)
        env.step(actions[0])
        t0 = time.perf_counter()
        for a in actions[1:]:
            env.step(a)
        return (n - 1) * n_envs / (time.perf_counter() - t0)

    native = rate(TakeoffVectorEnv(num_envs=n_envs, task="pitch"), steps)
    sync = rate(gym.vector.SyncVectorEnv([lambda: TakeoffEnv(task="pitch")] * n_envs), steps // 10)
    return {
        "vector_env_copies": n_envs,
        "native_env_steps_per_s": native,
        "sync_env_steps_per_s": sync,
        "native_over_sync": native / sync,
    }


def markdown(r: dict[str, Any]) -> str:
    """The table of docs/open-loop.md, "Costs, measured", from the results ``r``."""
    u, n, s, v = r["user_law"], r["new_law"], r["simulator"], r["vector_env"]
    ms = 1e3
    rows = [
        (
            "a user numba law against the built-in law (the pitch PID, `nominal`)",
            f"{u['ratio']:.2f}× ({u['user_pid_wall_s_median'] * ms:.1f} against "
            f"{u['builtin_pid_wall_s_median'] * ms:.1f} ms; minima {u['ratio_of_minima']:.2f}×; "
            f"the same run: {'yes' if u['same_run'] else 'NO'})",
        ),
        (
            "a new user law, definition to first result, warm process",
            f"{n['first_law_s']:.2f} s, then {n['second_law_s']:.2f} s (core signatures "
            f"{n['core_signatures_before']} before, {n['core_signatures_after']} after)",
        ),
        (
            "`Simulator.step()`, one tick a call",
            f"{s['simulator_step_ticks_per_s']:,.0f} ticks/s (the bound loop alone "
            f"{s['loop_ticks_per_s']:,.0f}: Python {s['python_share'] * 100:.0f} %)",
        ),
    ]
    if v:
        rows.append(
            (
                f"native vector env, {v['vector_env_copies']} copies, one core",
                f"{v['native_env_steps_per_s']:,.0f} env-steps/s ({v['native_over_sync']:.1f}× "
                f"`SyncVectorEnv`'s {v['sync_env_steps_per_s']:,.0f})",
            )
        )
    lines = ["| measurement | value |", "|---|---|", *(f"| {a} | {b} |" for a, b in rows)]
    return "\n".join(lines)


def write_doc(results: dict[str, Any], doc: Path = DOC) -> None:
    """The generated table of ``doc`` replaced by that of ``results``."""
    text = doc.read_text()
    head, rest = text.split(BEGIN)
    doc.write_text(head + BEGIN + markdown(results) + END + rest.split(END, 1)[1])


def main(argv: list[str]) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=20)
    args = parser.parse_args(argv)
    import tempfile

    with threadpool_limits(1), tempfile.TemporaryDirectory() as folder:
        results: dict[str, Any] = {"user_law": user_law_against_builtin(args.runs)}
        results["new_law"] = new_law_first_result(Path(folder))
        results["simulator"] = simulator_ticks()
        try:
            results["vector_env"] = vector_env()
        except ImportError:
            results["vector_env"] = None  # pip install -e '.[gym]'
    OUT.write_text(json.dumps(results, indent=2) + "\n")
    write_doc(results)
    print(markdown(results))


if __name__ == "__main__":
    main(sys.argv[1:])
