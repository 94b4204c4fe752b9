"""Run a suite: executors, resumable ``results.json``, crash capture (:func:`run_suite`).

Executors (``executor=``):

- ``"process"``: a :class:`concurrent.futures.ProcessPoolExecutor` of ``jobs`` workers;
- ``"ray"``: Ray tasks, one CPU each (``pip install "cyjplan[ray]"``): on the cluster at
  ``address``, or on a local Ray started here with ``jobs`` CPUs, listening on 127.0.0.1
  only (and stopped at the end); :mod:`~cyjplan.bench.ray_executor`, where Ray is imported;
- ``"serial"``: in this process, one task at a time (debugging; a crash that kills the
  process ends the run, and the records may differ from the others' in the last digits, see
  below).

Each task runs in a fresh process (``max_tasks_per_child=1``, Ray's ``max_calls=1``; with the
default ``"forkserver"`` start a fork of a process that imported everything and loaded the
hand once, :mod:`~cyjplan.bench.warm`, instead of 2-4 s of start-up and imports each with
``"spawn"``, ``docs/bench.md``) with one BLAS/OpenMP thread
(:data:`THREAD_VARIABLES`). The numbers then do not depend on what ran before in the process:
some state outlives a task in the libraries (after a grasp synthesis, a Kapandji IK in the same
process ends 1e-12 m elsewhere), and a planner can turn such a difference into another result.
Same suite, same records (timings aside), whichever executor, however many jobs, in whatever
order. With ``reuse_workers=True`` (``--reuse-workers``) a worker runs task after task instead
and keeps its caches (the hand, the objects, the MuJoCo scenes: :mod:`cyjplan.sim.scene_cache`):
faster, but a record may then depend on what its worker ran before.

A task's own errors are in its record (:func:`cyjplan.bench.pipeline.run_task`); a worker
process that dies (a segfault, the out-of-memory killer) is recorded as a crash of the task it
was running, and the others go on in a new pool.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Generator, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from contextlib import suppress
from pathlib import Path
from typing import Any

from ..exceptions import InvalidInput
from .lock import folder_lock
from .pipeline import crash_record, run_task, timeout_record
from .records import Record, Results
from .suite import Task
from .timeout import GRACE
from .worker import THREAD_VARIABLES, Marker, environment, execute, marker_name

EXECUTORS = ("process", "ray", "serial")
"""The executors :func:`run_suite` knows."""

RESULTS = "results.json"
"""The results file's name in the output folder."""

WARM = "cyjplan.bench.warm"
"""The module the forkserver imports once before forking the workers (the imports, the hand)."""

_POLL = 2.0
"""How often [s] the process executor looks for overdue workers."""


def _serial(tasks: Sequence[Task], jobs: int, out: Path, timeout: float | None = None,
            **_: Any) -> Iterator[Record]:
    for task in tasks:
        yield run_task(task, timeout=timeout)


def _process(tasks: Sequence[Task], jobs: int, out: Path, mp_context: str = "forkserver",
             timeout: float | None = None, reuse_workers: bool = False,
             **_: Any) -> Iterator[Record]:
    import multiprocessing

    running = out / ".running"
    running.mkdir(parents=True, exist_ok=True)
    for stale in running.iterdir():
        stale.unlink()
    context = multiprocessing.get_context(mp_context)
    if mp_context == "forkserver":
        context.set_forkserver_preload([WARM])
    pending = list(tasks)
    suspects: list[Task] = []  # running when a worker died, with others: each goes again alone
    try:
        with environment(THREAD_VARIABLES):
            while pending or suspects:
                alone = bool(suspects)
                batch = [suspects.pop(0)] if alone else pending
                finished: set[str] = set()
                killed: set[str] = set()
                broken = yield from _batch(batch, 1 if alone else jobs, context, running,
                                           finished, timeout, killed, reuse_workers)
                left = [t for t in batch if t.id not in finished]
                # A worker died: the tasks that left a marker were running (the pool then
                # stops the other workers too); the rest go again.
                were_running = [t for t in left if (running / marker_name(t)).exists()]
                for task in were_running:
                    (running / marker_name(task)).unlink()
                if not alone:
                    pending = [t for t in left if t not in were_running]
                if not broken:
                    continue
                if killed:  # we ended an overdue worker: the others it took down go again
                    pending = [*were_running, *pending] if not alone else pending
                elif not were_running:  # it broke outside any task (starting up): no loop
                    for task in left:
                        yield crash_record(task, "the process pool broke before the task ran")
                    pending = []
                elif alone or len(were_running) == 1:
                    for task in were_running:
                        yield crash_record(task, "its worker process died while running it "
                                                 "(BrokenProcessPool: a segfault, or killed)")
                else:
                    suspects += were_running
    finally:
        with suppress(OSError):  # not empty: another run uses the folder
            running.rmdir()


def _batch(batch: Sequence[Task], workers: int, context: Any, running: Path,
           finished: set[str], timeout: float | None = None,
           killed: set[str] | None = None,
           reuse_workers: bool = False) -> Generator[Record, None, bool]:
    """Run ``batch`` in a new pool of ``workers``.

    Yields the records (their ids go into ``finished``), and a timeout record for each task
    whose worker it killed, :data:`~cyjplan.bench.timeout.GRACE` past ``timeout`` [s] (their
    ids go into ``finished`` and ``killed``); returns whether the pool broke (a worker died).
    """
    fork = context.get_start_method() == "fork"
    pool = ProcessPoolExecutor(max_workers=workers, mp_context=context,
                               max_tasks_per_child=None if fork or reuse_workers else 1,
                               initializer=_ignore_interrupts)
    broken = stopped = False
    try:
        waiting = {pool.submit(execute, task, str(running), timeout) for task in batch}
        while waiting:
            done, waiting = wait(waiting, timeout=_POLL, return_when=FIRST_COMPLETED)
            for future in done:
                try:
                    record = future.result()
                except BrokenProcessPool:
                    broken = True
                    continue
                finished.add(record.id)
                yield record
            for record in _kill_overdue(batch, running, timeout, finished):
                finished.add(record.id)
                if killed is not None:
                    killed.add(record.id)
                yield record
    except BaseException:  # Ctrl-C (the workers ignore it) or the caller stopped: end them
        stopped = True
        _terminate(pool)
        for task in batch:
            (running / marker_name(task)).unlink(missing_ok=True)
        raise
    finally:
        # Waiting for terminated workers is quick; not waiting races the pool's own thread
        # (it may be starting a worker, max_tasks_per_child=1).
        pool.shutdown(wait=stopped or not broken, cancel_futures=True)
    return broken


def _kill_overdue(batch: Sequence[Task], running: Path, timeout: float | None,
                  finished: set[str]) -> list[Record]:
    """Kill the workers of tasks running :data:`GRACE` past ``timeout``; their records."""
    import signal
    import time

    if timeout is None:
        return []
    records = []
    for task in batch:
        path = running / marker_name(task)
        marker = Marker.read(path)
        if task.id in finished or marker is None:
            continue
        elapsed = time.time() - marker.started
        if elapsed > timeout + GRACE:
            with suppress(OSError):
                os.kill(marker.pid, signal.SIGKILL)
            path.unlink(missing_ok=True)
            records.append(timeout_record(task, marker.stage, timeout, elapsed))
    return records


def _ignore_interrupts() -> None:
    """A worker's start: Ctrl-C goes to the run's process, which ends the workers."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _terminate(pool: ProcessPoolExecutor) -> None:
    """End the pool's worker processes now (their running tasks are lost)."""
    processes = getattr(pool, "_processes", None) or {}
    for process in list(processes.values()):
        with suppress(Exception):
            process.terminate()


def _ray(tasks: Sequence[Task], jobs: int, out: Path, address: str | None = None,
         timeout: float | None = None, reuse_workers: bool = False,
         **_: Any) -> Iterator[Record]:
    from .ray_executor import run_on_ray

    return run_on_ray(tasks, jobs, address, timeout=timeout, reuse_workers=reuse_workers)


_RUNNERS: dict[str, Callable[..., Iterator[Record]]] = {
    "process": _process,
    "ray": _ray,
    "serial": _serial,
}


def run_suite(
    tasks: Sequence[Task],
    out: str | Path,
    *,
    executor: str = "process",
    jobs: int | None = None,
    address: str | None = None,
    retry_crashed: bool = False,
    on_start: Callable[[int, int], None] | None = None,
    on_record: Callable[[Record], None] | None = None,
    mp_context: str = "forkserver",
    timeout: float | None = None,
    reuse_workers: bool = False,
) -> list[Record]:
    """Run the tasks that have no record in ``out/results.json`` yet, and return all of them.

    Each record is saved as soon as its task ends: an interrupted run keeps what it
    finished, and a rerun with the same folder does only the rest. One run at a time per
    folder: a second one is refused while the first holds ``out/.lock``.

    Args:
        tasks: The suite (:func:`cyjplan.bench.build_suite`).
        out: The output folder (``results.json`` goes there).
        executor: ``"process"``, ``"ray"`` or ``"serial"`` (module docstring).
        jobs: Tasks run at once (default: the machine's CPU count); with ``ray`` and an
            ``address``, the cluster's CPUs decide instead.
        address: The Ray cluster to use (``"auto"``, ``"ray://host:10001"``, ...); default:
            a local Ray started for this run.
        retry_crashed: Run again the tasks whose record is a crash.
        on_start: Called once with (tasks to run, tasks already recorded).
        on_record: Called with each new record, as it arrives.
        mp_context: Start method of the process executor's workers (``"forkserver"``: each
            a fork of a server that imported the modules and loaded the hand once,
            :mod:`~cyjplan.bench.warm`; ``"spawn"``: a new interpreter each; ``"fork"``
            shares this process's state, as tests may need, and reuses the workers).
        timeout: Wall-time bound of each task [s] (None: unbounded): a task past it fails
            as a timeout in the stage it was in (:mod:`cyjplan.bench.timeout`).
        reuse_workers: Let each worker run many tasks, keeping its caches (module
            docstring); default: a fresh process per task.

    Returns:
        The records of ``tasks``, in their order.

    Raises:
        UnknownName: An unknown executor.
        InvalidInput: ``jobs`` < 1, ``address`` without Ray, an unreadable results file,
            another run using ``out`` (:func:`cyjplan.bench.lock.folder_lock`).
        MissingExtra: The Ray executor without Ray installed.
    """
    from ..exceptions import UnknownName

    if executor not in _RUNNERS:
        raise UnknownName("executor", executor, EXECUTORS)
    jobs = jobs if jobs is not None else (os.cpu_count() or 1)
    if jobs < 1:
        raise InvalidInput(f"jobs must be >= 1, got {jobs}")
    if timeout is not None and not timeout > 0:
        raise InvalidInput(f"the task timeout must be > 0 s, got {timeout}")
    if address is not None and executor != "ray":
        raise InvalidInput("--address is the Ray cluster's: use it with --executor ray")
    out = Path(out)
    with folder_lock(out):
        results = Results(out / RESULTS)
        if retry_crashed:
            results.remove([t.id for t in tasks if t.id in results and results[t.id].crashed])
        todo = [t for t in dict.fromkeys(tasks) if t.id not in results]
        if on_start is not None:
            on_start(len(todo), len(tasks) - len(todo))
        if todo:
            records = _RUNNERS[executor](todo, min(jobs, len(todo)), out, address=address,
                                         mp_context=mp_context, timeout=timeout,
                                         reuse_workers=reuse_workers)
            for record in records:
                results.add(record)
                if on_record is not None:
                    on_record(record)
    return [results[t.id] for t in tasks]

