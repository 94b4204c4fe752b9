"""The ``cyjplan`` command line (typer)."""

from __future__ import annotations

import math
import os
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
    """Run the main job: a cylindrical grasp of the 550 ml bottle, planned to the hardware.

    Hand tables and pictures, then grasp -> motion -> actuator schedule (validated, saved as
    JSON with a Gantt chart) -> MuJoCo validation of the schedule; writes ``demo/``.
    """
    import time

    from .motion import Trajectory, plan_grasp_motion
    from .objects import load
    from .render import render_grasp, render_poses
    from .schedule import compile_schedule, validate_schedule
    from .schedule.export import write_gantt

    started = time.perf_counter()
    hand = load_hand()
    console.print(joint_table(hand))
    console.print(channel_table(hand))
    poses = render_poses(hand, ["open", "fist", "point", "spread"], out / "hand.png")
    console.print(f"wrote {poses}")
    bottle = load("bottle_550ml")
    grasp, motion = plan_grasp_motion(hand, bottle, "schlesinger/cylindrical")
    console.print(
        f"grasp {grasp.posture} of {bottle.name} ({bottle.mass:.2f} kg): "
        f"{len(grasp.contacts)} contacts, force closure {grasp.force_closure}, "
        f"epsilon {grasp.quality.epsilon_l1:.3f}, penetration {grasp.penetration * 1e3:.2f} mm, "
        f"holds up to {grasp.max_object_mass:.2f} kg in all 6 gravity directions"
    )
    console.print(f"wrote {render_grasp(hand, bottle, grasp, out / 'grasp.png')}")
    phases = list(dict.fromkeys(p.phase.value for p in motion.phases))
    console.print(f"motion: {len(motion.times)} collision-checked samples, {' -> '.join(phases)}")
    try:
        schedule = compile_schedule(hand, Trajectory.from_samples(motion))
    except CyjplanError as failure:
        console.print(f"[yellow]schedule not compiled:[/yellow] {failure}")
    else:
        violations = validate_schedule(hand, schedule)
        console.print(
            f"schedule: {len(schedule.events)} events over {schedule.duration:.1f} s, "
            f"{len(violations)} violations; wrote {schedule.save(out / 'schedule.json')} and "
            f"{write_gantt(schedule, out / 'gantt.png', hand)}"
        )
        _demo_simulation(hand, bottle, schedule, grasp, out)
    console.print(f"demo done in {time.perf_counter() - started:.1f} s")


def _demo_simulation(hand: Hand, bottle, schedule, grasp, out: Path) -> None:
    from .sim import validate

    try:
        report = validate(hand, bottle, schedule, posture=grasp.posture)
    except CyjplanError as failure:
        console.print(f"[yellow]simulation not run:[/yellow] {failure}")
        return
    console.print(f"MuJoCo: {report.summary()}")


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


@app.command("send")
def send_command(
    schedule: Path = typer.Argument(..., help="Schedule JSON (docs/schedule-format.md)."),
    port: str = typer.Option("/dev/ttyACM0", "--port", help="Serial port of the Arduino Mega."),
    dry_run: bool = typer.Option(False, "--dry-run", help="Validate and encode; send nothing."),
    baud: int = typer.Option(115200, "--baud", help="Link speed [bit/s]."),
    check_positions: bool = typer.Option(
        True, "--check-positions/--no-check-positions",
        help="Let the device refuse if its motor positions differ from the schedule's start."),
) -> None:
    """Validate SCHEDULE and run it on the hand, with progress and live telemetry."""
    from rich.console import Group
    from rich.live import Live
    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

    from .hardware.messages import Telemetry
    from .hardware.sender import Progress as SendProgress
    from .hardware.sender import dry_run_summary, prepare
    from .hardware.sender import send as send_schedule

    hand = load_hand()
    prepared = prepare(schedule, hand)  # validates: UnsafeSchedule before anything is sent
    if dry_run:
        summary = dry_run_summary(prepared)
        table = Table(title=f"{schedule}: valid; dry run, nothing sent")
        table.add_column("quantity")
        table.add_column("value", justify="right")
        for key in ("events", "stream_bytes", "bytes_per_event", "duration_s", "pwm_period_s",
                    "channels_used"):
            value = summary[key]
            table.add_row(key, f"{value:.3f}" if isinstance(value, float) else str(value))
        console.print(table)
        return
    progress = Progress(TextColumn("{task.description}"), BarColumn(),
                        TextColumn("{task.completed}/{task.total} events"), TimeElapsedColumn())
    task = progress.add_task("connecting", total=prepared.stream.n_events)
    telemetry_table = Table(title="telemetry")
    live = Live(Group(progress, telemetry_table), console=console, refresh_per_second=8)
    names = [c.name for c in prepared.pins]

    def on_progress(p: SendProgress) -> None:
        progress.update(task, completed=p.executed,
                        description=f"{p.stage} {p.schedule_time:6.2f}/{p.duration:.2f} s")

    commands = {0: "stop", 1: "fwd", 2: "rev"}

    def on_telemetry(t: Telemetry) -> None:
        table = Table(title=f"device {getattr(t.state, 'name', t.state)}, {t.executed} events, "
                            f"flags {int(t.flags):#04x}, {t.frame_errors} bad frames")
        for column in ("motor", "command", "position [mm]", "SMA", "duty", "heat [ms]"):
            table.add_column(column)
        for row in range(17):
            motor = ("", "", "")
            if row < 15:
                motor = (names[row], commands.get(t.channel_state[row] & 3, "?"),
                         f"{t.motor_position[row] / 1000:.2f}")
            locked = " locked" if t.channel_state[15 + row] & 8 else ""
            table.add_row(*motor, names[15 + row], f"{t.sma_duty[row] / 255:.2f}{locked}",
                          str(t.sma_heat[row]))
        live.update(Group(progress, table))

    with live:
        result = send_schedule(prepared.document, port, hand=hand, baudrate=baud,
                               on_progress=on_progress, on_telemetry=on_telemetry,
                               check_positions=check_positions)
    console.print(
        f"{result.outcome.name}: {result.executed}/{result.n_events} events in "
        f"{result.wall_time:.1f} s ({result.stats.retransmits} retransmissions, device flags "
        f"{int(result.flags):#04x})"
    )


firmware_app = typer.Typer(no_args_is_help=True, help="The Arduino Mega firmware.")
app.add_typer(firmware_app, name="firmware")


@firmware_app.command("build")
def firmware_build(
    sim: bool = typer.Option(False, "--sim", help="Also build the simavr harness."),
    clean: bool = typer.Option(False, "--clean", help="Rebuild from scratch."),
) -> None:
    """Build firmware/build/cyj_hand0.elf and .hex (make -C firmware; needs gcc-avr)."""
    from .hardware.firmware import build, elf_path, hex_path, memory_usage

    build(sim=sim, clean=clean)
    use = memory_usage()
    console.print(f"ATmega2560: flash {use['flash']} of {use['flash_total']} bytes, SRAM "
                  f"{use['sram']} of {use['sram_total']} bytes (static; the rest is stack)")
    console.print(f"wrote {elf_path()} and {hex_path()}")


def _schedule_report(hand: Hand, schedule, executed) -> Table:
    """The table ``cyjplan gesture`` and ``cyjplan export`` print for a schedule."""
    from .schedule import verify_executed

    makespan = schedule.makespan
    table = Table(title=f"schedule: {schedule.meta.get('description', '')}")
    table.add_column("quantity")
    table.add_column("value", justify="right")
    table.add_row("events", str(len(schedule.events)))
    table.add_row("duration \\[s]", f"{schedule.duration:.3f}")
    if makespan is not None:
        table.add_row("lower bound \\[s]", f"{makespan.lower_bound:.3f}")
        table.add_row("makespan / lower bound", f"{makespan.ratio:.3f}")
        table.add_row("makespan / phase lower bound", f"{makespan.phase_ratio:.3f}")
    if schedule.target is not None:
        report = verify_executed(hand, schedule, executed=executed)
        table.add_row("executed final error, max \\[deg]",
                      f"{math.degrees(report.max_error):.2f} ({report.worst_joint})")
        table.add_row("executed min self distance \\[mm]",
                      f"{report.min_distance * 1e3:.2f} ({'-'.join(report.closest_pair)})")
    return table


def _write_exports(hand: Hand, schedule, executed, json_path: Path | None,
                   csv_path: Path | None, gantt_path: Path | None) -> None:
    from .schedule.export import export_schedule

    for path in export_schedule(hand, schedule, json_path, csv_path, gantt_path, executed):
        console.print(f"wrote {path}")


@app.command()
def gesture(
    name: str = typer.Argument(..., help="Gesture: a bit string thumb..little (01100) or an "
                                         "index gesture name."),
    export: Path | None = typer.Option(None, "--export", help="Schedule JSON to write."),
    csv_path: Path | None = typer.Option(None, "--csv", help="Events as CSV."),
    gantt: Path | None = typer.Option(None, "--gantt", help="Gantt chart PNG."),
    hold: float = typer.Option(1.0, help="How long the gesture is held at the end [s]."),
) -> None:
    """Compile a gesture (open hand -> gesture -> hold) into an actuator schedule.

    The schedule is validated (and its executed path verified) before anything is written.
    """
    from .motion import gesture_trajectory
    from .schedule import compile_schedule, reconstruct

    hand = load_hand()
    schedule = compile_schedule(hand, gesture_trajectory(hand, name, hold=hold))
    executed = reconstruct(hand, schedule)
    console.print(_schedule_report(hand, schedule, executed))
    _write_exports(hand, schedule, executed, export, csv_path, gantt)


@app.command("export")
def export_command(
    schedule_path: Path = typer.Argument(..., metavar="SCHEDULE.json",
                                         help="A schedule JSON file."),
    csv_path: Path | None = typer.Option(None, "--csv", help="Events as CSV."),
    gantt: Path | None = typer.Option(None, "--gantt", help="Gantt chart PNG."),
) -> None:
    """Validate a schedule file and export it as CSV and/or a Gantt chart.

    An unsafe schedule is refused (exit code 2) with its violations listed.
    """
    from .schedule import Schedule, reconstruct, validate_schedule

    hand = load_hand()
    schedule = Schedule.load(schedule_path)
    violations = validate_schedule(hand, schedule)
    if violations:
        from .exceptions import UnsafeSchedule

        raise UnsafeSchedule(violations)
    executed = reconstruct(hand, schedule)
    console.print(_schedule_report(hand, schedule, executed))
    _write_exports(hand, schedule, executed, None, csv_path, gantt)
    if csv_path is None and gantt is None:
        console.print("valid: nothing to write (use --csv or --gantt)")


@app.command("validate")
def validate_command(
    obj: str = typer.Argument(..., metavar="OBJECT", help="Catalog object name."),
    posture: str = typer.Argument(..., help="Posture id, e.g. schlesinger/cylindrical."),
    seed: int = typer.Option(0, help="Seed of the grasp's starts and the object's placement."),
    render_to: Path | None = typer.Option(None, "--render", help="PNG of the lifted grasp."),
    video: Path | None = typer.Option(None, "--video", help="MP4 of the run (needs imageio)."),
    json_path: Path | None = typer.Option(None, "--json", help="Write the report as JSON."),
) -> None:
    """Plan, compile and simulate a grasp in MuJoCo: lift, hold, six gravity directions."""
    import json

    from .grasp.planner import plan_grasp
    from .motion import plan_motion
    from .objects import load
    from .schedule import compile_schedule
    from .sim import validate

    hand = load_hand()
    target = load(obj)
    grasp = plan_grasp(hand, target, posture, seed=seed)
    schedule = compile_schedule(hand, plan_motion(hand, target, grasp))
    report = validate(hand, target, schedule, posture=posture, seed=seed, render=render_to,
                      video=video)
    console.print(report.summary(), markup=False, highlight=False)
    console.print(f"grasp: holds up to {grasp.max_object_mass:.3f} kg (object "
                  f"{target.mass:.3f} kg)")
    for path in (render_to, video):
        if path is not None:
            console.print(f"wrote {path}")
    if json_path is not None:
        json_path.parent.mkdir(parents=True, exist_ok=True)
        json_path.write_text(json.dumps(report.as_dict(), indent=2))
        console.print(f"wrote {json_path}")
    if not report.success:
        raise typer.Exit(1)


@app.command()
def bench(
    out: Path = typer.Option(Path("bench"), "--out",
                             help="Folder for results.json, summary.md and the plots."),
    objects: list[str] | None = typer.Option(
        None, "--objects", help="Only grasps of these catalog objects (a,b or repeated)."),
    postures: list[str] | None = typer.Option(
        None, "--postures", help="Only these postures (with --objects: on each of them)."),
    seeds: str | None = typer.Option(None, "--seeds", help="Grasp seeds: 0, 0,1 or 0-3 "
                                                           "(default 0)."),
    kinds: list[str] | None = typer.Option(
        None, "--kinds", help="grasp, gesture, kapandji (default all; grasp only with "
                              "--objects/--postures)."),
    quick: bool = typer.Option(False, "--quick", help="A small subset (about 15 s on 2 cores)."),
    jobs: int = typer.Option(os.cpu_count() or 1, "--jobs", help="Tasks run at once."),
    executor: str = typer.Option("process", "--executor", help="process, ray or serial."),
    address: str | None = typer.Option(
        None, "--address", help="Ray cluster to use (default: a local Ray)."),
    retry_crashed: bool = typer.Option(False, "--retry-crashed",
                                       help="Run again the tasks recorded as crashed."),
) -> None:
    """Run a benchmark suite: grasps (plan -> motion -> schedule -> MuJoCo), gestures, Kapandji.

    Writes OUT/results.json (one record per task; a rerun does only the missing ones),
    OUT/summary.md (with the paper's table next to ours) and plots (docs/bench.md).
    """
    import time

    from .bench import build_suite, comparison, parse_seeds, run_suite, write_summary
    from .bench.progress import BenchProgress
    from .bench.suite import split_names

    started = time.perf_counter()
    suite = build_suite(quick=quick, objects=split_names(objects),
                        postures=split_names(postures),
                        seeds=parse_seeds(seeds) if seeds is not None else None,
                        kinds=split_names(kinds))
    with BenchProgress(console) as progress:
        records = run_suite(suite, out, executor=executor, jobs=jobs, address=address,
                            retry_crashed=retry_crashed, on_start=progress.on_start,
                            on_record=progress.on_record)
    hand = load_hand()
    table = Table(title=f"{len(records)} tasks: {sum(r.success for r in records)} succeeded, "
                        f"{sum(r.crashed for r in records)} crashed")
    for column in ("", "paper", "cyjplan"):
        table.add_column(column)
    for row in comparison(records, hand):
        table.add_row(row.what, row.paper, row.ours)
    console.print(table)
    written = write_summary(records, out, hand, time.perf_counter() - started)
    console.print(f"wrote {out / 'results.json'}, " + ", ".join(str(p) for p in written))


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
