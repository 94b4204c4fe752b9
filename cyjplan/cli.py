"""The ``cyjplan`` command line (typer)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import typer
from rich.console import Console
from rich.table import Table

from .exceptions import CyjplanError
from .hand import Hand, load_hand

app = typer.Typer(add_completion=False, no_args_is_help=True, help=__doc__)
console = Console()


def joint_table(hand: Hand) -> Table:
    """The joint table: name, range [deg], coupling."""
    table = Table(title=f"{hand.spec.name}: {len(hand.joint_names)} joints, nq = {hand.nq}")
    table.add_column("joint")
    table.add_column("range [deg]", justify="right")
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


@app.command()
def info() -> None:
    """Print the hand's joint table."""
    hand = load_hand()
    console.print(joint_table(hand))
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
    """Run the main job: print the hand's tables and render it in a few poses."""
    from .render import render_poses

    hand = load_hand()
    console.print(joint_table(hand))
    distance, pair = hand.min_self_distance(hand.neutral())
    console.print(
        f"open hand: smallest self distance {distance * 1e3:.2f} mm ({pair[0]}-{pair[1]})"
    )
    path = render_poses(hand, ["open", "fist", "point", "pinch", "spread"], out / "hand.png")
    console.print(f"wrote {path}")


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
