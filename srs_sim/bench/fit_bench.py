"""``srs-sim bench --fit CARD``: what one fit of a well to a card costs, on one core.

Issue #23's figure: a fit of the default well with its four default
unknowns (damping, level, the load cell's gain and offset) in under 5
minutes on one core. A fit is one process's serial work (the candidates run
one after the other, ``card_fit``), so its CPU seconds on one core are what
it costs; the wall seconds are printed beside them (on a shared host they
are more). Also printed: the model cards and strokes it took, and the CPU
seconds of one model stroke, the figure that scales it to another well.
"""

from __future__ import annotations

import time

from srs_sim.analysis.card_file import read_card
from srs_sim.analysis.card_fit import DEFAULT_FIT, fit_card
from srs_sim.model.parameters.table import WellParameters

from .model_bench import one_core

GOAL_SECONDS = 300.0  # issue #23: under 5 minutes on one core


def bench_fit(params: WellParameters, card_path: str, names=DEFAULT_FIT) -> dict:
    """Fit ``params`` to the card CSV ``card_path`` on one core; its cost and what it found.

    Raises
    ------
    CardError, FitError
        As ``srs-sim fit`` would (the caller turns them into exit 2).
    """
    card = read_card(card_path, drive_spm=params.drive.spm)
    with one_core():
        cpu0, wall0 = time.process_time(), time.perf_counter()
        result = fit_card(params, card, names)
        cpu, wall = time.process_time() - cpu0, time.perf_counter() - wall0
    return {"card": card_path, "unknowns": len(result.unknowns), "cpu_seconds": cpu, "wall_seconds": wall,
            "evaluations": result.evaluations, "strokes": result.strokes, "iterations": result.iterations,
            "cpu_seconds_per_stroke": cpu / max(result.strokes, 1), "goal_cpu_seconds": GOAL_SECONDS,
            "rms_fitted_percent": result.rms_fitted * 100,
            "fitted": {u.name: u.fitted for u in result.unknowns}}


def format_fit_bench(result: dict) -> str:
    lines = [f"fit of {result['unknowns']} unknowns to {result['card']}: {result['cpu_seconds']:.1f} CPU s on one "
             f"core ({result['wall_seconds']:.1f} s wall), goal < {result['goal_cpu_seconds']:.0f} s: "
             f"{'met' if result['cpu_seconds'] < result['goal_cpu_seconds'] else 'NOT met'}",
             f"{result['iterations']} iterations, {result['evaluations']} model cards, {result['strokes']} strokes "
             f"({result['cpu_seconds_per_stroke']:.2f} CPU s a stroke, the fit's own work included); residual RMS "
             f"{result['rms_fitted_percent']:.3f} % of the load range",
             "fitted: " + ", ".join(f"{k} {v:.6g}" for k, v in result["fitted"].items())]
    return "\n".join(lines)
