"""The Ray executor's local Ray listens on 127.0.0.1 only (its servers have no authentication)."""

import os

import pytest

from cyjplan.bench import Task
from cyjplan.bench.ray_executor import LOOPBACK, run_on_ray

ray = pytest.importorskip("ray")  # imported before cyjplan asks for a local-only Ray
psutil = pytest.importorskip("psutil")  # Ray brings its own copy
pytestmark = pytest.mark.slow  # a local Ray cluster


def listening_addresses():
    """The addresses this process and its children (Ray's servers and workers) listen on."""
    mine = {p.pid for p in psutil.Process().children(recursive=True)} | {os.getpid()}
    return {c.laddr.ip for c in psutil.net_connections(kind="inet")
            if c.status == psutil.CONN_LISTEN and c.pid in mine}


def test_a_local_ray_listens_on_the_loopback_address_only():
    assert not ray.is_initialized()
    records = run_on_ray([Task("gesture", "00000")], jobs=1)
    record = next(records)  # Ray is running until the generator ends
    addresses = listening_addresses()
    node = ray.util.get_node_ip_address()
    assert list(records) == []
    assert not ray.is_initialized()
    assert record.success, record.failure
    assert node == LOOPBACK
    assert addresses and addresses <= {"127.0.0.1", "::ffff:127.0.0.1"}, addresses
