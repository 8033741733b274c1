"""The model's surface card at periodic steady state for a parameter set, warm-started: what a fit evaluates.

A card from statics takes the model 4-5 strokes to settle; a candidate of a
fit differs little from a set already run, so it starts from the steady
state nearest to it (``Simulation.continue_from``: the same elements, pump
and drive, its own parameters from then on) and settles in 2-3. A
candidate is steady when its last stroke differs from the one before by
less than ``tolerance`` (relative to the stroke and the load range, as
``StrokeTracker`` compares) after at least ``min_strokes``, or when the
differences have stopped falling at a floor just above it (``at_its_floor``);
the card it gives is that last stroke. The distance left to the exact periodic state
is a fraction of that tolerance (the transient falls by more than 10x a
stroke on the default well), well below a card's noise, so the card is a
smooth function of the parameters to that accuracy whatever state it
started from. Much below 1e-4 the strokes stop agreeing better (a floor of
a few 1e-5 on #62-39: the model's steps do not divide the period, so each
stroke samples its turns at other instants).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from srs_sim.model.parameters.table import WellParameters
from srs_sim.model.time.steady_state import Stroke
from srs_sim.model.well.simulation import Simulation

KEPT_STARTS = 6  # steady states kept to start from
FLOOR_STROKES = 4  # strokes that must agree no better than the ones before for a floor above the tolerance
FLOOR_FACTOR = 10.0  # a floor is taken as steady up to this many times the tolerance


def at_its_floor(differences: list, tolerance: float) -> bool:
    """Whether the stroke-to-stroke differences have stopped falling at a floor a little above ``tolerance``.

    The floor is the model's steps not dividing the period (each stroke
    samples its turns at other instants): on coarse elements it lies above
    1e-4 (1.0-2.1e-4 on #62-39 with 25 m elements, repeating every three
    strokes). The last ``FLOOR_STROKES`` strokes all below ``FLOOR_FACTOR``
    times the tolerance, none better than half the best before them: the
    transient (falling 10x a stroke) is gone, and running on gives nothing.
    """
    if len(differences) < FLOOR_STROKES + 2:
        return False
    last, before = differences[-FLOOR_STROKES:], differences[:-FLOOR_STROKES]
    return max(last) < FLOOR_FACTOR * tolerance and min(last) >= 0.5 * min(before)


class NotSteady(RuntimeError):
    """A candidate that did not reach its periodic steady state within the strokes allowed."""


@dataclass(frozen=True)
class ModelCard:
    """A steady model card: position above the stroke's bottom [m], load [N] and time since the stroke's start
    (the interpolated bottom) [s] per model step, and the stroke's period [s]."""

    position: np.ndarray
    load: np.ndarray
    time: np.ndarray
    period: float
    strokes: int  # strokes run for it
    difference: float  # its last stroke against the one before, relative
    number: int = 0  # the stroke's number in its Simulation (from a cold start: the node's stroke number)
    surface: np.ndarray | None = None  # (samples, 2) polished-rod position [m], load [N] as the model gives them


class SteadyCards:
    """Steady surface cards of ``base`` with some parameters changed, each started from the nearest steady state.

    Parameters
    ----------
    base : WellParameters
    scales : dict
        Dotted name -> the scale distances to the steady states are measured in.
    tolerance : float
        Relative stroke-to-stroke difference at which a card is steady.
    min_strokes, max_strokes : int
        Strokes run for one card at least and at most.
    """

    def __init__(self, base: WellParameters, scales: dict, tolerance: float = 1e-4, min_strokes: int = 2,
                 max_strokes: int = 30):
        self.base = base
        self.scales = dict(scales)
        self.tolerance = tolerance
        self.min_strokes = min_strokes
        self.max_strokes = max_strokes
        self.evaluations = 0  # cards computed
        self.strokes = 0  # model strokes run for them
        self._starts: list[tuple[dict, Simulation]] = []

    def _nearest(self, values: dict) -> Simulation | None:
        """The kept steady state whose parameters are nearest ``values`` (in units of ``scales``), or None."""
        def distance(other: dict) -> float:
            return sum(float(np.sum(((np.asarray(values[k], float) - np.asarray(other[k], float)) / s) ** 2))
                       for k, s in self.scales.items())
        if not self._starts:
            return None
        return min(self._starts, key=lambda start: distance(start[0]))[1]

    def card(self, values: dict) -> ModelCard:
        """The steady card with the dotted ``values`` over ``base`` (ParameterError for a refused set).

        Raises
        ------
        NotSteady
            Not steady after ``max_strokes``.
        """
        params = self.base.with_values(values)
        sim = Simulation(params)
        start = self._nearest(values)
        if start is not None:
            sim.continue_from(start)
        stroke: Stroke | None = None
        differences = []
        for run in range(1, self.max_strokes + 1):
            stroke = sim.run(strokes=1)[-1]
            differences.append(stroke.difference)
            if run >= self.min_strokes and (stroke.difference < self.tolerance
                                            or at_its_floor(differences, self.tolerance)):
                break
        else:
            raise NotSteady(f"{', '.join(f'{k} = {v}' for k, v in values.items())}: not steady after "
                            f"{self.max_strokes} strokes (last difference {stroke.difference:.2g}, tolerance "
                            f"{self.tolerance:g})")
        self.evaluations += 1
        self.strokes += run
        del sim.trackers[0].strokes[:-1]  # the start of the next candidate needs only the last stroke
        self._starts.append((dict(values), sim))
        del self._starts[:-KEPT_STARTS]
        position = stroke.polished_rod_position
        return ModelCard(position - position.min(), stroke.polished_rod_load.copy(), stroke.t - stroke.start,
                         stroke.duration, run, stroke.difference, int(stroke.number), stroke.surface_card().copy())


def cold_steady_card(params: WellParameters, tolerance: float = 1e-4, min_strokes: int = 2,
                     max_strokes: int = 30) -> ModelCard:
    """The steady card of ``params`` run from its initial state, as ``srs-sim run --params`` runs it.

    The card a fit's warm-started candidates give differs from this one by
    less than ``tolerance``; this one is what a node started on the same
    parameters publishes as its stroke ``number`` (same steps, same points).
    """
    return SteadyCards(params, {}, tolerance=tolerance, min_strokes=min_strokes, max_strokes=max_strokes).card({})

