"""The ``cyjplan`` command line (typer): :data:`app`, and :func:`main`, the script's entry point.

One module per command group: :mod:`~cyjplan.cli.hand` (``info``, ``render``, ``postures``,
``plot``), :mod:`~cyjplan.cli.demo`, :mod:`~cyjplan.cli.kinematics` (``kapandji``,
``gestures``), :mod:`~cyjplan.cli.grasp` (``plan``, ``validate``), :mod:`~cyjplan.cli.schedule`
(``gesture``, ``export``), :mod:`~cyjplan.cli.hardware` (``send``, ``firmware``) and
:mod:`~cyjplan.cli.bench`. The commands are registered here, in the order ``--help`` lists them.
"""

from __future__ import annotations

import typer

from ..exceptions import CyjplanError
from . import bench, demo, grasp, hand, hardware, kinematics, schedule, view
from .common import console

__all__ = ["app", "main"]

app = typer.Typer(add_completion=False, no_args_is_help=True,
                  help="The ``cyjplan`` command line (typer).")
for command in (hand.info, hand.render, demo.demo, kinematics.kapandji, kinematics.gestures,
                hand.postures, grasp.plan):
    app.command()(command)

plot_app = typer.Typer(no_args_is_help=True, help="Figures of the tendon and actuator models.")
app.add_typer(plot_app, name="plot")
plot_app.command("tendons")(hand.plot_tendons)
plot_app.command("actuators")(hand.plot_actuators)

app.command("send")(hardware.send_command)

firmware_app = typer.Typer(no_args_is_help=True, help="The Arduino Mega firmware.")
app.add_typer(firmware_app, name="firmware")
firmware_app.command("build")(hardware.firmware_build)

app.command()(schedule.gesture)
app.command("export")(schedule.export_command)
app.command("validate")(grasp.validate_command)
app.command()(view.view)
app.command()(bench.bench)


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
