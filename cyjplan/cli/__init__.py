"""The ``cyjplan`` command line (typer): :data:`app`, and :func:`main`, the script's entry point.

One module per command group: :mod:`~cyjplan.cli.hand` (``info``, ``render``, ``postures``,
``plot``), :mod:`~cyjplan.cli.demo`, :mod:`~cyjplan.cli.kinematics` (``kapandji``,
``gestures``), :mod:`~cyjplan.cli.grasp` (``plan``, ``validate``), :mod:`~cyjplan.cli.schedule`
(``gesture``, ``export``), :mod:`~cyjplan.cli.hardware` (``send``, ``firmware``) and
:mod:`~cyjplan.cli.bench`. The commands are registered here, in the order ``--help`` lists them.
"""

from __future__ import annotations

import sys
from typing import Any

import typer
from rich.markup import escape

from ..exceptions import CyjplanError
from . import bench, demo, grasp, hand, hardware, kinematics, schedule, view
from .common import console, error_console

__all__ = ["app", "console", "main", "run"]

app = typer.Typer(add_completion=False, no_args_is_help=True,
                  help="The ``cyjplan`` command line (typer).")


def _print_version(value: bool) -> None:
    if value:
        from importlib import metadata

        try:
            version = metadata.version("cyjplan")
        except metadata.PackageNotFoundError:
            version = "unknown"
        typer.echo(f"cyjplan {version}")
        raise typer.Exit()


@app.callback()
def _options(
    version: bool = typer.Option(False, "--version", callback=_print_version, is_eager=True,
                                 help="Print the version and exit."),
) -> None:
    """Grasp and motion planning for the CYJ Hand-0, from the hand's tables to its motors."""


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
    """Entry point of the ``cyjplan`` script, and its exit codes (the README lists them too).

    0 on success; 1 on a failure (any :class:`~cyjplan.exceptions.CyjplanError`: an unsafe
    schedule, no grasp found, a refused run; ``validate`` FAILED); 2 on a usage error (an
    unknown option, a missing argument); 130 on Ctrl-C. Errors print as one line on stderr,
    never as a traceback.
    """
    raise SystemExit(run(sys.argv[1:]))


def run(args: list[str]) -> int:
    """Run the command line on ``args`` and return its exit code (see :func:`main`)."""
    click = _click()
    try:
        code = app(args=args, prog_name="cyjplan", standalone_mode=False)
    except CyjplanError as e:
        error_console.print(f"[red]error:[/red] {escape(str(e))}", soft_wrap=True)
        return 1
    except click.exceptions.UsageError as e:
        if type(e).__name__ == "NoArgsIsHelpError":  # the help is printed already
            return e.exit_code
        hint = f" (see '{e.ctx.command_path} --help')" if e.ctx is not None else ""
        message = e.format_message().rstrip(".")
        error_console.print(f"[red]usage error:[/red] {escape(message)}{hint}", soft_wrap=True)
        return e.exit_code
    except click.exceptions.ClickException as e:
        error_console.print(f"[red]error:[/red] {escape(e.format_message())}", soft_wrap=True)
        return e.exit_code
    except typer.Abort:
        error_console.print("aborted")
        return 1
    except KeyboardInterrupt:
        error_console.print("interrupted")
        return 130
    return code if isinstance(code, int) else 0


def _click() -> Any:
    """The click that typer uses (typer >= 0.25 vendors it as ``typer._click``)."""
    import typer.core

    vendored = getattr(typer.core, "_click", None)
    if vendored is not None:
        return vendored
    import click

    return click
