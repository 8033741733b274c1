"""``srs-sim dataset`` and ``srs-sim dataset-plot``: the labelled card library of issue #25.

``dataset`` draws ``--count`` samples of ``--seed`` from SPACE.yaml (default
``config/card_space.yaml``), runs each to its periodic steady state and
writes one Parquet row a card into ``--out`` (``srs_sim.dataset``); started
again with the same arguments it continues where it stopped. It prints a
progress bar on stderr and, at the end, the cards per core-second.
With ``--mcap`` it then writes each sample's run as the bag ``srs-sim simulate --bag``
writes (``DIR/bags/sample_<index>``): the sample run again alone from its
``parameters`` for its ``strokes`` (the same run, so its last stroke is the
row's card), a bag folder written under a temporary name and renamed, so a
stopped run leaves whole bags only and the next one writes the rest.
``dataset-plot`` draws example surface and pump cards of every class.
"""

from __future__ import annotations

import os
import sys

from srs_sim.cli.arguments import UsageError
from srs_sim.default_params import default_params_path

BAR = 30  # characters of the progress bar


def default_space_path() -> str | None:
    params = default_params_path()
    path = None if params is None else os.path.join(os.path.dirname(params), "card_space.yaml")
    return path if path is not None and os.path.exists(path) else None


def _progress_bar(state) -> None:
    filled = int(BAR * state.written / state.total) if state.total else BAR
    rate = state.cards_per_core_second
    rate_text = f", {rate:.3g} cards per core-second" if rate == rate else ""
    print(f"\rsrs-sim dataset: [{'#' * filled}{'.' * (BAR - filled)}] {state.written}/{state.total} cards"
          f"{rate_text}", end="", file=sys.stderr, flush=True)


def sample_bag_name(index: int) -> str:
    return f"sample_{index:07d}"


def write_sample_bags(folder: str, progress=None) -> int:
    """Write the bag of every row of the library in ``folder`` that has none yet; the number written."""
    import json
    import shutil
    from srs_sim.cli.bag_commands import attach_offline_recorder
    from srs_sim.dataset.card_table import read_library
    from srs_sim.model.parameters.table import WellParameters
    from srs_sim.model.well.simulation import Simulation
    bags = os.path.join(folder, "bags")
    os.makedirs(bags, exist_ok=True)
    for name in os.listdir(bags):
        if name.startswith(".tmp-"):  # a bag a stopped run left unfinished
            shutil.rmtree(os.path.join(bags, name))
    rows = read_library(folder).select(["index", "parameters", "strokes"]).to_pylist()
    written = 0
    for row in rows:
        final = os.path.join(bags, sample_bag_name(row["index"]))
        if os.path.exists(final):
            continue
        params = WellParameters().with_values(json.loads(row["parameters"]))
        sim = Simulation(params)
        temporary = os.path.join(bags, ".tmp-" + sample_bag_name(row["index"]))
        recorder = attach_offline_recorder(sim, temporary, params)
        try:
            sim.run(strokes=row["strokes"])
            sim.flush()
        finally:
            recorder.close()
        os.replace(temporary, final)
        written += 1
        if progress is not None:
            progress(written, len(rows))
    return written


def cmd_dataset(args) -> int:
    from srs_sim.dataset.card_table import LibraryMismatch
    from srs_sim.dataset.library_run import run_library
    from srs_sim.dataset.space_file import SpaceError, read_space
    if args.count < 1:
        raise UsageError(f"--count {args.count}: allowed is a whole number >= 1")
    if args.workers < 1:
        raise UsageError(f"--workers {args.workers}: allowed is a whole number >= 1")
    if args.seed < 0:
        raise UsageError(f"--seed {args.seed}: allowed is a whole number >= 0")
    space = args.space or default_space_path()
    if space is None:
        raise UsageError("--space: no default config/card_space.yaml found; give SPACE.yaml")
    try:
        read_space(space)
        state = run_library(space, args.count, args.seed, args.out, args.workers,
                            progress=None if args.quiet else _progress_bar)
    except (SpaceError, LibraryMismatch) as exc:
        raise UsageError(str(exc)) from None
    if not args.quiet:
        print(file=sys.stderr)
    if args.mcap:
        def bag_progress(done: int, total: int) -> None:
            if not args.quiet:
                print(f"\rsrs-sim dataset: bags {done} new ({total} cards)", end="", file=sys.stderr, flush=True)
        bags = write_sample_bags(args.out, bag_progress)
        if not args.quiet and bags:
            print(file=sys.stderr)
        print(f"srs-sim dataset: {bags} bags written to {os.path.join(args.out, 'bags')}")
    run = state.written - state.resumed
    print(f"srs-sim dataset: {state.written} cards in {args.out} ({state.resumed} there before, {run} run now: "
          f"{state.cpu_seconds:.1f} core-seconds, {state.cards_per_core_second:.3g} cards per core-second, "
          f"{state.wall_seconds:.1f} s wall on {args.workers} worker(s))")
    return 0


def cmd_dataset_plot(args) -> int:
    from srs_sim.dataset.card_grid import plot_card_grid
    if not os.path.isdir(args.folder):
        raise UsageError(f"{args.folder}: no such folder (a library written by srs-sim dataset)")
    if not os.path.isdir(os.path.dirname(os.path.abspath(args.out))):
        raise UsageError(f"--out {args.out}: folder {os.path.dirname(os.path.abspath(args.out))} does not exist")
    if args.per_class < 1:
        raise UsageError(f"--per-class {args.per_class}: allowed is a whole number >= 1")
    shown = plot_card_grid(args.folder, args.out, args.per_class)
    if not shown:
        raise UsageError(f"{args.folder}: holds no complete part (no cards to plot)")
    print(f"srs-sim dataset-plot: {args.out}: {', '.join(f'{k} ({n})' for k, n in shown.items())}")
    return 0


def add_commands(sub) -> None:
    """The subcommands dataset and dataset-plot."""
    p = sub.add_parser("dataset", help="a labelled card library: N physically simulated cards, every class named, "
                                       "as Parquet")
    p.add_argument("--count", type=int, required=True, metavar="N", help="cards to make (samples 0..N-1)")
    p.add_argument("--seed", type=int, required=True, metavar="S",
                   help="the library's seed: each sample's draws come from (S, its index) alone")
    p.add_argument("--out", required=True, metavar="DIR",
                   help="folder of the Parquet parts; an existing one of the same arguments is continued")
    p.add_argument("--space", metavar="SPACE.yaml", help="the ranges to draw from (default config/card_space.yaml)")
    p.add_argument("--workers", type=int, default=1, metavar="K", help="processes running designs (default 1)")
    p.add_argument("--mcap", action="store_true",
                   help="also write each sample's run as a bag (DIR/bags/sample_<index>, as simulate --bag)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=cmd_dataset)

    p = sub.add_parser("dataset-plot", help="a grid of example cards per class of a card library: surface and "
                                            "pump card side by side")
    p.add_argument("folder", metavar="DIR", help="a folder written by srs-sim dataset")
    p.add_argument("--out", required=True, metavar="grid.png")
    p.add_argument("--per-class", type=int, default=3, metavar="N", help="examples of each class (default 3)")
    p.set_defaults(func=cmd_dataset_plot)
