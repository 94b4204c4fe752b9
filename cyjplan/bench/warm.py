"""What every bench task needs before it starts, done once: the imports and the hand.

The process executor's default start method is ``"forkserver"``: a server process imports
this module once (:data:`cyjplan.bench.runner.WARM`; nothing else imports it), and each
task's fresh worker is a fork of it, so a task no longer pays the interpreter's start, the
imports (pinocchio, coal, MuJoCo, the planners) and the hand's loading: 2-4 s each with
``"spawn"``. A worker still runs one task only
(:mod:`~cyjplan.bench.runner`), and every one starts from the same state: what the server did
here, which is what a spawned worker does first anyway (the imports, then
:func:`cyjplan.load_hand`, the same deterministic build); nothing a task leaves behind
reaches the next.
"""

from __future__ import annotations

import importlib

MODULES = (
    "numpy",
    "mujoco",
    "pinocchio",
    "cyjplan.grasp",
    "cyjplan.motion",
    "cyjplan.schedule",
    "cyjplan.sim",
    "cyjplan.objects",
    "cyjplan.taxonomy",
    "cyjplan.kapandji",
    "cyjplan.gestures",
    "cyjplan.bench.worker",
)
"""The modules a task imports, on its way or lazily in a stage."""


def warm() -> None:
    """Import :data:`MODULES` and load the bench's hand (``cyjplan.bench.pipeline._hand``)."""
    for name in MODULES:
        importlib.import_module(name)
    from .pipeline import _hand

    _hand()


warm()
