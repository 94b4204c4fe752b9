"""A held grasp counts on its SMAs only for the force their latched contraction gives."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest

from cyjplan.actuators.sma import SmaParams, initial_state, max_tension, sma_step, stroke
from cyjplan.actuators.sma_hold import (
    STOP_TAKE_UP,
    held_tension,
    hold_temperature,
    latched_force,
)
from cyjplan.grasp.holding import ContactSet, Statics, direction_masses
from cyjplan.grasp.object_parts import collided_normal_error
from cyjplan.grasp.planner import plan_grasp
from cyjplan.hand import load_hand
from cyjplan.objects import load
from cyjplan.tendons.held import held_tension_limits, unturned

SMA = SmaParams()
STIFFNESS = 3.5e4  # [N/m] the hand's tendons


@pytest.fixture(scope="module")
def hand():
    return load_hand()


def _wire_force(fraction: float) -> float:
    """The closed form: n sigma_r pi D^2 / 4 (1 - xi) / a [N]."""
    return (SMA.wire_count * SMA.recovery_stress * math.pi * SMA.wire_diameter**2 / 4.0
            * (1.0 - fraction) / SMA.amplification)


@pytest.mark.parametrize("heating", [1.0, 1.2, 1.4, 1.6, 2.5])
def test_a_wire_heated_then_held_gives_the_force_of_its_latched_contraction(heating):
    # heated at full duty for `heating` s, then at the hold temperature for 60 s
    state = sma_step(SMA, initial_state(SMA), 1.0, heating)
    for _ in range(60):
        state = sma_step(SMA, state, 0.16, 1.0)
    assert state.temperature > SMA.martensite_start  # the phase stays latched
    y, fraction = stroke(SMA, state), state.martensite_fraction
    assert max_tension(SMA, state) == pytest.approx(_wire_force(fraction), rel=1e-12)
    force = latched_force(SMA, y, state.temperature)
    assert force == pytest.approx(_wire_force(fraction), rel=1e-9, abs=1e-9)
    assert force < SMA.max_force or fraction == 0.0


def test_the_latched_force_is_the_inverse_of_the_stroke_at_the_hold_temperature():
    hold = hold_temperature(SMA)
    assert hold == SMA.martensite_start + 5.0
    for fraction in np.linspace(0.0, 1.0, 11):
        y = stroke(SMA, type(initial_state(SMA))(hold, float(fraction)))
        assert latched_force(SMA, y) == pytest.approx(_wire_force(fraction), abs=1e-9)
    assert latched_force(SMA, -1e-3) == 0.0
    assert latched_force(SMA, SMA.stroke + 1e-3) == SMA.max_force
    # 1 mm of contraction: 1/18 of the transformation plus what the hot wire's expansion
    # (alpha_M dT of strain, 52 K above ambient) takes back
    rise = hold - SMA.ambient_temperature
    strain = 1e-3 / (SMA.amplification * SMA.wire_length) + SMA.expansion_martensite * rise
    fraction = strain / (SMA.recoverable_strain
                         - (SMA.expansion_austenite - SMA.expansion_martensite) * rise)
    assert latched_force(SMA, 1e-3) == pytest.approx(SMA.max_force * fraction, rel=1e-12)
    assert SMA.max_force / 18.0 < latched_force(SMA, 1e-3) < SMA.max_force / 18.0 + 1.0


@pytest.mark.parametrize("take_up", [-2e-3, 0.0, 2e-6, 0.5e-3, 1.3e-3, 4e-3, 12e-3, 17.9e-3])
def test_the_held_tension_is_the_fixed_point_of_wire_and_tendon(take_up):
    t = held_tension(SMA, take_up, STIFFNESS)
    if take_up <= STOP_TAKE_UP:  # the module rests on its end stop, which holds any load
        assert t == math.inf
        return
    assert 0.0 <= t <= SMA.max_force
    # the wire contracted by take-up + t/k carries t and holds exactly what it carries
    if 0.0 < t < SMA.max_force:
        assert latched_force(SMA, take_up + t / STIFFNESS) == pytest.approx(t, rel=1e-9)
    # more tension would need more than the wire holds at its (longer) contraction
    more = t + 0.5
    assert latched_force(SMA, take_up + more / STIFFNESS) < more or t == SMA.max_force
    assert t >= latched_force(SMA, take_up) - 1e-12  # the stretch only adds


def test_held_limits_keep_the_motors_and_bound_the_smas_by_the_posture(hand):
    act = hand.actuation
    q = hand.q_from_joints({"index_mcp_abd": math.radians(8.0), "thumb_cmc_abd": 0.3,
                            "thumb_cmc_rot": 0.6, "index_mcp": 0.8})
    limits = held_tension_limits(act, q)
    channels = hand.channels
    take_up = act.slack(q)
    for i, channel in enumerate(channels):
        if channel.kind == "motor":
            assert limits[i] == channel.max_tension
        elif act.channels[i].role == "extensor" and take_up[i] > STOP_TAKE_UP:
            assert limits[i] == 0.0  # cold in the hold, its tendon slack
        else:
            wire = held_tension(SMA, float(take_up[i]), act.tendon_stiffness)
            assert limits[i] == pytest.approx(min(channel.max_tension, wire))
    extensor = [c.name for c in channels].index("index_ext_proximal")
    assert take_up[extensor] > 1e-3 and limits[extensor] == 0.0  # the flexed index's
    radial = [c.name for c in channels].index("index_lat_radial")
    assert take_up[radial] > 0.0  # the abducted index takes up its radial wire: a few N
    assert 0.0 < limits[radial] < 0.5 * channels[radial].max_tension
    # at the open hand the lateral wires are 0.057 mm past their zero: on their end stops,
    # they hold up to the channel's limit
    neutral = held_tension_limits(act, hand.neutral())
    assert act.slack(hand.neutral())[radial] < 0.0
    assert neutral[radial] == channels[radial].max_tension


def test_an_extensor_holds_only_where_its_tendon_rests_on_the_stop(hand):
    # an extensor's zero is its longest length: the fully flexed finger stretches it onto
    # the module's stop (which holds up to the channel's limit); any less flexion leaves it
    # slack, and the hold keeps it cold
    act, names = hand.actuation, [c.name for c in hand.channels]
    e = names.index("index_ext_proximal")
    index = [j for j, n in enumerate(hand.q_names) if n.startswith("index_") and "abd" not in n]
    for bound, expected in ((hand.upper, hand.channels[e].max_tension), (hand.lower, 0.0)):
        q = hand.neutral().copy()
        q[index] = bound[index]
        assert held_tension_limits(act, q)[e] == expected
    assert act.slack(q)[e] > 1e-3  # extended: 6.6 mm of slack


def test_the_holding_programs_count_on_no_more_than_the_held_wires(hand):
    grasp = plan_grasp(hand, "sphere_40mm", "cutkosky/13-precision-sphere")
    obj = load("sphere_40mm")
    limits = held_tension_limits(hand.actuation, grasp.q)
    sma = np.array([c.kind == "sma" for c in hand.channels])
    heated = sma & (hand.actuation.slack(grasp.q) > STOP_TAKE_UP)
    assert heated.any()
    assert np.all(limits[heated] < SMA.max_force)  # no wire here is contracted through
    assert np.all(limits[sma & ~heated] == SMA.max_force)  # the rest sit on their stops
    feasible = np.array(grasp.allocation.feasible)
    assert feasible.any()
    assert np.all(grasp.allocation.tensions[feasible] <= limits + 1e-6)
    pose = pin.SE3(np.linalg.inv(np.asarray(grasp.wrist)))
    contacts = ContactSet(np.array([c.position for c in grasp.contacts]),
                          np.array([c.normal for c in grasp.contacts]),
                          tuple(c.link for c in grasp.contacts))
    scale = obj.characteristic_length
    statics = Statics(hand, grasp.q, pose, contacts, obj.friction, scale,
                      collided_normal_error(obj))
    np.testing.assert_array_equal(statics.t_max, limits)
    held = direction_masses(hand, grasp.q, pose, contacts, obj.friction, scale,
                            statics=statics)
    # the SMA bounds of a wire heated through, as before: never less mass
    statics.t_max = np.array([c.max_tension for c in hand.channels])
    heated = direction_masses(hand, grasp.q, pose, contacts, obj.friction, scale,
                              statics=statics)
    assert np.all(np.asarray(heated) >= np.asarray(held) - 1e-6)


def test_a_too_weak_grasp_names_its_binding_joints_and_what_sets_each_channels_limit(hand):
    from cyjplan.exceptions import GraspNotFound
    from cyjplan.grasp.evaluation import lift_directions
    from cyjplan.grasp.holding import weakest_direction
    from cyjplan.objects.real_set import load_real
    from cyjplan.taxonomy import posture

    # the ring's power disk is refused (its thumb's ab/ad, an SMA latched at its take-up, and
    # the little finger's, held by a spring only the way the load pushes, limit it); the
    # bunny's spherical grasp, once refused here, holds from the side (grasp.side_starts),
    # block_toy_cube's 7-thumb-3-finger since a joint within STOP_REACH of its stop counts
    obj, template = load_real("ring"), posture("cutkosky/10-power-disk")
    with pytest.raises(GraspNotFound) as caught:
        plan_grasp(hand, obj, template, seed=0, seeds=2)
    grasp = caught.value.best
    assert grasp is not None and not grasp.feasible
    pose = pin.SE3(np.linalg.inv(np.asarray(grasp.wrist)))
    contacts = ContactSet(np.array([c.position for c in grasp.contacts]),
                          np.array([c.normal for c in grasp.contacts]),
                          tuple(c.link for c in grasp.contacts))
    statics = Statics(hand, grasp.q, pose, contacts, obj.friction, obj.characteristic_length,
                      collided_normal_error(obj))
    directions = lift_directions(template, pose)
    masses = direction_masses(hand, grasp.q, pose, contacts, obj.friction,
                              obj.characteristic_length, directions, statics)
    assert min(masses) < obj.mass
    words = weakest_direction(hand, statics, directions, masses)
    assert "limited at " in words, words
    joints = words.split("limited at ")[1].split("; ")[0]
    named = [part.split(" (a torque toward ")[0] for part in joints.split("), ")]
    assert named and all(name in hand.q_names for name in named), words
    # a channel is named with its limit, and an SMA's with what sets it: 0 N only where it is
    # a cold extensor, else the latched take-up that gives its (positive) limit
    if "tension limits binding: " in words:
        limits = dict(zip([c.name for c in hand.channels], statics.t_max, strict=True))
        roles = {c.name: c.role for c in hand.actuation.channels}
        for part in words.split("tension limits binding: ")[1].split("), "):
            name, detail = part.split(" (")
            assert float(detail.split(" N")[0]) == pytest.approx(limits[name], abs=0.05)
            if "cold extensor" in detail:
                assert roles[name] == "extensor" and limits[name] == 0.0, words
            elif "SMA latched" in detail:
                assert limits[name] > 0.0, words
    assert grasp.allocation.weakest == words  # the message the search gave


def test_unturned_says_which_way_no_tension_turns_a_joint(hand):
    """An ulnar-spread little finger: only its SMA pulls it further ulnar (toward smaller
    angles), nothing back (its spring does); the thumb's CMC flexion toward smaller angles
    only by its extensors, cold (0 N) in a flexed hold; toward larger by the flexors."""
    q = hand.q_from_joints({"little_mcp_abd": math.radians(-13.0), "little_mcp": 0.4,
                            "thumb_cmc_flex": 0.9, "thumb_cmc_abd": 0.9})
    limits = held_tension_limits(hand.actuation, q)
    j_little, j_flex = hand.q_names.index("little_mcp_abd"), hand.q_names.index("thumb_cmc_flex")
    assert unturned(hand.actuation, q, j_little, 1.0, limits).startswith("no tendon turns it")
    assert unturned(hand.actuation, q, j_little, -1.0, limits) == ""
    cold = unturned(hand.actuation, q, j_flex, -1.0, limits)
    assert "thumb_ext_proximal" in cold and "0 N" in cold
    assert unturned(hand.actuation, q, j_flex, 1.0, limits) == ""
