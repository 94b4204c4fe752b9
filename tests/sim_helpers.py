"""A simple-rule schedule for the simulation tests (independent of the schedule compiler).

Rule: each motor runs at full speed towards its tendon length of the next sample and stops;
a segment lasts as long as its slowest motor needs (or its nominal time); after the pre-shape
the hand dwells so that the SMA modules can heat; each SMA module with a contraction to reach
(its tendon shorter than its zero length) is switched fully on until the thermal model says it
is there, then held at the temperature it reached; the extensors stay off.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from cyjplan.actuators.motor import MotorParams
from cyjplan.actuators.sma import SmaParams, hold_duty, initial_state, sma_step, stroke
from cyjplan.motion import Phase

DWELL = 3.0  # [s] after the pre-shape
SMA_TICK = 0.005  # [s]
SQUEEZE_TAKE_UP = 1.2e-3  # [m] extra flexor travel in the squeeze (~40 N of tendon stretch)
SMALL = 3e-4  # [m] SMA contractions below this are not worth heating for


@dataclass(frozen=True)
class Timed:
    times: np.ndarray
    q: np.ndarray
    wrist: np.ndarray
    phases: tuple[str, ...]


def rule_schedule(hand, motion, drop_flexors: bool = False):
    """``(schedule JSON mapping, trajectory on its clock)`` for a MotionSamples."""
    actuation = hand.actuation
    motor = MotorParams()
    sma = SmaParams()
    q = np.asarray(motion.q)
    nominal = np.diff(np.asarray(motion.times), prepend=0.0)
    slack = np.array([actuation.slack(row) for row in q])  # (n, 32): x for motors, y for SMA
    kinds = [c.kind for c in hand.channels]
    names = [c.name for c in hand.channels]
    motors = [i for i, k in enumerate(kinds) if k == "motor"]
    wrist = np.asarray(motion.wrist)
    times, rows = [0.0], [0]
    events = []
    for i in range(1, len(q)):
        start = times[-1]
        if motion.phases[i - 1].phase is Phase.PRESHAPE and (
                motion.phases[i].phase is not Phase.PRESHAPE):
            start += DWELL
            times.append(start)
            rows.append(i - 1)
        delta = slack[i] - slack[i - 1]
        if motion.phases[i].phase is Phase.SQUEEZE:
            count = sum(p.phase is Phase.SQUEEZE for p in motion.phases)
            pulling = [j for j in motors if delta[j] > 0]
            delta[pulling] += SQUEEZE_TAKE_UP / count
        runs = np.abs(delta[motors]) / motor.speed
        duration = max(float(nominal[i]), float(runs.max(initial=0.0)), 1e-3)
        for j, run in zip(motors, runs, strict=True):
            if run > 1e-6:
                events.append((start, names[j], "fwd" if delta[j] > 0 else "rev", 0.0))
                events.append((start + run, names[j], "stop", 0.0))
        times.append(start + duration)
        rows.append(i)
    times = np.array(times)
    q, wrist, slack = q[rows], wrist[rows], slack[rows]
    phases = tuple(str(motion.phases[i]) for i in rows)
    # SMA: bang-bang on the thermal model along the timeline
    end = times[-1]
    ticks = np.arange(0.0, end + SMA_TICK, SMA_TICK)
    for j, record in enumerate(actuation.channels):
        if record.kind != "sma" or record.role == "extensor":
            continue
        wanted = np.interp(ticks, times, slack[:, j])
        if wanted.max() < SMALL:
            continue
        state, duty_now = initial_state(sma), 0.0
        for t, want in zip(ticks, wanted, strict=True):
            y = max(stroke(sma, state), 0.0)
            if y < want - 5e-5 and state.temperature < sma.austenite_start - 1.0:
                duty = 1.0
            elif y < want - 5e-5 and state.temperature < sma.max_safe_temperature - 10:
                duty = round(min(1.0, hold_duty(sma, state.temperature) + 0.05), 3)
            elif y > want + 3e-4 or want < 1e-4:
                duty = 0.0
            else:
                duty = round(hold_duty(sma, max(state.temperature, sma.martensite_start + 5)),
                             3)
            if duty != duty_now:
                if duty > 0:
                    events.append((float(t), names[j], "on", duty))
                else:
                    events.append((float(t), names[j], "off", 0.0))
                duty_now = duty
            state = sma_step(sma, state, duty, SMA_TICK)
    if drop_flexors:
        events = [e for e in events if kinds[names.index(e[1])] != "motor"]
    events.sort(key=lambda e: e[0])
    document = {
        "format": "cyjplan.schedule",
        "version": 1,
        "hand": "cyj_hand0",
        "channels": [{"name": c.name, "kind": c.kind, "pins": {}} for c in hand.channels],
        "events": [
            {"t": round(t, 3), "channel": c, "action": a, **({"duty": d} if a == "on" else {})}
            for t, c, a, d in events  # on the firmware's 1 ms tick, as the format requires
        ],
        "meta": {},
    }
    timed = Timed(times, q, wrist, phases)
    return document, timed
