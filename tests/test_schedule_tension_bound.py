"""The energy bound on a motor's tension holds, and the overload rule keeps its exact verdicts.

The rule solves the equilibrium at an event time only where the bound
(:mod:`cyjplan.schedule.tension_bound`) cannot rule out an overload; here every event time is
solved as well, and the bound, the verdicts and the messages are compared with that.
"""

from unittest import mock

import numpy as np
import pytest

from cyjplan import Schedule
from cyjplan.motion import gesture_trajectory
from cyjplan.schedule import channel_records, compile_schedule, motor_rules, reconstruct
from cyjplan.schedule.commands import Commands, histories
from cyjplan.schedule.executed import object_stops, tensions_at
from cyjplan.schedule.format import FORMAT
from cyjplan.schedule.tension_bound import motor_tension_bounds


def event_times(act, schedule, path):
    commands = Commands.from_schedule(schedule, act.names)
    events = np.concatenate([commands.times[int(c)] for c in act.motor_index])
    return np.setdiff1d(events[(events >= 0.0) & (events <= schedule.duration)], path.times)


def every_time_solved(hand, act, schedule, path, commands, times):
    return tensions_at(hand, schedule, path, times, act)


def compare_motor_rules(hand, schedule):
    """The rule's violations, with the bound and with every event time solved (equal)."""
    act = hand.actuation
    path = reconstruct(hand, schedule)
    commands = Commands.from_schedule(schedule, act.names)
    bounded = motor_rules.motor_violations(hand, act, schedule, path, commands)
    with mock.patch.object(motor_rules, "_event_tensions", every_time_solved):
        solved = motor_rules.motor_violations(hand, act, schedule, path, commands)
    assert bounded == solved
    return bounded


def looped_bounds(act, path, times, actuators, stops):
    """The bound time by time, with the solver's own ``_pieces`` and ``_energy``."""
    from cyjplan.schedule.tension_bound import ITERATIONS, RISE, _terms

    solver, hand = act.equilibrium, act.hand
    before = np.clip(np.searchsorted(path.times, times, side="right") - 1, 0, len(path.times) - 1)
    digit = np.array([act.digits.index(act.channels[int(c)].digit) for c in act.motor_index])
    out = np.empty((len(times), len(act.motor_index)))
    for i, t in enumerate(times):
        blocked = stops is not None and t >= stops.start
        lower, upper = (stops.lower, stops.upper) if blocked else (hand.lower, hand.upper)
        allowed, cap, forces = _terms(act, actuators.motor_position[i], actuators.sma_stroke[i],
                                      actuators.sma_force[i])
        previous = path.q[before[i]]
        start = np.clip(previous, lower, upper)
        stretch, springs, _ = solver._pieces(start, allowed, False)
        energy = solver._energy(start, previous, stretch, springs, cap, forces)
        out[i] = np.sqrt(2.0 * solver.k * (np.maximum(energy, 0.0) + ITERATIONS * RISE))[digit]
    return out


def check_bound(hand, schedule):
    act = hand.actuation
    path = reconstruct(hand, schedule)
    times = event_times(act, schedule, path)
    assert len(times) > 10
    actuators, stops = histories(schedule, act, times), object_stops(hand, schedule)
    bounds = motor_tension_bounds(act, path, times, actuators, stops)
    assert np.array_equal(bounds, looped_bounds(act, path, times, actuators, stops))
    tensions = tensions_at(hand, schedule, path, times, act)[:, act.motor_index]
    assert np.all(tensions <= bounds)
    assert np.any(tensions > 1.0)  # the bound is tested where the tendons pull


@pytest.mark.parametrize("name", ["01100", "11111", "10011"])
def test_the_bound_holds_at_a_gesture_s_events(hand, name):
    schedule = compile_schedule(hand, gesture_trajectory(hand, name))
    check_bound(hand, schedule)
    assert compare_motor_rules(hand, schedule) == []


def pull(stop: float) -> Schedule:
    """The index flexor driven from 0 until ``stop`` [s]: its MCP reaches the joint's end
    after 13.1 mm, then the motor pulls on the stop (overloaded from about 12.72 s)."""
    events = [{"t": 0.0, "channel": "index_flex_proximal", "action": "fwd"},
              {"t": stop, "channel": "index_flex_proximal", "action": "stop"}]
    return Schedule.from_dict({"format": FORMAT, "version": 1, "hand": "cyj_hand0",
                               "channels": channel_records(), "events": events,
                               "meta": {"duration": stop + 0.5}})


def test_an_overload_at_an_event_between_samples_is_found_with_its_tension(hand):
    at_event = 0
    for stop in np.round(np.linspace(12.60, 12.80, 11), 3):
        schedule = pull(float(stop))
        violations = compare_motor_rules(hand, schedule)
        overloads = [v for v in violations if v.rule == "motor_overload"]
        if stop >= 12.76:
            assert overloads, stop
        at_event += any(v.time == stop for v in overloads)
    assert at_event  # some of them first overload at the stop, between two samples


def test_a_grasp_s_events(hand, plans):
    _, motion = plans.motion("tennis_ball", "cutkosky/14-tripod")
    schedule = compile_schedule(hand, motion)
    check_bound(hand, schedule)
    compare_motor_rules(hand, schedule)


def test_the_bound_counts_the_solver_s_iterations():
    import inspect

    from cyjplan.schedule.tension_bound import ITERATIONS
    from cyjplan.tendons.equilibrium import Equilibrium

    assert inspect.signature(Equilibrium.solve).parameters["iterations"].default == ITERATIONS
