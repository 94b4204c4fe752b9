"""Write the firmware's generated headers: ``python -m cyjplan.hardware.generate [--check]``.

``firmware/cyj_hand0/pinmap.h`` comes from the hand's pin map
(:func:`cyjplan.hardware.pinmap.hand_pin_map`), ``limits.h`` from the actuator models and the
hand's tendons (:func:`cyjplan.hardware.limits.device_limits`,
:func:`~cyjplan.hardware.limits.drive_limits`). ``--check`` exits 1 if a committed header
differs from what would be generated.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from .firmware import firmware_dir
from .limits import device_limits, drive_limits, limits_header
from .pinmap import hand_pin_map, pin_header


def headers() -> dict[str, str]:
    """File name -> text of every generated firmware header."""
    pins, source = hand_pin_map()
    return {
        "pinmap.h": pin_header(pins, source),
        "limits.h": limits_header(device_limits(), drive_limits()),
    }


def main(argv: list[str] | None = None) -> int:
    """Write (or with ``--check`` compare) the generated headers; the exit status."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="compare, do not write")
    parser.add_argument("--out", type=Path, default=None, help="folder (default: firmware)")
    args = parser.parse_args(argv)
    out = args.out or firmware_dir() / "cyj_hand0"
    stale = []
    for name, text in headers().items():
        path = out / name
        if args.check:
            if not path.is_file() or path.read_text() != text:
                stale.append(str(path))
        else:
            path.write_text(text)
            print(f"wrote {path}")
    if stale:
        print("out of date (run python -m cyjplan.hardware.generate): " + ", ".join(stale))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
