"""The pin map the firmware drives: the schedule side's, checked; its hash; its header."""

import zlib

import pytest

from cyjplan.exceptions import InvalidInput
from cyjplan.hardware.generate import headers, main
from cyjplan.hardware.pinmap import (
    MEGA_PINS,
    channel_pins,
    hand_pin_map,
    hash_bytes,
    pin_map_hash,
)
from cyjplan.schedule.pins import PIN_MAP, channel_records


def test_the_hand_pin_map_is_the_schedule_sides():
    pins, source = hand_pin_map()
    assert "PIN_MAP" in source
    assert [c.name for c in pins] == list(PIN_MAP)
    for channel in pins:
        expected = PIN_MAP[channel.name]
        if channel.kind == "motor":
            assert channel.pins == (expected["fwd"], expected["rev"])
        else:
            assert channel.pins == (expected["relay"],)
    assert [c.number for c in pins] == list(range(32))


def test_mega_pin_table_spot_checks():
    """Against the Arduino core's variants/mega/pins_arduino.h."""
    assert MEGA_PINS[0] == ("E", 0) and MEGA_PINS[1] == ("E", 1)
    assert MEGA_PINS[2] == ("E", 4) and MEGA_PINS[13] == ("B", 7)
    assert MEGA_PINS[22] == ("A", 0) and MEGA_PINS[30] == ("C", 7) and MEGA_PINS[37] == ("C", 0)
    assert MEGA_PINS[38] == ("D", 7) and MEGA_PINS[41] == ("G", 0) and MEGA_PINS[49] == ("L", 0)
    assert MEGA_PINS[53] == ("B", 0) and MEGA_PINS[54] == ("F", 0) and MEGA_PINS[69] == ("K", 7)
    assert len(MEGA_PINS) == 70 and len(set(MEGA_PINS.values())) == 70


def test_hash_is_crc32_of_the_pin_pairs():
    pins, _ = hand_pin_map()
    data = hash_bytes(pins)
    assert len(data) == 64 and data[:2] == bytes(pins[0].pins) and data[-1] == 0xFF
    assert pin_map_hash(pins) == zlib.crc32(data)
    assert zlib.crc32(b"123456789") == 0xCBF43926  # the check value docs/protocol.md quotes


def test_a_moved_pin_changes_the_hash():
    records = channel_records()
    records[3]["pins"] = {"fwd": records[3]["pins"]["rev"], "rev": records[3]["pins"]["fwd"]}
    assert pin_map_hash(channel_pins(records)) != pin_map_hash(hand_pin_map()[0])


@pytest.mark.parametrize(("change", "message"), [
    (lambda r: r[0]["pins"].update(fwd=13), "reserved"),
    (lambda r: r[0]["pins"].update(fwd=1), "reserved"),
    (lambda r: r[20]["pins"].update(relay=70), "not an Arduino Mega pin"),
    (lambda r: r[20]["pins"].update(relay=r[21]["pins"]["relay"]), "already used"),
    (lambda r: r[0]["pins"].pop("rev"), "exactly"),
    (lambda r: r.pop(), "15 motors then 17 SMAs"),
])
def test_bad_pin_maps_are_refused(change, message):
    records = channel_records()
    change(records)
    with pytest.raises(InvalidInput, match=message):
        channel_pins(records)


def test_generated_headers_are_up_to_date():
    """firmware/cyj_hand0/{pinmap,limits}.h are what the generator writes (--check)."""
    assert main(["--check"]) == 0


def test_header_carries_every_pin_and_the_hash():
    pins, _ = hand_pin_map()
    text = headers()["pinmap.h"]
    assert f"0x{pin_map_hash(pins):08X}UL" in text
    for channel in pins:
        assert channel.name in text
        for pin in channel.pins:
            port, bit = MEGA_PINS[pin]
            assert f"{{{pin}, CYJ_PORT_{port}, {bit}}}" in text


def test_check_reports_a_stale_header(tmp_path, capsys):
    (tmp_path / "pinmap.h").write_text("stale")
    assert main(["--check", "--out", str(tmp_path)]) == 1
    assert "out of date" in capsys.readouterr().out
