"""The held end of a grasp schedule (cyjplan.schedule.held): which SMAs stay on, at what duty,
the validator's refusal of an unsafe held duty, and MuJoCo playing the held state."""

import math

import numpy as np
import pytest

from cyjplan.actuators.sma import (
    SmaParams,
    initial_state,
    sma_step,
    steady_state_temperature,
)
from cyjplan.schedule import Event, Schedule, validate_schedule
from cyjplan.schedule.held import final_holds, held_duty, held_is_safe, is_grasp
from cyjplan.schedule.pins import channel_records
from cyjplan.schedule.sma_branches import hold_temperature
from cyjplan.schedule.sma_control import DutyPlan

SMA = SmaParams()


def test_the_held_duty_is_the_lowest_level_that_keeps_the_hold_temperature():
    duty = held_duty(SMA)
    k = round(duty * 255)
    assert duty == k / 255
    assert steady_state_temperature(SMA, k / 255) >= hold_temperature(SMA)
    assert steady_state_temperature(SMA, (k - 1) / 255) < hold_temperature(SMA)
    # the maths: T = T_amb + u I^2 R / (h A); the hold is Ms + 5 K = 77 degC
    expected = math.ceil((hold_temperature(SMA) - SMA.ambient_temperature) * SMA.conductance
                         / SMA.heating_power * 255) / 255
    assert duty == expected
    assert held_is_safe(SMA, duty)
    assert not held_is_safe(SMA, 0.5)  # 0.5 settles far above 130 degC


def test_a_held_wire_keeps_its_contraction_for_ever():
    """Contracted (at Af), then at the held duty for 10 min: the martensite fraction does
    not move (the wire never cools below Ms) and the temperature settles below the limit."""
    state = sma_step(SMA, initial_state(SMA), 1.0, 1.7)
    assert state.temperature > SMA.austenite_finish
    fraction = state.martensite_fraction
    for _ in range(600):
        state = sma_step(SMA, state, held_duty(SMA), 1.0)
    assert state.martensite_fraction == fraction
    assert SMA.martensite_start < state.temperature <= SMA.max_safe_temperature
    assert state.temperature == pytest.approx(steady_state_temperature(SMA, held_duty(SMA)))


def _plan(duties_ms):
    plan = DutyPlan.cold(SMA)
    for duty, ms in duties_ms:
        plan.run(duty, ms)
    return plan


def test_final_holds_are_the_plans_still_on_with_a_latched_contraction():
    held = _plan([(1.0, 1700), (0.15, 3000)])  # contracted, then holding
    released = _plan([(1.0, 1700), (0.0, 3000)])  # contracted, then switched off
    warm = _plan([(0.15, 3000)])  # on, but never transformed: holds nothing
    holds = final_holds(SMA, {20: held, 21: released, 22: warm, 23: None})
    assert holds == {20: held_duty(SMA)}


def _schedule(hand, events, duration):
    return Schedule.from_dict({
        "format": "cyjplan.schedule", "version": 2, "hand": hand.spec.name,
        "channels": channel_records(), "duration": duration,
        "events": [{"t": e.t, "channel": e.channel, "action": e.action}
                   | ({"duty": e.duty} if e.action == "on" else {}) for e in events]})


def test_an_unsafe_duty_held_after_the_end_is_refused(hand):
    """A relay left on at 0.5 is refused however short its run (its steady state is unsafe);
    the same run ending off, or a safe held duty, is accepted."""
    name = "thumb_abd"
    unsafe = _schedule(hand, [Event(0.0, name, "on", 0.5)], 0.5)
    violations = validate_schedule(hand, unsafe)
    assert [v.rule for v in violations] == ["sma_on_time"]
    assert "held on after the end" in violations[0].message
    ended = _schedule(hand, [Event(0.0, name, "on", 0.5), Event(0.5, name, "off")], 0.5)
    assert validate_schedule(hand, ended) == []
    held = _schedule(hand, [Event(0.0, name, "on", 0.5),
                            Event(0.5, name, "on", held_duty(hand.actuation.sma))], 0.5)
    assert validate_schedule(hand, held) == []


def test_a_grasp_schedule_ends_holding_and_a_gesture_ends_off(hand, plans):
    from cyjplan.motion import Trajectory
    from cyjplan.motion.gesture_motion import gesture_trajectory
    from cyjplan.schedule import compile_schedule
    from cyjplan.schedule.commands import Commands, sma_states
    from cyjplan.schedule.sma_branches import latched_stroke

    grasp, motion = plans.motion("cylinder_medium", "cutkosky/3-medium-wrap")
    assert is_grasp(Trajectory.from_samples(motion).phases)
    schedule = compile_schedule(hand, Trajectory.from_samples(motion))
    assert validate_schedule(hand, schedule) == []
    act = hand.actuation
    last = {}
    for event in schedule.events:
        last[event.channel] = event
    held = {n for n, e in last.items() if e.action == "on"}
    assert held, "the medium wrap holds no SMA"
    for name in held:
        assert last[name].t == pytest.approx(schedule.duration)
        assert last[name].duty == held_duty(act.sma)
    # the held wires are contracted at the end, the others are off
    commands = Commands.from_schedule(schedule, act.names)
    for c in act.sma_index:
        name = act.names[int(c)]
        if not len(commands.times[int(c)]):
            continue
        state = sma_states(commands, int(c), act.sma, np.array([schedule.duration]))[0]
        assert (latched_stroke(act.sma, state) > 2e-6) == (name in held), name
    gesture = compile_schedule(hand, gesture_trajectory(hand, "10000"))
    assert not is_grasp(gesture_trajectory(hand, "10000").phases)
    assert all(e.action in ("off", "stop") for e in gesture.events
               if e.t == pytest.approx(gesture.duration))


def test_mujoco_plays_the_held_state_through_the_hold_and_the_gravity_test(hand, plans):
    """The player past the schedule's end (the 1 s hold and six 1 s directions): every held
    wire keeps its phase (so its force) and settles at the held duty's steady state; the same
    schedule ending off would have let go (its wires below Ms, their force lower)."""
    from dataclasses import replace

    from cyjplan.actuators.sma import max_tension
    from cyjplan.motion import Trajectory
    from cyjplan.objects import load
    from cyjplan.schedule import compile_schedule
    from cyjplan.sim import Player, build_scene, schedule_events

    _, motion = plans.motion("cylinder_medium", "cutkosky/3-medium-wrap")
    schedule = compile_schedule(hand, Trajectory.from_samples(motion))
    end = schedule.duration
    held = {e.channel for e in schedule.events if e.action == "on" and e.t == end}
    released = replace(schedule, events=tuple(
        replace(e, action="off", duty=None) if e.channel in held and e.t == end else e
        for e in schedule.events))
    scene = build_scene(hand, load("cylinder_medium"))
    after = end + scene.settings.hold_time + 6 * scene.settings.test_time
    states = {}
    for label, which in (("held", schedule), ("released", released)):
        player = Player(scene, schedule_events(hand, which))
        player._advance(end)
        at_end = player.sma_states()
        player._advance(after)
        states[label] = (at_end, player.sma_states())
    sma = hand.actuation.sma
    for name in held:
        at_end, later = states["held"]
        assert later[name].martensite_fraction == at_end[name].martensite_fraction
        assert max_tension(sma, later[name]) == max_tension(sma, at_end[name]) > 0.0
        assert later[name].temperature == pytest.approx(
            steady_state_temperature(sma, held_duty(sma)), abs=0.5)
        _, let_go = states["released"]
        assert let_go[name].temperature < sma.martensite_start
        assert max_tension(sma, let_go[name]) < max_tension(sma, at_end[name])
