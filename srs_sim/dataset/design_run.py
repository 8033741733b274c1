"""The samples of one design run and turned into rows, in index order.

Each sample runs alone from statics (``sample_run.run_sample``), so its row
is a function of (seed, index) and the space only. The samples of a design
are twins in most of their parameters and could step as one batch
(``model.well.simulation_batch``, bit for bit the same rows); that is not
done yet (README, "Card library": open).
"""

from __future__ import annotations

from .sample_draw import draw_sample
from .sample_run import run_sample
from .space_file import Space


def run_design(space: Space, seed: int, indices) -> list:
    """Rows of the samples ``indices`` (consecutive, one design) of the library of ``seed``."""
    rows = []
    for index in indices:
        sample = draw_sample(space, seed, index)
        rows.append(run_sample(sample, sample.parameters(space), space.min_strokes, space.max_strokes,
                               space.card_samples, space.classes[sample.class_name].strokes))
    return rows
