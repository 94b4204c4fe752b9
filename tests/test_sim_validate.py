"""The whole validation run and its honesty checks (plans one grasp; a few seconds per run).

The honesty checks play a schedule built by the simple rule of ``sim_helpers`` (a JSON
schedule of the issue-6 format, independent of the compiler's evolution); the compiler's own
schedule of the same motion is played by :func:`test_compiled_schedule_is_played`.
"""

import json

import pytest
from sim_helpers import rule_schedule

import cyjplan
from cyjplan.motion import plan_motion
from cyjplan.objects import load
from cyjplan.schedule import compile_schedule
from cyjplan.sim import DIRECTIONS, validate

POSTURE = "cutkosky/2-small-diameter"
pytestmark = pytest.mark.slow  # MuJoCo validation runs


@pytest.fixture(scope="module")
def hand():
    return cyjplan.load_hand()


@pytest.fixture(scope="module")
def planned(hand):
    template = cyjplan.taxonomy.posture(POSTURE)
    obj = load(template.object)
    grasp = cyjplan.plan_grasp(hand, obj, template)
    motion = plan_motion(hand, obj, grasp)
    schedule, timed = rule_schedule(hand, motion)
    return template, obj, grasp, schedule, timed, motion


@pytest.fixture(scope="module")
def picture(tmp_path_factory):
    return tmp_path_factory.mktemp("sim") / "grasp.png"


@pytest.fixture(scope="module")
def nominal(hand, planned, picture):
    template, obj, _, schedule, timed, _ = planned
    return validate(hand, obj, schedule, timed, posture=template, seed=1, render=picture)


def test_the_planned_grasp_holds_in_all_six_directions(nominal):
    assert nominal.success, nominal.summary()
    assert nominal.lifted and nominal.lift_height > 0.09
    assert len(nominal.directions) == len(DIRECTIONS)
    assert all(d.passed and d.required for d in nominal.directions)
    assert nominal.max_penetration < 2e-3
    assert all(nominal.tension_max[n] <= nominal.tension_limits[n] + 1e-6
               for n in nominal.tension_max)
    assert nominal.simulated_time > 6 * 1.0 + 1.0  # six directions of 1 s and the hold
    assert nominal.real_time_factor > 0
    json.dumps(nominal.as_dict())  # the report is JSON-ready


def test_without_flexor_events_the_hand_never_closes_and_fails(hand, planned):
    template, obj, _, schedule, timed, _ = planned
    motors = {c.name for c in hand.channels if c.kind == "motor"}
    document = dict(schedule)
    document["events"] = [e for e in schedule["events"] if e["channel"] not in motors]
    report = validate(hand, obj, document, timed, posture=template, seed=1)
    assert not report.success
    assert not report.lifted
    assert report.failure.startswith("not lifted")
    assert max(report.tension_max[n] for n in motors) < 5.0  # passive contact only


def test_ten_times_the_holdable_mass_slips(hand, planned):
    template, obj, grasp, schedule, timed, _ = planned
    heavy = 10 * grasp.max_object_mass
    report = validate(hand, obj, schedule, timed, posture=template, seed=1, object_mass=heavy)
    assert not report.success
    slipped = [d for d in report.directions if not d.passed]
    assert not report.lifted or slipped


def test_same_seed_same_result(hand, planned, nominal):
    template, obj, _, schedule, timed, _ = planned
    again = validate(hand, obj, schedule, timed, posture=template, seed=1)
    assert again.outcome() == nominal.outcome()


def test_picture_of_the_lifted_grasp(nominal, picture):
    from PIL import Image

    image = Image.open(picture)
    assert image.size[0] == 3 * image.size[1]
    assert image.getextrema()[0][1] > image.getextrema()[0][0]  # not blank


def test_compiled_schedule_is_played(hand, planned):
    """The compiler's schedule carries its wrist path (meta.plan): no trajectory needed."""
    template, obj, _, _, _, motion = planned
    schedule = compile_schedule(hand, motion)
    report = validate(hand, obj, schedule, posture=template,
                      settings=cyjplan.sim.SimSettings(hold_time=0.2))
    assert report.simulated_time >= schedule.duration
    assert len(report.joint_errors) == len(hand.joint_names)


def test_the_hook_carries_the_mug_by_its_handle(hand, plans):
    """A non-prehensile grasp: lifted where the hand holds it, held against world -z only."""
    template = cyjplan.taxonomy.posture("schlesinger/hook")
    grasp, motion = plans.grasp_motion(template.object, template.id)
    schedule = compile_schedule(hand, motion)
    report = validate(hand, template.object, schedule, posture=template)
    assert report.success, report.summary()
    assert report.lift_height >= cyjplan.sim.SimSettings().min_lift
    down = [d for d in report.directions if d.required]
    assert [d.direction for d in down] == [(0.0, 0.0, -1.0)] and down[0].passed
    # without its flexor events the hook never closes, and the mug stays on the table
    document = schedule.to_dict()
    flexors = {c.name for c in hand.channels if c.kind == "motor"}
    document["events"] = [e for e in document["events"] if e["channel"] not in flexors]
    report = validate(hand, template.object, cyjplan.Schedule.from_dict(document),
                      posture=template)
    assert not report.success and not report.lifted


def test_cli_has_the_validate_command():
    from typer.testing import CliRunner

    from cyjplan.cli import app

    result = CliRunner().invoke(app, ["validate", "--help"])
    assert result.exit_code == 0
    for option in ("--render", "--video", "--seed", "--json"):
        assert option in result.output
