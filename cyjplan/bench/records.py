"""What one task found (:class:`Record`) and the ``results.json`` keeping them (:class:`Results`).

``results.json`` holds one record per task id, sorted by id; it is rewritten (atomically)
after every finished task, so an interrupted run keeps what it finished and a rerun in the
same folder runs only the tasks without a record (``docs/bench.md``).

Units: SI ([m], [rad], [s], [kg]); every field says its unit.
"""

from __future__ import annotations

import json
import math
import os
import tempfile
from collections.abc import Iterable, Iterator, Mapping
from dataclasses import MISSING, asdict, dataclass, field, fields
from importlib import metadata
from pathlib import Path
from typing import Any

from ..exceptions import InvalidInput

FORMAT = "cyjplan-bench"
VERSION = 1


def cyjplan_version() -> str:
    """The version of the installed cyjplan (its package metadata); ``"unknown"`` if none."""
    try:
        return metadata.version("cyjplan")
    except metadata.PackageNotFoundError:
        return "unknown"


def json_ready(value: Any) -> Any:
    """``value`` as JSON would give it back: tuples as lists, non-finite floats as None."""
    if isinstance(value, Mapping):
        return {str(k): json_ready(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [json_ready(v) for v in value]
    if hasattr(value, "item") and callable(value.item):  # numpy scalars
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


@dataclass(frozen=True)
class Record:
    """The outcome of one task (``docs/bench.md`` lists the fields with examples).

    Attributes:
        id: The task's id (:attr:`cyjplan.bench.Task.id`).
        kind: ``"grasp"``, ``"gesture"`` or ``"kapandji"``.
        name: Posture id, gesture bit string or Kapandji position.
        object: The catalog object (grasps), else None.
        seed: The seed (grasps), else None.
        object_set: ``"canonical"`` (the catalogue) or ``"real"`` (the real set).
        timeout: The task's wall-time bound [s], or None.
        success: Every stage passed.
        stage: ``"done"``, or the stage where it stopped: ``grasp``, ``motion``,
            ``schedule``, ``sim`` (grasps), ``motion``, ``schedule`` (gestures), ``ik``
            (Kapandji); ``setup`` before the first, ``worker`` when its process died.
        failure: Why it stopped, in words (``""`` on success).
        crashed: It raised an error that is not a :class:`cyjplan.CyjplanError` (a bug), or
            its worker process died.
        traceback: The traceback of a crash, else None.
        grasp_failure: Why no grasp was found (:class:`cyjplan.exceptions.GraspFailure`
            value), when the grasp stage failed so.
        quality: The grasp's Ferrari-Canny epsilon (L1, soft-finger contacts) [-]: of the
            grasp, or of the best attempt when no grasp passed its checks.
        force_closure: Whether the grasp's contacts reach force closure.
        penetration: The grasp's deepest hand-object overlap (python-fcl, real mesh) [m].
        max_object_mass: The largest mass the grasp's tendons hold [kg].
        makespan_ratio: The schedule's duration over its lower bound [-].
        schedule: The schedule: ``events``, ``duration`` [s], ``lower_bound`` [s],
            ``phase_ratio`` [-], ``violations`` (rule names), and its executed path's
            check: ``executed_passed``, ``executed_error`` (largest final joint error [rad]),
            ``executed_worst_joint``, ``executed_min_distance`` (smallest self distance [m]).
        sim: The MuJoCo validation (grasps): :meth:`cyjplan.sim.SimReport.as_dict` without
            its wall-clock fields (those are in ``timings``); ``directions`` has the six
            gravity directions' results.
        kapandji: The Kapandji position's checks: ``target``, ``pad_distance`` [m],
            ``normal_angle`` [rad], ``min_distance`` [m], ``within_limits``.
        search: A grasp task with more than one candidate (:mod:`cyjplan.bench.candidates`):
            ``candidates`` (K), ``order``, ``planner_sim_seed``, ``planned``, ``satisfied``
            (candidates whose grasp satisfied the template), ``tried`` (candidates run
            through motion, schedule and the planner's MuJoCo check), ``planner_held``,
            ``judge_failed`` (the planner's check held, the judge's run on the task's seed
            did not), ``chosen`` (the candidate returned, or None), ``attempts`` (each
            candidate's ``index``, ``stage``, ``reason``, ``robustness``, ``seconds`` [s],
            ``planner_sim``); absent (None) for the single-shot pipeline.
        warnings: Python warnings raised while the task ran (unique messages).
        timings: Wall-clock time of each stage that ran and ``total`` [s]; for a MuJoCo
            run also ``sim_real_time_factor`` (simulated over wall time, [-]). The only
            fields that differ between two runs of the same task.
    """

    id: str
    kind: str
    name: str
    object: str | None
    seed: int | None
    success: bool
    stage: str
    failure: str = ""
    crashed: bool = False
    traceback: str | None = None
    object_set: str = "canonical"
    timeout: float | None = None
    grasp_failure: str | None = None
    quality: float | None = None
    force_closure: bool | None = None
    penetration: float | None = None
    max_object_mass: float | None = None
    makespan_ratio: float | None = None
    schedule: Mapping[str, Any] | None = None
    sim: Mapping[str, Any] | None = None
    kapandji: Mapping[str, Any] | None = None
    warnings: tuple[str, ...] = ()
    timings: Mapping[str, float] = field(default_factory=dict)
    search: Mapping[str, Any] | None = None

    def as_dict(self) -> dict[str, Any]:
        """The record as it is stored in ``results.json`` (no ``search`` key when None)."""
        out = json_ready(asdict(self))
        if out["search"] is None:
            del out["search"]
        return out

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> Record:
        """Read a record written by :meth:`as_dict`.

        Raises:
            InvalidInput: A field is missing or unknown.
        """
        names = {f.name for f in fields(cls)}
        unknown = set(data) - names
        missing = {f.name for f in fields(cls)
                   if f.default is MISSING and f.default_factory is MISSING}
        if unknown or missing - set(data):
            raise InvalidInput(
                f"not a bench record: unknown fields {sorted(unknown)}, missing "
                f"{sorted(missing - set(data))}"
            )
        values = dict(data)
        values["warnings"] = tuple(values.get("warnings", ()))
        return cls(**values)

    def outcome(self) -> dict[str, Any]:
        """Everything but the timings and the time bound: equal for two runs of a task.

        Two runs of the same task and seed give equal outcomes when both end within their
        bounds, whichever executor ran them.
        """
        out = self.as_dict()
        del out["timings"], out["timeout"]
        return out



class Results:
    """The ``results.json`` of a benchmark folder: records by task id.

    Args:
        path: The file (created on the first :meth:`add`).

    Raises:
        InvalidInput: The file exists but is not a bench results file.
    """

    def __init__(self, path: str | Path):
        self.path = Path(path)
        self._records: dict[str, Record] = {}
        if self.path.exists():
            try:
                document = json.loads(self.path.read_text())
            except (OSError, json.JSONDecodeError) as error:
                raise InvalidInput(f"cannot read {self.path}: {error}") from error
            if not isinstance(document, dict) or document.get("format") != FORMAT:
                raise InvalidInput(
                    f"{self.path} is not a cyjplan bench results file (no "
                    f"'format': '{FORMAT}'); choose another --out folder"
                )
            for item in document.get("records", []):
                record = Record.from_dict(item)
                self._records[record.id] = record

    def __contains__(self, task_id: object) -> bool:
        return task_id in self._records

    def __getitem__(self, task_id: str) -> Record:
        return self._records[task_id]

    def __iter__(self) -> Iterator[Record]:
        return iter(sorted(self._records.values(), key=lambda r: r.id))

    def __len__(self) -> int:
        return len(self._records)

    def add(self, record: Record) -> None:
        """Keep (or replace) a record and rewrite the file."""
        self._records[record.id] = record
        self.save()

    def remove(self, task_ids: Iterable[str]) -> None:
        """Forget these records (so a run does them again) and rewrite the file."""
        for task_id in task_ids:
            self._records.pop(task_id, None)
        self.save()

    def save(self) -> Path:
        """Write the file atomically (a crash mid-write leaves the previous one)."""
        self.path.parent.mkdir(parents=True, exist_ok=True)
        document = {
            "format": FORMAT,
            "version": VERSION,
            "cyjplan": cyjplan_version(),
            "units": "SI: m, rad, s, kg (docs/bench.md)",
            "records": [r.as_dict() for r in self],
        }
        text = json.dumps(document, indent=1, allow_nan=False) + "\n"
        # A temporary file of this writer's own in the same folder, then one rename: a
        # reader sees the old file or the new one, and two writers never share a name.
        handle, temporary = tempfile.mkstemp(dir=self.path.parent, prefix=self.path.name + ".",
                                             suffix=".tmp")
        try:
            with os.fdopen(handle, "w") as file:
                file.write(text)
            mode = self.path.stat().st_mode & 0o777 if self.path.exists() else 0o644
            os.chmod(temporary, mode)  # mkstemp makes it 0600
            os.replace(temporary, self.path)
        except BaseException:
            Path(temporary).unlink(missing_ok=True)
            raise
        return self.path
