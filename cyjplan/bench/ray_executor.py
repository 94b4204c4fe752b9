"""The Ray executor: one Ray task per benchmark task, on a cluster or on a local Ray.

Ray is imported only here (``pip install "cyjplan[ray]"``). A local Ray, started for the run
when no ``address`` is given, listens on the loopback interface only (127.0.0.1): Ray's
servers have no authentication, and on Linux Ray otherwise binds them to every interface of
the machine. To use other machines, start a cluster (``ray start --head``) and pass its
``address``.
"""

from __future__ import annotations

import logging
import os
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from ..exceptions import InvalidInput, MissingExtra
from .pipeline import crash_record
from .records import Record
from .suite import Task
from .worker import THREAD_VARIABLES, environment, execute

LOOPBACK = "127.0.0.1"
"""The address a local Ray listens on."""

LOCAL_ONLY = {"RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER": "0"}
"""Ray's switch (read when it is imported) for a single-machine Ray on the loopback address,
its default on macOS and Windows."""


def run_on_ray(tasks: Sequence[Task], jobs: int, address: str | None = None,
               timeout: float | None = None, reuse_workers: bool = False) -> Iterator[Record]:
    """Run the tasks as Ray tasks, one CPU each; yield their records as they end.

    Args:
        tasks: The tasks.
        jobs: CPUs of a local Ray (a cluster's own CPUs decide otherwise).
        address: The Ray cluster (``"auto"``, ``"ray://host:10001"``, ...); None: a local
            Ray on 127.0.0.1, started here and stopped at the end.
        timeout: Wall-time bound of each task [s] (in-process alarm only), or None.
        reuse_workers: A Ray worker runs many tasks and keeps its caches (``max_calls=0``);
            default: a fresh worker per task (``max_calls=1``).

    Raises:
        MissingExtra: Ray is not installed.
        InvalidInput: A local Ray would not listen on the loopback address only.
    """
    with environment(LOCAL_ONLY if address is None else {}):
        try:
            import ray
            import ray.exceptions
        except ImportError as error:
            raise MissingExtra("ray", "the Ray executor") from error
        started_here = not ray.is_initialized()
        if started_here:
            _start(ray, jobs, address)
    remote: Any = ray.remote(num_cpus=1, max_retries=0,
                             max_calls=0 if reuse_workers else 1)(execute)
    try:
        refs = {remote.remote(task, None, timeout): task for task in tasks}
        waiting = list(refs)
        while waiting:
            done, waiting = ray.wait(waiting, num_returns=1)
            for ref in done:
                try:
                    record = ray.get(ref)
                except ray.exceptions.RayError as error:
                    record = crash_record(refs[ref], f"Ray: {type(error).__name__}", str(error))
                yield record
    finally:
        if started_here:
            ray.shutdown()


@contextmanager
def _local_only(ray: Any, on: bool) -> Iterator[None]:
    """Inside, a Ray imported before :data:`LOCAL_ONLY` was set starts a local-only Ray too.

    Ray reads the variable once, into ``ray._private.ray_constants.ENABLE_RAY_CLUSTER``, which
    it looks up when it picks the node's address; :func:`_start` checks the address it got.
    """
    constants: Any = getattr(getattr(ray, "_private", None), "ray_constants", None)
    saved = getattr(constants, "ENABLE_RAY_CLUSTER", None)
    if on and saved is not None:
        constants.ENABLE_RAY_CLUSTER = False
    try:
        yield
    finally:
        if on and saved is not None:
            constants.ENABLE_RAY_CLUSTER = saved


def _start(ray: Any, jobs: int, address: str | None) -> None:
    """``ray.init``: connect to ``address``, or start a local Ray of ``jobs`` CPUs on 127.0.0.1.

    Raises:
        InvalidInput: The local Ray's node address is not the loopback one (a Ray that
            ignores :data:`LOCAL_ONLY`); it is stopped again.
    """
    env_vars = dict(THREAD_VARIABLES)
    options: dict[str, Any] = {"log_to_driver": False, "logging_level": logging.WARNING}
    if address is None:  # a local Ray: its workers import this very cyjplan
        root = str(Path(__file__).resolve().parents[2])
        env_vars["PYTHONPATH"] = os.pathsep.join(
            p for p in (root, os.environ.get("PYTHONPATH")) if p)
        env_vars.update(LOCAL_ONLY)
        options.update(num_cpus=jobs, include_dashboard=False, _node_ip_address=LOOPBACK)
    else:
        options["address"] = address
    with _local_only(ray, address is None):
        ray.init(runtime_env={"env_vars": env_vars}, **options)
    node = ray.util.get_node_ip_address()
    if address is None and node != LOOPBACK:
        ray.shutdown()
        raise InvalidInput(
            f"the local Ray would listen on {node}, not only on {LOOPBACK}; start one yourself "
            f"(ray start --head --node-ip-address {LOOPBACK}) and pass --address")
