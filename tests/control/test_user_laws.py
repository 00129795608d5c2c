"""A user's own control law (docs/open-loop.md): declared with ``rt.law`` or given as a numba or
plain Python function, named in a scenario by module or file, flown with no recompilation of
the core; its memory and commands logged, its failures named statuses; the built-in PID laws
rewritten as user laws (examples/laws/) fly the built-in runs to the bit."""

import functools
import importlib.util
import math
import subprocess
import sys
import textwrap
from pathlib import Path

import numba
import numpy as np
import pytest

import rlv_takeoff as rt
from rlv_takeoff.config import ConfigError, load_scenario, override
from rlv_takeoff.core.entry import kernels
from rlv_takeoff.laws import SIGNATURE, Out, Ref, Sig, law, names, normal

ROOT = Path(__file__).parents[2]
EXAMPLES = ROOT / "examples"
SHORT = {"run": {"t_end_s": 40.0}}  # past the rotation (26 s): the pitch law has flown 14 s

P = names(k_p=-2.0, k_d=-0.4)
M = names(e=0.0, calls=0.0)


def _pd(t, sig, ref, prm, mem, rng, out):
    """The examples' PD law, counting its calls in its memory."""
    e = sig[Sig.alpha] - ref[Ref.alpha_cmd]
    e_dot = sig[Sig.omega_z] - sig[Sig.theta_dot] - ref[Ref.alpha_nom_rate]
    out[Out.delta_e_cmd] = ref[Ref.delta_e_nom] - prm[P.k_p] * e - prm[P.k_d] * e_dot
    mem[M.e] = e
    mem[M.calls] += 1.0
    return 0


pd = law(params=P, memory=M)(_pd)
python_pd = law(params=P, memory=M, python=True)(_pd)


def _nominal(**sections):
    sc, vehicle = load_scenario("nominal")
    return override(sc, **{**SHORT, **sections}), vehicle


def _example(name):
    return str(EXAMPLES / "laws" / f"{name}.py")


@functools.cache
def _example_module(name):
    """The module of the example law file ``name`` (examples/laws/)."""
    spec = importlib.util.spec_from_file_location(f"example_{name}", _example(name))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _equal_runs(a, b, tol=1e-12):
    """Every column both have, every event and every metric of ``a`` and ``b`` agree to
    ``tol``; the largest difference."""
    shared = [c for c in a.columns if c in b.columns]
    assert len(shared) == len(a.columns) and a.data.shape[0] == b.data.shape[0]
    diff = max(np.nanmax(np.abs(a.column(c) - b.column(c)), initial=0.0) for c in shared)
    for c in shared:
        assert np.array_equal(np.isnan(a.column(c)), np.isnan(b.column(c))), c
    assert a.events == b.events and a.status == b.status
    for key, value in a.metrics.items():
        other = b.metrics[key]
        if isinstance(value, float) and other is not None:
            diff = max(diff, abs(value - other))
        else:
            assert value == other, key
    assert diff <= tol, diff
    return diff


# --- the built-in laws through the same door -----------------------------------------------
@pytest.mark.parametrize("case", ["nominal", "crosswind"])
@pytest.mark.parametrize("planes", [("pitch",), ("lateral",), ("pitch", "lateral")])
def test_the_pid_laws_as_user_laws_fly_the_built_in_runs(case, planes):
    sc, vehicle = load_scenario(case)
    builtin = rt.simulate(override(sc, control=dict.fromkeys(planes, "pid")), vehicle)
    params, given = {}, {}
    for plane in planes:
        example = _example_module(f"{plane}_pid")
        params.update(example.params_of(builtin))  # one name, one value: h is shared
        given[f"{plane}_law"] = getattr(example, f"{plane}_pid")
    mine = override(sc, control={"user": {"params": params}})
    user = rt.simulate(mine, vehicle, **given)
    assert user.status == "safe_altitude" and user.scenario.control.pitch == (
        "user" if "pitch" in planes else "impc"
    )
    assert _equal_runs(builtin, _core_columns(user)) == 0.0  # to the bit, in fact


def _core_columns(result):
    """``result`` without its user columns (the built-in run has none)."""
    keep = [i for i, c in enumerate(result.columns) if not c.startswith("user_")]
    columns = tuple(result.columns[i] for i in keep)
    return rt.Result(
        result.scenario,
        result.vehicle,
        columns,
        result.data[:, keep],
        result.events,
        result.metrics,
        result.status,
        result.nominal,
    )


def test_the_reproduction_test_fails_for_another_law():
    """The comparison finds a difference: the PID's twin with another K_beta is not the PID."""
    sc, vehicle = load_scenario("crosswind")
    builtin = rt.simulate(override(sc, control={"lateral": "pid"}), vehicle)
    reference = f"{_example('lateral_pid')}:lateral_pid"
    user = rt.simulate(
        override(sc, control={"user": {"params": {"K_beta": 0.31}}}), vehicle, lateral_law=reference
    )
    with pytest.raises(AssertionError):
        _equal_runs(builtin, _core_columns(user))


@pytest.mark.parametrize(
    ("script", "says"),
    [
        ("own_pitch_law.py", "nominal flown by the PD law"),
        ("laws/pitch_pid.py", "largest difference over the 87 columns: 0"),
        ("laws/lateral_pid.py", "largest difference over the 87 columns: 0"),
    ],
)
def test_each_example_runs_and_shows_what_it_says(script, says):
    done = subprocess.run(
        [sys.executable, str(EXAMPLES / script)], capture_output=True, text=True, timeout=300
    )
    assert done.returncode == 0, done.stderr
    assert says in done.stdout and "safe_altitude" in done.stdout, done.stdout


# --- flying a law ---------------------------------------------------------------------------
def test_a_law_flies_and_logs_its_memory_and_commands():
    result = rt.simulate(*_nominal(), pitch_law=pd)
    assert result.status == "time_limit" and result.scenario.control.pitch == "user"
    assert result.scenario.control.user.pitch == pd.name == "test_user_laws:_pd"
    e, calls = result.column("user_e"), result.column("user_calls")
    flying = result.column("t_s") > result.metrics["t_rotation_s"]
    assert calls[0] == 0 and np.all(np.diff(calls) >= 0) and calls[-1] > 1000
    assert np.ptp(e[flying]) > 0.001  # it evolves with the flight
    alpha_error = np.radians(result.column("alpha_deg") - result.column("alpha_cmd_deg"))
    assert abs(e[-1] - alpha_error[-1]) < 0.01  # the law's own error, as logged
    # the law's command is the loop's command from the rotation on, in degrees as it is
    rotating = calls > 0
    mine, loop = result.column("user_delta_e_cmd_deg"), result.column("delta_e_cmd_deg")
    assert np.allclose(mine[rotating][1:], loop[rotating][1:], atol=1e-9)
    assert "user_yaw_acc_deg_s2" not in result.columns  # the lateral channel is the built-in's


def test_a_python_law_flies_the_numba_law_s_run():
    numba_run = rt.simulate(*_nominal(), pitch_law=pd)
    python_run = rt.simulate(*_nominal(), pitch_law=python_pd)
    assert python_pd.python and not pd.python
    assert np.array_equal(numba_run.data, python_run.data, equal_nan=True)


def test_numba_functions_of_the_signature_fly_as_they_are():
    def body(t, sig, ref, prm, mem, rng, out):
        out[Out.delta_e_cmd] = ref[Ref.delta_e_nom] + 2.0 * (sig[Sig.alpha] - ref[Ref.alpha_cmd])
        return 0

    runs = [
        rt.simulate(*_nominal(), pitch_law=given)
        for given in (
            numba.cfunc(SIGNATURE)(body),
            numba.njit(SIGNATURE)(body),
            numba.njit(body),  # compiled for the signature when given
            body,  # plain Python
        )
    ]
    assert runs[0].status == "time_limit"
    for other in runs[1:]:
        assert np.array_equal(runs[0].data, other.data, equal_nan=True)


def _fresh_law(k):
    """A law never seen before: a new function, its gain k a constant of its closure."""

    def fresh(t, sig, ref, prm, mem, rng, out):
        out[Out.delta_e_cmd] = ref[Ref.delta_e_nom] + k * (sig[Sig.alpha] - ref[Ref.alpha_cmd])
        return 0

    return law(fresh)


def test_a_new_law_costs_no_recompilation_of_the_core():
    start, advance = kernels()
    rt.simulate(*_nominal(), pitch_law=pd)
    before = (len(start.signatures), len(advance.signatures))
    for gain in (1.0, 2.0):  # two laws never seen before
        assert rt.simulate(*_nominal(), pitch_law=_fresh_law(gain)).status == "time_limit"
    assert (len(start.signatures), len(advance.signatures)) == before == (1, 1)


def test_parameters_and_memory_come_from_the_scenario_by_name():
    base = rt.simulate(*_nominal(), pitch_law=pd)
    given = rt.simulate(
        *_nominal(control={"user": {"params": {"k_d": -0.2}, "memory": {"calls": 100.0}}}),
        pitch_law=pd,
    )
    assert given.column("user_calls")[0] == 100.0 and base.column("user_calls")[0] == 0.0
    assert given.column("user_calls")[-1] - 100.0 == base.column("user_calls")[-1]
    assert not np.array_equal(base.column("delta_e_deg"), given.column("delta_e_deg"))
    for wrong, says in (
        (
            {"params": {"k_pp": 1.0}},
            r"params\.k_pp: not a parameter of the pitch law .*did you mean 'k_p'",
        ),
        ({"memory": {"E": 1.0}}, r"memory\.E: not in the memory of the pitch law"),
        ({"params": {"k_p": [1.0, 2.0]}}, r"params\.k_p = \[1\.0, 2\.0\]: expects a number"),
    ):
        with pytest.raises(ConfigError, match=says):
            rt.simulate(*_nominal(control={"user": wrong}), pitch_law=pd)


M_NOISE = names(noise=0.0)


@law(memory=M_NOISE)
def noisy(t, sig, ref, prm, mem, rng, out):
    """The trim elevator and a draw of the generator, logged."""
    mem[M_NOISE.noise] = normal(rng)
    out[Out.delta_e_cmd] = ref[Ref.delta_e_nom] + 1e-4 * mem[M_NOISE.noise]
    return 0


def test_a_law_s_generator_is_seeded_by_the_scenario():
    def noise(seed):
        result = rt.simulate(*_nominal(control={"user": {"seed": seed}}), pitch_law=noisy)
        return result.column("user_noise")

    a, b, c = noise(1), noise(1), noise(2)
    assert np.array_equal(a, b) and not np.array_equal(a, c)
    drawn = a[a != 0.0]
    assert drawn.size > 1000 and abs(drawn.mean()) < 0.1 and abs(drawn.std() - 1.0) < 0.1


def test_a_lateral_law_may_command_the_surfaces():
    @law
    def centred(t, sig, ref, prm, mem, rng, out):
        out[Out.delta_r_cmd] = -0.5 * sig[Sig.Y] - 0.5 * sig[Sig.Y_dot]
        out[Out.delta_a_cmd] = 0.0
        out[Out.delta_nw_cmd] = -0.2 * sig[Sig.Y] - 0.2 * sig[Sig.Y_dot]
        return 0

    sc, vehicle = load_scenario("lateral-offset-1m")
    sc = override(sc, run={"t_end_s": 30.0}, control={"user": {"lateral_outputs": "surfaces"}})
    result = rt.simulate(sc, vehicle, lateral_law=centred)
    assert result.status == "time_limit"
    assert "user_delta_r_cmd_deg" in result.columns and "user_yaw_acc_deg_s2" not in result.columns
    on = result.column("t_s") > 5.0
    for name in ("delta_r_cmd_deg", "delta_nw_cmd_deg"):
        assert np.allclose(result.column(f"user_{name}")[on], result.column(name)[on])
    assert abs(result.column("Y_m")[-1]) < 0.5  # it steered back to the centreline


# --- failures -------------------------------------------------------------------------------
@law
def nan_late(t, sig, ref, prm, mem, rng, out):
    out[Out.delta_e_cmd] = ref[Ref.delta_e_nom] if t < 30.0 else math.nan
    return 0


@law
def raises_late(t, sig, ref, prm, mem, rng, out):
    if t > 30.0:
        raise ValueError("gain table exhausted")
    out[Out.delta_e_cmd] = ref[Ref.delta_e_nom]
    return 0


def _python_raises_late(t, sig, ref, prm, mem, rng, out):
    if t > 30.0:
        raise KeyError("no such gain")
    out[Out.delta_e_cmd] = ref[Ref.delta_e_nom]
    return 0


@law
def fails_late(t, sig, ref, prm, mem, rng, out):
    out[Out.delta_e_cmd] = ref[Ref.delta_e_nom]
    return 7 if t > 30.0 else 0


@pytest.mark.parametrize(
    ("bad", "status", "reason"),
    [
        (nan_late, "user_law_non_finite", "the user law gave a command that is not finite"),
        (raises_late, "user_law_error", "raised an exception: ValueError: gain table exhausted"),
        (_python_raises_late, "user_law_error", "raised an exception: KeyError: 'no such gain'"),
        (fails_late, "user_law_failed", "the user law returned a failure: pitch law"),
    ],
    ids=["nan", "njit-raise", "python-raise", "non-zero"],
)
def test_a_failing_law_ends_its_run_with_a_named_status(bad, status, reason):
    result = rt.simulate(*_nominal(), pitch_law=bad)
    assert result.status == status and result.metrics["status"] == status
    m = result.metrics
    assert not m["success"] and m["outcome"] == "failure" and reason in m["failure_reason"]
    assert "_late" in m["failure_reason"]  # it names the law
    t = result.column("t_s")
    assert 30.0 <= t[-1] < 30.05 and m["t_rotation_s"] < 30.0  # the rows flown so far
    assert np.all(np.isfinite(result.column("H_m")))


def test_a_law_that_cannot_fly_is_one_line_naming_it(tmp_path):
    (tmp_path / "laws.py").write_text(
        textwrap.dedent(
            """
            import numba
            from rlv_takeoff.laws import Out, Sig, law

            @numba.njit("float64(float64)")
            def other_signature(t):
                return t

            def six(t, sig, ref, prm, mem, out):
                return 0
            """
        )
    )
    (tmp_path / "typo.py").write_text(
        "from rlv_takeoff.laws import Out, Sig, law\n\n"
        "@law\ndef typo(t, sig, ref, prm, mem, rng, out):\n"
        "    out[Out.delta_e_cmd] = sig[Sig.alpah]\n    return 0\n"
    )
    cases = {
        "laws.py:other_signature": "compiled for float64(float64), not the law signature int64(",
        "laws.py:six": "takes (t, sig, ref, prm, mem, out); a law takes 7 arguments",
        "laws.py:sixx": "has no 'sixx'; did you mean 'six'?",
        "typo.py:typo": "does not compile for the law signature: Unknown attribute 'alpah'",
        "none.py:f": "no such file",
        "no_such_module:f": "no module 'no_such_module'",
    }
    for reference, says in cases.items():
        if ".py:" in reference:
            reference = str(tmp_path / reference)
        with pytest.raises(ConfigError) as info:
            rt.simulate(*_nominal(), pitch_law=reference)
        message = str(info.value)
        assert says in message and "\n" not in message, message
        assert message.startswith("control.user.pitch = "), message


P_MODE = names(mode=0.0)


@law(params=P_MODE, python=True)
def python_by_mode(t, sig, ref, prm, mem, rng, out):
    """From 30 s: flies on (mode 0), raises (1) or fails (2)."""
    out[Out.delta_e_cmd] = ref[Ref.delta_e_nom]
    if t > 30.0 and prm[P_MODE.mode] == 1.0:
        raise RuntimeError("mode 1")
    return 5 if t > 30.0 and prm[P_MODE.mode] == 2.0 else 0


def test_a_python_law_s_exception_belongs_to_its_run_alone():
    def status(mode):
        sc = _nominal(control={"user": {"params": {"mode": mode}}})
        return rt.simulate(*sc, pitch_law=python_by_mode).status

    assert status(1.0) == "user_law_error"
    assert status(0.0) == "time_limit"  # no exception of the run before
    assert [status(1.0), status(2.0)] == ["user_law_error", "user_law_failed"]
    assert python_by_mode.take_raised() is None  # each run took its own
