"""The benchmark's report: the paper's table next to ours, Markdown tables, plots.

:func:`comparison` puts the seed paper's results (the real CYJ Hand-0) next to what cyjplan
reaches here, and says how each of ours is measured; :func:`markdown` is the whole summary;
:func:`write_summary` writes it with two plots (matplotlib, imported only inside it, Agg):
the outcome of every posture's tasks by the stage where they stopped, and the time of each
stage.
"""

from __future__ import annotations

import json
import math
import platform
from collections import Counter, defaultdict
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..hand import Hand
from .causes import SUMMARY_JSON, mode, outcome_json, outcome_section
from .records import Record, cyjplan_version, json_ready

SUMMARY = "summary.md"
POSTURE_PLOT = "success_per_posture.png"
TIME_PLOT = "timings.png"
FAILURE_WIDTH = 140
"""Characters of a failure reason shown in the summary's tables (the record has it all)."""


@dataclass(frozen=True)
class Comparison:
    """One row of the paper comparison.

    Attributes:
        what: The measure.
        paper: The paper's figure (the real hand).
        ours: cyjplan's figure.
        how: How cyjplan's figure is obtained.
    """

    what: str
    paper: str
    ours: str
    how: str


def _fraction(passed: int, run: int, total: int) -> str:
    if run == total:
        return f"{passed}/{total}"
    return f"{passed}/{run} run (of {total})" if run else f"not run (of {total})"


def _family(records: Sequence[Record], family: str) -> tuple[str, str]:
    """(figure, note) for a grasp family: postures on their canonical objects."""
    from ..taxonomy import postures

    canonical = {p.id: p.object for p in postures(family)}
    mine = [r for r in records if r.kind == "grasp" and r.object_set == "canonical"
            and canonical.get(r.name) == r.object]
    by_posture: dict[str, list[Record]] = defaultdict(list)
    for record in mine:
        by_posture[record.name].append(record)
    passed = sum(any(r.success for r in rs) for rs in by_posture.values())
    seeds = f"{sum(r.success for r in mine)}/{len(mine)} (posture, seed) runs succeeded"
    return _fraction(passed, len(by_posture), len(canonical)), seeds


def single_finger_load(hand: Hand) -> float:
    """The universal finger's fingertip capacity [N] in the paper's test posture.

    The index finger at MCP 30 deg, PIP 60 deg (DIP = k PIP), loaded normal to its distal
    phalanx (:func:`cyjplan.tendons.fingertip_capacity`).
    """
    from ..actuators.motor import OVERLOAD_CALIBRATION_POSTURE
    from ..tendons import fingertip_capacity
    from ..tendons.capacity import distal_normal

    q = hand.q_from_joints({"index_mcp": OVERLOAD_CALIBRATION_POSTURE["mcp"],
                            "index_pip": OVERLOAD_CALIBRATION_POSTURE["pip"]})
    return fingertip_capacity(hand, q, "index", distal_normal(hand, q, "index"))


def comparison(records: Sequence[Record], hand: Hand | None = None) -> tuple[Comparison, ...]:
    """The paper's table next to ours (Kapandji, gestures, Schlesinger, Cutkosky, finger load).

    Args:
        records: The run's records.
        hand: The hand, for the fingertip load (default: :func:`cyjplan.load_hand`).
    """
    from ..gestures import COMBINATIONS
    from ..hand import load_hand
    from ..units import STANDARD_GRAVITY

    kapandji = [r for r in records if r.kind == "kapandji"]
    gestures = [r for r in records if r.kind == "gesture" and r.name in COMBINATIONS]
    schlesinger, schlesinger_seeds = _family(records, "schlesinger")
    cutkosky, cutkosky_seeds = _family(records, "cutkosky")
    load = single_finger_load(hand or load_hand()) / STANDARD_GRAVITY
    mujoco = ("MuJoCo, the compiled schedule played open loop: lifted 10 cm and held under "
              "gravity in 6 directions (canonical objects; a posture counts when one of its "
              "seeds succeeds): ")
    return (
        Comparison("Kapandji test", "10/10",
                   _fraction(sum(r.success for r in kapandji), len(kapandji), 10),
                   "IK of the thumb pad on each target: within 2 mm, overlap < 1 mm, within "
                   "the joint ranges (kinematics; no MuJoCo run)"),
        Comparison("gestures (flexed/extended combinations)", "32/32",
                   _fraction(sum(r.success for r in gestures), len(gestures), 32),
                   "motion -> actuator schedule -> executed path (tendon equilibrium) ends at "
                   "the gesture within tolerance, collision-free, schedule safe (no MuJoCo run: "
                   "it judges a grasped object)"),
        Comparison("Schlesinger grasps", "5/6", schlesinger, mujoco + schlesinger_seeds),
        Comparison("Cutkosky grasps", "9/16", cutkosky, mujoco + cutkosky_seeds),
        Comparison("single-finger load", "1.2 kgf", f"{load:.2f} kgf",
                   "tendon statics LP (not simulated) in the paper's test posture; the "
                   "motor overload tension is calibrated to the 1.5 kgf that burned the "
                   "paper's motor there, so this is not an independent figure"),
    )


def _number(value: float | None, scale: float = 1.0, digits: int = 2) -> str:
    if value is None or not math.isfinite(value):
        return "-"
    text = f"{value * scale:.{digits}f}"
    return text.lstrip("-") if float(text) == 0.0 else text  # no "-0.00"


def _short(text: str) -> str:
    text = " ".join(text.split()).replace("|", "/")
    return text if len(text) <= FAILURE_WIDTH else text[: FAILURE_WIDTH - 3] + "..."


def _result(record: Record) -> str:
    if record.success:
        return "ok"
    return "CRASH" if record.crashed else "FAIL"


def _table(header: Sequence[str], rows: Sequence[Sequence[str]]) -> list[str]:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(row) + " |" for row in rows]
    return lines


def _directions(record: Record) -> str:
    if not record.sim:
        return "-"
    directions = record.sim.get("directions") or []
    if not directions:
        return "not lifted" if not record.sim.get("lifted") else "-"
    required = [d for d in directions if d["required"]]
    return f"{sum(d['passed'] for d in required)}/{len(required)}"


def timing_rows(records: Sequence[Record]) -> list[tuple[str, str, list[float]]]:
    """(kind, stage, times [s]) of every stage that ran, pipeline order."""
    order = ("grasp", "motion", "schedule", "sim", "judge", "ik", "total")
    rows = []
    for kind in ("grasp", "gesture", "kapandji"):
        mine = [r for r in records if r.kind == kind]
        for stage in order:
            times = [r.timings[stage] for r in mine if stage in r.timings]
            if times:
                rows.append((kind, stage, times))
    return rows


def markdown(records: Sequence[Record], hand: Hand | None = None, wall_time: float | None = None,
             plots: Sequence[str] = ()) -> str:
    """The summary as Markdown: counts, the paper comparison, one table per kind, timings.

    Args:
        records: The run's records.
        hand: The hand, for the fingertip load (default: loaded).
        wall_time: The run's wall time [s], if known.
        plots: Picture files (relative to the summary) to show at the end.
    """
    lines = _header(records, wall_time)
    lines += ["", "## Compared with the paper", ""]
    lines += _table(("", "paper (the real hand)", "cyjplan (here)", "how cyjplan's figure is "
                     "measured"),
                    [(c.what, c.paper, c.ours, c.how) for c in comparison(records, hand)])
    for section in (outcome_section, _grasp_section, _gesture_section, _kapandji_section,
                    _timing_section, _crash_section):
        lines += section(records)
    if plots:
        lines += ["", "## Plots", ""]
        lines += [f"![{Path(p).stem}]({p})" for p in plots]
    return "\n".join(lines).rstrip() + "\n"


def _header(records: Sequence[Record], wall_time: float | None) -> list[str]:
    """The title and the run's counts, versions and times."""
    counts = Counter(_result(r) for r in records)
    run = f"; this run's wall time {wall_time:.1f} s" if wall_time is not None else ""
    return ["# cyjplan bench", "", (
        f"{len(records)} tasks: {counts['ok']} succeeded, {counts['FAIL']} failed, "
        f"{counts['CRASH']} crashed. cyjplan {cyjplan_version()}, Python "
        f"{platform.python_version()}, {platform.machine()}; task time "
        f"{sum(r.timings.get('total', 0.0) for r in records):.1f} s in all{run}. Units: the "
        "records are SI (m, rad, s, kg); tables print mm and deg."
    ), *(["", f"Grasp mode: {mode(records)}."] if any(r.kind == "grasp" for r in records)
         else [])]


def _grasp_section(records: Sequence[Record]) -> list[str]:
    """One row per grasp task, then why the failed ones stopped."""
    grasps = [r for r in records if r.kind == "grasp"]
    if not grasps:
        return []
    lines = ["", "## Grasps", "",
             "grasp -> motion -> schedule -> MuJoCo; *stopped at* is the stage that failed.", ""]
    lines += _table(
        ("posture", "object", "seed", "result", "stopped at", "epsilon", "penetration [mm]",
         "holds [kg]", "makespan ratio", "gravity tests passed", "time [s]"),
        [(r.name, str(r.object), str(r.seed), _result(r), "" if r.success else r.stage,
          _number(r.quality, digits=3), _number(r.penetration, 1e3),
          _number(r.max_object_mass), _number(r.makespan_ratio), _directions(r),
          _number(r.timings.get("total"), digits=1)) for r in grasps],
    )
    failed = [r for r in grasps if not r.success]
    if failed:
        lines += ["", "Why they stopped:", ""]
        lines += [f"- `{r.id}` ({r.stage}): {_short(r.failure)}" for r in failed]
    return lines


def _gesture_section(records: Sequence[Record]) -> list[str]:
    """One row per gesture task: its schedule's executed path."""
    gestures = [r for r in records if r.kind == "gesture"]
    if not gestures:
        return []
    lines = ["", "## Gestures", "", "motion -> schedule -> executed path (no MuJoCo: no object).",
             ""]
    return lines + _table(
        ("gesture", "result", "makespan ratio", "executed final error [deg]",
         "min self distance [mm]", "time [s]", "why not"),
        [(r.name, _result(r), _number(r.makespan_ratio, digits=3),
          _number((r.schedule or {}).get("executed_error"), 180.0 / math.pi),
          _number((r.schedule or {}).get("executed_min_distance"), 1e3),
          _number(r.timings.get("total")), _short(r.failure)) for r in gestures],
    )


def _kapandji_section(records: Sequence[Record]) -> list[str]:
    """One row per Kapandji position."""
    kapandji = [r for r in records if r.kind == "kapandji"]
    if not kapandji:
        return []
    return ["", "## Kapandji test", ""] + _table(
        ("position", "target", "result", "pad to target [mm]", "min distance [mm]", "time [s]"),
        [(r.name, str((r.kapandji or {}).get("target", "-")), _result(r),
          _number((r.kapandji or {}).get("pad_distance"), 1e3),
          _number((r.kapandji or {}).get("min_distance"), 1e3),
          _number(r.timings.get("total"))) for r in kapandji],
    )


def _timing_section(records: Sequence[Record]) -> list[str]:
    """Median, p95 and largest time of each (kind, stage)."""
    timings = timing_rows(records)
    if not timings:
        return []
    return ["", "## Time per stage", ""] + _table(
        ("kind", "stage", "tasks", "median [s]", "p95 [s]", "max [s]"),
        [(kind, stage, str(len(t)), f"{np.median(t):.2f}", f"{np.percentile(t, 95):.2f}",
          f"{max(t):.2f}") for kind, stage, t in timings],
    )


def _crash_section(records: Sequence[Record]) -> list[str]:
    """The traceback of every crashed task."""
    crashed = [r for r in records if r.crashed]
    if not crashed:
        return []
    lines = ["", "## Crashes", ""]
    for record in crashed:
        lines += [f"### `{record.id}`", "", "```", (record.traceback or "").rstrip(), "```", ""]
    return lines


def _pyplot() -> Any:
    """The pyplot module of matplotlib, on the Agg backend (no display needed)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _save(figure: Any, path: str | Path) -> Path:
    """Lay out, write at 110 dpi and close a figure."""
    import matplotlib.pyplot as plt

    figure.tight_layout()
    path = Path(path)
    figure.savefig(path, dpi=110)
    plt.close(figure)
    return path


def plot_postures(records: Sequence[Record], path: str | Path) -> Path | None:
    """Bars per posture: its tasks by outcome (succeeded, or the stage that failed).

    Returns:
        The file written, or None when there are no grasp records.
    """
    grasps = [r for r in records if r.kind == "grasp"]
    if not grasps:
        return None
    plt = _pyplot()
    from matplotlib.ticker import MaxNLocator

    names = list(dict.fromkeys(r.name for r in grasps))
    outcomes = ("success", "sim", "schedule", "motion", "grasp", "crashed")
    colours = ("#2a9d8f", "#e9c46a", "#f4a261", "#e76f51", "#9b2226", "#555555")
    counts = {o: np.zeros(len(names)) for o in outcomes}
    for record in grasps:
        outcome = "success" if record.success else "crashed" if record.crashed else record.stage
        counts[outcome if outcome in counts else "crashed"][names.index(record.name)] += 1
    figure, axes = plt.subplots(figsize=(9.5, 0.32 * len(names) + 1.4))
    left = np.zeros(len(names))
    for outcome, colour in zip(outcomes, colours, strict=True):
        label = "succeeded" if outcome == "success" else (
            "crashed" if outcome == "crashed" else f"failed at {outcome}")
        axes.barh(names, counts[outcome], left=left, color=colour, label=label)
        left += counts[outcome]
    axes.invert_yaxis()
    axes.set_xlabel("tasks (seeds x objects)")
    axes.xaxis.set_major_locator(MaxNLocator(integer=True))
    axes.set_title("grasps: outcome per posture (MuJoCo success, or the stage that failed)")
    axes.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, frameon=False)
    return _save(figure, path)


def plot_timings(records: Sequence[Record], path: str | Path) -> Path | None:
    """The distribution of each stage's time (log scale), one box per (kind, stage).

    Returns:
        The file written, or None when no stage ran.
    """
    rows = timing_rows(records)
    if not rows:
        return None
    import matplotlib

    plt = _pyplot()
    figure, axes = plt.subplots(figsize=(8.0, 0.4 * len(rows) + 1.4))
    data = [np.maximum(t, 1e-3) for _, _, t in rows]
    version = tuple(int(v) for v in matplotlib.__version__.split(".")[:2])
    horizontal = {"orientation": "horizontal"} if version >= (3, 10) else {"vert": False}
    axes.boxplot(data, widths=0.6, **horizontal)
    for k, times in enumerate(data, start=1):
        axes.scatter(times, np.full(len(times), k), s=8, alpha=0.6, color="#264653")
    axes.set_yticks(range(1, len(rows) + 1), [f"{kind}: {stage}" for kind, stage, _ in rows])
    axes.invert_yaxis()
    axes.set_xscale("log")
    axes.set_xlabel("wall time [s]")
    axes.set_title("time per stage and task")
    return _save(figure, path)


def write_summary(records: Sequence[Record], out: str | Path, hand: Hand | None = None,
                  wall_time: float | None = None) -> list[Path]:
    """Write ``summary.md``, ``summary.json`` and the plots into ``out``; returns the files.

    ``summary.json`` is :func:`cyjplan.bench.causes.outcome_json`.

    Args:
        records: The run's records.
        out: The folder.
        hand: The hand, for the fingertip load (default: loaded).
        wall_time: The run's wall time [s], if known.
    """
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    plots = [p for p in (plot_postures(records, out / POSTURE_PLOT),
                         plot_timings(records, out / TIME_PLOT)) if p is not None]
    summary = out / SUMMARY
    summary.write_text(markdown(records, hand, wall_time, [p.name for p in plots]))
    table = out / SUMMARY_JSON
    table.write_text(json.dumps(json_ready(outcome_json(records)), indent=1) + "\n")
    return [summary, table, *plots]
