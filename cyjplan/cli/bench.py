"""``cyjplan bench``: a benchmark suite, its records and summary, the paper's table beside ours."""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import typer

from .common import console, titled_table

if TYPE_CHECKING:
    from ..bench.records import Record

DEFAULT_TIMEOUT = 300.0
"""Default ``--task-timeout`` [s]: :data:`cyjplan.bench.timeout.DEFAULT_TIMEOUT` (not imported
here, so that ``cyjplan --help`` stays fast)."""


def bench(
    out: Path = typer.Option(Path("bench"), "--out",
                             help="Folder for results.json, summary.md and the plots."),
    objects: list[str] | None = typer.Option(
        None, "--objects", help="Only grasps of these catalog objects (a,b or repeated)."),
    postures: list[str] | None = typer.Option(
        None, "--postures", help="Only these postures (with --objects: on each of them)."),
    seeds: str | None = typer.Option(None, "--seeds", help="Grasp seeds: 0, 0,1 or 0-3 "
                                                           "(default 0)."),
    kinds: list[str] | None = typer.Option(
        None, "--kinds", help="grasp, gesture, kapandji (default all; grasp only with "
                              "--objects/--postures)."),
    quick: bool = typer.Option(False, "--quick", help="A small subset (15 s on 2 idle cores, "
                                                      "about a minute on busy ones)."),
    jobs: int = typer.Option(os.cpu_count() or 1, "--jobs", help="Tasks run at once."),
    executor: str = typer.Option("process", "--executor", help="process, ray or serial."),
    address: str | None = typer.Option(
        None, "--address", help="Ray cluster to use (default: a local Ray)."),
    retry_crashed: bool = typer.Option(False, "--retry-crashed",
                                       help="Run again the tasks recorded as crashed."),
    object_set: str = typer.Option(
        "canonical", "--set", help="canonical (the catalogue, gestures, Kapandji) or real "
                                   "(household meshes, objects/real: one grasp per object "
                                   "and natural posture)."),
    reuse_workers: bool = typer.Option(
        False, "--reuse-workers", help="A worker runs task after task and keeps its hand, "
                                       "object and MuJoCo scene caches (faster; default: a "
                                       "fresh process per task)."),
    candidates: int = typer.Option(
        1, "--candidates", help="Grasp candidates per grasp task: 1 is the single-shot "
                                "pipeline; K > 1 runs plan_grasp_motion(validate=True, "
                                "attempts=K) and judges its schedule on the task's seed."),
    task_timeout: float = typer.Option(
        DEFAULT_TIMEOUT, "--task-timeout",
        help="Wall-time bound of one task, in seconds; past it the task fails as a timeout "
             "in its stage."),
) -> None:
    """Run a benchmark suite: grasps (plan -> motion -> schedule -> MuJoCo), gestures, Kapandji.

    Writes OUT/results.json (one record per task; a rerun does only the missing ones),
    OUT/summary.md (the per-object table, the failure causes, the paper's table next to
    ours), OUT/summary.json and plots (docs/bench.md). One run per OUT at a time. Ctrl-C
    stops it: the summary of the tasks done is written, exit 130.
    """
    import time

    from ..bench import build_suite, parse_seeds, run_suite
    from ..bench.lock import folder_lock
    from ..bench.progress import BenchProgress
    from ..bench.records import Results
    from ..bench.runner import RESULTS
    from ..bench.suite import split_names

    started = time.perf_counter()
    suite = build_suite(quick=quick, objects=split_names(objects),
                        postures=split_names(postures),
                        seeds=parse_seeds(seeds) if seeds is not None else None,
                        kinds=split_names(kinds), object_set=object_set,
                        candidates=candidates)
    with folder_lock(out):
        try:
            with BenchProgress(console) as progress:
                records = run_suite(suite, out, executor=executor, jobs=jobs, address=address,
                                    retry_crashed=retry_crashed, on_start=progress.on_start,
                                    on_record=progress.on_record, timeout=task_timeout,
                                    reuse_workers=reuse_workers)
        except KeyboardInterrupt:
            done = Results(out / RESULTS)
            records = [done[t.id] for t in suite if t.id in done]
            console.print(f"[yellow]interrupted:[/yellow] {len(records)} of {len(suite)} "
                          "tasks recorded; run again with the same --out for the rest")
            _report(records, out, time.perf_counter() - started)
            raise typer.Exit(130) from None
        _report(records, out, time.perf_counter() - started)


def _report(records: Sequence[Record], out: Path, wall_time: float) -> None:
    """Print the paper's table beside ours; write the summary and its plots."""
    from ..bench import comparison, write_summary
    from ..hand import load_hand

    hand = load_hand()
    title = (f"{len(records)} tasks: {sum(r.success for r in records)} succeeded, "
             f"{sum(r.crashed for r in records)} crashed")
    if any(r.object_set == "canonical" for r in records):
        table = titled_table(title, ("", "paper", "cyjplan"))
        for row in comparison(records, hand):
            table.add_row(row.what, row.paper, row.ours)
        console.print(table)
    _print_outcomes(records, title)
    written = write_summary(records, out, hand, wall_time)
    console.print(f"wrote {out / 'results.json'}, " + ", ".join(str(p) for p in written))


def _print_outcomes(records: Sequence[Record], title: str) -> None:
    """The per-object table and the failure-cause histogram of the grasp tasks."""
    from ..bench.causes import histogram, mode, pair_rows

    rows = pair_rows(records)
    if not rows:
        return
    searched = any(row.tried is not None for row in rows)
    table = titled_table(f"grasps per object ({title}; {mode(records)})",
                         ("object", "posture", "seed", "result", "cause",
                          *(("tried",) if searched else ()), "time [s]"))
    for row in rows:
        tried = (str(row.tried if row.tried is not None else ""),) if searched else ()
        table.add_row(row.object, row.posture, str(row.seed), row.result, row.cause, *tried,
                      f"{row.time:.1f}")
    console.print(table)
    causes = histogram(records)
    if causes:
        table = titled_table("failure causes", ("cause", "tasks"))
        for name, count in causes:
            table.add_row(name, str(count))
        console.print(table)
