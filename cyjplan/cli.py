"""The ``cyjplan`` command line (typer)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import typer
from rich.console import Console
from rich.table import Table

from .exceptions import CyjplanError, GraspNotFound, InvalidInput
from .hand import Hand, load_hand

app = typer.Typer(add_completion=False, no_args_is_help=True, help=__doc__)
console = Console()


def joint_table(hand: Hand) -> Table:
    """The joint table: name, range [deg], coupling."""
    table = Table(title=f"{hand.spec.name}: {len(hand.joint_names)} joints, nq = {hand.nq}")
    table.add_column("joint")
    table.add_column("range \\[deg]", justify="right")
    table.add_column("axis (joint frame)")
    table.add_column("coupling")
    for joint in hand.spec.joints:
        coupling = f"= {joint.mimic[1]:.4g} x {joint.mimic[0]}" if joint.mimic else "actuated"
        table.add_row(
            joint.name,
            f"{np.degrees(joint.lower):.1f} .. {np.degrees(joint.upper):.1f}",
            " ".join(f"{a:+.3f}" for a in joint.axis),
            coupling,
        )
    return table


def channel_table(hand: Hand) -> Table:
    """The channel table: name, kind, crossed joints, stroke, travel, max tension."""
    motors = sum(c.kind == "motor" for c in hand.channels)
    table = Table(
        title=f"{len(hand.channels)} channels: {motors} motor + {len(hand.channels) - motors} SMA",
        caption="travel: length change over the crossed joints' full ranges",
    )
    table.add_column("channel", no_wrap=True)
    table.add_column("kind")
    table.add_column("crosses")
    table.add_column("stroke \\[mm]", justify="right")
    table.add_column("travel \\[mm]", justify="right")
    table.add_column("max tension \\[N]", justify="right")
    for channel in hand.channels:
        digit = channel.name.split("_")[0]
        try:
            travel = hand.tendons.travel(channel.name)
            text = f"{travel * 1e3:.2f}"
        except InvalidInput:  # a joint range lets the tendon swing over the axis
            travel, text = math.inf, "over the axis"
        table.add_row(
            channel.name,
            channel.kind,
            " ".join(joint.removeprefix(f"{digit}_") for joint in channel.joints),
            f"{channel.stroke * 1e3:.0f}",
            text if travel <= channel.stroke else f"[red]{text}[/red]",
            f"{channel.max_tension:.2f}",
        )
    return table


@app.command()
def info() -> None:
    """Print the hand's joint table and its tendon channel table."""
    hand = load_hand()
    console.print(joint_table(hand))
    console.print(channel_table(hand))
    mass = sum(link.mass for link in hand.spec.links)
    console.print(f"total mass {mass * 1e3:.1f} g; URDF {hand.urdf_path}; MJCF {hand.mjcf_path}")


@app.command()
def render(
    pose: list[str] = typer.Option(["open"], "--pose", help="Named pose(s) to render."),
    output: Path = typer.Option(Path("hand.png"), "-o", "--output", help="PNG to write."),
    view: list[str] = typer.Option(["palmar", "side"], "--view", help="Camera view(s)."),
) -> None:
    """Render named poses of the hand to a PNG (MuJoCo offscreen)."""
    from .render import render_poses

    hand = load_hand()
    path = render_poses(hand, pose, output, views=view)
    console.print(f"wrote {path}")


@app.command()
def demo(
    out: Path = typer.Option(Path("demo"), "--out", help="Folder for the demo's files."),
) -> None:
    """Run the main job: the hand, then a cylindrical grasp of the 550 ml bottle and its motion."""
    import time

    from .grasp.planner import plan_grasp
    from .motion import plan_motion
    from .objects import load
    from .render import render_grasp, render_poses

    started = time.perf_counter()
    hand = load_hand()
    console.print(joint_table(hand))
    console.print(channel_table(hand))
    distance, pair = hand.min_self_distance(hand.neutral())
    console.print(
        f"open hand: smallest self distance {distance * 1e3:.2f} mm ({pair[0]}-{pair[1]})"
    )
    poses = render_poses(hand, ["open", "fist", "point", "spread"], out / "hand.png")
    console.print(f"wrote {poses}")
    bottle = load("bottle_550ml")
    grasp = plan_grasp(hand, bottle, "schlesinger/cylindrical")
    console.print(
        f"grasp {grasp.posture} of {bottle.name} ({bottle.mass:.2f} kg): "
        f"{len(grasp.contacts)} contacts, force closure {grasp.force_closure}, "
        f"epsilon {grasp.quality.epsilon_l1:.3f}, penetration {grasp.penetration * 1e3:.2f} mm, "
        f"holds up to {grasp.max_object_mass:.2f} kg in all 6 gravity directions, "
        f"planned in {grasp.solve_time:.2f} s"
    )
    console.print(f"wrote {render_grasp(hand, bottle, grasp, out / 'grasp.png')}")
    motion = plan_motion(hand, bottle, grasp)
    phases = list(dict.fromkeys(motion.phases))
    console.print(
        f"motion: {len(motion.times)} collision-checked samples, phases {' -> '.join(phases)}"
    )
    console.print(f"demo done in {time.perf_counter() - started:.1f} s")


@app.command()
def kapandji(
    json_path: Path | None = typer.Option(None, "--json", help="Write the results as JSON."),
    render_dir: Path | None = typer.Option(
        None, "--render", help="Folder for one PNG per position."
    ),
) -> None:
    """Solve the Kapandji opposition test (10 thumb positions) and report each."""
    import json

    from .kapandji import MAX_PENETRATION, PAD_TOLERANCE, TARGETS
    from .kapandji import kapandji as solve_kapandji

    hand = load_hand()
    results = solve_kapandji(hand)
    table = Table(title="Kapandji test: thumb_distal_pad on the target frame")
    for column in ("#", "target", "where", "pad [mm]", "min distance [mm]", "closest pair",
                   "passed"):
        table.add_column(column)
    for result in results:
        table.add_row(
            str(result.position), result.target, TARGETS[result.position].description,
            f"{result.pad_distance * 1e3:.2f}", f"{result.min_distance * 1e3:.2f}",
            "-".join(result.closest_pair), "yes" if result.passed else "[red]no[/red]",
        )
    console.print(table)
    passed = sum(r.passed for r in results)
    console.print(
        f"{passed}/{len(results)} positions (pad within {PAD_TOLERANCE * 1e3:.0f} mm, overlap "
        f"< {MAX_PENETRATION * 1e3:.0f} mm, within joint ranges)"
    )
    if json_path is not None:
        json_path.parent.mkdir(parents=True, exist_ok=True)
        json_path.write_text(json.dumps([r.as_dict() for r in results], indent=2))
        console.print(f"wrote {json_path}")
    if render_dir is not None:
        from .render import render_configurations, save_png

        for result in results:
            image = np.concatenate(
                [render_configurations(hand, [result.q], [f"Kapandji {result.position}"], view)
                 for view in ("palmar", "thumb")],
                axis=1,
            )
            save_png(image, render_dir / f"kapandji_{result.position:02d}.png")
        console.print(f"wrote {len(results)} images to {render_dir}")


@app.command()
def gestures(
    json_path: Path | None = typer.Option(None, "--json", help="Write the gestures as JSON."),
    render_dir: Path | None = typer.Option(
        None, "--render", help="Folder for the contact sheets."
    ),
) -> None:
    """Compute the 32 flexed/extended combinations and the 11 index gestures."""
    import json

    from .gestures import COMBINATIONS, INDEX_GESTURES, contact_sheet
    from .gestures import gestures as compute_gestures

    hand = load_hand()
    library = compute_gestures(hand)
    table = Table(title=f"{len(library)} gestures (bits: thumb..little, 1 = flexed)")
    for column in ("name", "description", "min self distance [mm]", "closest pair"):
        table.add_column(column)
    for name, item in library.items():
        table.add_row(name, item.description, f"{item.min_distance * 1e3:.2f}",
                      "-".join(item.closest_pair))
    console.print(table)
    free = sum(item.min_distance > 0.0 and hand.within_limits(item.q, tolerance=1e-6)
               for item in library.values())
    console.print(f"{free}/{len(library)} within joint ranges and self-collision-free")
    if json_path is not None:
        json_path.parent.mkdir(parents=True, exist_ok=True)
        json_path.write_text(
            json.dumps({name: item.as_dict() for name, item in library.items()}, indent=2)
        )
        console.print(f"wrote {json_path}")
    if render_dir is not None:
        sheet = contact_sheet(hand, render_dir / "gestures_32.png", library, COMBINATIONS)
        index = contact_sheet(hand, render_dir / "gestures_index.png", library,
                              tuple(INDEX_GESTURES), columns=6)
        console.print(f"wrote {sheet} and {index}")


@app.command()
def postures() -> None:
    """List the 22 grasp posture templates (Schlesinger and Cutkosky)."""
    from .taxonomy import postures as all_postures

    table = Table(title="grasp postures")
    for column in ("id", "kind", "thumb", "digits", "approach", "object"):
        table.add_column(column)
    for p in all_postures():
        table.add_row(p.id, p.kind, p.thumb, " ".join(p.digits), p.approach, p.object)
    console.print(table)


@app.command()
def plan(
    obj: str = typer.Argument(..., metavar="OBJECT", help="Catalog name or a mesh file."),
    posture: str = typer.Argument(..., help="Posture id, e.g. schlesinger/cylindrical."),
    seed: int = typer.Option(0, help="Random seed of the starts."),
    mass: float = typer.Option(0.2, help="Mass [kg] of a mesh file's object."),
    render_to: Path | None = typer.Option(None, "--render", help="PNG of the grasp."),
) -> None:
    """Plan a grasp of OBJECT in POSTURE and print its contacts and quality."""
    from .grasp.planner import plan_grasp
    from .objects import from_mesh, load

    hand = load_hand()
    target = from_mesh(obj, mass) if Path(obj).suffix else load(obj)
    try:
        grasp = plan_grasp(hand, target, posture, seed=seed)
    except GraspNotFound as failure:
        if render_to is not None and failure.best is not None:
            from .render import render_grasp

            path = render_grasp(hand, target, failure.best, render_to)
            console.print(f"wrote {path} (the best attempt, which fails)")
        raise
    table = Table(title=f"{grasp.posture} on {grasp.object}: {len(grasp.contacts)} contacts")
    for column in ("link", "x [mm]", "y [mm]", "z [mm]", "distance [mm]"):
        table.add_column(column)
    for c in grasp.contacts:
        table.add_row(c.link, *(f"{v * 1e3:.1f}" for v in c.position), f"{c.distance * 1e3:.2f}")
    console.print(table)
    console.print(
        f"force closure {grasp.force_closure}, epsilon (L1) {grasp.quality.epsilon_l1:.4f}, "
        f"penetration {grasp.penetration * 1e3:.2f} mm, holds up to "
        f"{grasp.max_object_mass:.3f} kg ({'feasible' if grasp.feasible else 'NOT feasible'} "
        f"for {target.mass:.3f} kg), planned in {grasp.solve_time:.2f} s"
    )
    if render_to is not None:
        from .render import render_grasp

        console.print(f"wrote {render_grasp(hand, target, grasp, render_to)}")


plot_app = typer.Typer(no_args_is_help=True, help="Figures of the tendon and actuator models.")
app.add_typer(plot_app, name="plot")


@plot_app.command("tendons")
def plot_tendons(
    output: Path = typer.Option(Path("tendons.png"), "-o", "--output", help="PNG to write."),
) -> None:
    """The paper's Fig. 9: PIP flexor length and moment arm against the PIP angle."""
    from .tendons.plots import plot_tendon_routing

    output.parent.mkdir(parents=True, exist_ok=True)
    console.print(f"wrote {plot_tendon_routing(output)}")


@plot_app.command("actuators")
def plot_actuators(
    output: Path = typer.Option(Path("actuators.png"), "-o", "--output", help="PNG to write."),
) -> None:
    """The motor and SMA module models: stroke, temperature, phase, hysteresis."""
    from .actuators.plots import plot_actuators as draw

    output.parent.mkdir(parents=True, exist_ok=True)
    console.print(f"wrote {draw(output)}")


def main() -> None:
    """Entry point of the ``cyjplan`` script: errors of cyjplan print as one line, exit 2."""
    try:
        app(standalone_mode=False)
    except CyjplanError as e:
        console.print(f"[red]error:[/red] {e}")
        raise SystemExit(2) from None
    except typer.Exit as e:
        raise SystemExit(e.exit_code) from None
    except Exception as e:  # click usage errors
        import click

        if isinstance(e, click.ClickException):
            e.show()
            raise SystemExit(e.exit_code) from None
        raise


if __name__ == "__main__":
    main()
