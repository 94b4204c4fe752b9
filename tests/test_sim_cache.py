"""Validation scenes compiled once per object and reset for every run (no simulation)."""

import numpy as np
import pytest

import cyjplan
from cyjplan.grasp.support import support_of
from cyjplan.objects import load
from cyjplan.sim import SimSettings
from cyjplan.sim.scene_cache import clear, scene_for
from cyjplan.sim.wrist_path import WristPath


@pytest.fixture(scope="module")
def hand():
    return cyjplan.load_hand()


def test_a_scene_is_compiled_once_per_key_and_reset(hand):
    clear()
    obj = load("small_box")
    settings = SimSettings()
    support = support_of(obj)
    scene = scene_for(hand, obj, settings, 0, None, support)
    compiled = np.array(scene.model.actuator_forcerange)
    # what a run changes
    scene.model.opt.gravity[:] = [9.8, 0.0, 0.0]
    scene.model.opt.noslip_iterations = 0
    scene.model.actuator_forcerange[:, 0] = -1.0
    again = scene_for(hand, obj, settings, 0, None, support)
    assert again is scene
    assert np.allclose(again.model.opt.gravity, [0.0, 0.0, -9.80665])
    assert again.model.opt.noslip_iterations == settings.noslip_iterations
    assert np.array_equal(again.model.actuator_forcerange, compiled)
    # another seed (placement), mass or object is another scene
    assert scene_for(hand, obj, settings, 1, None, support) is not scene
    heavier = scene_for(hand, obj, settings, 0, 2 * obj.mass, support)
    assert heavier is not scene
    body = heavier.object_body
    assert heavier.model.body_mass[body] == pytest.approx(2 * scene.model.body_mass[body])
    other = load("tennis_ball")
    assert scene_for(hand, other, settings, 0, None, support_of(other)).obj is other
    clear()


def test_the_path_interpolates_many_times_as_one():
    rng = np.random.default_rng(3)
    wrist = np.tile(np.eye(4), (5, 1, 1))
    for k in range(5):
        axis = rng.normal(size=3)
        axis /= np.linalg.norm(axis)
        angle = rng.uniform(0, 3)
        K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
        wrist[k, :3, :3] = np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K
        wrist[k, :3, 3] = rng.normal(size=3)
    wrist[2] = wrist[1]  # a still segment
    path = WristPath(np.array([0.0, 0.4, 1.0, 1.0, 2.5]), wrist)
    times = np.concatenate([rng.uniform(-0.5, 3.0, 300), [0.0, 0.4, 1.0, 2.5]])
    positions, quaternions = path.at_many(times)
    for k, t in enumerate(times):
        position, quaternion = path.at(t)
        assert np.allclose(positions[k], position, atol=1e-12)
        assert np.allclose(quaternions[k], quaternion, atol=1e-12)
