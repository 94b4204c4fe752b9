"""The hand itself: its joint and channel tables (``info``), pictures, postures and figures."""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import typer
from rich import box
from rich.table import Table

from ..exceptions import InvalidInput
from .common import console, load_hand, titled_table

if TYPE_CHECKING:
    from ..hand import Hand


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


def info() -> None:
    """Print the hand's joint table and its tendon channel table."""
    hand = load_hand()
    console.print(joint_table(hand))
    console.print(channel_table(hand))
    mass = sum(link.mass for link in hand.spec.links)
    console.print(f"total mass {mass * 1e3:.1f} g; URDF {hand.urdf_path}; MJCF {hand.mjcf_path}")


def render(
    pose: list[str] = typer.Option(["open"], "--pose", help="Named pose(s) to render."),
    output: Path = typer.Option(Path("hand.png"), "-o", "--output", help="PNG to write."),
    view: list[str] = typer.Option(["palmar", "side"], "--view", help="Camera view(s)."),
) -> None:
    """Render named poses of the hand to a PNG (MuJoCo offscreen)."""
    from ..render import render_poses

    hand = load_hand()
    path = render_poses(hand, pose, output, views=view)
    console.print(f"wrote {path}")


def postures() -> None:
    """List the 22 grasp posture templates (Schlesinger and Cutkosky)."""
    from ..taxonomy import postures as all_postures

    console.print(posture_table(all_postures(), console.width))


#: Below this width [characters] the posture table joins its short columns (ids stay whole).
POSTURE_TABLE_WIDTH = 100


def posture_table(templates: Sequence[Any], width: int) -> Table:
    """The posture templates, one row each, for a terminal ``width`` characters wide.

    Below :data:`POSTURE_TABLE_WIDTH`, kind, thumb and approach share one column that wraps
    and digits are initials; ids are never cut.
    """
    longest = max(len(p.id) for p in templates)
    if width >= POSTURE_TABLE_WIDTH:
        table = titled_table("grasp postures",
                             ("id", "kind", "thumb", "digits", "approach", "object"))
        table.columns[0].no_wrap, table.columns[0].min_width = True, longest
        for p in templates:
            table.add_row(p.id, p.kind, p.thumb, " ".join(p.digits), p.approach, p.object)
        return table
    table = Table(title="grasp postures", box=box.SIMPLE_HEAD, pad_edge=False,
                  caption="digits: T thumb, I index, M middle, R ring, L little")
    table.add_column("id", no_wrap=True, min_width=longest)
    table.add_column("kind, thumb, approach")
    table.add_column("digits", no_wrap=True)
    table.add_column("object", no_wrap=True)
    for p in templates:
        table.add_row(p.id, f"{p.kind}, {p.thumb}, {p.approach}",
                      "".join(digit[0].upper() for digit in p.digits), p.object)
    return table


def plot_tendons(
    output: Path = typer.Option(Path("tendons.png"), "-o", "--output", help="PNG to write."),
) -> None:
    """The paper's Fig. 9: PIP flexor length and moment arm against the PIP angle."""
    from ..tendons.plots import plot_tendon_routing

    output.parent.mkdir(parents=True, exist_ok=True)
    console.print(f"wrote {plot_tendon_routing(output)}")


def plot_actuators(
    output: Path = typer.Option(Path("actuators.png"), "-o", "--output", help="PNG to write."),
) -> None:
    """The motor and SMA module models: stroke, temperature, phase, hysteresis."""
    from ..actuators.plots import plot_actuators as draw

    output.parent.mkdir(parents=True, exist_ok=True)
    console.print(f"wrote {draw(output)}")
