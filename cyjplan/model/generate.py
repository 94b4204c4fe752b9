"""Generate ``cyj_hand0.urdf`` and ``cyj_hand0.xml`` from ``hand.toml``.

Usage: ``python -m cyjplan.model.generate [--check]``. With ``--check`` nothing is written and
the exit status says whether the committed files are up to date.

The MJCF carries the tendons as spatial tendons through sites. Their sites are derived from
the spec by the tendon layer (:class:`cyjplan.tendons.model.TendonModel`); this script is the
one place that puts the two together (imported here, inside the function, so that the
description writers themselves never import the tendon layer).
"""

from __future__ import annotations

import sys
from pathlib import Path

from ..generated import run, stale
from ..paths import robot_dir
from .mjcf import write_mjcf
from .spec import load_spec
from .urdf import write_urdf


def generated_files(folder: Path | None = None) -> dict[Path, str]:
    """Return ``{path: text}`` of every file derived from the spec."""
    from ..tendons.model import TendonModel

    folder = folder or robot_dir()
    spec = load_spec(folder / "hand.toml")
    return {
        folder / f"{spec.name}.urdf": write_urdf(spec),
        folder / f"{spec.name}.xml": write_mjcf(spec, TendonModel(spec).mjcf_tendons()),
    }


def stale_files(folder: Path | None = None) -> list[Path]:
    """Return the generated files whose committed text differs from a fresh generation."""
    return stale(generated_files(folder))


def main(argv: list[str] | None = None) -> int:
    """Write the files, or with ``--check`` report stale ones (exit 1)."""
    return run(generated_files, sys.argv[1:] if argv is None else argv)


if __name__ == "__main__":
    raise SystemExit(main())
