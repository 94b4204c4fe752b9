"""Batch benchmark: plan -> motion -> schedule -> MuJoCo over a suite (``cyjplan bench``).

:mod:`~cyjplan.bench.suite` makes the tasks (:class:`Task`, :func:`build_suite`),
:mod:`~cyjplan.bench.pipeline` runs one (:func:`run_task`), :mod:`~cyjplan.bench.runner` runs a
suite on an executor with a resumable ``results.json`` (:func:`run_suite`),
:mod:`~cyjplan.bench.records` is that file (:class:`Record`, :class:`Results`) and
:mod:`~cyjplan.bench.summary` writes the Markdown summary, the paper comparison and plots;
:mod:`~cyjplan.bench.causes` names why each grasp failed (the per-object table, the
histogram) and :mod:`~cyjplan.bench.timeout` bounds each task's wall time.
``docs/bench.md`` describes the records and their units.
"""

from .causes import cause
from .pipeline import run_task
from .records import Record, Results
from .runner import EXECUTORS, run_suite
from .suite import KINDS, OBJECT_SETS, Task, build_suite, parse_seeds, real_tasks
from .summary import Comparison, comparison, markdown, write_summary

__all__ = [
    "EXECUTORS",
    "KINDS",
    "OBJECT_SETS",
    "Comparison",
    "Record",
    "Results",
    "Task",
    "build_suite",
    "cause",
    "comparison",
    "markdown",
    "parse_seeds",
    "real_tasks",
    "run_suite",
    "run_task",
    "write_summary",
]
