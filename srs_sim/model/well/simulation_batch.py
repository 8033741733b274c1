"""Wells of one configuration stepped as one batch: one pass of the compiled kernels over (wells, ...) arrays.

A :class:`~srs_sim.model.well.simulation.Simulation` of one well costs ~30 us a
step for a 500-node string, most of it the Python around the kernels (the
integrator's stages, the pump's outputs, the sample row). Those calls cost
the same for one well as for twenty, so wells that share their equations
and time (:func:`batch_key`: their parameters but the unit's set point,
start and on/off and a vertical chamber pump's level, inflow and faults,
which the batch carries per well; their step and time) step together in
one ``Simulation(p, wells=K)``, the *engine*, each kernel looping over the
wells inside.

Each well keeps its own Simulation (its node reads it, resets it, changes
its parameters between ticks): :meth:`SimulationBatch.gather` joins the
members' states into the batch, :meth:`SimulationBatch.step` advances all,
:meth:`SimulationBatch.sync` parts the states back and hands each member
the rows it logged (``Simulation.append_rows``: the same blocks as its own
steps would have flushed). A state moves only as the one declared
``BetweenStepState`` (``between_steps.join``, ``part``: each field by its
own rule), so the batch has no list of names that a new piece of state
could be missing from. Between a gather and a sync the members are
left as they were at the gather (or the last sync).

Bit for bit: the engine steps with ``Simulation.advance``, the loop every
well steps with, and its kernels compute each well's row with the
arithmetic of a one-well run. Where that does not hold by construction,
the batch does not try: a step in which a well's pump event fires (a valve
opens or closes: the step is redone in parts per well, ``event_location``)
is taken for that well alone (the engine's ``locate_events``), by a
one-well Simulation (the batch's ``stand_in``) loaded with the well's state
before the step, exactly as the well's own Simulation would take it; its
result replaces the well's row. Events come a few times a stroke, against
a thousand steps.
"""

from __future__ import annotations

import numpy as np

from .dynamics import RodStringDynamics
from ..time.between_steps import join, part
from ..time.event_location import fired
from ..parameters.table import WellParameters, parameter_specs
from ..drive.polished_rod_motion import HarmonicUnit
from ..pump.pump_chamber import ChamberPump
from .simulation import Simulation


# Whether the step reads a parameter is a property of the parameter, declared once in the table
# (``param(batch=...)``, parameter_declaration.BATCH_RULES). Never read by a harmonic-unit well's step
# ("outside": its node's, its outputs', its stroke trackers' (each member keeps its own)), nor the beam
# unit's parameters (a batch's unit is the harmonic one): wells that differ only in them are twins.
# May differ from well to well: the unit's set point and start ("per_well_unit": the batch's unit has one
# per well); with a chamber pump in a vertical well also what enters the step only through the chamber's
# row of constants ("per_well_chamber": ChamberPump.well_constants, one row per well). An ideal pump's
# forces are the level's, and in a deviated well the level also sets the rod-tubing drag's load bound
# (RodStringDynamics): there those must agree.
_RULE = {name: spec.batch for name, spec in parameter_specs().items()}
OUTSIDE_THE_STEP = frozenset(name for name, rule in _RULE.items() if rule == "outside" or name.startswith("unit."))
PER_WELL_UNIT = frozenset(name for name, rule in _RULE.items() if rule == "per_well_unit")
PER_WELL_CHAMBER = frozenset(name for name, rule in _RULE.items() if rule == "per_well_chamber")
_STEP_PARAMETERS = tuple(name for name in parameter_specs() if name not in OUTSIDE_THE_STEP)
_COMPARED = {chamber: tuple(name for name in _STEP_PARAMETERS
                            if name not in PER_WELL_UNIT and not (chamber and name in PER_WELL_CHAMBER))
             for chamber in (False, True)}
_keys: dict[tuple, tuple] = {}  # (id(params), chamber) -> (params, the values of the parameters compared)


def step_parameters(params: WellParameters, chamber_rows: bool = False) -> tuple:
    """The values of the parameters twins share, cached per parameter set.

    Every parameter the step reads (not those ``OUTSIDE_THE_STEP``) but the
    unit's ``PER_WELL_UNIT``; with ``chamber_rows`` not those
    ``PER_WELL_CHAMBER`` either.
    """
    cached = _keys.get((id(params), chamber_rows))
    if cached is None or cached[0] is not params:
        if len(_keys) > 4096:
            _keys.clear()
        values = tuple(params.get(name) for name in _COMPARED[chamber_rows])
        cached = _keys[(id(params), chamber_rows)] = (params, values)
    return cached[1]


def batch_key(sim: Simulation):
    """What Simulations must share to step as one batch, (equations, time), or None for one that steps only alone.

    Batchable: one well, the equations of ``RodStringDynamics``, the built-in
    harmonic unit (a beam unit's motion depends on the well's own load; an
    external stream is the well's own), and then equal parameters of the
    step (:func:`step_parameters`: not the unit's set point and start; with
    a chamber pump in a vertical well not its level, inflow and pump faults
    either), step, time and unit (``HarmonicUnit.batch_key``: not its set
    point or on/off), and the string's internal damping (its retardation
    time depends on the SPM when the fluid drag it tops up is a power law).
    """
    if sim.wells != 1 or type(sim.drive) is not HarmonicUnit or type(sim.dynamics) is not RodStringDynamics:
        return None
    unit = sim.drive.batch_key()
    if unit is None:
        return None
    rows = type(sim.dynamics.pump) is ChamberPump and not sim.dynamics.tubing_friction.kernel_arguments()[0]
    damping = sim.dynamics.internal_damping.retardation_time
    return (step_parameters(sim.params, rows), rows, sim.h, sim.integrator.name, unit, damping), sim.t


class SimulationBatch:
    """The Simulations ``members`` (one well each, equal :func:`batch_key`) stepped as one.

    Parameters
    ----------
    members : sequence of Simulation
    log_steps : int
        Steps logged between two :meth:`sync` calls at most.
    """

    def __init__(self, members, log_steps: int):
        self.members = list(members)
        first = self.members[0]
        self.equations = batch_key(first)[0]  # what the batch was built for (its engine's parameters)
        count = len(self.members)
        self.engine = Simulation(first.params, wells=count, drive=HarmonicUnit(
            first.drive.stroke_length, first.params.drive.spm, count))
        self.stand_in = Simulation(first.params, wells=1, drive=HarmonicUnit(
            first.drive.stroke_length, first.params.drive.spm, 1))
        self.engine.locate_events = self._events_alone
        for sim in (self.engine, self.stand_in):  # the members' own damping (batch_key: one for all)
            sim.dynamics.internal_damping.take_rate(first.dynamics.internal_damping)
        self.stand_in.dynamics.internal_damping.defer()  # the engine's constrain damps the well's step
        for sim in (self.engine, self.stand_in):
            sim.dynamics.set_time_step(sim.h)
        self._rows = np.empty((log_steps, count, self.engine.dynamics.row_width))
        self._logged = 0
        self.gather()

    @property
    def t(self) -> float:
        return self.engine.t

    @property
    def x(self) -> np.ndarray:
        return self.engine.x

    def gather(self) -> None:
        """The members' present states become the batch's (call before stepping, whenever a member changed).

        The states move as ``BetweenStepState`` objects (``between_steps.join``), the drives' by the unit's
        ``take_wells``; beside them the engine takes the parameters in force (a chamber pump's per-well row).
        """
        members, engine = self.members, self.engine
        first = members[0]
        engine.params, engine.drive_spm = first.params, first.drive_spm
        pump = engine.dynamics.pump
        if hasattr(pump, "well_constants"):  # each well its own level, inflow, pump faults (PER_WELL_CHAMBER)
            pump.well_constants = np.concatenate([m.dynamics.pump.well_constants for m in members])
        engine.take_state(join([m.state for m in members]))
        engine.drive.take_wells([m.drive for m in members])
        self._logged = 0

    def step(self) -> None:
        """One model step of every member: the engine's ``advance`` (module docstring: how an event step
        stays bit for bit)."""
        engine = self.engine
        state, drive = engine.state, engine.drive
        starting = state.t >= state.start_at  # drive.start_at reached: Simulation.set_running(True), per well
        if starting.any():
            drive.running = drive.running | starting
            state.start_at = np.where(starting, np.inf, state.start_at)
        row = engine.advance()
        self._rows[self._logged] = row
        self._logged += 1

    def _events_alone(self, dynamics, integrator, u, t0, h, x0, g0, x1, observed, u1):
        """The engine's ``locate_events``: each well whose event fired takes the step alone, on the stand-in.

        Its state and observation replace the well's rows of x1 and observed
        (in place), its phase the well's; the other wells keep the step taken
        without events, as alone. Returns (x1, observed, events of each well).
        """
        phase = dynamics.phase.copy()
        events = np.zeros(phase.shape[0], dtype=np.int64)
        for w in np.nonzero(fired(g0, observed.events).any(axis=1))[0]:
            phase[w], events[w] = self._alone(w, x1, observed)
        dynamics.set_phase(phase)
        return x1, observed, events

    def _alone(self, w, x1, observed):
        """Well w's step on the one-well stand-in, its result into x1 and observed; (phase, events).

        The engine's state is still the step's start (``advance`` takes the
        new one after this), its unit switched on where ``step`` did.
        """
        alone, engine, member = self.stand_in, self.engine, self.members[w]
        alone.params, alone.drive_spm = member.params, member.drive_spm
        if hasattr(alone.dynamics.pump, "well_constants"):
            alone.dynamics.pump.well_constants = member.dynamics.pump.well_constants
        alone.take_state(part(engine.state, w))
        engine.drive.give_well(w, alone.drive)
        alone.advance()
        x1[w] = alone.x[0]
        for value, own in zip(observed, alone.observed):
            value[w] = own[0]
        return alone.dynamics.phase[0], alone.event_count - engine.state.event_count[w]

    def sync(self) -> None:
        """Give the members the batch's states (``between_steps.part``) and the rows logged since the last sync."""
        engine, rows = self.engine, self._rows[:self._logged]
        for w, m in enumerate(self.members):
            m.take_state(part(engine.state, w))
            engine.drive.give_well(w, m.drive)
            if len(rows):
                m.append_rows(rows[:, w:w + 1])
        self._logged = 0
