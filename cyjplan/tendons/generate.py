"""Generate ``cyj_hand0.urdf`` and ``cyj_hand0.xml`` from ``hand.toml`` and ``actuation.toml``.

Usage: ``python -m cyjplan.tendons.generate [--check]``. With ``--check`` nothing is written and
the exit status says whether the committed files are up to date.

The MJCF carries the tendons as spatial tendons through sites. Their sites are derived from
the spec by the tendon layer (:class:`cyjplan.tendons.model.TendonModel`, with the channels and
springs of ``actuation.toml``); this script, in the tendon layer, is the one place that puts
the two together, so that the description writers (:mod:`cyjplan.model`) never import the
tendon layer.
"""

from __future__ import annotations

from pathlib import Path

from ..actuators.defaults import ACTUATION_FILE
from ..generated import run
from ..model.mjcf import write_mjcf
from ..model.spec import load_spec
from ..model.urdf import write_urdf
from ..paths import robot_dir
from .actuation_spec import load_actuation_spec
from .model import TendonModel


def generated_files(folder: Path | None = None) -> dict[Path, str]:
    """Return ``{path: text}`` of every file derived from the spec."""
    folder = folder or robot_dir()
    spec = load_spec(folder / "hand.toml")
    tendons = TendonModel(spec, load_actuation_spec(folder / ACTUATION_FILE))
    return {
        folder / f"{spec.name}.urdf": write_urdf(spec),
        folder / f"{spec.name}.xml": write_mjcf(spec, tendons.mjcf_tendons()),
    }


if __name__ == "__main__":
    raise SystemExit(run(generated_files))
