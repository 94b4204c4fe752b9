"""Shared fixtures: the hand, plans made once per test run, the firmware and a simulated Mega.

``pytest -n 2 -m "not slow"`` is the inner loop; ``pytest -n 2`` runs everything (pytest-xdist,
``--dist loadfile`` from pyproject.toml: a file's tests stay on one worker, so its module
fixtures are built once). ``slow`` marks the end-to-end runs (MuJoCo, simavr, a whole pipeline
in a subprocess, Ray) and the planner sweeps; every test that uses the simulated Mega
(``mega``) or a planned grasp (``plans``) is marked here. The firmware build is locked so that
two workers never run make at once.
"""

import copyreg
import fcntl
import hashlib
import os
import pickle
import re
import tempfile
import types
from contextlib import contextmanager
from pathlib import Path

import pytest

os.environ.setdefault("MUJOCO_GL", "egl")
if os.environ.get("PYTEST_XDIST_WORKER"):
    # xdist workers get COLUMNS=80 and LINES=24; the CLI's console and the tests' own runs
    # must see what a serial run sees.
    for variable in ("COLUMNS", "LINES"):
        os.environ.pop(variable, None)


SLOW_FIXTURES = ("mega", "plans")


def pytest_collection_modifyitems(config, items):
    """Mark ``slow`` every test that needs a simulated Mega or a planned grasp and motion."""
    for item in items:
        if any(name in getattr(item, "fixturenames", ()) for name in SLOW_FIXTURES):
            item.add_marker(pytest.mark.slow)


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_protocol(item, nextitem):
    """Under xdist, tests with "ray" in their name or file run one at a time (one local Ray)."""
    run = os.environ.get("PYTEST_XDIST_TESTRUNUID")
    if run and "ray" in re.split(r"[\W_]+", item.nodeid.lower()):
        with file_lock(Path(tempfile.gettempdir()) / f"cyjplan-ray-{run}.lock"):
            yield
    else:
        yield


@pytest.fixture(scope="session")
def hand():
    import cyjplan

    return cyjplan.load_hand()


@pytest.fixture(scope="session")
def uncoupled():
    import cyjplan

    return cyjplan.load_hand(coupled=False)


def read_only(mapping: dict) -> types.MappingProxyType:
    """A read-only view of ``mapping`` (how a pickled ``MappingProxyType`` is rebuilt)."""
    return types.MappingProxyType(mapping)


# Plans go between xdist workers as pickles; some results hold a read-only dict view.
copyreg.pickle(types.MappingProxyType, lambda view: (read_only, (dict(view),)))


class Plans:
    """Grasps and their motions planned once per test run, by their arguments.

    A test that checks the planner itself (determinism, failures, options) calls it directly;
    tests that only need *a* planned grasp of a catalog object share these. Under pytest-xdist
    the first worker to ask plans and pickles the result into the run's shared temporary
    folder (under a file lock); the others load it.
    """

    def __init__(self, hand, shared: Path | None):
        self.hand = hand
        self.shared = shared
        self._memo: dict = {}

    def _once(self, key: tuple, make):
        if key in self._memo:
            return self._memo[key]
        if self.shared is None:
            value = make()
        else:
            name = hashlib.sha1(repr(key).encode()).hexdigest()[:16]
            path = self.shared / f"{name}.pickle"
            with file_lock(path.with_suffix(".lock")):
                if path.exists():
                    value = pickle.loads(path.read_bytes())
                else:
                    value = make()
                    path.write_bytes(pickle.dumps(value))
        self._memo[key] = value
        return value

    def grasp(self, obj: str, posture: str, seed: int = 0):
        """``cyjplan.plan_grasp(hand, obj, posture, seed=seed)``."""
        import cyjplan

        return self._once(("grasp", obj, posture, seed),
                          lambda: cyjplan.plan_grasp(self.hand, obj, posture, seed=seed))

    def motion(self, obj: str, posture: str, seed: int = 0):
        """``(grasp, cyjplan.plan_motion(hand, obj, grasp))`` of :meth:`grasp`'s grasp."""
        from cyjplan.motion import plan_motion

        grasp = self.grasp(obj, posture, seed)
        return grasp, self._once(("motion", obj, posture, seed),
                                 lambda: plan_motion(self.hand, obj, grasp))

    def grasp_motion(self, obj: str, posture: str):
        """``cyjplan.motion.plan_grasp_motion(hand, obj, posture)``: the first seed whose
        grasp has a motion (seed 0's is :meth:`motion`'s)."""
        from cyjplan.exceptions import GraspNotFound, NoSolutionFound
        from cyjplan.motion import plan_grasp_motion

        try:
            return self.motion(obj, posture)
        except (GraspNotFound, NoSolutionFound):
            return self._once(("grasp_motion", obj, posture),
                              lambda: plan_grasp_motion(self.hand, obj, posture))


@pytest.fixture(scope="session")
def plans(tmp_path_factory):
    """:class:`Plans` shared by every test file of the run (and every xdist worker).

    It loads its own hand: some test files override ``hand`` with a module fixture.
    """
    import cyjplan

    worker = os.environ.get("PYTEST_XDIST_WORKER")
    shared = tmp_path_factory.getbasetemp().parent if worker else None
    return Plans(cyjplan.load_hand(), shared)


@contextmanager
def file_lock(path: Path):
    """An exclusive lock held on ``path`` (created if missing), across processes."""
    with open(path, "a") as handle:
        fcntl.flock(handle, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(handle, fcntl.LOCK_UN)


def firmware_lock():
    """An exclusive lock on this checkout's firmware build, across processes."""
    from cyjplan.hardware.firmware import build_dir

    tag = hashlib.sha1(str(build_dir().resolve()).encode()).hexdigest()[:12]
    return file_lock(Path(tempfile.gettempdir()) / f"cyjplan-firmware-{tag}.lock")


@pytest.fixture(scope="session")
def hil_build():
    """Build the firmware and the simavr harness once (tests/test_hil_*.py)."""
    from hil_helpers import require_toolchain

    from cyjplan.hardware.firmware import build

    require_toolchain()
    with firmware_lock():
        return build(sim=True)


@pytest.fixture
def mega(hil_build, tmp_path):
    """A fresh simulated Arduino Mega running the firmware; stopped after the test."""
    from hil_helpers import start_mega

    sim = start_mega(tmp_path)
    yield sim
    sim.stop()
