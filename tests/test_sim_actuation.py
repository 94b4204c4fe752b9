"""Schedules into actuators: exact motor integration, the SMA thermal model, tendons only pull."""

import mujoco
import numpy as np
import pytest

import cyjplan
from cyjplan.actuators import MotorParams, SmaParams, initial_state, sma_step
from cyjplan.exceptions import InvalidInput, UnknownName
from cyjplan.objects import load
from cyjplan.sim import Player, build_scene, schedule_events
from cyjplan.sim.scene import body_pose


def _document(events):
    return {"format": "cyjplan.schedule", "version": 1, "hand": "cyj_hand0", "channels": [],
            "events": events, "meta": {}}


@pytest.fixture(scope="module")
def hand():
    return cyjplan.load_hand()


@pytest.fixture(scope="module")
def scene(hand):
    return build_scene(hand, load("marble_15mm"))


def _run(scene, hand, events, duration, q=None):
    """Play events with the hand far from the object; returns (data, player)."""
    wrist = np.eye(4)
    wrist[:3, 3] = [-0.2, 0.0, 0.15]
    data = scene.new_data(hand.neutral() if q is None else q, wrist)
    player = Player(scene, schedule_events(hand, _document(events)))
    steps = scene.settings.steps_per_control
    for _ in range(round(duration / player.period)):
        player.control(data)
        mujoco.mj_step(scene.model, data, steps)
        player.check_overload(data)
    return data, player


def test_motor_setpoint_integrates_the_events_exactly(hand, scene):
    speed = MotorParams().speed
    i = [c.name for c in hand.channels].index("index_flex_proximal")
    # 1.234 s forward, then 0.5 s reverse; events off the control grid
    events = [{"t": 0.0137, "channel": "index_flex_proximal", "action": "fwd"},
              {"t": 1.2477, "channel": "index_flex_proximal", "action": "rev"},
              {"t": 1.7477, "channel": "index_flex_proximal", "action": "stop"}]
    data, player = _run(scene, hand, events, 2.1)
    expected = (1.234 - 0.5) * speed
    assert player.state.position[i] == pytest.approx(expected, abs=1e-12)
    act = data.act[scene.model.actuator_actadr[scene.actuators[i]]]
    assert scene.zero_lengths[i] - act == pytest.approx(expected, abs=1e-9)
    # the finger flexed: the tendon follows its setpoint (within the stretch)
    assert data.ten_length[scene.tendons[i]] < scene.zero_lengths[i] - 0.5 * expected


def test_motor_is_clipped_to_its_stroke(hand, scene):
    i = [c.name for c in hand.channels].index("little_flex_middle")
    stroke = hand.channels[i].stroke
    player = Player(scene, schedule_events(hand, _document(
        [{"t": 0.0, "channel": "little_flex_middle", "action": "fwd"}])))
    player._advance(stroke / MotorParams().speed + 5.0)
    assert player.state.position[i] == pytest.approx(stroke)


def test_sma_follows_the_thermal_model_exactly(hand, scene):
    params = SmaParams()
    events = [{"t": 0.05, "channel": "index_ext_middle", "action": "on", "duty": 1.0},
              {"t": 0.95, "channel": "index_ext_middle", "action": "on", "duty": 0.3},
              {"t": 1.4, "channel": "index_ext_middle", "action": "off"}]
    player = Player(scene, schedule_events(hand, _document(events)))
    player._advance(2.0)
    state = initial_state(params)
    for duty, dt in ((0.0, 0.05), (1.0, 0.9), (0.3, 0.45), (0.0, 0.6)):
        state = sma_step(params, state, duty, dt)
    simulated = player.sma_states()["index_ext_middle"]
    assert simulated.temperature == pytest.approx(state.temperature, rel=1e-12)
    assert simulated.martensite_fraction == pytest.approx(state.martensite_fraction, abs=1e-12)


def test_cold_extensor_is_slack_and_hot_one_pulls(hand, scene):
    names = [c.name for c in hand.channels]
    flex = [{"t": 0.0, "channel": f"index_flex_{p}", "action": "fwd"}
            for p in ("proximal", "middle")]
    flex += [{"t": 3.0, "channel": f"index_flex_{p}", "action": "stop"}
             for p in ("proximal", "middle")]
    data, _ = _run(scene, hand, flex, 3.2)
    tensions = scene.tensions(data)
    assert tensions[names.index("index_flex_middle")] > 0.0
    assert tensions[names.index("index_ext_middle")] == 0.0  # cold: slack
    assert np.all(tensions >= 0.0)  # tendons only pull
    flexed = scene.joint_angles(data)[hand.joint_names.index("index_pip")]
    assert flexed > 0.05
    # the motor pays out, then the extensor heats: it pulls and the finger opens
    extend = flex + [{"t": 3.2, "channel": f"index_flex_{p}", "action": "rev"}
                     for p in ("proximal", "middle")]
    extend += [{"t": 3.4, "channel": "index_ext_middle", "action": "on", "duty": 1.0},
               {"t": 5.2, "channel": "index_ext_middle", "action": "on", "duty": 0.15},
               {"t": 6.2, "channel": "index_flex_proximal", "action": "stop"},
               {"t": 6.2, "channel": "index_flex_middle", "action": "stop"}]
    data, player = _run(scene, hand, extend, 6.5)
    assert player.sma_states()["index_ext_middle"].martensite_fraction < 0.5
    assert scene.joint_angles(data)[hand.joint_names.index("index_pip")] < 0.5 * flexed


def test_bad_schedules_raise(hand):
    with pytest.raises(UnknownName):
        schedule_events(hand, _document([{"t": 0, "channel": "nope", "action": "fwd"}]))
    with pytest.raises(InvalidInput):
        schedule_events(hand, _document([{"t": 0, "channel": "thumb_abd", "action": "fwd"}]))
    with pytest.raises(InvalidInput):
        schedule_events(hand, _document([{"t": -1, "channel": "thumb_abd", "action": "off"}]))
    with pytest.raises(InvalidInput):
        schedule_events(hand, {"format": "something else", "events": []})


def test_object_stays_put_while_the_hand_moves_away(hand, scene):
    data, _ = _run(scene, hand, [], 0.5)
    assert np.linalg.norm(body_pose(data, scene.object_body)[:2, 3]) < 5e-3
