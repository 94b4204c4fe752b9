"""``cyjplan.hardware.send`` and ``cyjplan send``: validation first, dry run, refusals."""

import json

import pytest
from typer.testing import CliRunner

from cyjplan.cli import app
from cyjplan.exceptions import InvalidInput, UnsafeSchedule
from cyjplan.hardware import Outcome, send
from cyjplan.hardware.sender import dry_run_summary, prepare
from cyjplan.schedule import Schedule
from cyjplan.schedule.pins import channel_records

runner = CliRunner()


def document(events, meta=None):
    return {"format": "cyjplan.schedule", "version": 1, "hand": "cyj_hand0",
            "channels": channel_records(), "events": events, "meta": meta or {}}


SMALL = document([
    {"t": 0.0, "channel": "index_flex_middle", "action": "fwd"},
    {"t": 1.5, "channel": "index_flex_middle", "action": "stop"},
])


class UntouchablePort:
    """Fails the test if anything is sent."""

    def read(self, size=1):
        raise AssertionError("the port was read")

    def write(self, data):
        raise AssertionError("the port was written")

    def close(self):
        pass


TOO_FAR = document([{"t": 0.0, "channel": "index_flex_middle", "action": "fwd"},
                    {"t": 25.0, "channel": "index_flex_middle", "action": "stop"}])


def test_dry_run_encodes_and_sends_nothing(hand):
    result = send(SMALL, UntouchablePort(), hand=hand, dry_run=True)
    assert result.dry_run and result.outcome is Outcome.NONE
    assert (result.n_events, result.n_bytes, result.duration) == (2, 5, 1.5)


def test_an_unsafe_schedule_is_refused_before_the_port_is_touched(hand):
    """29 mm of travel on a 20 mm stroke: the validator's motor_stroke rule."""
    with pytest.raises(UnsafeSchedule, match="motor_stroke"):
        send(TOO_FAR, UntouchablePort(), hand=hand)
    with pytest.raises(UnsafeSchedule):
        send(TOO_FAR, UntouchablePort(), hand=hand, dry_run=True)


def test_schedules_from_files_mappings_and_schedule_objects_agree(hand, tmp_path):
    path = tmp_path / "s.json"
    path.write_text(json.dumps(SMALL))
    streams = {prepare(source, hand).stream.data
               for source in (SMALL, path, str(path), Schedule.from_dict(SMALL))}
    assert streams == {bytes.fromhex("00 24 dc 0b 04")}


def test_a_schedule_for_another_pin_map_is_refused(hand):
    """Swapped direction pins: the validator and the sender both refuse it."""
    moved = json.loads(json.dumps(SMALL))
    moved["channels"][4]["pins"] = {"fwd": 31, "rev": 30}
    with pytest.raises(UnsafeSchedule, match="channel_mismatch"):
        prepare(moved, hand)
    with pytest.raises(InvalidInput, match="index_flex_middle"):
        prepare(moved, check=False)


def test_a_pwm_period_the_firmware_cannot_run_is_refused():
    with pytest.raises(InvalidInput, match="sma_pwm_period"):
        prepare(document(SMALL["events"], {"sma_pwm_period": 0.5}), check=False)


def test_start_positions_come_from_the_initial_section():
    version_2 = {**document(SMALL["events"]), "version": 2,
                 "initial": {"motor_position": {"index_flex_middle": 0.004}},
                 "sma_pwm_period": 0.2}
    prepared = prepare(version_2, check=False)
    assert prepared.start_positions[4] == 0.004 and sum(prepared.start_positions) == 0.004
    assert prepared.pwm_period == 0.2
    assert dry_run_summary(prepared)["events_per_channel"] == {"index_flex_middle": 2}
    # meta is free-form: the sender takes nothing from it
    ignored = {**document(SMALL["events"]), "version": 2, "meta": {"initial": {
        "motor_position": {"index_flex_middle": 0.004}}, "sma_pwm_period": 0.5}}
    prepared = prepare(ignored, check=False)
    assert sum(prepared.start_positions) == 0.0 and prepared.pwm_period == 0.255


def test_version_1_files_give_their_meta_initial():
    meta = {"initial": {"motor_position": {"index_flex_middle": 0.004}}}
    prepared = prepare(document(SMALL["events"], meta), check=False)
    assert prepared.start_positions[4] == 0.004 and sum(prepared.start_positions) == 0.004


def test_cli_dry_run(tmp_path):
    path = tmp_path / "s.json"
    path.write_text(json.dumps(SMALL))
    result = runner.invoke(app, ["send", str(path), "--port", "/nonexistent", "--dry-run"])
    assert result.exit_code == 0, result.output
    assert "dry run" in " ".join(result.output.split()) and "stream_bytes" in result.output


def test_cli_refuses_an_unsafe_schedule(tmp_path):
    from cyjplan.cli import main

    path = tmp_path / "s.json"
    path.write_text(json.dumps(TOO_FAR))
    import sys

    argv = sys.argv
    sys.argv = ["cyjplan", "send", str(path), "--port", "/nonexistent"]
    try:
        with pytest.raises(SystemExit) as exit_:
            main()
    finally:
        sys.argv = argv
    assert exit_.value.code == 1


def test_cli_firmware_build_reports_memory(hil_build):
    result = runner.invoke(app, ["firmware", "build"])
    assert result.exit_code == 0, result.output
    assert "SRAM" in result.output and "of 8192 bytes" in result.output
