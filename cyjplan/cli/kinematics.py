"""The hand's kinematic tests: the Kapandji opposition test and the gesture library."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import typer

from .common import console, load_hand, titled_table, write_json

if TYPE_CHECKING:
    from ..hand import Hand


def kapandji(
    json_path: Path | None = typer.Option(None, "--json", help="Write the results as JSON."),
    render_dir: Path | None = typer.Option(
        None, "--render", help="Folder for one PNG per position."
    ),
) -> None:
    """Solve the Kapandji opposition test (10 thumb positions) and report each."""
    from ..kapandji import MAX_PENETRATION, PAD_TOLERANCE, TARGETS
    from ..kapandji import kapandji as solve_kapandji

    hand = load_hand()
    results = solve_kapandji(hand)
    table = titled_table("Kapandji test: thumb_distal_pad on the target frame",
                         ("#", "target", "where", "pad [mm]", "min distance [mm]",
                          "closest pair", "passed"))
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
        write_json(json_path, [r.as_dict() for r in results])
    if render_dir is not None:
        _render_kapandji(hand, results, render_dir)


def _render_kapandji(hand: Hand, results: Sequence[Any], render_dir: Path) -> None:
    """One PNG per position: the palmar and the thumb's views side by side."""
    from ..render import render_configurations, save_png

    for result in results:
        image = np.concatenate(
            [render_configurations(hand, [result.q], [f"Kapandji {result.position}"], view)
             for view in ("palmar", "thumb")],
            axis=1,
        )
        save_png(image, render_dir / f"kapandji_{result.position:02d}.png")
    console.print(f"wrote {len(results)} images to {render_dir}")


def gestures(
    json_path: Path | None = typer.Option(None, "--json", help="Write the gestures as JSON."),
    render_dir: Path | None = typer.Option(
        None, "--render", help="Folder for the contact sheets."
    ),
) -> None:
    """Compute the 32 flexed/extended combinations and the 11 index gestures."""
    from ..gestures import COMBINATIONS, INDEX_GESTURES, contact_sheet
    from ..gestures import gestures as compute_gestures

    hand = load_hand()
    library = compute_gestures(hand)
    table = titled_table(f"{len(library)} gestures (bits: thumb..little, 1 = flexed)",
                         ("name", "description", "min self distance [mm]", "closest pair"))
    for name, item in library.items():
        table.add_row(name, item.description, f"{item.min_distance * 1e3:.2f}",
                      "-".join(item.closest_pair))
    console.print(table)
    free = sum(item.min_distance > 0.0 and hand.within_limits(item.q, tolerance=1e-6)
               for item in library.values())
    console.print(f"{free}/{len(library)} within joint ranges and self-collision-free")
    if json_path is not None:
        write_json(json_path, {name: item.as_dict() for name, item in library.items()})
    if render_dir is not None:
        sheet = contact_sheet(hand, render_dir / "gestures_32.png", library, COMBINATIONS)
        index = contact_sheet(hand, render_dir / "gestures_index.png", library,
                              tuple(INDEX_GESTURES), columns=6)
        console.print(f"wrote {sheet} and {index}")
