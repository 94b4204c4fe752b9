"""The actuation spec (``robots/cyj_hand0/actuation.toml``) and ``Hand.actuation``."""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from cyjplan.exceptions import ModelError, UnknownName
from cyjplan.hand import Hand
from cyjplan.paths import robot_dir
from cyjplan.schedule.pins import PIN_MAP, RESERVED_PINS
from cyjplan.tendons.actuation_spec import default_actuation_spec, load_actuation_spec
from cyjplan.tendons.routing import JointRouting, segment_lengths
from cyjplan.units import MM, STANDARD_GRAVITY

FILE = robot_dir() / "actuation.toml"


def test_nothing_is_read_at_import():
    code = (
        "import sys\n"
        "opened = []\n"
        "sys.addaudithook(lambda e, a: opened.append(str(a[0])) if e == 'open' else None)\n"
        "import cyjplan, cyjplan.tendons, cyjplan.schedule, cyjplan.hardware, cyjplan.sim\n"
        "print([p for p in opened if p.endswith('.toml')])\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == "[]"


def test_the_spec_holds_the_hand_values():
    spec = default_actuation_spec()
    assert spec.tendon_stiffness == 3.5e4
    assert spec.tendon_breaking_tension == 40.0 * STANDARD_GRAVITY
    assert spec.pwm_period == 0.255
    assert spec.motor.speed == 100.0 / 60.0 * 0.7e-3 and spec.motor.stroke == 20e-3
    assert spec.sma.stroke == 18e-3 and spec.sma.wire_count == 6
    kinds = [c.kind for c in spec.channels]
    assert kinds == ["motor"] * 15 + ["sma"] * 17 and len(spec.springs) == 20
    assert dict(spec.pins.reserved) == {0: "UART0 RX (host link)", 1: "UART0 TX (host link)",
                                        13: "status LED"}
    assert dict(RESERVED_PINS) == dict(spec.pins.reserved)
    motors = [PIN_MAP[c.name] for c in spec.channels if c.kind == "motor"]
    assert [dict(p) for p in motors] == [{"fwd": 22 + 2 * k, "rev": 23 + 2 * k}
                                         for k in range(15)]


def test_routing_designs_are_the_holes_in_mm():
    routing = default_actuation_spec().routing
    assert routing["flexor_main"] == JointRouting.from_holes(11 * MM, 5 * MM, 9.5 * MM,
                                                             5.14 * MM)
    assert routing["flexor_dip"] == routing["flexor_main"].scaled(0.65)
    assert routing["lateral_negative"].side == "extensor"


def test_eq9_kernel_is_the_routing_law():
    routing = default_actuation_spec().routing["flexor_main"]
    theta = np.linspace(0.0, math.radians(110.0), 23)
    length, derivative = segment_lengths(routing.L1, routing.L2, routing.base_angle,
                                         routing.sign, theta)
    alpha = math.pi - routing.offset_angle - theta
    expected = np.sqrt(routing.L1**2 + routing.L2**2 - 2 * routing.L1 * routing.L2 * np.cos(alpha))
    np.testing.assert_allclose(length, expected, rtol=1e-15)
    np.testing.assert_array_equal(routing.length(theta), length)
    np.testing.assert_array_equal(routing.length_derivative(theta), derivative)
    step = 1e-7
    numeric = (routing.length(theta + step) - routing.length(theta - step)) / (2 * step)
    np.testing.assert_allclose(derivative, numeric, atol=1e-9)


def _edited(tmp_path: Path, old: str, new: str) -> Path:
    text = FILE.read_text()
    assert old in text
    path = tmp_path / "actuation.toml"
    path.write_text(text.replace(old, new))
    return path


def test_a_changed_file_changes_the_hand(tmp_path, hand):
    path = _edited(tmp_path, "stiffness_n_per_m = 3.5e4", "stiffness_n_per_m = 2.0e4")
    spec = load_actuation_spec(path)
    other = Hand(hand.spec, hand.urdf_path, hand.mjcf_path, actuation_spec=spec)
    assert other.actuation.tendon_stiffness == 2.0e4
    assert hand.actuation.tendon_stiffness == 3.5e4
    assert other.actuation.zero_length.shape == (32,)
    np.testing.assert_array_equal(other.tendon_lengths(hand.neutral()),
                                  hand.tendon_lengths(hand.neutral()))


def test_bad_files_raise(tmp_path):
    with pytest.raises(UnknownName, match="routing design"):
        load_actuation_spec(_edited(tmp_path, 'thumb_ip = "flexor_thumb_ip"', 'thumb_ip = "nope"'))
    with pytest.raises(UnknownName, match="joint"):
        load_actuation_spec(_edited(tmp_path, ' thumb_ip = "flexor_thumb_ip"',
                                    ' thumb_ipp = "flexor_thumb_ip"'))
    with pytest.raises(ModelError, match="lacks"):
        load_actuation_spec(_edited(tmp_path, "[relay]\npwm_period_s", "[relay]\nperiod_s"))
    with pytest.raises(ModelError, match="cannot read"):
        load_actuation_spec(tmp_path / "missing.toml")


def test_hand_actuation_is_built_once(hand):
    actuation = hand.actuation
    assert hand.actuation is actuation
    assert actuation.equilibrium is actuation.equilibrium
    assert actuation.motor == default_actuation_spec().motor
    assert dict(actuation.pin_map) == {name: dict(p) for name, p in PIN_MAP.items()}
    assert actuation.pwm_period == 0.255
    assert [s.name for s in actuation.springs] == [s.name for s in hand.tendons.springs]
