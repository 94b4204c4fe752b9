import os

import pytest

os.environ.setdefault("MUJOCO_GL", "egl")


@pytest.fixture(scope="session")
def hand():
    import cyjplan

    return cyjplan.load_hand()


@pytest.fixture(scope="session")
def uncoupled():
    import cyjplan

    return cyjplan.load_hand(coupled=False)


@pytest.fixture(scope="session")
def hil_build():
    """Build the firmware and the simavr harness once (tests/test_hil_*.py)."""
    from hil_helpers import require_toolchain

    from cyjplan.hardware.firmware import build

    require_toolchain()
    return build(sim=True)


@pytest.fixture
def mega(hil_build, tmp_path):
    """A fresh simulated Arduino Mega running the firmware; stopped after the test."""
    from hil_helpers import start_mega

    sim = start_mega(tmp_path)
    yield sim
    sim.stop()
