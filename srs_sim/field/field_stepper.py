"""The physics of a field: every well advanced by its own number of model steps per tick.

This is the one object between the well nodes of a fleet and the model. A
tick of the fleet asks each well's pacer how many steps are due, hands the
counts to :meth:`FieldStepper.advance`, and then lets every well flush and
publish what its Simulation logged. The interface:

- :meth:`FieldStepper.add` a well's Simulation, the callables that run
  after each of its steps (the 10 Hz profile, the beam unit's log) and,
  optionally, ``hooks_from``: the sim time before which those callables do
  nothing (the profile's next time); :meth:`SteppedWell.attach` a new
  Simulation of that well (a reset).
- :meth:`FieldStepper.advance` ``(limits, deadline)``: well i takes up to
  ``limits[i]`` steps (None: as many as the budget allows) until the clock
  passes ``deadline``; it returns the steps each took. Afterwards each
  well's Simulation is where as many of its own ``step()`` calls would have
  put it (time, state, logged rows, trackers), bit for bit.
- A well whose step raises, or whose state stops being finite, has its
  :attr:`SteppedWell.failure` set and is not stepped again until a new
  Simulation is attached; the other wells go on.

Batches: wells that share their equations and time
(``simulation_batch.batch_key``: their unit's set point, start and on/off,
and a vertical chamber pump's level, inflow and faults may differ) and this
tick's limit step together as one
:class:`~srs_sim.model.well.simulation_batch.SimulationBatch`, one pass of the
kernels over all of them (a field of 20 copies of one well: 3.7x less CPU
a well, ``srs-sim bench --fleet``). A well whose hooks must run after every
step (no ``hooks_from``: the beam unit's log) steps alone. A batch
gathers its members' states at the start of every ``advance`` (a node may
have reset a well, changed its parameters or stopped its unit between
ticks) and syncs them back after every chunk and wherever a member's hooks
are due. A batch step that raises leaves the members as at the last sync;
they then take the rest of their steps alone, so the well at fault fails
alone.

The wells take turns in chunks of ``chunk`` steps (a batch is one turn),
the turn with the least sim time first: a tick whose budget runs out
leaves the wells within a chunk of each other in sim time, so a field that
cannot keep up slows every well alike instead of starving the last ones,
and a field run flat out (``real_time_factor`` 0) keeps one field time for
all its wells.
"""

from __future__ import annotations

import heapq
import math
import time
from dataclasses import dataclass
from typing import Callable, Sequence

import numpy as np

from srs_sim.model.well.simulation_batch import SimulationBatch, batch_key

CHUNK = 16  # steps a well takes before the next well's turn and a look at the clock


@dataclass(frozen=True)
class WellFailure:
    """Why a well stopped: the sim time of its last good step [s], a one-line reason, the exception if any."""

    t: float
    reason: str
    exception: BaseException | None = None


class SteppedWell:
    """One well of a :class:`FieldStepper`: its Simulation, what runs after each of its steps, its failure."""

    def __init__(self, sim, after_step: Sequence[Callable[[], None]] = (),
                 hooks_from: Callable[[], float] | None = None):
        self.attach(sim, after_step, hooks_from)

    def attach(self, sim, after_step: Sequence[Callable[[], None]] = (),
               hooks_from: Callable[[], float] | None = None) -> None:
        """Step ``sim`` from now on (a start or a reset), with ``after_step`` after each step; clears a failure.

        ``hooks_from``: () -> the sim time before which ``after_step`` does
        nothing [s]; without it a well with hooks steps alone (they run after
        every step).
        """
        self.sim = sim
        self.after_step = tuple(after_step)
        self.hooks_from = hooks_from if after_step else (lambda: math.inf)
        self.failure: WellFailure | None = None

    def batch_key(self):
        """What a well shares with the wells it can step with as one batch, or None (it steps alone)."""
        if self.hooks_from is None:
            return None
        return batch_key(self.sim)

    def check_finite(self) -> bool:
        """False (and the failure set) if the state is not finite."""
        sim = self.sim
        if np.isfinite(sim.x).all():
            return True
        bad = int(np.count_nonzero(~np.isfinite(sim.x)))
        self.failure = WellFailure(float(sim.t), f"the model state is not finite ({bad} of {sim.x.size} "
                                                 f"values NaN or infinite) at t = {sim.t:.6f} s")
        return False

    def fail(self, exc: BaseException) -> None:
        """Stop this well for an error outside its step (its publishing, in a fleet); the first failure stays."""
        if self.failure is None:
            self.failure = WellFailure(float(self.sim.t), f"{type(exc).__name__}: {exc}".replace("\n", " "), exc)

    def run(self, count: int) -> int:
        """Up to ``count`` steps; fewer if the well fails (then :attr:`failure` says why). Returns the steps taken."""
        sim, hooks = self.sim, self.after_step
        done = 0
        try:
            for _ in range(count):
                sim.step()
                for hook in hooks:
                    hook()
                done += 1
        except Exception as exc:  # noqa: BLE001 - any error of one well's model stops that well, not the field
            self.failure = WellFailure(float(sim.t), f"{type(exc).__name__}: {exc}".replace("\n", " "), exc)
            return done
        self.check_finite()  # once a chunk, not every step: ~3 us for a 500-node string, against ~1 ms of stepping
        return done


class BatchTurn:
    """Wells of one ``batch_key`` and limit taking their turns as one :class:`SimulationBatch`."""

    def __init__(self, wells: list[SteppedWell], batch: SimulationBatch):
        self.wells = wells
        self.batch = batch
        batch.gather()

    @property
    def t(self) -> float:
        return self.batch.t

    def run(self, count: int) -> list[int]:
        """Up to ``count`` steps of every member; the steps each took (a failure stops a member early)."""
        batch, wells = self.batch, self.wells
        synced = 0
        try:
            hooks_at = min(w.hooks_from() for w in wells)
            for k in range(1, count + 1):
                batch.step()
                if batch.t >= hooks_at:
                    batch.sync()
                    synced = k
                    if not self._run_hooks():
                        return [k] * len(wells)  # one failed in its hooks: the stepper regroups the others
                    hooks_at = min(w.hooks_from() for w in wells)
            if synced < count:
                batch.sync()
                synced = count
        except Exception:  # noqa: BLE001 - which well? each takes the rest alone, from the last sync
            taken = [synced + well.run(count - synced) for well in wells]
            if all(well.failure is None for well in wells):
                batch.gather()  # the members moved on alone, to one time
            # else one stopped at its own time: this batch steps no more (the stepper regroups the others)
            return taken
        for well in wells:
            well.check_finite()
        return [count] * len(wells)

    def _run_hooks(self) -> bool:
        """Every member's hooks after the step just synced; False if one raised (that member's failure is set)."""
        ok = True
        for well in self.wells:
            try:
                for hook in well.after_step:
                    hook()
            except Exception as exc:  # noqa: BLE001 - one well's error stops that well
                well.fail(exc)
                ok = False
        return ok


class FieldStepper:
    """Advances every well of a field by its own number of model steps per tick (module docstring: the contract).

    Parameters
    ----------
    chunk : int
        Steps a well takes per turn.
    clock : callable () -> float
        The clock ``deadline`` is read on [s] (default ``time.monotonic``).
    """

    def __init__(self, chunk: int = CHUNK, clock: Callable[[], float] = time.monotonic, batch: bool = True):
        if chunk < 1:
            raise ValueError(f"chunk = {chunk!r}: allowed is a whole number of steps >= 1")
        self.chunk = int(chunk)
        self.clock = clock
        self.batch = batch  # False: every well its own turn (the reference the batches are measured against)
        self.wells: list[SteppedWell] = []
        self._batches: dict[tuple, SimulationBatch] = {}  # by the ids of their members' Simulations
        self.batched_wells = 0  # wells that stepped in a batch in the last advance
        self.batched_steps = 0  # well-steps taken in batches, in total

    def add(self, sim, after_step: Sequence[Callable[[], None]] = (),
            hooks_from: Callable[[], float] | None = None) -> SteppedWell:
        """A new well, stepped from the next :meth:`advance` on (its limit goes last in ``limits``)."""
        well = SteppedWell(sim, after_step, hooks_from)
        self.wells.append(well)
        return well

    def _turns(self, limits) -> list:
        """This advance's turns: (members' indices, a BatchTurn or None for a well alone)."""
        groups: dict = {}
        for i, well in enumerate(self.wells):
            if well.failure is not None or (limits[i] is not None and limits[i] <= 0):
                continue
            key = well.batch_key() if self.batch else None
            groups.setdefault(("alone", i) if key is None else (key, limits[i]), []).append(i)
        turns, kept = [], {}
        for (key, _), members in groups.items():
            if len(members) == 1:
                turns.append((members, None))
                continue
            wells = [self.wells[i] for i in members]
            ids = tuple(id(w.sim) for w in wells)
            batch = self._batches.get(ids)
            if (batch is None or any(m is not w.sim for m, w in zip(batch.members, wells))
                    or batch.equations != key[0]):  # other members, or their parameters changed together
                batch = SimulationBatch([w.sim for w in wells], self.chunk)
            kept[ids] = batch
            turns.append((members, BatchTurn(wells, batch)))
        self._batches = kept
        self.batched_wells = sum(len(members) for members, turn in turns if turn is not None)
        return turns

    def advance(self, limits: Sequence[int | None], deadline: float) -> list[int]:
        """Well i takes up to ``limits[i]`` steps (None: no limit) until ``clock() >= deadline``; steps taken each.

        The next turn is always the well with the least sim time (the first
        in ``wells`` among equals), so wells of different steps, and a field
        stepped flat out, stay together in sim time. A failed well takes
        none. The clock is read after every turn, so a tick overruns its
        deadline by at most one turn (a chunk of one well, or of one batch).
        """
        wells = self.wells
        if len(limits) != len(wells):
            raise ValueError(f"{len(limits)} limits for {len(wells)} wells: allowed is one limit per well")
        done = [0] * len(wells)
        turns = self._turns(limits)
        heap = [(self._time(turn), k) for k, turn in enumerate(turns)]
        heapq.heapify(heap)
        chunk, clock = self.chunk, self.clock
        while heap:
            _, k = heapq.heappop(heap)
            members, batch = turns[k]
            limit = limits[members[0]]  # one limit for the members of a batch
            count = chunk if limit is None else min(chunk, limit - done[members[0]])
            if batch is None:
                taken = [wells[members[0]].run(count)]
            else:
                taken = batch.run(count)
            for i, steps in zip(members, taken):
                done[i] += steps
            if batch is not None:
                self.batched_steps += sum(taken)
            live = [i for i in members if wells[i].failure is None]
            if not live or (limit is not None and done[live[0]] >= limit):
                pass  # this turn is over
            elif len(live) < len(members):
                # A member failed: the others go on, as a batch again if more than one.
                for members_left, turn in self._regroup(live):
                    turns.append((members_left, turn))
                    heapq.heappush(heap, (self._time(turns[-1]), len(turns) - 1))
            else:
                heapq.heappush(heap, (self._time(turns[k]), k))
            if clock() >= deadline:
                break
        return done

    def _time(self, turn) -> float:
        members, batch = turn
        return batch.t if batch is not None else self.wells[members[0]].sim.t

    def _regroup(self, live: list[int]) -> list:
        """The turn of the members of a batch still running after one failed: a batch of them, or one alone."""
        if len(live) == 1:
            return [(live, None)]
        wells = [self.wells[i] for i in live]
        batch = SimulationBatch([w.sim for w in wells], self.chunk)
        self._batches[tuple(id(w.sim) for w in wells)] = batch
        return [(live, BatchTurn(wells, batch))]
