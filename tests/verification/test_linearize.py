"""Linearisation (docs/analysis.md): the Jacobians against a direct perturbation of the full
model and python-control's own linearisation, the points of an array of times, the signs of
docs/model.md, a what-if truth."""

import control as ct
import numpy as np
import pytest

import rlv_takeoff as rt
from rlv_takeoff.core import layout as lay
from rlv_takeoff.core.plant.eom import derivatives
from rlv_takeoff.design.linearize import jacobians, operating_points, plane_of


@pytest.fixture(scope="module")
def run():
    return rt.simulate("nominal")


@pytest.fixture(scope="module")
def points(run):
    """The rotation (two wheels), lift-off and climb points of the nominal."""
    t, phase = run.column("t_s"), run.column("phase")
    airborne = t[phase == lay.Phase.AIRBORNE]
    return {
        "rotation": t[phase == lay.Phase.TWO_WHEEL].mean(),
        "lift-off": airborne[0],
        "climb": (airborne[0] + t[-1]) / 2,
    }


def _relative(a, b):
    return np.abs(a - b).max() / np.abs(b).max()


@pytest.mark.parametrize("label", ["rotation", "climb"])
@pytest.mark.parametrize("plane", ["pitch", "lateral"])
def test_the_jacobians_agree_with_a_direct_perturbation_of_the_full_state(
    run, points, label, plane
):
    op = operating_points(run, np.array([points[label]]), plane)[0]
    A, B, C, D = jacobians(op)
    coords = plane_of(plane, op.phase)
    # a smaller and a larger step give the same derivatives (the central differences converge)
    for step in (0.1, 10.0):
        for mine, other in zip((A, B, C, D), jacobians(op, step=step), strict=True):
            assert np.abs(mine - other).max() <= 1e-5 * max(1.0, np.abs(mine).max())
    # omega_z (pitch) or omega_y (lateral) perturbed in the full state, not through the chart
    rate = "omega_z" if plane == "pitch" else "omega_y"
    h = 1e-6
    rates = []
    for sign in (1.0, -1.0):
        x = op.x0.copy()
        x[lay.State[rate]] += sign * h
        xdot, aux = np.empty(lay.N_X), np.empty(lay.N_A)
        derivatives(x, op.u0, op.d, op.p, xdot, aux)
        rates.append(coords.values(x, xdot, aux, op.aux0)[1])
    column = (rates[0] - rates[1]) / (2 * h)
    j = coords.states.index(rate)
    assert np.allclose(column, A[:, j], rtol=1e-6, atol=1e-6 * np.abs(A).max())


@pytest.mark.parametrize("label", ["rotation", "lift-off", "climb"])
def test_control_linearize_of_the_iosystem_agrees(run, points, label):
    G = rt.linearize(run, points[label])
    io = rt.iosystem(run, points[label])
    L = ct.linearize(io, io.point.z0, io.point.v0)
    # python-control's forward differences (absolute step 1e-6): measured 1.4e-6 at most
    for mine, theirs in ((G.A, L.A), (G.B, L.B), (G.C, L.C)):
        assert _relative(theirs, mine) < 5e-6
    assert G.state_labels == io.state_labels and G.input_labels == ["delta_e_cmd"]


def test_an_array_of_times_gives_a_list_with_their_points(run):
    systems = rt.linearize(run, np.array([30.0, 60.0]), plane="lateral")
    assert [round(G.point.t) for G in systems] == [30, 60]
    assert systems[0].point.phase == lay.Phase.TWO_WHEEL
    assert systems[1].input_labels == ["delta_r_cmd", "delta_a_cmd"]
    assert all("." not in name for G in systems for name in [*G.state_labels, G.name])
    with pytest.raises(ValueError, match="outside the run"):
        rt.linearize(run, 1e4)
    with pytest.raises(ValueError, match="three wheels"):
        rt.linearize(run, 5.0)


def test_the_elevator_pitches_the_nose_down_and_the_short_period_is_stable(run, points):
    for label in ("lift-off", "climb"):
        G = rt.linearize(run, points[label])
        s = G.state_labels
        # docs/model.md: a positive elevator pitches the nose down
        assert G.A[s.index("omega_z"), s.index("delta_e")] < 0.0
        block = [s.index("alpha"), s.index("omega_z")]
        assert np.all(np.linalg.eigvals(G.A[np.ix_(block, block)]).real < 0.0)
    rotation = rt.linearize(run, points["rotation"])
    s = rotation.state_labels
    assert rotation.A[s.index("omega_z"), s.index("delta_e")] < 0.0  # on two wheels too


def test_a_what_if_truth_changes_the_model_at_the_same_point(run, points):
    G = rt.linearize(run, points["climb"])
    weak = rt.linearize(run, points["climb"], overrides={"uncertainty.pitch_moment": 0.35})
    s = G.state_labels
    k = (s.index("omega_z"), s.index("delta_e"))
    assert np.array_equal(weak.point.x0, G.point.x0)
    assert weak.A[k] == pytest.approx(0.35 * G.A[k], rel=1e-4)
