"""The benchmark's tasks: :class:`Task` and the suites :func:`build_suite` makes.

A task is one run of the pipeline on one item:

- ``grasp``: a posture on an object with a seed: grasp -> motion -> schedule -> MuJoCo;
- ``gesture``: one of the 32 flexed/extended digit combinations (``"01100"``, thumb..little):
  motion -> schedule -> executed path;
- ``kapandji``: one of the 10 positions of the Kapandji opposition test (IK).

The **real set** (``object_set="real"``, :func:`real_tasks`) is one grasp per (object,
natural posture) of :mod:`cyjplan.objects.real_set`; its quick suite is :data:`QUICK_REAL`.

The **full suite** is every posture of :func:`cyjplan.taxonomy.postures` on its canonical
object for each seed, the 32 combinations and the 10 Kapandji positions. The **quick suite**
(:data:`QUICK_GRASPS`, :data:`QUICK_GESTURES`, all 10 Kapandji positions) runs in about 15 s
on 2 cores from a cold start.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, replace

from ..exceptions import InvalidInput, UnknownName

KINDS = ("grasp", "gesture", "kapandji")
"""The task kinds, in the order a suite lists them."""

OBJECT_SETS = ("canonical", "real")
"""The object sets: the catalogue's objects (each posture on its own) and the real set
(:mod:`cyjplan.objects.real_set`: household meshes, each with its natural postures)."""

QUICK_GRASPS: tuple[tuple[str, str, int], ...] = (
    ("sphere_40mm", "schlesinger/three-finger-pinch", 0),
)
"""The quick suite's grasps: (object, posture, seed): one that goes through MuJoCo in 5-15 s
(the 550 ml bottle's cylindrical grasp, the demo's, spends 25-80 s planning its motion)."""

QUICK_REAL: tuple[tuple[str, str], ...] = (
    ("lemon", "cutkosky/14-tripod"),
    ("foam_die", "cutkosky/13-precision-sphere"),
    ("can", "schlesinger/cylindrical"),
)
"""The quick real set: (object, posture) pairs of :mod:`cyjplan.objects.real_set`."""

QUICK_GESTURES = ("01000", "01100", "11111")
"""The quick suite's gestures: index flexed, index and middle flexed, the fist."""

KAPANDJI_POSITIONS = tuple(range(1, 11))
"""The Kapandji test's positions."""


@dataclass(frozen=True)
class Task:
    """One item of a benchmark suite.

    Attributes:
        kind: ``"grasp"``, ``"gesture"`` or ``"kapandji"``.
        name: The posture id (grasp), the gesture's bit string (gesture) or the position
            ``"1"`` .. ``"10"`` (kapandji).
        object: The catalog object (grasp), else None.
        seed: The seed of the grasp's starts and the object's placement in MuJoCo (grasp),
            else None: gestures and the Kapandji test draw nothing at random.
        object_set: Where ``object`` comes from: ``"canonical"`` (the catalogue,
            :func:`cyjplan.objects.load`) or ``"real"``
            (:func:`cyjplan.objects.real_set.load_real`).
        candidates: Grasp candidates the task may try (grasp): 1 is the single-shot
            pipeline; more runs :func:`cyjplan.plan_grasp_motion` with ``validate=True``
            (:mod:`cyjplan.bench.candidates`).
    """

    kind: str
    name: str
    object: str | None = None
    seed: int | None = None
    object_set: str = "canonical"
    candidates: int = 1

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise UnknownName("task kind", self.kind, KINDS)
        if self.object_set not in OBJECT_SETS:
            raise UnknownName("object set", self.object_set, OBJECT_SETS)
        if self.object_set != "canonical" and self.kind != "grasp":
            raise InvalidInput(f"a {self.kind} task has no object set, got {self.object_set!r}")
        if (self.kind == "grasp") != (self.object is not None and self.seed is not None):
            raise InvalidInput(
                f"a {self.kind} task {'needs' if self.kind == 'grasp' else 'takes no'} object "
                f"and seed, got object={self.object!r}, seed={self.seed!r}"
            )
        if self.seed is not None and self.seed < 0:
            raise InvalidInput(f"seeds are >= 0, got {self.seed}")
        check_candidates(self.candidates)
        if self.candidates != 1 and self.kind != "grasp":
            raise InvalidInput(f"a {self.kind} task has no grasp candidates, got "
                               f"{self.candidates}")

    @property
    def id(self) -> str:
        """Its record's key: ``grasp/OBJECT/POSTURE/seedN``, ``gesture/NAME``, ``kapandji/N``.

        A real-set grasp's key starts with ``real/`` instead of ``grasp/``; a grasp with
        ``K`` > 1 candidates ends with ``/kK`` (a folder keeps each mode's records apart).
        """
        if self.kind == "grasp":
            prefix = "grasp" if self.object_set == "canonical" else self.object_set
            mode = f"/k{self.candidates}" if self.candidates != 1 else ""
            return f"{prefix}/{self.object}/{self.name}/seed{self.seed}{mode}"
        return f"{self.kind}/{self.name}"


def check_candidates(count: object) -> int:
    """``count`` if it is a valid number of grasp candidates (an integer >= 1).

    Raises:
        InvalidInput: It is not.
    """
    if isinstance(count, bool) or not isinstance(count, int) or count < 1:
        raise InvalidInput(f"the number of grasp candidates (--candidates) must be an integer "
                           f">= 1 (1: the single-shot pipeline), got {count!r}")
    return count


def parse_seeds(text: str) -> tuple[int, ...]:
    """Seeds from ``"0"``, ``"0,1,5"`` or ``"0-3"`` (inclusive ranges), in the order given.

    Raises:
        InvalidInput: Not a list of non-negative integers and ranges.
    """
    seeds: list[int] = []
    for part in (p.strip() for p in text.split(",")):
        try:
            if "-" in part[1:]:
                first, last = (int(v) for v in part.split("-", 1))
                if last < first:
                    raise ValueError
                seeds.extend(range(first, last + 1))
            else:
                seeds.append(int(part))
        except ValueError:
            raise InvalidInput(
                f"bad seeds {text!r}: give integers >= 0 and ranges, e.g. '0', '0,1', '0-3'"
            ) from None
    if any(s < 0 for s in seeds):
        raise InvalidInput(f"bad seeds {text!r}: seeds are >= 0")
    return tuple(dict.fromkeys(seeds))


def split_names(values: Iterable[str] | None) -> tuple[str, ...] | None:
    """Names given as repeated options and/or comma-separated (``a,b --x c``); None stays None."""
    if values is None:
        return None
    names = [n.strip() for v in values for n in v.split(",") if n.strip()]
    return tuple(dict.fromkeys(names)) if names else None


def build_suite(
    *,
    quick: bool = False,
    objects: Sequence[str] | None = None,
    postures: Sequence[str] | None = None,
    seeds: Sequence[int] | None = None,
    kinds: Sequence[str] | None = None,
    object_set: str = "canonical",
    candidates: int = 1,
) -> list[Task]:
    """The tasks of a benchmark run, grasps first (the longest), each once.

    Args:
        object_set: ``"canonical"`` (the catalogue, gestures and Kapandji) or ``"real"``:
            one grasp per (object, natural posture) of the real set (:func:`real_tasks`;
            ``objects``, ``postures``, ``seeds`` and ``quick`` apply to it, ``kinds`` must
            be absent or ``grasp``).
        quick: The quick suite (module docstring) instead of the full one; it takes no
            ``objects`` or ``postures``.
        objects: Only grasps of these catalog objects: with ``postures``, every posture on
            every object (a posture on another object than its canonical one is allowed:
            its failure is information); alone, the postures whose canonical object it is.
        postures: Only these postures (on their canonical objects, unless ``objects``).
        seeds: Seeds of every grasp (default ``(0,)``; the quick suite's own seed when not
            given).
        kinds: Task kinds to include (default: all; only ``grasp`` when ``objects`` or
            ``postures`` restrict the grasps).
        candidates: Grasp candidates each grasp task may try (:attr:`Task.candidates`).

    Raises:
        UnknownName: An unknown object, posture or kind (the message lists the valid ones).
        InvalidInput: ``quick`` with ``objects`` or ``postures``, a negative seed, K < 1,
            or an empty suite.
    """
    from ..gestures import COMBINATIONS
    from ..objects import catalog_entry
    from ..taxonomy import posture as get_posture
    from ..taxonomy import postures as all_postures

    check_candidates(candidates)
    if object_set != "canonical":
        _check_grasp_set(object_set, kinds)
        real = real_tasks(quick=quick, objects=objects, postures=postures, seeds=seeds)
        return [replace(t, candidates=candidates) for t in real]
    if quick and (objects or postures):
        raise InvalidInput("--quick is a fixed subset: drop it, or drop --objects/--postures")
    for kind in (k for k in kinds or () if k not in KINDS):
        raise UnknownName("task kind", kind, KINDS)
    for name in objects or ():
        catalog_entry(name)  # raises UnknownName
    chosen = [get_posture(p) for p in postures] if postures else list(all_postures())
    kinds = kinds if kinds is not None else ("grasp",) if objects or postures else KINDS
    if seeds is not None and any(s < 0 for s in seeds):
        raise InvalidInput(f"seeds are >= 0, got {list(seeds)}")

    grasps: list[tuple[str, str]] = []
    if quick:
        grasps = [(obj, posture) for obj, posture, _ in QUICK_GRASPS]
    elif objects and postures:
        grasps = [(obj, p.id) for obj in objects for p in chosen]
    else:
        grasps = [(p.object, p.id) for p in chosen if not objects or p.object in objects]
        if objects and not grasps:
            raise InvalidInput(
                f"no posture has {', '.join(objects)} as its canonical object; name the "
                "postures too (--postures) to try them on it"
            )
    tasks: list[Task] = []
    if "grasp" in kinds:
        for obj, posture in grasps:
            default = [s for o, p, s in QUICK_GRASPS if (o, p) == (obj, posture)] if quick else [0]
            for seed in seeds if seeds is not None else default:
                tasks.append(Task("grasp", posture, obj, seed, candidates=candidates))
    if "gesture" in kinds:
        tasks += [Task("gesture", name) for name in (QUICK_GESTURES if quick else COMBINATIONS)]
    if "kapandji" in kinds:
        tasks += [Task("kapandji", str(p)) for p in KAPANDJI_POSITIONS]
    if not tasks:
        raise InvalidInput("the suite is empty: check --kinds, --objects, --postures, --seeds")
    return list({t.id: t for t in tasks}.values())


def _check_grasp_set(object_set: str, kinds: Sequence[str] | None) -> None:
    """Refuse an unknown object set, or kinds other than grasps for a grasp-only set."""
    if object_set not in OBJECT_SETS:
        raise UnknownName("object set", object_set, OBJECT_SETS)
    if kinds is not None and tuple(kinds) != ("grasp",):
        raise InvalidInput(f"the {object_set} set has only grasp tasks: drop --kinds")


def real_tasks(
    *,
    quick: bool = False,
    objects: Sequence[str] | None = None,
    postures: Sequence[str] | None = None,
    seeds: Sequence[int] | None = None,
) -> list[Task]:
    """The real set's grasp tasks: each object with each of its natural postures.

    Args:
        quick: Only :data:`QUICK_REAL` (it takes no ``objects`` or ``postures``).
        objects: Only these objects of the set.
        postures: Only these postures: of each object's natural ones, or, with ``objects``,
            these postures on each of them (a failure is then information).
        seeds: Seeds of every grasp (default ``(0,)``).

    Raises:
        UnknownName: An object not in the real set, or an unknown posture.
        InvalidInput: ``quick`` with ``objects`` or ``postures``, a negative seed, or an
            empty suite.
    """
    from ..objects.real_set import real_object, real_objects
    from ..taxonomy import posture as get_posture

    if quick and (objects or postures):
        raise InvalidInput("--quick is a fixed subset: drop it, or drop --objects/--postures")
    if seeds is not None and any(s < 0 for s in seeds):
        raise InvalidInput(f"seeds are >= 0, got {list(seeds)}")
    chosen = [get_posture(p).id for p in postures or ()]  # raises UnknownName
    if quick:
        pairs = list(QUICK_REAL)
    else:
        entries = [real_object(n) for n in objects] if objects else list(real_objects())
        if objects and chosen:
            pairs = [(e.name, p) for e in entries for p in chosen]
        else:
            pairs = [(e.name, p) for e in entries for p in e.postures
                     if not chosen or p in chosen]
    tasks = [Task("grasp", posture, name, seed, object_set="real")
             for name, posture in pairs for seed in (seeds if seeds is not None else (0,))]
    if not tasks:
        raise InvalidInput("the suite is empty: no object of the real set has these postures "
                           "(name the objects too, --objects, to try them anyway)")
    return list({t.id: t for t in tasks}.values())
