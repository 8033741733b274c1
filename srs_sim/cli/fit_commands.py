"""``srs-sim compare``, ``srs-sim fit`` and ``srs-sim synthetic-card``: the model against a measured card.

``compare`` is what a user runs first: the a-priori prediction of the params
file against the card, figure by figure. ``fit`` fits the rod damping, the
fluid level (and what ``--fit`` adds) and the load cell's gain and offset,
and writes FITTED.yaml. ``synthetic-card`` makes a card from the simulator
with a known load cell and noise, for trying both (labelled synthetic).
"""

from __future__ import annotations

import json
import os
import sys

from srs_sim.cli.arguments import UsageError, add_params_arguments, overrides_of, parameters_of, params_path_of


def is_bag(path: str) -> bool:
    """A recorded bag (a folder, or one .mcap file) rather than a card CSV."""
    return os.path.isdir(path) or path.endswith(".mcap")


def _card(args, params):
    from srs_sim.analysis.card_file import CardError, read_card
    try:
        if is_bag(args.card):
            return bag_card(args.card, args.stroke, args.spm, params.drive.spm)
        if args.stroke is not None:
            raise UsageError(f"--stroke {args.stroke}: only for a bag; --card {args.card} is a card CSV")
        return read_card(args.card, args.spm, params.drive.spm)
    except CardError as exc:
        raise UsageError(str(exc)) from None


def bag_card(path: str, stroke: int | None, spm: float | None, drive_spm: float):
    """The surface card of stroke ``stroke`` of a recorded bag (its ``cards/surface``), as a measured card.

    Its SPM is ``--spm`` or the stroke's summary's ``spm``. The points are
    the message's float32, as any reader of the bag gets them.

    Raises
    ------
    UsageError
        No ``--stroke``, a bag that cannot be read, a stroke not in it, a stroke without a surface card or
        (without ``--spm``) without a summary's SPM; CardError for a card that fails read_card's checks.
    """
    from srs_sim.analysis.card_file import checked_card
    from srs_sim.bag import BagError
    from srs_sim.bag.strokes import recorded_strokes, select_strokes
    try:
        _, strokes = recorded_strokes(path)
        numbered = [s.number for s in strokes if s.number is not None and s.surface is not None]
        if stroke is None:
            span = f"{numbered[0]}..{numbered[-1]}" if numbered else "none"
            raise UsageError(f"--card {path} is a bag: give the stroke to fit with --stroke N (it has strokes {span})")
        if not stroke >= 1:
            raise UsageError(f"--stroke {stroke}: allowed is a stroke number >= 1")
        chosen = select_strokes(strokes, [stroke])[0]
    except BagError as exc:
        raise UsageError(f"--card {path}: {exc}") from None
    source = f"{path} stroke {stroke}"
    if chosen.surface is None or not len(chosen.surface):
        raise UsageError(f"{source}: no cards/surface message for this stroke in the bag")
    if spm is None:
        try:
            spm = float(chosen.summary["spm"])
        except (KeyError, ValueError):
            raise UsageError(f"{source}: its stroke/summary gives no spm: give the card's SPM with --spm") from None
    return checked_card(chosen.surface[:, 0].copy(), chosen.surface[:, 1].copy(), source, spm, drive_spm)


def _check_output(option: str, path: str | None) -> None:
    if path is not None and not os.path.isdir(os.path.dirname(os.path.abspath(path))):
        raise UsageError(f"{option} {path}: folder {os.path.dirname(os.path.abspath(path))} does not exist")


def cmd_compare(args) -> int:
    from srs_sim.analysis.card_compare import compare_cards, format_comparison
    from srs_sim.analysis.card_file import STROKE_TOLERANCE
    from srs_sim.analysis.steady_cards import SteadyCards
    params = parameters_of(args)
    _check_output("--plot", args.plot)
    card = _card(args, params)
    model = SteadyCards(params, {}).card({})
    result = compare_cards(card.position, card.load, model.position, model.load)
    result.update(card=card.source, spm=card.spm, model_strokes=model.strokes)
    stroke = params.drive.stroke_length
    if abs(card.stroke - stroke) > STROKE_TOLERANCE * stroke:
        print(f"srs-sim: warning: the card's stroke {card.stroke:.4g} m differs from drive.stroke_length = "
              f"{stroke:.4g} m by more than {STROKE_TOLERANCE * 100:.0f} %", file=sys.stderr)
    if args.plot:
        from srs_sim.analysis.card_plot import plot_cards
        plot_cards(args.plot, (card.position, card.load), [("a priori", model.position, model.load)],
                   f"{params.well.name}: {os.path.basename(card.source)} against the a-priori model")
    if args.json:
        print(json.dumps(result))
    else:
        print(f"card {card.source} ({len(card.load)} points, {card.spm:.4g} SPM) against the a-priori model of "
              f"well {params.well.name} (steady after {model.strokes} strokes)")
        print(format_comparison(result))
    return 0


def cmd_fit(args) -> int:
    from srs_sim.analysis.card_fit import DEFAULT_FIT, GAIN, OFFSET, FitError, fit_card, fit_unknowns, format_fit
    from srs_sim.analysis.fitted_params import write_fitted
    params = parameters_of(args)
    names = list(dict.fromkeys(list(DEFAULT_FIT) + list(args.fit or [])))
    try:
        fit_unknowns(params, names)
    except FitError as exc:
        raise UsageError(str(exc)) from None
    _check_output("--out", args.out)
    _check_output("--plot", args.plot)
    _check_output("--fitted-card", args.fitted_card)
    card = _card(args, params)

    def progress(line: str) -> None:
        print(f"srs-sim fit: {line}", file=sys.stderr, flush=True)

    if not args.max_evaluations >= 1:
        raise UsageError(f"--max-evaluations {args.max_evaluations}: allowed is a whole number >= 1")
    try:
        result = fit_card(params, card, names, progress=progress, max_evaluations=args.max_evaluations)
    except FitError as exc:
        raise UsageError(str(exc)) from None
    gain = next(u for u in result.unknowns if u.name == GAIN)
    offset = next(u for u in result.unknowns if u.name == OFFSET)
    notes = {}
    for name in result.fitted_values:
        entries = [u for u in result.unknowns if u.name.split("[")[0] == name]
        notes[name] = "fitted by srs-sim fit: " + ", ".join(
            f"{u.name} a priori {u.a_priori:.6g}, 1-sigma {u.sigma:.3g}{', at its ' + u.bound_hit + ' bound' if u.bound_hit else ''}"
            for u in entries)
    header = [f"Fitted by srs-sim fit to the card {card.source} ({len(card.load)} points, {card.spm:.4g} SPM)",
              f"from {params_path_of(args)}: fitted {', '.join(result.fitted_values)};",
              f"residual RMS {result.rms_fitted * 100:.3f} % of the card's load range (a priori "
              f"{result.rms_a_priori * 100:.3f} %), of this file's card at stroke {result.fitted_stroke} of a run "
              "from its initial state (srs-sim run --params this file publishes it as that stroke).",
              f"The load cell (not a parameter of the well, not applied here): gain {gain.fitted:.5f} +- "
              f"{gain.sigma:.2g}, offset {offset.fitted:.1f} +- {offset.sigma:.2g} N.",
              "Every other value is the input file's."]
    try:
        write_fitted(params_path_of(args), args.out, result.fitted_values, notes, header, overrides_of(args),
                     params.with_values(result.fitted_values))
    except OSError as exc:
        raise UsageError(f"--out {args.out}: cannot write: {exc.strerror or exc}") from None
    if args.fitted_card:
        try:
            write_model_card(args.fitted_card, result.fitted_surface)
        except OSError as exc:
            raise UsageError(f"--fitted-card {args.fitted_card}: cannot write: {exc.strerror or exc}") from None
    if args.plot:
        from srs_sim.analysis.card_plot import plot_cards
        position, load = result.fitted_card
        plot_cards(args.plot, (card.position, card.load),
                   [("a priori", *result.a_priori_card),
                    ("fitted (with the load cell's gain and offset)", position, gain.fitted * load + offset.fitted)],
                   f"{params.well.name}: fit to {os.path.basename(card.source)}")
    if args.json:
        out = result.as_dict()
        out.update(card=card.source, out=args.out, fitted_card=args.fitted_card)
        print(json.dumps(out))
    else:
        print(format_fit(result))
        print(f"wrote {args.out}")
    return 0


def write_model_card(path: str, surface) -> None:
    """The fitted well's physical card (before the load cell) as a card CSV, every value exact (17 digits)."""
    with open(path, "w", encoding="utf-8") as stream:
        stream.write("position_m,load_N\n")  # a card CSV as --card reads it; the stroke is in FITTED.yaml's header
        for position, load in surface:
            stream.write(f"{float(position)!r},{float(load)!r}\n")


def cmd_synthetic_card(args) -> int:
    import numpy as np

    from srs_sim.analysis.card_file import LOAD_UNITS, POSITION_UNITS
    from srs_sim.analysis.synthetic_card import synthetic_card
    params = parameters_of(args)
    if not args.points >= 50:
        raise UsageError(f"--points {args.points}: allowed is a whole number >= 50")
    if not (0.5 <= args.gain <= 1.5):
        raise UsageError(f"--gain {args.gain}: allowed is a number in [0.5, 1.5]")
    if not (abs(args.offset) <= 0.5 and 0.0 <= args.noise <= 0.2):
        raise UsageError("--offset in [-0.5, 0.5] and --noise in [0, 0.2] (fractions of the load range) are allowed")
    _check_output("--out", args.out)
    card = synthetic_card(params, gain=args.gain, offset_fraction=args.offset, noise_fraction=args.noise,
                          points=args.points, seed=args.seed)
    position_unit, load_unit = ("m", "N") if args.units == "si" else ("in", "lbf")
    position = card["position"] / POSITION_UNITS[position_unit]
    load = card["load"] / LOAD_UNITS[load_unit]
    with open(args.out, "w", encoding="utf-8") as stream:
        stream.write(f"t_s,position_{position_unit},load_{load_unit}\n")
        for row in np.column_stack((card["time"], position, load)):
            stream.write(",".join(f"{v:.9g}" for v in row) + "\n")
    print(f"wrote {args.out}: a synthetic card of well {params.well.name} ({args.points + 1} points), load cell "
          f"gain {args.gain:g}, offset {card['offset']:.1f} N ({args.offset * 100:g} % of the range "
          f"{card['load_range']:.1f} N), noise sigma {args.noise * 100:g} % of the range, seed {args.seed}")
    return 0


def add_commands(sub) -> None:
    """The subcommands compare, fit and synthetic-card."""
    p = sub.add_parser("compare", help="the a-priori model against a measured surface card, figure by figure")
    add_params_arguments(p)
    _card_arguments(p)
    p.add_argument("--plot", metavar="PNG", help="the measured and the a-priori card on one picture")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=cmd_compare)

    p = sub.add_parser("fit", help="fit the damping, the fluid level and the load cell to a measured surface card")
    add_params_arguments(p)
    _card_arguments(p)
    p.add_argument("--fit", action="append", metavar="NAME",
                   help="also fit this numeric parameter within its table range (repeatable); always fitted: "
                        "rod_damping.damping_factor, well.dynamic_fluid_level and the load cell's gain and offset")
    p.add_argument("--out", required=True, metavar="FITTED.yaml",
                   help="the params file with the fitted values (runs with srs-sim run --params)")
    p.add_argument("--plot", metavar="PNG", help="measured, a-priori and fitted cards on one picture")
    p.add_argument("--fitted-card", metavar="CSV",
                   help="write the fitted well's physical card (before the load cell's gain and offset): the stroke "
                        "FITTED.yaml's header names, as a node started on it publishes it")
    p.add_argument("--max-evaluations", type=int, default=60,
                   help="residual evaluations of least_squares at most (default 60; each a steady model card)")
    p.add_argument("--json", action="store_true", help="print one JSON object (progress lines go to stderr)")
    p.set_defaults(func=cmd_fit)

    p = sub.add_parser("synthetic-card", help="a card CSV made by the simulator, with a load cell's gain, offset "
                                              "and noise (for trying compare and fit)")
    add_params_arguments(p)
    p.add_argument("--out", required=True, metavar="CARD.csv")
    p.add_argument("--gain", type=float, default=1.0, help="load-cell gain (default 1)")
    p.add_argument("--offset", type=float, default=0.0, help="load-cell offset, a fraction of the load range")
    p.add_argument("--noise", type=float, default=0.0, help="Gaussian noise sigma, a fraction of the load range")
    p.add_argument("--points", type=int, default=1500,
                   help="samples at equal times over the stroke (default 1500: 100 Hz at 4 SPM)")
    p.add_argument("--seed", type=int, default=0, help="seed of the noise (default 0)")
    p.add_argument("--units", choices=("si", "field"), default="si",
                   help="si: position_m,load_N; field: position_in,load_lbf")
    p.set_defaults(func=cmd_synthetic_card)


def _card_arguments(p) -> None:
    p.add_argument("--card", required=True, metavar="CARD.csv|BAG",
                   help="one measured surface card: CSV with the header position_<m|in|ft|cm>,load_<N|kN|lbf|klbf> "
                        "and optionally t_s, one closed stroke in time order; or a recorded bag (folder or .mcap) "
                        "with --stroke N: that stroke's cards/surface")
    p.add_argument("--stroke", type=int, default=None, metavar="N",
                   help="with a bag as --card: the stroke number (of stroke/summary) whose card to use")
    p.add_argument("--spm", type=float, default=None,
                   help="the card's strokes per minute (default: from its t_s column); checked against drive.spm "
                        "within 2 %%")
