"""The paper's Fig. 9 from the chosen routing (matplotlib is imported only inside the function).

:func:`plot_tendon_routing` draws the universal finger's PIP flexor (the middle-phalanx
flexor, ``flexor_main`` of ``actuation.toml`` ``[routing]``): (a) tendon length against PIP
angle over 0-110 deg with a fitted straight line, (b) moment arm against PIP angle over
0-90 deg with a fitted straight line.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .channels import routing as routing_design
from .routing import JointRouting


def _panel(axes, degrees, values, fit, label: str, title: str, ylabel: str) -> None:
    """One panel: ``values`` [mm] against the PIP angle [deg] and their linear ``fit``."""
    axes.plot(degrees, values, color="red", label=label)
    axes.plot(degrees, np.polyval(fit, degrees), color="black", lw=0.8,
              label=f"fit: {fit[0]:.3f} mm/deg")
    axes.set(title=title, xlabel="PIP angle [deg]", ylabel=ylabel)
    axes.legend()


def plot_tendon_routing(path: str | Path, routing: JointRouting | None = None) -> Path:
    """Write a PNG reproducing Fig. 9 (tendon length and moment arm vs PIP angle).

    Args:
        path: Output file (PNG).
        routing: The routing to draw (default: the PIP flexor, ``flexor_main``).

    Returns:
        The path written.
    """
    routing = routing or routing_design("flexor_main")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    degrees = np.linspace(0.0, 110.0, 221)
    theta = np.radians(degrees)
    length = 1e3 * routing.length(theta)
    length_fit = np.polyfit(degrees, length, 1)
    arm_degrees = degrees[degrees <= 90.0]
    arm = 1e3 * routing.moment_arm(np.radians(arm_degrees))
    arm_fit = np.polyfit(arm_degrees, arm, 1)
    shortening = length[0] - length[-1]

    figure, (left, right) = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True)
    _panel(left, degrees, length, length_fit, "tendon length",
           f"(a) length: shortens {shortening:.2f} mm over 0-110 deg", "tendon length l [mm]")
    _panel(right, arm_degrees, arm, arm_fit, "moment arm",
           "(b) moment arm h (Eq. 10), 0-90 deg", "moment arm h [mm]")
    figure.suptitle(
        "Universal finger PIP flexor, Eq. (9)-(10): "
        f"L1={1e3 * routing.L1:.2f} L2={1e3 * routing.L2:.2f} R1={1e3 * routing.R1:.2f} "
        f"R2={1e3 * routing.R2:.2f} d1={1e3 * routing.d1:.2f} d2={1e3 * routing.d2:.2f} mm",
        fontsize=9,
    )
    output = Path(path)
    figure.savefig(output, dpi=110)
    plt.close(figure)
    return output
