"""Every cyjplan error pickles: one raised in a process-pool worker reaches the caller intact."""

import inspect
import pickle
from concurrent.futures import ProcessPoolExecutor

import pytest

from cyjplan import exceptions as ex
from cyjplan.schedule import Violation

VIOLATION = Violation("max_duty", "F3", 1.5, "F3 above its duty cycle")

#: One of each error class, built the way cyjplan raises it.
SAMPLES = [
    ex.CyjplanError("root"),
    ex.InvalidInput("mass must be > 0"),
    ex.UnknownName("joint", "thumb_x", ["thumb_cmc", "thumb_mcp"]),
    ex.ModelError("bad URDF"),
    ex.NoSolutionFound("QP infeasible", problem={"P": [1.0]}, result=None),
    ex.Unreachable("too far", distance=0.012),
    ex.RenderError("no EGL"),
    ex.OutOfLimits("index_mcp", 2.0, -0.1, 1.6),
    ex.MeshError("cup.stl", "file not found"),
    ex.GraspNotFound("power", "mug", ex.GraspFailure.COLLISION, ["index hits the mug"]),
    ex.Infeasible("no tension", rows=["index_pip"], saturated=["F3"]),
    ex.ScheduleFormatError("events[3].t", "not a number"),
    ex.UnsafeSchedule([VIOLATION]),
    ex.HardwareError("no answer"),
    ex.LinkError("timed out", stats={"sent": 3}),
    ex.HandshakeError("other protocol", (2, 17), (1, 4)),
    ex.DeviceRefused("LOAD", "BUFFER_FULL", 12),
    ex.RunFailed("stopped", "STOPPED", result=None),
    ex.FirmwareBuildError("make", "avr-gcc: not found"),
    ex.SimulationError("diverged", time=0.25),
    ex.MissingExtra("sim", "MuJoCo validation"),
    ex.PlanningTimeout("grasp", 2.0, 2.4),
]


def _classes():
    return {cls for _, cls in inspect.getmembers(ex, inspect.isclass)
            if issubclass(cls, ex.CyjplanError)}


def test_the_samples_cover_every_error_class():
    assert {type(error) for error in SAMPLES} == _classes()


@pytest.mark.parametrize("error", SAMPLES, ids=lambda e: type(e).__name__)
def test_an_error_pickles_with_its_message_and_attributes(error):
    copy = pickle.loads(pickle.dumps(error))
    assert type(copy) is type(error)
    assert str(copy) == str(error)
    assert copy.args == error.args
    assert vars(copy) == vars(error)


def _raise_unknown_name(name):
    raise ex.UnknownName("object", name, ["mug", "bottle_550ml"])


def test_an_error_raised_in_a_worker_process_reaches_the_caller_as_itself():
    with ProcessPoolExecutor(max_workers=1) as pool:
        future = pool.submit(_raise_unknown_name, "teapot")
        with pytest.raises(ex.UnknownName) as caught:
            future.result(timeout=60)
    assert caught.value.name == "teapot"
    assert caught.value.valid == ("mug", "bottle_550ml")
    assert "valid objects: mug, bottle_550ml" in str(caught.value)
