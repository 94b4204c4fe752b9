"""Build the firmware and the simulator harness (``cyjplan firmware build``).

``make -C firmware`` builds ``firmware/build/cyj_hand0.elf`` and ``.hex`` with avr-gcc;
``make -C firmware sim`` also builds ``firmware/build/cyj_sim``, the simavr harness.
"""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

from ..exceptions import FirmwareBuildError
from ..paths import data_dir


def firmware_dir() -> Path:
    """The ``firmware`` folder of a source checkout.

    Raises:
        FirmwareBuildError: There is none (an installed wheel carries no firmware sources).
    """
    try:
        return data_dir("firmware")
    except FileNotFoundError as e:
        raise FirmwareBuildError("cyjplan firmware build", "the firmware sources are not "
                                 "installed: run it from a clone of the repository") from e


def build_dir() -> Path:
    """Where the build writes its outputs."""
    return firmware_dir() / "build"


def elf_path() -> Path:
    """The firmware ELF (what simavr loads)."""
    return build_dir() / "cyj_hand0.elf"


def hex_path() -> Path:
    """The firmware in Intel HEX (what avrdude flashes)."""
    return build_dir() / "cyj_hand0.hex"


def harness_path() -> Path:
    """The simavr harness executable."""
    return build_dir() / "cyj_sim"


def build(sim: bool = False, *, clean: bool = False) -> str:
    """Run ``make -C firmware`` (and ``sim``), at low priority, on one core.

    Args:
        sim: Also build the simavr harness.
        clean: Remove the previous build first.

    Returns:
        make's output (avr-size's memory figures included).

    Raises:
        FirmwareBuildError: make (or the toolchain) is missing or failed.
    """
    if shutil.which("make") is None:
        raise FirmwareBuildError("make", "make is not installed")
    folder = firmware_dir()
    prefix = ["nice", "-n", "10"] if shutil.which("nice") else []
    output = ""
    targets = (["clean"] if clean else []) + (["sim"] if sim else ["all"])
    for target in targets:
        command = [*prefix, "make", "-C", str(folder), target]
        result = subprocess.run(command, capture_output=True, text=True)
        output += result.stdout + result.stderr
        if result.returncode != 0:
            raise FirmwareBuildError(" ".join(command), output)
    return output


def ensure_built(sim: bool = False) -> None:
    """Build what is missing or out of date (make's own dependency rules decide)."""
    build(sim)


def memory_usage() -> dict[str, int]:
    """Flash and SRAM the built firmware uses, in [bytes] (``avr-size``).

    Returns:
        ``{"flash": .text + .data, "sram": .data + .bss + .noinit, "flash_total": 262144,
        "sram_total": 8192}``.

    Raises:
        FirmwareBuildError: avr-size is missing or the ELF is not built.
    """
    if shutil.which("avr-size") is None or not elf_path().exists():
        raise FirmwareBuildError("avr-size", "avr-size or the firmware ELF is missing")
    result = subprocess.run(["avr-size", "-A", str(elf_path())], capture_output=True, text=True)
    sections = {}
    for line in result.stdout.splitlines():
        parts = line.split()
        if len(parts) >= 2 and parts[0].startswith(".") and parts[1].isdigit():
            sections[parts[0]] = int(parts[1])
    data = sections.get(".data", 0)
    return {
        "flash": sections.get(".text", 0) + data,
        "sram": data + sections.get(".bss", 0) + sections.get(".noinit", 0),
        "flash_total": 256 * 1024,
        "sram_total": 8 * 1024,
    }
