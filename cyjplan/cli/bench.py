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
) -> None:
    """Run a benchmark suite: grasps (plan -> motion -> schedule -> MuJoCo), gestures, Kapandji.

    Writes OUT/results.json (one record per task; a rerun does only the missing ones),
    OUT/summary.md (with the paper's table next to ours) and plots (docs/bench.md). One run
    per OUT at a time. Ctrl-C stops it: the summary of the tasks done is written, exit 130.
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
                        kinds=split_names(kinds))
    with folder_lock(out):
        try:
            with BenchProgress(console) as progress:
                records = run_suite(suite, out, executor=executor, jobs=jobs, address=address,
                                    retry_crashed=retry_crashed, on_start=progress.on_start,
                                    on_record=progress.on_record)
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
    table = titled_table(f"{len(records)} tasks: {sum(r.success for r in records)} succeeded, "
                         f"{sum(r.crashed for r in records)} crashed", ("", "paper", "cyjplan"))
    for row in comparison(records, hand):
        table.add_row(row.what, row.paper, row.ours)
    console.print(table)
    written = write_summary(records, out, hand, wall_time)
    console.print(f"wrote {out / 'results.json'}, " + ", ".join(str(p) for p in written))
