"""CPU time of one grasp-synthesis iteration, robust to a loaded machine.

Per posture (its canonical object): start 0 of ``plan_grasps``' stream (the nominal placement,
backed off), then ``GraspSynthesis.run`` for exactly ``--iterations`` QP iterations (the
tolerance set to 0 and the patience past the end, so no run stops early), repeated; prints
the least CPU time per iteration over the repeats [us] (``time.process_time``: another
process's load lengthens the wall time, much less the least CPU time) and a checksum of the
final ``q`` (hex of the sum of its absolute values), so that two versions can be compared
for speed and for the same arithmetic. Run it in two trees (``PYTHONPATH=<tree>``), one
after the other, two or three times alternating.

Run: ``python benchmarks/bench_grasp_iteration.py [--postures ID ...] [--iterations 30]
[--repeats 15]``; ``--quick``: one posture, 5 iterations, 2 repeats.
"""

from __future__ import annotations

import argparse
import dataclasses
import time
import warnings

import numpy as np

DEFAULT_POSTURES = ("cutkosky/1-large-diameter", "cutkosky/9-thumb-index-finger",
                    "cutkosky/14-tripod", "cutkosky/16-lateral-pinch", "schlesinger/cylindrical")


def iteration_time(hand, posture_id: str, iterations: int, repeats: int) -> tuple[float, str]:
    """Least CPU time per iteration [s] over ``repeats`` runs, and the final ``q``'s checksum."""
    from cyjplan.grasp.placement import perturbed
    from cyjplan.grasp.search import Z_AXIS, back_off, context
    from cyjplan.grasp.synthesis import GraspSynthesis
    from cyjplan.objects import load
    from cyjplan.taxonomy import posture

    template = posture(posture_id)
    ctx = context(hand, load(template.object), template, None, None)
    first = ctx.syntheses[0]
    start = perturbed(ctx.nominals[0], ctx.scene.obj, np.random.default_rng(0), 0,
                      spin=ctx.spin)
    start = back_off(first.distances, ctx.q0, start, ctx.direction)
    settings = dataclasses.replace(first.settings, iterations=iterations, tolerance=0.0,
                                   patience=iterations + 1)
    support = first.support.parts if first.support is not None else ()
    synthesis = GraspSynthesis(hand, first.distances.parts, template, settings, support)
    axis = Z_AXIS if ctx.across[0] else None
    best, checksum = np.inf, ""
    for _ in range(repeats):
        synthesis.distances.reset()
        began = time.process_time()
        result = synthesis.run(ctx.q0, start, axis=axis)
        best = min(best, (time.process_time() - began) / result.iterations)
        checksum = float(np.abs(result.q).sum()).hex()
    return best, checksum


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--postures", nargs="*", default=list(DEFAULT_POSTURES))
    parser.add_argument("--iterations", type=int, default=30)
    parser.add_argument("--repeats", type=int, default=15)
    parser.add_argument("--quick", action="store_true",
                        help="one posture, 5 iterations, 2 repeats")
    args = parser.parse_args()
    if args.quick:
        args.postures, args.iterations, args.repeats = ["cutkosky/14-tripod"], 5, 2
    warnings.filterwarnings("ignore")
    import cyjplan

    hand = cyjplan.load_hand()
    print(f"{'posture':34s} {'CPU/iteration [us]':>18s}  checksum of q")
    for posture_id in args.postures:
        seconds, checksum = iteration_time(hand, posture_id, args.iterations, args.repeats)
        print(f"{posture_id:34s} {1e6 * seconds:18.0f}  {checksum}", flush=True)


if __name__ == "__main__":
    main()
