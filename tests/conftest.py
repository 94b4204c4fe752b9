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
