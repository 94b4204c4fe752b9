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
from .bench import bench
from .common import console
from .demo import demo
from .grasp import plan, validate_command
from .hand import info, plot_actuators, plot_tendons, postures, render
from .hardware import firmware_build, send_command
from .kinematics import gestures, kapandji
from .schedule import export_command, gesture

__all__ = ["app", "main"]

app = typer.Typer(add_completion=False, no_args_is_help=True,
                  help="The ``cyjplan`` command line (typer).")
for command in (info, render, demo, kapandji, gestures, postures, plan):
    app.command()(command)

plot_app = typer.Typer(no_args_is_help=True, help="Figures of the tendon and actuator models.")
app.add_typer(plot_app, name="plot")
plot_app.command("tendons")(plot_tendons)
plot_app.command("actuators")(plot_actuators)

app.command("send")(send_command)

firmware_app = typer.Typer(no_args_is_help=True, help="The Arduino Mega firmware.")
app.add_typer(firmware_app, name="firmware")
firmware_app.command("build")(firmware_build)

app.command()(gesture)
app.command("export")(export_command)
app.command("validate")(validate_command)
app.command()(bench)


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
