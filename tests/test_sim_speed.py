"""The fast validation loop against a straightforward per-tick one: the same numbers, bit for bit.

The reference below is the loop as it was: each control tick steps every SMA module's
``SmaState`` with ``sma_step`` through the events, integrates the motors, asks the wrist path
whether it moves and where it is, and records every contact by pair kind with masks. The fast
loop (``cyjplan.sim.open_loop``, ``stepping``, ``recorder``) must give the same report and the
same trace on a planned grasp, and the same actuator states on an event list with events off
the control grid.
"""

import copy
import types

import mujoco
import numpy as np
import pytest

import cyjplan.sim.gravity_test as gravity_module
import cyjplan.sim.validation as validation_module
from cyjplan.actuators import MotorParams, SmaParams, initial_state, sma_step
from cyjplan.actuators.sma import max_tension, stroke
from cyjplan.exceptions import SimulationError
from cyjplan.sim import Event, validate
from cyjplan.sim.actuation import SATURATION, Player
from cyjplan.sim.open_loop import MOTOR_ACTIONS, OpenLoop
from cyjplan.sim.recorder import FREE_PHASES, PAIRS, Recorder


class ReferencePlayer(Player):
    """The player stepping each SMA module's state every tick (no table)."""

    def __init__(self, scene, events, motor=None, sma=None, initial=None):
        super().__init__(scene, events, motor, sma, initial)
        n = len(scene.hand.channels)
        cold = initial_state(self.sma_params)
        self.ref = {"time": 0.0, "cursor": 0, "command": np.zeros(n, dtype=int),
                    "position": np.zeros(n) if initial is None else np.array(initial, float),
                    "duty": np.zeros(n), "burned": np.zeros(n, dtype=bool),
                    "sma": {i: cold for i in self.sma_index},
                    "peak": np.where(scene.motor, np.nan, cold.temperature)}

    @property
    def state(self):
        """What the validation reads of the player, from the reference's own state."""
        s = self.ref
        return types.SimpleNamespace(position=s["position"], peak_temperature=s["peak"],
                                     stopped_at_limit=s["burned"])

    @state.setter
    def state(self, _value):
        pass  # the base class's table, unused here

    def snapshot(self):
        return copy.deepcopy(self.ref)

    def restore(self, state):
        self.ref = copy.deepcopy(state)

    def _advance(self, until, period=None):
        s = self.ref
        while True:
            event = self.events[s["cursor"]] if s["cursor"] < len(self.events) else None
            t_next = until if event is None or event.t > until else max(event.t, s["time"])
            dt = t_next - s["time"]
            if dt > 0.0:
                moving = ~s["burned"] & (s["command"] != 0)
                s["position"] = np.where(moving, np.clip(
                    s["position"] + s["command"] * self.motor_params.speed * dt, 0.0,
                    self.strokes), s["position"])
                for i in self.sma_index:
                    module = s["sma"][i]
                    if s["duty"][i] == 0.0 and module.temperature <= \
                            self.sma_params.ambient_temperature:
                        continue
                    module = s["sma"][i] = sma_step(self.sma_params, module, float(s["duty"][i]),
                                                    dt)
                    s["peak"][i] = max(s["peak"][i], module.temperature)
                s["time"] = t_next
            if event is None or event.t > until:
                return
            if event.action in MOTOR_ACTIONS:
                s["command"][event.channel] = MOTOR_ACTIONS[event.action]
            else:
                s["duty"][event.channel] = event.duty if event.action == "on" else 0.0
            s["cursor"] += 1

    def control(self, data):
        scene, s = self.scene, self.ref
        self._advance(s["time"] + self.period)
        target = np.array(scene.zero_lengths)
        target[self.motor_index] -= s["position"][self.motor_index]
        k = scene.settings.tendon_stiffness
        sma = self._sma
        forces = np.array([min(max_tension(self.sma_params, s["sma"][i]), scene.limits[i])
                           for i in self.sma_index])
        contractions = np.array([max(stroke(self.sma_params, s["sma"][i]), 0.0)
                                 for i in self.sma_index])
        zero = scene.zero_lengths[sma]
        gave = data.ten_length[scene.tendons[sma]] > zero + forces / k
        scene.model.actuator_forcerange[scene.actuators[sma], 0] = np.where(
            gave, -scene.limits[sma], -forces)
        target[sma] = np.where(gave, target[sma], zero - contractions)
        current = data.act[scene.model.actuator_actadr[scene.actuators]]
        data.ctrl[scene.actuators] = (target - current) / self.period

    def check_overload(self, data):
        if not self.scene.settings.burn_motors:
            return
        s = self.ref
        driven = self.scene.motor & (s["command"] != 0) & ~s["burned"]
        tensions = -np.asarray(data.actuator_force[self.scene.actuators])
        burning = driven & (tensions >= SATURATION * self.scene.limits)
        s["burned"] |= burning


class ReferenceRecorder(Recorder):
    """The recorder with a mask per pair kind and the phase asked at every tick."""

    def record(self, data, t, period):
        ncon = data.ncon
        if ncon:
            dist = np.asarray(data.contact.dist[:ncon])
            geoms = np.asarray(data.contact.geom[:ncon])
            a, b = self.kind[geoms[:, 0]], self.kind[geoms[:, 1]]
            low, high = np.minimum(a, b), np.maximum(a, b)
            for j, (_, pair) in enumerate(PAIRS):
                mask = (low == pair[0]) & (high == pair[1])
                if np.any(mask):
                    self._deepest[j] = max(self._deepest[j], float(-dist[mask].min()))
        self.peak_height = max(self.peak_height, float(data.xpos[self.scene.object_body][2]))
        tensions = self.scene.tensions(data)
        self.tension_max = np.maximum(self.tension_max, tensions)
        self.saturated += period * (tensions >= SATURATION * self.scene.limits)
        if self.trace is not None:
            for key, value in (("t", t), ("object", np.array(data.xpos[self.scene.object_body])),
                               ("palm", np.array(data.xpos[self.scene.palm_body])),
                               ("joints", self.scene.joint_angles(data)),
                               ("tensions", tensions)):
                self.trace[key].append(value)
        if t <= self.plan.end and self.plan.phase_at(t).phase in FREE_PHASES:
            reference = self.plan.reference(t)
            if reference is not None:
                error = np.abs(self.scene.joint_angles(data) - reference)
                self.free_error = max(self.free_error, float(error.max()))
        while self.next_sample < len(self.sample_times) and \
                self.sample_times[self.next_sample] <= t + 1e-9:
            self.samples[self.next_sample] = self.scene.joint_angles(data)
            self.next_sample += 1


def reference_run_until(scene, data, player, wrist, start, end, recorder, frames=None,
                        watch=None):
    """Every tick: the controls, the wrist path asked afresh, the physics, the records."""
    model, settings = scene.model, scene.settings
    steps = settings.steps_per_control
    period = steps * settings.timestep
    t = start
    while t < end - 1e-9:
        if player is not None:
            player.control(data)
        if wrist is not None and wrist.moving(t, t + period):
            positions, quaternions = wrist.at_many(t + settings.timestep * np.arange(1, steps + 1))
            for k in range(steps):
                data.mocap_pos[scene.palm_mocap] = positions[k]
                data.mocap_quat[scene.palm_mocap] = quaternions[k]
                mujoco.mj_step(model, data)
        else:
            if wrist is not None:
                data.mocap_pos[scene.palm_mocap], data.mocap_quat[scene.palm_mocap] = \
                    wrist.at(t + period)
            mujoco.mj_step(model, data, steps)
        t += period
        if player is not None:
            player.check_overload(data)
        if not np.all(np.isfinite(data.qpos)):
            raise SimulationError("diverged", t)
        if recorder is not None:
            recorder.record(data, t, period)
        if watch is not None and watch(t):
            break
    return t


@pytest.fixture(scope="module")
def pinch(plans, hand):
    from cyjplan.schedule import compile_schedule

    _, motion = plans.motion("sphere_40mm", "schlesinger/three-finger-pinch")
    return compile_schedule(hand, motion)


def test_validate_equals_the_per_tick_reference_on_a_planned_grasp(hand, pinch, monkeypatch):
    fast = validate(hand, "sphere_40mm", pinch, posture="schlesinger/three-finger-pinch",
                    trace=True)
    monkeypatch.setattr(validation_module, "Player", ReferencePlayer)
    monkeypatch.setattr(validation_module, "Recorder", ReferenceRecorder)
    monkeypatch.setattr(validation_module, "run_until", reference_run_until)
    monkeypatch.setattr(gravity_module, "run_until", reference_run_until)
    slow = validate(hand, "sphere_40mm", pinch, posture="schlesinger/three-finger-pinch",
                    trace=True)
    assert len(slow.directions) == 6 and slow.lifted  # the test ran the whole validation
    assert max(slow.sma_peak_temperature.values()) > 40.0  # the SMA modules were heated
    a, b = fast.as_dict(), slow.as_dict()
    for key in ("wall_time", "real_time_factor"):
        a.pop(key), b.pop(key)
    assert a == b
    for key, series in fast.extra["trace"].items():
        assert np.array_equal(series, slow.extra["trace"][key]), key


def _events(kinds):
    """Motor and relay events on and off the 21 ms grid, duties of several values."""
    rng = np.random.default_rng(3)
    events = []
    for index, kind in enumerate(kinds):
        t = float(rng.uniform(0.0, 0.3))
        for k in range(6):
            if kind == "motor":
                events.append(Event(t, index, str(rng.choice(["fwd", "rev", "stop", "fwd"]))))
            elif k % 2 == 0:
                events.append(Event(t, index, "on", float(rng.choice([1.0, 0.4, 0.15]))))
            else:
                events.append(Event(t, index, "off"))
            t += float(0.021 * rng.integers(1, 40) if rng.integers(2) else rng.uniform(0.05, 1.5))
    return tuple(sorted(events, key=lambda e: e.t))


def test_open_loop_rows_equal_stepping_each_module(hand):
    kinds = [c.kind for c in hand.channels]
    motor = np.array([k == "motor" for k in kinds])
    strokes = np.array([c.stroke for c in hand.channels])
    zero = np.linspace(0.1, 0.2, len(kinds))
    limits = np.array([c.max_tension for c in hand.channels])
    params, motor_params = SmaParams(), MotorParams()
    events = _events(kinds)
    loop = OpenLoop(events, motor, strokes, zero, limits, 35e3, np.full(len(kinds), 1e-3),
                    motor_params, params)
    sma = np.flatnonzero(~motor)
    states = {int(i): initial_state(params) for i in sma}
    position, command, duty = np.full(len(kinds), 1e-3), np.zeros(len(kinds), int), \
        np.zeros(len(kinds))
    t, cursor, row, period = 0.0, 0, 0, 0.021
    peak = {int(i): params.ambient_temperature for i in sma}
    partial = set()  # modules seen part way through their transformation
    for tick in range(400):
        until = t + period if tick != 150 else t + 0.0137  # one tick off the grid
        while True:
            event = events[cursor] if cursor < len(events) else None
            t_next = until if event is None or event.t > until else max(event.t, t)
            if t_next - t > 0.0:
                dt = t_next - t
                position = np.where(command != 0, np.clip(
                    position + command * motor_params.speed * dt, 0.0, strokes), position)
                for i in states:
                    if duty[i] != 0.0 or states[i].temperature > params.ambient_temperature:
                        states[i] = sma_step(params, states[i], float(duty[i]), dt)
                        peak[i] = max(peak[i], states[i].temperature)
                t = t_next
            if event is None or event.t > until:
                break
            if event.action in MOTOR_ACTIONS:
                command[event.channel] = MOTOR_ACTIONS[event.action]
            else:
                duty[event.channel] = event.duty if event.action == "on" else 0.0
            cursor += 1
        row = loop.advance(row, until, period if tick != 150 else None)
        arrays = loop.arrays
        assert loop.times[row] == t
        assert np.array_equal(arrays["position"][row], position)
        for j, i in enumerate(sma):
            assert loop.sma_state(row, int(i)) == states[int(i)]
            assert arrays["peak"][row, j] == peak[int(i)]
            force = min(max_tension(params, states[int(i)]), limits[i])
            assert arrays["neg_force"][row, j] == -force
            assert arrays["threshold"][row, j] == zero[i] + force / 35e3
            assert arrays["target"][row, i] == zero[i] - max(stroke(params, states[int(i)]), 0.0)
        assert np.array_equal(arrays["target"][row, motor], zero[motor] - position[motor])
        partial |= {i for i, s in states.items() if 0.0 < s.martensite_fraction < 1.0}
    assert len(partial) >= 3  # the events took modules through their transformation
    assert loop.rows < 400 + 2 * 64  # the ticks ahead are kept, not made again


def test_the_gravity_test_on_threads_equals_it_serial(hand, pinch, monkeypatch):
    """The six directions on two lanes (``cyjplan.sim.lanes``) give the serial test's report."""
    calls = []
    threaded = gravity_module.run_directions

    def counted(*args, **kwargs):
        calls.append(args[7])
        return threaded(*args, **kwargs)

    monkeypatch.setattr(gravity_module, "run_directions", counted)
    monkeypatch.setattr(gravity_module, "test_threads", lambda: 2)
    two = validate(hand, "sphere_40mm", pinch, posture="schlesinger/three-finger-pinch")
    assert calls == [2] and len(two.directions) == 6
    monkeypatch.setattr(gravity_module, "test_threads", lambda: 1)
    one = validate(hand, "sphere_40mm", pinch, posture="schlesinger/three-finger-pinch")
    assert calls == [2]  # the serial loop
    a, b = two.as_dict(), one.as_dict()
    for key in ("wall_time", "real_time_factor"):
        a.pop(key), b.pop(key)
    assert a == b
