"""Command line: ``srs-sim simulate | bench | run | fleet | ...``.

Every user error (bad parameter, unreadable file) is one line on stderr naming
what was wrong and what is allowed, with exit status 2, and no output file is
left behind.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile

from srs_sim import stop_signals
from srs_sim.cli.arguments import (UsageError, add_params_arguments, overrides_of, parameters_of,
                                   params_path_of)
from srs_sim.bag import BagError
from srs_sim.cli.bag_commands import add_commands, attach_offline_recorder
from srs_sim.cli import dataset_commands, fit_commands
from srs_sim.field.field_options import add_field_arguments
from srs_sim.model.parameters.table import ParameterError, load_parameters, parse_override
from srs_sim.model.parameters.params_file import DEFAULT_NODE_NAME, WELL_NODE_NAME, fully_qualified_name, node_name_from_ros_args

CSV_COLUMNS = ("t", "polished_rod_position", "polished_rod_velocity", "polished_rod_load",
               "plunger_position", "plunger_velocity", "plunger_load", "pump_pressure",
               "standing_valve_open", "traveling_valve_open")
MAX_STROKES_TO_STEADY = 50


def stroke_line(stroke, plunger_area: float, stall_reason: str = "") -> str:
    """One printed line per stroke: PPRL, MPRL, plunger stroke, fillage, liquid, valve positions, steady state,
    or ``stalled: <reason>`` for a stroke the unit stalled in (``stall.StallWatch``)."""
    steady = "steady" if stroke.steady else f"not steady (diff {stroke.difference:.2e})"
    if stall_reason:
        steady = f"stalled: {stall_reason}"
    v = stroke.valve_positions()
    return (f"stroke {stroke.number:3d}  PPRL {stroke.peak_load / 1e3:8.3f} kN  MPRL {stroke.min_load / 1e3:8.3f} kN"
            f"  plunger stroke {stroke.plunger_stroke:6.3f} m  fillage {stroke.fillage(plunger_area) * 100:5.1f} %"
            f"  liquid {stroke.discharged_liquid(plunger_area) * 1e3:6.3f} L"
            f"  SV {v['standing_valve_opens']:6.3f}/{v['standing_valve_closes']:6.3f} m"
            f"  TV {v['traveling_valve_opens']:6.3f}/{v['traveling_valve_closes']:6.3f} m  {steady}")


def stalled_line(values: dict) -> str:
    """The line of a stroke that did not complete (``stall.StallWatch.pop_overdue``)."""
    return (f"stroke {values['stroke']:3d}  stalled: not complete after {values['duration']:.1f} s, polished rod over "
            f"{values['polished_rod_stroke']:6.3f} m, plunger over {values['plunger_stroke']:6.3f} m: "
            f"{values['stall_reason']}")


def loading_line(values: dict) -> str:
    """The stroke's loading (stroke_loading.StrokeLoading.values) as one indented line."""
    tapers = []
    k = 1
    while f"taper_{k}_goodman_loading" in values:
        tapers.append(f"taper {k} {values[f'taper_{k}_min_stress'] / 1e6:5.1f}-{values[f'taper_{k}_max_stress'] / 1e6:5.1f} MPa"
                      f" Goodman {values[f'taper_{k}_goodman_loading'] * 100:5.1f} %")
        k += 1
    text = "    rods: " + ", ".join(tapers)
    if "peak_net_torque" in values:
        text += (f"; unit: gearbox {values['gearbox_loading_percent']:5.1f} %, structure "
                 f"{values['structure_loading_percent']:5.1f} %, net torque {values['min_net_torque'] / 1e3:6.1f}/"
                 f"{values['peak_net_torque'] / 1e3:6.1f} kN*m")
        if "recommended_counterbalance_moment" in values:
            text += f", counterbalance for least peak torque {values['recommended_counterbalance_moment'] / 1e3:6.1f} kN*m"
        else:
            text += f", air pressure for least peak torque {values['recommended_air_pressure'] / 1e6:6.3f} MPa"
    return text


def run_stroke_or_stall(sim, watch) -> None:
    """``sim.run(strokes=1)``, or until the watch has a stroke overdue (a stalled crank may never complete one)."""
    from srs_sim.model.time.sample_rows import RAW_FIELDS
    v_col = RAW_FIELDS.index("polished_rod_velocity")
    last = float(sim.latest[0, v_col])
    while not watch.overdue:
        v = float(sim.step()[0, v_col])
        if last < 0.0 <= v:
            break
        last = v
    sim.flush()


def cmd_simulate(args) -> int:
    from srs_sim.model.well.simulation import Simulation
    from srs_sim.model.time.steady_state import SAMPLE_FIELDS

    params = parameters_of(args)
    if args.strokes is not None and args.strokes < 1:
        raise UsageError(f"--strokes {args.strokes}: allowed is a whole number >= 1")
    if args.duration is not None and args.duration <= 0:
        raise UsageError(f"--duration {args.duration}: allowed is a number of seconds > 0")
    from srs_sim.model.drive.stroke_loading import build_stroke_loading
    sim = Simulation(params)
    loading = build_stroke_loading(params, sim.drive)
    watch = None
    if params.drive.mode == "unit":
        from srs_sim.model.drive.stall import StallWatch
        from srs_sim.model.well.factories import counterbalance_warning
        watch = StallWatch(sim, params.drive.spm_rate)
        warning = counterbalance_warning(params, sim.drive.params)
        if warning:
            print(f"srs-sim: warning: {warning}", file=sys.stderr, flush=True)
    dyn = sim.dynamics
    print(f"well {params.well.name}: {dyn.n - 1} elements, integrator {sim.integrator.name}, "
          f"time step {sim.h:.6g} s (stability limit {sim.stability_limit:.6g} s)")
    out_tmp = None
    writer = None
    if args.out:
        directory = os.path.dirname(os.path.abspath(args.out))
        if not os.path.isdir(directory):
            raise UsageError(f"--out {args.out}: folder {directory} does not exist")
        fd, out_tmp = tempfile.mkstemp(prefix=".srs-sim-", suffix=".csv", dir=directory)
        writer = os.fdopen(fd, "w", encoding="utf-8")
        writer.write(",".join(CSV_COLUMNS) + "\n")
        order = [SAMPLE_FIELDS.index(c) for c in CSV_COLUMNS]

        def write_block(block):
            for row in block[:, 0, order]:
                writer.write(",".join(f"{v:.9g}" for v in row) + "\n")

        sim.listeners.append(write_block)
    recorder = None
    failure = ""  # why the recording failed, if it did
    try:
        if args.bag:
            recorder = attach_offline_recorder(sim, args.bag, params)
        printed = 0

        def report():
            nonlocal printed
            for stroke in sim.trackers[0].strokes:
                if stroke.number > printed:
                    stall = watch.stroke_values(stroke)["stall_reason"] if watch is not None else ""
                    print(stroke_line(stroke, dyn.pump.plunger_area, stall), flush=True)
                    print(loading_line(loading.values(stroke)), flush=True)
                    printed = stroke.number
            for values in (watch.pop_overdue() if watch is not None else ()):
                print(stalled_line(values), flush=True)

        if args.duration is not None:
            steps = int(round(args.duration / sim.h))
            for _ in range(steps):
                sim.step()
                if sim.trackers[0].count > printed or sim._log_len == 0:
                    report()
        else:
            target = args.strokes if args.strokes is not None else MAX_STROKES_TO_STEADY
            for _ in range(target):
                if watch is None:
                    sim.run(strokes=1)
                else:
                    run_stroke_or_stall(sim, watch)
                report()
                if args.strokes is None and sim.trackers[0].steady_at is not None:
                    break
        sim.flush()
        report()
        tracker = sim.trackers[0]
        if tracker.steady_at is not None:
            print(f"periodic steady state reached at stroke {tracker.steady_at} "
                  f"(tolerance {params.numerics.steady_state_tolerance:g})")
        else:
            print(f"periodic steady state not reached in {tracker.count} strokes "
                  f"(tolerance {params.numerics.steady_state_tolerance:g})")
        if writer is not None:
            writer.close()
            os.replace(out_tmp, args.out)
            out_tmp = None
    except (BagError, OSError) as exc:  # a write failed (a full disk, a file-size limit): said once, below
        if recorder is None:
            raise
        failure = f"{args.bag}: {exc}"
    finally:
        stop_signals.hold()  # a stop signal from here on must not leave the bag unfinished or the CSV behind
        if recorder is not None:
            try:
                recorder.close()
            except BagError as exc:  # names the bag and the write that failed
                failure = str(exc)
        if out_tmp is not None:
            writer.close()
            os.unlink(out_tmp)
    if failure:
        # One line, as the node logs it; what the bag holds up to its last whole chunk stays on disk.
        print(f"srs-sim: error: recording failed: {failure.replace('; run repair on it', '')}; the bag keeps what "
              f"was written: run `srs-sim bag repair {args.bag}` to make it readable", file=sys.stderr, flush=True)
        return 1
    return 0


def cmd_bench(args) -> int:
    if args.seconds is not None and not args.seconds > 0:
        raise UsageError(f"--seconds {args.seconds}: allowed is a number of seconds > 0")
    if args.record and not args.node:
        raise UsageError("--record measures the node recording: use it with --node")
    if args.against is not None and args.vertical:
        raise UsageError("--against and --vertical are two comparisons: allowed is one of them per run")
    if args.executor != "events" and args.fleet is None:
        raise UsageError(f"--executor {args.executor} chooses the executor of --fleet: use it with --fleet N")
    if args.anchor is not None:
        if args.against is not None or args.vertical or args.fleet is not None or args.node or args.fit:
            raise UsageError("--anchor compares the offline single-well step with the C anchor: not with "
                             "--against, --vertical, --fleet, --node or --fit")
        return _bench_anchor(args)
    if args.fit is not None:
        if args.against is not None or args.vertical or args.fleet is not None or args.node or args.record:
            raise UsageError("--fit measures one fit of the offline model: not with --against, --vertical, "
                             "--fleet, --node or --record")
        return _bench_fit(args)
    if args.against is not None:
        if args.fleet is not None:
            raise UsageError("--against compares the offline model of two revisions: not with --fleet")
        return _bench_against(args)
    if args.vertical:
        if args.fleet is not None:
            raise UsageError("--vertical compares the offline model of two wells: not with --fleet")
        return _bench_vertical(args)
    if args.rounds is not None:
        raise UsageError("--rounds counts the turns of --against, --vertical or --anchor: use it with one of them")
    if args.fleet is not None:
        if args.node or args.record:
            raise UsageError("--fleet measures a field of wells: not with --node or --record")
        if args.fleet < 1:
            raise UsageError(f"--fleet {args.fleet}: allowed is a whole number of wells >= 1")
        from srs_sim.bench.fleet_bench import bench_fleet, format_fleet_bench
        result = bench_fleet(parameters_of(args), args.fleet, seconds=args.seconds or 6.0, executor=args.executor)
        print(json.dumps(result) if args.json else format_fleet_bench(result))
        return 0
    if args.node:
        from srs_sim.bench.node_bench import bench_node, format_node_bench
        result = bench_node(parameters_of(args), seconds=args.seconds or 6.0, record=args.record)
        print(json.dumps(result) if args.json else format_node_bench(result))
        return 0
    from srs_sim.bench.model_bench import run_model_bench
    result = run_model_bench(parameters_of(args), seconds=args.seconds or 20.0)
    if args.json:
        print(json.dumps(result))
    else:
        for side in ("on", "off"):
            print(f"absorber {side:3s}: real-time factor {result[f'rtf_absorber_{side}']:7.2f}  "
                  f"{result[f'us_per_step_absorber_{side}']:7.2f} us/step  dt {result[f'dt_absorber_{side}']:.6g} s  "
                  f"{result[f'sim_seconds_per_cpu_second_absorber_{side}']:6.2f} sim s per CPU s  "
                  f"({result['elements']} elements, one core)")
    return 0


def _check_rounds(args) -> None:
    """``--rounds`` of the comparisons that take turns: a whole number >= 1."""
    if args.rounds is not None and not args.rounds >= 1:
        raise UsageError(f"--rounds {args.rounds}: allowed is a whole number >= 1")


def _bench_anchor(args) -> int:
    from srs_sim.bench.anchor_bench import AnchorError, bench_anchor, format_anchor_bench
    _check_rounds(args)
    try:
        result = bench_anchor(parameters_of(args), args.anchor, seconds=args.seconds or 10.0,
                              rounds=args.rounds or 3)
    except AnchorError as exc:
        raise UsageError(str(exc)) from None
    print(json.dumps(result) if args.json else format_anchor_bench(result))
    return 0


def _bench_fit(args) -> int:
    from srs_sim.analysis.card_file import CardError
    from srs_sim.analysis.card_fit import FitError
    from srs_sim.bench.fit_bench import bench_fit, format_fit_bench
    try:
        result = bench_fit(parameters_of(args), args.fit)
    except (CardError, FitError) as exc:
        raise UsageError(str(exc)) from None
    print(json.dumps(result) if args.json else format_fit_bench(result))
    return 0


def _bench_against(args) -> int:
    if args.node:
        raise UsageError("--against compares the offline model of two revisions: not with --node")
    _check_rounds(args)
    from srs_sim.bench.model_bench import compare_revisions, format_comparison
    parameters_of(args)  # this tree refuses bad parameters before anything starts
    try:
        result = compare_revisions(args.against, params_path_of(args), overrides_of(args),
                                   window=args.seconds or 5.0, rounds=args.rounds or 8)
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    print(json.dumps(result) if args.json else format_comparison(result))
    return 0


def _bench_vertical(args) -> int:
    if args.node:
        raise UsageError("--vertical compares the offline model of two wells: not with --node")
    _check_rounds(args)
    from srs_sim.bench.model_bench import compare_with_vertical, format_vertical_comparison
    parameters_of(args)
    try:
        result = compare_with_vertical(params_path_of(args), overrides_of(args), window=args.seconds or 5.0,
                                       rounds=args.rounds or 8)
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    print(json.dumps(result) if args.json else format_vertical_comparison(result))
    return 0


def cmd_sweep(args) -> int:
    from srs_sim.analysis.sweep import count_resonances, frequency_response, parameter_sweep
    params = parameters_of(args)
    if args.frequency_response:
        import numpy as np
        lo, hi, count = args.frequencies
        points = frequency_response(params, np.linspace(lo, hi, int(count)))
        print("frequency_rad_s  plunger_amplitude_m  peak_polished_rod_load_kN")
        for q in points:
            print(f"{q.frequency:15.3f}  {q.plunger_amplitude:19.4f}  {q.peak_polished_rod_load / 1e3:25.3f}")
        print(f"resonances: {count_resonances(points)}")
        return 0
    if not args.sweep:
        raise UsageError("sweep needs --sweep KEY=V1,V2,... or --frequency-response")
    key, _, raw = args.sweep.partition("=")
    values = [parse_override(f"{key}={v}")[1] for v in raw.split(",") if v.strip()]
    if not values:
        raise UsageError(f"--sweep {args.sweep}: expected KEY=V1,V2,...")
    print(f"{key:>16}  strokes  steady  peak_plunger_kN  min_plunger_kN  SV_opens_m  TV_opens_m  card_area_kJ  PPRL_kN  MPRL_kN")
    for r in parameter_sweep(params, key.strip(), values, max_strokes=args.max_strokes):
        print(f"{str(r.value):>16}  {r.strokes:7d}  {str(r.steady):>6}  {r.peak_plunger_load / 1e3:15.3f}  "
              f"{r.min_plunger_load / 1e3:14.3f}  {r.standing_valve_opens:10.4f}  {r.traveling_valve_opens:10.4f}  "
              f"{r.pump_card_area / 1e3:12.3f}  {r.peak_polished_rod_load / 1e3:7.3f}  {r.min_polished_rod_load / 1e3:7.3f}")
    return 0


def _node_arguments(args, node_name: str, well_overrides=None) -> tuple[str | None, dict]:
    """(params file, ``--set`` overrides) of a node command; the parameters they give the node ``node_name``
    (fully qualified) are refused before ROS starts."""
    overrides = overrides_of(args)
    path = params_path_of(args)
    load_parameters(path, overrides if well_overrides is None else well_overrides(overrides), node_name=node_name)
    return path, overrides


def cmd_poc(args) -> int:
    from srs_sim.ros.poc.poc_node import run_poc_node, split_overrides
    ros_args = ["--ros-args", *args.ros_args] if args.ros_args else None
    # The controller reads the well's sections of the file: the well node's, in the controller's namespace.
    namespace = node_name_from_ros_args("poc", ros_args).rsplit("/", 1)[0] or "/"
    well = fully_qualified_name(WELL_NODE_NAME, namespace)
    path, overrides = _node_arguments(args, well, lambda overrides: split_overrides(overrides)[1])
    return run_poc_node(params_file=path, overrides=overrides, args=ros_args) or 0


def cmd_unit(args) -> int:
    from srs_sim.ros.unit.unit_node import run_unit_node
    path, overrides = _node_arguments(args, "/srs_unit")
    return run_unit_node(params_file=path, overrides=overrides) or 0


def cmd_run(args) -> int:
    from srs_sim.ros.well.well_node import run_node
    path, overrides = _node_arguments(args, DEFAULT_NODE_NAME)
    return run_node(params_file=path, overrides=overrides) or 0


def cmd_fleet(args) -> int:
    from srs_sim.default_params import default_params_path
    from srs_sim.field.field_options import check_bag_folder, field_of, write_field
    field = field_of(args, default_params_path())  # a refused field: one line naming the file, well and key
    if args.write_field is not None:
        try:
            write_field(field, args.write_field)
        except OSError as exc:
            raise UsageError(f"--write-field {args.write_field}: cannot write: {exc.strerror or exc}") from None
        return 0
    if args.bag is not None:
        check_bag_folder(args.bag)
    from srs_sim.ros.well.fleet import run_fleet
    return run_fleet(field, args.bag, program="srs-sim fleet", executor=args.executor) or 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="srs-sim", description="A virtual sucker-rod pumping well.")
    sub = parser.add_subparsers(dest="command", required=True)

    p = sub.add_parser("simulate", help="run the well offline, as fast as possible, no ROS")
    add_params_arguments(p)
    group = p.add_mutually_exclusive_group()
    group.add_argument("--strokes", type=int, help="number of strokes (default: until periodic steady state)")
    group.add_argument("--duration", type=float, help="simulated seconds")
    p.add_argument("--out", help="CSV file of every model step")
    p.add_argument("--bag", help="also write a rosbag2 MCAP bag folder of the run (as the node would record it)")
    p.set_defaults(func=cmd_simulate)

    p = sub.add_parser("bench", help="real-time factor and cost per step of the model")
    add_params_arguments(p)
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--seconds", type=float, default=None,
                   help="simulated seconds per measurement (default 20); with --node, wall seconds at "
                        "real_time_factor 1 (default 6; the flat-out windows are one stroke each)")
    p.add_argument("--node", action="store_true", help="benchmark the ROS node instead of the offline model")
    p.add_argument("--record", action="store_true", help="with --node: also run flat out while recording every topic")
    p.add_argument("--fleet", type=int, metavar="N",
                   help="a field of N copies of the well: the cost of a step alone and in the field, and how many "
                        "wells one core runs at real time with 20 Hz publishing (--seconds: wall seconds at factor 1, "
                        "default 6)")
    p.add_argument("--executor", choices=("events", "single"), default="events",
                   help="with --fleet: the rclpy executor of the ROS part: events (EventsExecutor, what a fleet spins "
                        "by default) or single (SingleThreadedExecutor, srs-sim fleet --executor single)")
    p.add_argument("--against", metavar="REV",
                   help="compare this tree's offline model with git revision REV's in one run, taking turns on "
                        "one core, and print the ratio new/old (--seconds: simulated seconds per window, default 5)")
    p.add_argument("--vertical", action="store_true",
                   help="compare a deviated well's cost per model step with the same well without its survey, "
                        "in one run, taking turns on one core (--seconds: simulated seconds per window, default 5)")
    p.add_argument("--rounds", type=int, default=None,
                   help="with --against or --vertical: A B B A rounds per case (default 8); with --anchor (default 3)")
    p.add_argument("--anchor", metavar="PATH",
                   help="the single-well step (absorber on) against the C anchor built from "
                        "shared/bench/rod_anchor.c with -O2, taking turns on one core; prints both and the ratio "
                        "(--seconds: simulated seconds per window, default 10; --rounds, default 3)")
    p.add_argument("--fit", metavar="CARD.csv",
                   help="the cost of one srs-sim fit of the well (damping, level, load cell) to this card on one "
                        "core: CPU and wall seconds, model cards and strokes (e.g. config/cards/synthetic_62_39.csv)")
    p.set_defaults(func=cmd_bench)

    p = sub.add_parser("sweep", help="parameter sweep to steady state, or the amplitude-frequency curve")
    add_params_arguments(p)
    p.add_argument("--sweep", metavar="KEY=V1,V2,...", help="the parameter and its values")
    p.add_argument("--max-strokes", type=int, default=20, help="strokes per value at most")
    p.add_argument("--frequency-response", action="store_true", help="sweep the excitation frequency instead")
    p.add_argument("--frequencies", type=float, nargs=3, default=(0.5, 20.0, 40), metavar=("LO", "HI", "N"),
                   help="rad/s range and count for --frequency-response")
    p.set_defaults(func=cmd_sweep)

    p = sub.add_parser("run", help="start the ROS 2 node on a well")
    add_params_arguments(p)
    p.set_defaults(func=cmd_run)

    p = sub.add_parser("fleet", help="run many wells in one process, each a well node in its own namespace")
    add_field_arguments(p)
    p.set_defaults(func=cmd_fleet)

    p = sub.add_parser("unit", help="run the beam unit alone as a ROS 2 node: polished_rod/command out, polished_rod/state in")
    add_params_arguments(p)
    p.set_defaults(func=cmd_unit)

    p = sub.add_parser("poc", help="start the example pump-off controller on a well's topics and unit/run service")
    add_params_arguments(p, "the well's params-file YAML, as given to srs-sim run (default: config/well_62_39.yaml)",
                         "a well parameter override given to srs-sim run, or a controller parameter (repeatable)")
    p.add_argument("--ros-args", dest="ros_args", nargs=argparse.REMAINDER, default=[],
                   help="ROS arguments to the end of the line, e.g. --ros-args -r __ns:=/field/well_7")
    p.set_defaults(func=cmd_poc)
    add_commands(sub)  # replay, plot, info, bag repair / steady
    fit_commands.add_commands(sub)  # compare, fit, synthetic-card
    dataset_commands.add_commands(sub)  # dataset, dataset-plot
    return parser


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except (ParameterError, UsageError) as exc:
        print(f"srs-sim: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        return 130


if __name__ == "__main__":
    sys.exit(main())
