"""The grasp motion: phases in order, limits, collision-free away from the intended contacts."""

import numpy as np
import pinocchio as pin
import pytest

from cyjplan.exceptions import NoSolutionFound
from cyjplan.grasp.contact_geometry import HandObjectDistances
from cyjplan.grasp.object_parts import convex_parts
from cyjplan.motion import plan_motion
from cyjplan.motion.grasp_motion import closing_orders, grasp_digits
from cyjplan.objects import load

PHASES = ("open", "preshape", "approach", "close", "squeeze", "lift")


@pytest.mark.parametrize(
    "posture",
    ["schlesinger/cylindrical", "schlesinger/spherical", "cutkosky/9-thumb-index-finger",
     "cutkosky/15-hook-platform", "schlesinger/hook"],
)
def test_motion_of_a_grasp(hand, posture, plans):
    from cyjplan.taxonomy import posture as get

    template = get(posture)
    obj = load(template.object)
    grasp, motion = plans.grasp_motion(template.object, template.id)
    # Phases appear in order, each at least once.
    kinds = [label.phase.value for label in motion.phases]
    order = [PHASES.index(k) for k in kinds]
    assert order == sorted(order) and set(kinds) == set(PHASES)
    assert np.all(np.diff(motion.times) > 0)
    # Starts open, reaches the grasp before the squeeze, lifts 10 cm.
    assert np.allclose(motion.q[0], hand.neutral())
    last_close = max(i for i, k in enumerate(kinds) if k == "close")
    # A wrap closes every digit at once (one closing phase; the thumb does not touch a finger)
    closings = {label for label in motion.phases if label.phase.value == "close"}
    if template.kind == "power":
        assert [set(label.digits) for label in closings] == [set(template.close_order)]
    # the grasping digits reach the grasp; a digit taking no part stays as the way in left it
    grasping = grasp_digits(hand, template, grasp.contact_links)
    first_close = kinds.index("close")
    assert np.allclose(motion.q[last_close][grasping], np.array(grasp.q)[grasping])
    assert np.allclose(motion.q[first_close - 1:last_close + 1][:, ~grasping],
                       motion.q[first_close - 1][~grasping])
    lift = motion.wrist[-1][:3, 3] - motion.wrist[last_close][:3, 3]
    assert lift == pytest.approx([0.0, 0.0, 0.10], abs=1e-9)
    # Limits (the coupling is built into q) and sampling fine enough to check collisions.
    for q in motion.q:
        assert hand.within_limits(q)
    assert np.max(np.abs(np.diff(motion.q, axis=0))) <= np.radians(1.0) + 1e-9
    steps = np.linalg.norm(np.diff(motion.wrist[:, :3, 3], axis=0), axis=1)
    assert steps.max() <= 0.002 + 1e-9
    # Collision-free before contact: no link within the object until the hand closes.
    distances = HandObjectDistances(hand, convex_parts(obj))
    touching = set(grasp.contact_links)
    for q, wrist, kind in zip(motion.q, motion.wrist, kinds, strict=True):
        if kind in ("squeeze", "lift"):
            continue
        for link in distances.links(q, pin.SE3(wrist).inverse()):
            floor = -1e-3 if link.name in touching else -1e-4
            assert link.distance >= floor, (kind, link.name, link.distance)
        assert hand.min_self_distance(q)[0] > -1e-4


def test_motion_refuses_a_grasp_it_cannot_reach(hand, plans):
    obj = load("cylinder_medium")
    grasp = plans.grasp("cylinder_medium", "cutkosky/3-medium-wrap")
    # The same grasp with the object moved into the palm: no collision-free approach.
    sunk = pin.SE3(np.array(grasp.wrist)) * pin.SE3(np.eye(3), np.array([0.0, 0.0, 0.03]))
    from dataclasses import replace

    with pytest.raises(NoSolutionFound):
        plan_motion(hand, obj, replace(grasp, wrist=sunk.homogeneous))


def test_the_hook_comes_in_open_and_curls_round_the_bar(hand, plans):
    obj = load("mug")
    grasp, motion = plans.grasp_motion("mug", "schlesinger/hook")
    kinds = [label.phase.value for label in motion.phases]
    entry = max(i for i, k in enumerate(kinds) if k == "approach")
    pip = [hand.q_names.index(f"{d}_pip") for d in ("index", "middle")]
    # it arrives with the hook opened, and the wrist moves on while the fingers curl
    assert np.all(motion.q[entry, pip] < np.array(grasp.q)[pip] - np.radians(20.0))
    closing = [i for i, k in enumerate(kinds) if k == "close"]
    travel = motion.wrist[closing[-1]][:3, 3] - motion.wrist[entry][:3, 3]
    assert np.linalg.norm(travel) > 0.003
    # the closed hook could not have come in where the open one does
    distances = HandObjectDistances(hand, convex_parts(obj))
    at_entry = pin.SE3(motion.wrist[entry]).inverse()
    assert min(link.distance for link in distances.links(np.array(grasp.q), at_entry)) < -1e-3


class _Walls:
    """A checker under which the hand is clear while its wrist stays within ``room`` [m] of
    the plane x = 0 (a slot it can only leave along y or z)."""

    def __init__(self, room: float):
        self.room = room

    def margin(self, q, wrist, above=-np.inf):  # always exact
        return self.room - abs(float(wrist.translation[0]))


def test_hook_entry_refuses_a_hook_that_cannot_open(hand):
    from cyjplan.motion.hook_entry import hook_entry, leaves

    q = hand.neutral()
    walls = _Walls(-1e-3)  # already inside
    with pytest.raises(NoSolutionFound, match="cannot open past 100 %"):
        hook_entry(walls, q, pin.SE3.Identity(), np.ones(hand.nq, bool), [np.eye(3)[0]], 0.05)
    # a slide of 5 cm along x leaves a 2 cm room, along y it does not
    room = _Walls(0.02)
    assert not leaves(room, q, pin.SE3.Identity(), np.eye(3)[0], 0.05)
    assert leaves(room, q, pin.SE3.Identity(), np.eye(3)[1], 0.05)
    with pytest.raises(NoSolutionFound, match="no straight way out"):
        hook_entry(room, q, pin.SE3.Identity(), np.ones(hand.nq, bool), [np.eye(3)[0]], 0.05)


def test_wires_take_their_grasp_angles_before_the_approach(hand, plans):
    """SMA-only coordinates stay at the grasp's values from the approach on: a wire that had
    to cool for its spring to turn a joint back while the digit closes would lag its flexors."""
    from cyjplan.tendons.reach import sma_coordinates

    grasp, motion = plans.grasp_motion("cylinder_medium", "cutkosky/3-medium-wrap")
    kinds = [label.phase.value for label in motion.phases]
    sma = sma_coordinates(hand)
    start = kinds.index("approach")
    end = max(i for i, k in enumerate(kinds) if k == "close")
    assert np.allclose(motion.q[start : end + 1][:, sma], np.array(grasp.q)[sma], atol=1e-9)


def test_closing_orders_try_every_digit_at_once_first():
    order = ("index", "middle", "ring", "little", "thumb")
    assert closing_orders(order) == [
        (order,), (("index", "middle", "ring", "little"), "thumb"), order, order[::-1]]
    # no thumb: nothing to put last
    assert closing_orders(("index", "middle")) == [(("index", "middle"),), ("index", "middle"),
                                                   ("middle", "index")]


@pytest.mark.parametrize("posture", ["schlesinger/cylindrical", "schlesinger/two-finger-pinch"])
def test_the_squeeze_presses_each_digit_within_its_shares_and_below_the_overload(hand, posture,
                                                                                 plans):
    """Against rigid contacts the squeeze only flexes, each joint at most MAX_SQUEEZE past the
    grasp; every grasping digit's most stretched flexor takes up at least the smallest of its
    shares (1.5 x the allocation's largest tension + 5 N, within SQUEEZE_TENSION) unless a
    joint ran out of squeeze travel, and no flexor reaches the motor overload tension."""
    from cyjplan.motion.grasp_motion import MAX_SQUEEZE, SQUEEZE_TENSION, squeeze
    from cyjplan.taxonomy import posture as get

    template = get(posture)
    grasp, _ = plans.grasp_motion(template.object, template.id)
    q = np.array(grasp.q)
    squeezed = squeeze(hand, grasp, template.digits)
    assert np.all(squeezed >= q - 1e-12) and np.all(squeezed - q <= MAX_SQUEEZE + 1e-12)
    held = np.nan_to_num(np.nanmax(np.array(grasp.allocation.tensions), axis=0), nan=0.0)
    shares = np.clip(1.5 * held + 5.0, *SQUEEZE_TENSION)
    tension = -hand.moment_arms(q) @ (squeezed - q) * hand.actuation.tendon_stiffness
    reached = []
    for digit in template.digits:
        rows = [i for i, c in enumerate(hand.channels)
                if c.kind == "motor" and c.name.startswith(f"{digit}_")]
        assert np.all(tension[rows] < hand.actuation.motor.overload_tension), digit
        turned = np.abs(squeezed - q)[[j for j, n in enumerate(hand.q_names)
                                       if n.startswith(f"{digit}_")]]
        if turned.max() < MAX_SQUEEZE - 1e-9:
            assert tension[rows].max() >= shares[rows].min() * (1 - 1e-6), digit
            reached.append(digit)
    assert reached  # the take-up was checked on some digit, not only the travel cap
