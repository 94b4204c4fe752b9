"""The terminal display of a benchmark run: a rich progress bar and a line per finished task.

On a terminal the bar stays at the bottom with the lines above it; elsewhere (a log file, CI)
only the lines are printed, each with its count, so the output stays readable.
"""

from __future__ import annotations

from types import TracebackType

from rich.console import Console
from rich.markup import escape
from rich.progress import (
    BarColumn,
    MofNCompleteColumn,
    Progress,
    TaskID,
    TextColumn,
    TimeElapsedColumn,
    TimeRemainingColumn,
)

from .records import Record


class BenchProgress:
    """Callbacks for :func:`cyjplan.bench.run_suite` (``on_start``, ``on_record``).

    Args:
        console: Where to print.
    """

    def __init__(self, console: Console):
        self.console = console
        self.done = 0
        self.total = 0
        self._bar: Progress | None = None
        self._task: TaskID | None = None

    def __enter__(self) -> BenchProgress:
        return self

    def __exit__(self, kind: type[BaseException] | None, error: BaseException | None,
                 trace: TracebackType | None) -> None:
        if self._bar is not None:
            self._bar.stop()

    def on_start(self, todo: int, recorded: int) -> None:
        """The run starts: ``todo`` tasks to run, ``recorded`` already in results.json."""
        self.total = todo
        kept = f"; {recorded} already recorded, kept" if recorded else ""
        self.console.print(f"{todo} task(s) to run{kept}", highlight=False, soft_wrap=True)
        if todo and self.console.is_terminal:
            self._bar = Progress(TextColumn("bench"), BarColumn(), MofNCompleteColumn(),
                                 TimeElapsedColumn(), TextColumn("eta"), TimeRemainingColumn(),
                                 console=self.console)
            self._task = self._bar.add_task("bench", total=todo)
            self._bar.start()

    def on_record(self, record: Record) -> None:
        """A task ended."""
        self.done += 1
        if record.success:
            verdict = "[green]ok[/green]"
        else:
            kind = "CRASH" if record.crashed else "FAIL"
            reason = " ".join(record.failure.split())
            reason = reason if len(reason) <= 100 else reason[:97] + "..."
            verdict = f"[red]{kind}[/red] at {record.stage}: {escape(reason)}"
        width = len(str(self.total))
        self.console.print(
            f"[{self.done:{width}d}/{self.total}] {escape(record.id)} "
            f"{record.timings.get('total', 0.0):.1f} s {verdict}", highlight=False, soft_wrap=True)
        if self._bar is not None and self._task is not None:
            self._bar.advance(self._task)
