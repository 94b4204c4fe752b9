"""The IK API takes pink's arguments in pink's order; cyjplan's own ones are keyword-only."""

import inspect

import numpy as np
import pytest

from cyjplan.ik import (
    Configuration,
    ContactTask,
    FrameTask,
    PostureTask,
    build_ik,
    solve_ik,
)

#: Our callables and the names of pink's positional parameters they share, in pink's order.
PINK_ORDER = {
    FrameTask.__init__: ("self", "frame", "position_cost", "orientation_cost", "lm_damping",
                         "gain"),
    PostureTask.__init__: ("self", "cost", "lm_damping", "gain"),
    build_ik: ("configuration", "tasks", "dt", "damping", "limits"),
    solve_ik: ("configuration", "tasks", "dt", "solver", "damping", "limits"),
}


def _positional(function) -> tuple[str, ...]:
    kinds = (inspect.Parameter.POSITIONAL_ONLY, inspect.Parameter.POSITIONAL_OR_KEYWORD)
    return tuple(
        name for name, p in inspect.signature(function).parameters.items() if p.kind in kinds
    )


@pytest.mark.parametrize("function", list(PINK_ORDER), ids=lambda f: f.__qualname__)
def test_positional_parameters_are_pinks(function):
    assert _positional(function) == PINK_ORDER[function]


def test_pink_itself_agrees_where_installed():
    pink = pytest.importorskip("pink")
    from pink.tasks import FrameTask as PinkFrameTask
    from pink.tasks import PostureTask as PinkPostureTask

    theirs = {
        FrameTask.__init__: PinkFrameTask.__init__,
        PostureTask.__init__: PinkPostureTask.__init__,
        build_ik: pink.build_ik,
        solve_ik: pink.solve_ik,
    }
    for ours, pinks in theirs.items():
        names = _positional(ours)
        assert _positional(pinks)[: len(names)] == names


def test_positional_calls_mean_what_pink_means(hand):
    frame = FrameTask("index_tip", 1.0, 0.0, 0.2, 0.5)
    assert (frame.lm_damping, frame.gain) == (0.2, 0.5)
    posture = PostureTask(1.0, 0.3, 0.7)
    assert (posture.lm_damping, posture.gain) == (0.3, 0.7)
    posture.set_target(hand.pose("fist"))
    configuration = Configuration(hand, hand.neutral())
    # damping before limits: a large damping shrinks the step; limits=[] frees it
    free = build_ik(configuration, [posture], 0.01, 1e-12, [])
    damped = build_ik(configuration, [posture], 0.01, 10.0, [])
    assert np.allclose(np.diag(damped.P) - np.diag(free.P), 10.0)
    assert free.lb is None and free.G is None
    v = solve_ik(configuration, [posture], 0.01, "daqp", 1e-12, [])
    assert np.all(np.isfinite(v))


def test_cyjplans_own_parameters_are_keyword_only(hand):
    configuration = Configuration(hand, hand.neutral())
    with pytest.raises(TypeError):
        build_ik(configuration, [], 0.01, 1e-12, None, False)  # coupling
    with pytest.raises(TypeError):
        solve_ik(configuration, [], 0.01, "daqp", 1e-12, None, True)  # coupling
    with pytest.raises(TypeError):
        ContactTask("index_tip_pad", 1.0, 1.0, (0.0, 0.0, -1.0))  # local_normal
    task = ContactTask("index_tip_pad", 1.0, 1.0, local_normal=(0.0, 0.0, 1.0), gain=0.4)
    assert task.gain == 0.4 and np.allclose(task.local_normal, [0.0, 0.0, 1.0])
