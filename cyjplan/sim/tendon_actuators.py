r"""The actuators of a validation scene: one per channel, on the channel's spatial tendon.

Each actuator is named as its channel; tendons only pull, so every force range is
:math:`[-T_{max}, 0]`, MuJoCo's sign for a tension pulling the tendon shorter:

- a *motor* channel is a ``general`` actuator with ``dyntype="integrator"``: its activation
  :math:`s` is the length setpoint of the tendon at the lead-screw nut, integrating the
  control :math:`\dot s = u` with :math:`u \in \{-v, 0, +v\}` (forward shortens the tendon,
  :math:`v` = 1.17 mm/s), clamped to the 20 mm stroke; the affine servo
  :math:`f = k_m (s - L) - b \dot L` clipped to :math:`[-T_{max}, 0]` is the stiffness of the
  tendon and the nut (a stopped motor is self-locking: :math:`u = 0` holds :math:`s`);
- an *SMA* channel is a ``general`` actuator without dynamics whose control is the natural
  length :math:`\ell` of the module's tendon, set every control step from the thermal model
  (:mod:`cyjplan.actuators.sma`, :mod:`cyjplan.sim.actuation`): the same affine law, with
  :math:`T_{max} = F_{max} (1 - \xi)` written into the model's force range each step, so a
  cold module (martensite, :math:`\xi = 1`) pulls with nothing: slack.

Tendon lengths in MuJoCo equal ``hand.tendon_lengths(q)`` (the tendon model's tests), so the
setpoints are computed with the tendon model.

**Zero lengths and tendon stiffness** are the schedule compiler's
(:class:`cyjplan.tendons.actuation.Actuation`, one source): a motor's setpoint starts at the
tendon's length at the open hand (the nut fully paid out, motor position 0); an SMA module's
tendon may be at most :math:`\ell_0 - \max(y, 0)` long, :math:`y` the thermal model's stroke
(contraction positive) and :math:`\ell_0` its zero length (the longest length over the joint
ranges for an extensor or a pair, so that a cold module never holds its antagonist back; for a
module working against a return spring, the open hand's length less the spring's stretch, so
that the cold module's end stop holds the open hand). Every actuated tendon stretches as
``hand.actuation.tendon_stiffness`` (35 kN/m).

Units: [m], [s], [N].
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..actuators.motor import MotorParams
from ..hand import Hand
from ..tendons.actuation import Actuation
from .settings import SimSettings


def add_tendon_actuators(spec: Any, hand: Hand, settings: SimSettings) -> np.ndarray:
    """Add one actuator per channel (``hand.channels`` order); returns the zero lengths [m].

    Args:
        spec: The ``mujoco.MjSpec`` of the scene (the hand's tendons in it).
        hand: The hand.
        settings: Tendon stiffness [N/m] and damping [N s/m].

    Returns:
        Per channel, the tendon length at actuator position 0 [m] (the compiler's).
    """
    import mujoco

    motor_params = MotorParams()
    zero = np.array(Actuation(hand, tendon_stiffness=settings.tendon_stiffness).zero_length)
    k, kv = settings.tendon_stiffness, settings.tendon_damping
    for index, channel in enumerate(hand.channels):
        actuator = spec.add_actuator(name=channel.name, target=channel.name)
        actuator.trntype = mujoco.mjtTrn.mjTRN_TENDON
        actuator.gaintype = mujoco.mjtGain.mjGAIN_FIXED
        actuator.biastype = mujoco.mjtBias.mjBIAS_AFFINE
        actuator.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
        actuator.forcerange = [-channel.max_tension, 0.0]
        if channel.kind == "motor":
            actuator.dyntype = mujoco.mjtDyn.mjDYN_INTEGRATOR
            actuator.actlimited = mujoco.mjtLimited.mjLIMITED_TRUE
            actuator.actrange = [zero[index] - channel.stroke, zero[index]]
            actuator.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
            actuator.ctrlrange = [-motor_params.speed, motor_params.speed]
        else:
            actuator.dyntype = mujoco.mjtDyn.mjDYN_INTEGRATOR
            actuator.ctrllimited = mujoco.mjtLimited.mjLIMITED_FALSE
            # the actuation writes -F_max (1 - xi) into the lower bound every control step
        gain = np.zeros(10)
        gain[0] = k
        bias = np.zeros(10)
        bias[1], bias[2] = -k, -kv
        actuator.gainprm = gain
        actuator.biasprm = bias
    return zero
