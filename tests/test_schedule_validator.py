"""The validator rejects one deliberately unsafe schedule per rule, naming the rule."""

import copy

import numpy as np
import pytest

from cyjplan import Schedule, UnsafeSchedule, validate_schedule
from cyjplan.schedule import RULES, channel_records, check_schedule
from cyjplan.schedule.format import FORMAT


def document(events, **changes):
    duration = max([e["t"] for e in events] + [0.0]) + 0.5
    out = {"format": FORMAT, "version": 1, "hand": "cyj_hand0",
           "channels": channel_records(), "events": events, "meta": {"duration": duration}}
    out.update(changes)
    return out


def on(t, channel, duty=1.0):
    return {"t": t, "channel": channel, "action": "on", "duty": duty}


def act(t, channel, action):
    return {"t": t, "channel": channel, "action": action}


THUMB = ("thumb_flex_proximal", "thumb_flex_middle", "thumb_flex_distal",
         "index_flex_proximal", "index_flex_middle")

UNSAFE = {
    # the nut paid out beyond its released end
    "motor_stroke": [act(0.0, "index_flex_proximal", "rev"),
                     act(1.0, "index_flex_proximal", "stop")],
    # driven 19.8 mm: the MCP reaches 90 deg after 13.1 mm, then the motor pulls on the stop
    "motor_overload": [act(0.0, "index_flex_proximal", "fwd"),
                       act(17.0, "index_flex_proximal", "stop")],
    # full power for 2 s: 118 degC, fully austenite, 18 mm wanted of a 1.2 mm tendon window
    "sma_stroke": [on(0.0, "index_lat_radial"), act(2.0, "index_lat_radial", "off")],
    # full power longer than the 2.31 s that heats a cold wire to 130 degC
    "sma_on_time": [on(0.0, "index_lat_radial"), act(2.6, "index_lat_radial", "off")],
    # two bursts, each short enough, too close together
    "sma_temperature": [on(0.0, "thumb_add"), act(2.2, "thumb_add", "off"),
                        on(2.5, "thumb_add"), act(4.7, "thumb_add", "off")],
    # the extensor heated while its flexor holds the finger flexed
    "antagonists": [act(0.0, "index_flex_proximal", "fwd"),
                    act(6.0, "index_flex_proximal", "stop"),
                    on(6.0, "index_ext_proximal"), act(8.0, "index_ext_proximal", "off")],
    # the thumb flexed across the palm without abducting: it runs into the index finger
    "self_collision": [act(0.0, c, "fwd") for c in THUMB] + [act(12.0, c, "stop") for c in THUMB],
    "event_order": [act(1.0, "index_flex_proximal", "fwd"),
                    act(0.5, "index_flex_proximal", "stop")],
    "bad_action": [on(0.0, "index_flex_proximal", 0.5)],
    "unknown_channel": [act(0.0, "index_flex_extra", "fwd")],
}


@pytest.mark.parametrize("rule", sorted(UNSAFE))
def test_each_unsafe_schedule_is_rejected_with_its_rule(hand, rule):
    violations = validate_schedule(hand, document(UNSAFE[rule]))
    assert rule in {v.rule for v in violations}, violations
    assert all(v.rule in RULES for v in violations)
    times = [v.time for v in violations if v.time is not None]
    assert times == sorted(times)


def test_channel_and_hand_mismatches(hand):
    records = channel_records()
    records[3]["pins"] = {"fwd": 2, "rev": 3}
    assert "channel_mismatch" in {v.rule for v in validate_schedule(
        hand, document([], channels=records))}
    records = channel_records()[1:]
    assert "channel_mismatch" in {v.rule for v in validate_schedule(
        hand, document([], channels=records))}
    records = channel_records()
    records[0]["kind"] = "sma"
    assert "channel_mismatch" in {v.rule for v in validate_schedule(
        hand, document([], channels=records))}
    assert {v.rule for v in validate_schedule(hand, document([], hand="other_hand"))} == {
        "hand_mismatch"}


def test_bad_json_is_a_format_violation(hand, tmp_path):
    assert [v.rule for v in validate_schedule(hand, '{"format": "cyjplan.schedule"')] == [
        "format"]
    assert [v.rule for v in validate_schedule(hand, {"format": "x"})] == ["format"]
    (tmp_path / "bad.json").write_text("[]")
    assert [v.rule for v in validate_schedule(hand, tmp_path / "bad.json")] == ["format"]


def test_every_rule_has_a_test():
    covered = set(UNSAFE) | {"channel_mismatch", "hand_mismatch", "format", "time_grid"}
    assert covered == set(RULES)


def test_a_sub_millisecond_time_is_a_time_grid_violation(hand):
    from cyjplan.schedule import Event

    base = Schedule.from_dict(document([]))
    schedule = Schedule(base.channels, (Event(0.0015, "index_flex_proximal", "fwd"),
                                        Event(0.0025, "index_flex_proximal", "stop")))
    assert {v.rule for v in validate_schedule(hand, schedule)} == {"time_grid"}
    # a time 1e-12 s off its tick is that tick, exactly
    assert Schedule(base.channels, (Event(0.007 + 1e-12, "thumb_abd", "off"),)).events[0].t \
        == 0.007


def test_check_raises_with_the_violations(hand):
    schedule = Schedule.from_dict(document(UNSAFE["motor_stroke"]))
    with pytest.raises(UnsafeSchedule) as error:
        check_schedule(hand, schedule)
    assert error.value.violations[0].rule == "motor_stroke"
    assert "motor_stroke" in str(error.value)


def test_an_empty_schedule_is_safe(hand):
    assert validate_schedule(hand, document([])) == []


def test_exporters_refuse_unsafe_schedules(hand, tmp_path):
    from cyjplan.schedule.export import export_schedule, write_csv

    schedule = Schedule.from_dict(document(UNSAFE["sma_on_time"]))
    with pytest.raises(UnsafeSchedule):
        write_csv(schedule, tmp_path / "x.csv", hand)
    with pytest.raises(UnsafeSchedule):
        export_schedule(hand, schedule, tmp_path / "x.json")
    assert not (tmp_path / "x.csv").exists() and not (tmp_path / "x.json").exists()


def test_structure_rules_skip_the_physics(hand):
    events = copy.deepcopy(UNSAFE["motor_stroke"]) + [act(1.0, "nope", "fwd")]
    rules = {v.rule for v in validate_schedule(hand, document(events))}
    assert rules == {"unknown_channel"}


def test_tension_estimate_is_the_statics_of_the_springs(hand):
    """A finger flexed by its proximal flexor: the flexor's tension balances the springs."""
    from cyjplan.schedule import reconstruct

    schedule = Schedule.from_dict(document([act(0.0, "index_flex_proximal", "fwd"),
                                            act(5.0, "index_flex_proximal", "stop")]))
    path = reconstruct(hand, schedule)
    c = hand.tendons.channel_names.index("index_flex_proximal")
    q = path.final
    R = hand.moment_arms(q)
    from cyjplan.tendons import spring_torque

    tau = spring_torque(hand, q)
    j = hand.q_names.index("index_mcp")
    # -R^T f + tau = 0 on the MCP: the proximal flexor alone (the others are slack)
    assert -R[c, j] * path.tensions[-1, c] == pytest.approx(-tau[j], rel=1e-3, abs=1e-6)
    assert np.degrees(q[j]) > 20.0
