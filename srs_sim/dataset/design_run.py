"""The samples of one design run and turned into rows, in index order; twins stepped as one batch.

The samples of a design share most of their parameters. Those whose
Simulations have equal ``simulation_batch.batch_key`` (the built-in unit, a
vertical chamber pump, the same step parameters: they may differ in level,
inflow and pump faults) step together in one ``SimulationBatch``, which
steps each well bit for bit as it would step alone; the others run alone.
Either way a sample's row is that of its own run from statics, stopped at
the first stroke that meets the steady-state rule (``sample_run``): a
member of a batch that has settled keeps stepping with the others until a
turn ends, but its row is the stroke at which it settled, and a batch
whose members drop below two hands the last one on to run alone. So the
row depends only on (seed, index) and the space, never on the batching
(``tests/test_dataset_library.py`` compares both).
"""

from __future__ import annotations

from srs_sim.model.well.simulation import Simulation
from srs_sim.model.well.simulation_batch import SimulationBatch, batch_key

from .sample_draw import draw_sample
from .sample_run import card_row, run_to_steady
from .space_file import Space

TURN = 256  # model steps of a batch between two looks at its members' strokes


class _Member:
    """A sample's Simulation and the strokes of it looked at so far; ``result`` (stroke, strokes, steady) once
    the steady-state rule (or the class's stroke count) has picked its stroke."""

    def __init__(self, sim: Simulation, min_strokes: int, max_strokes: int, exact_strokes: int | None):
        self.sim = sim
        self.rule = (min_strokes, max_strokes, exact_strokes)
        self.looked = 0  # strokes of the tracker already judged
        self.result = None

    def look(self) -> bool:
        """Judge the strokes completed since the last look, as ``run_to_steady`` judges them; True once settled.

        Judged strokes are dropped from the tracker but the last (the next one is compared with it)."""
        low, high, exact = self.rule
        tolerance = self.sim.params.numerics.steady_state_tolerance
        strokes = self.sim.trackers[0].strokes
        kept = 1 if self.looked else 0  # the last stroke judged, still in the list
        for stroke in strokes[kept:]:
            if self.result is not None:
                break
            self.looked += 1
            if exact is None and self.looked >= low and stroke.difference < tolerance:
                self.result = (stroke, self.looked, True)
            elif self.looked == (exact or high):
                self.result = (stroke, self.looked, bool(stroke.difference < tolerance))
        del strokes[:-1]
        return self.result is not None


def _run_batch(members: list) -> None:
    """Step ``members`` (equal batch keys, all at t = 0) as one batch until every one has settled."""
    waiting = list(members)
    while len(waiting) >= 2:
        batch = SimulationBatch([m.sim for m in waiting], log_steps=TURN)
        while all(m.result is None for m in waiting):
            for _ in range(TURN):
                batch.step()
            batch.sync()
            for m in waiting:
                m.sim.flush()
                m.look()
        waiting = [m for m in waiting if m.result is None]
    for m in waiting:  # the last one alone, from where the batch left it
        while not m.look():
            m.sim.run(strokes=1)


def run_design(space: Space, seed: int, indices, batch: bool = True) -> list:
    """Rows of the samples ``indices`` (consecutive, one design) of the library of ``seed``; ``batch`` False runs
    every sample alone (the same rows, slower)."""
    samples = [draw_sample(space, seed, index) for index in indices]
    params = [sample.parameters(space) for sample in samples]
    members = [_Member(Simulation(p), space.min_strokes, space.max_strokes, space.classes[s.class_name].strokes)
               for s, p in zip(samples, params)]
    groups: dict = {}
    for m in members:
        key = batch_key(m.sim) if batch else None
        groups.setdefault(id(m) if key is None else key[0], []).append(m)
    for group in groups.values():
        if len(group) >= 2:
            _run_batch(group)
        else:
            m = group[0]
            m.result = run_to_steady(m.sim, *m.rule)
    return [card_row(s, p, m.sim, *m.result, space.card_samples) for s, p, m in zip(samples, params, members)]
