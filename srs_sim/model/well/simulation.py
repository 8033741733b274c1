"""The time loop: it advances time, locates events and records samples; nothing else.

Every step advances all wells by the model step ``h`` with the integrator
the factory chose for the dynamics (``factories.make_time_stepping``), the
drive's motion as the input (``step_contract`` shows the whole step). Pump
phase changes are events, located inside the step by ``event_location``.
The loop never reads or writes the state's layout: constraints, phases and
sample rows are the dynamics'.

Each step logs one raw row per well (``sample_rows``: ``RAW_FIELDS``, the
drive's state, the taper-top forces); ``flush`` derives the sample rows
(``SAMPLE_FIELDS`` and the same trailing columns) of a whole block at once and
hands them to the stroke trackers and to listeners (CSV writers, publishers),
so the step itself stays cheap.
"""

from __future__ import annotations

import numpy as np

from .dynamics import RodStringDynamics
from ..time.between_steps import BetweenStepState, state_attributes
from ..time.event_location import any_fired, step_through_events
from .factories import make_drive, make_time_stepping
from ..parameters.table import WellParameters, parameter_specs
from ..time.sample_rows import RAW_FIELDS
from ..time.steady_state import StrokeTracker
from ..time.step_contract import Drive
from ..drive.polished_rod_motion import HarmonicUnit

LOG_BLOCK = 512  # steps between flushes


@state_attributes(but=("phase",))  # the phase is the dynamics' (Simulation.phase), the same array as the state's
class Simulation:
    """A well (or a batch of wells of one configuration) stepping in time.

    Parameters
    ----------
    params : WellParameters
    wells : int
        Wells of this configuration stepped together.
    drive : Drive, optional
        The polished-rod motion, taken in the state it is in; default the one
        ``drive.mode`` names (``factories.make_drive``), which with
        ``drive.start_at`` > 0 stands at rest until the first step at or after
        that time switches it on (:meth:`set_running` before then cancels it).

    Between steps the state is ``state``, a
    :class:`~srs_sim.model.time.between_steps.BetweenStepState` (time, the
    counters, a pending switch-on, ``x``, the pump's ``phase``, ``observed``
    (the dynamics' ``Observation`` at (t, x): the event values the next step
    starts from) and ``latest`` (the last raw rows)), and the drive's own.
    ``t``, ``x`` and the others read and write its fields; the dynamics'
    phase is the state's (:meth:`take_state` sets both). ``simulation_batch``
    moves states between a batch and its wells only as these objects.
    """

    def __init__(self, params: WellParameters, wells: int = 1, drive: Drive | None = None):
        self.params = params
        self.wells = wells
        self.dynamics = RodStringDynamics(params, wells)
        stepping = make_time_stepping(params, self.dynamics)
        self.integrator = stepping.integrator
        self.h = stepping.time_step
        self.dynamics.set_time_step(self.h)
        self.stability_limit = stepping.stability_limit
        self.drive: Drive = drive if drive is not None else make_drive(params, wells)
        # Only a drive made here from the table is held for drive.start_at; a given one is taken as it is.
        self._delayed_start = drive is None and params.drive.start_at > 0.0
        self.listeners = []  # callables receiving each flushed block (steps, wells, fields)
        # How a step in which an event fired is redone (a batch of wells redoes it well by well: simulation_batch).
        self.locate_events = step_through_events
        self.drive_spm = params.drive.spm
        self.taper_top_elements = self.dynamics.taper_top_elements  # their forces follow the drive columns
        self._start()

    def reset(self) -> None:
        """Back to the initial state, the drive's too: static equilibrium (or zero), time 0."""
        self.drive.reset()
        self._start()

    def _start(self) -> None:
        """Time 0: the dynamics' initial state and phase, the drive as it is, no strokes, an empty log."""
        x = self.dynamics.reset(self.params)
        self.drive.begin_step(0.0, self.h)
        self.trackers = [StrokeTracker(self.params.drive.stroke_length,
                                       self.params.numerics.steady_state_tolerance) for _ in range(self.wells)]
        u = self.drive.motion(0.0)
        observed = self.dynamics.observe(0.0, x, u)
        self._log = np.empty((LOG_BLOCK, self.wells, self.dynamics.row_width))
        self._log_len = 0
        self.state = BetweenStepState(
            t=0.0, step_count=0, event_count=0,
            start_at=self.params.drive.start_at if self._delayed_start else None,
            x=x, phase=self.dynamics.phase, observed=observed,
            latest=self.dynamics.sample(0.0, x, u, observed, self.drive.logged_state()))

    def take_state(self, state: BetweenStepState) -> None:
        """Go on from ``state`` (this Simulation's layout; its arrays become this Simulation's): its phase
        becomes the dynamics'. The drive's own state is the drive's to take."""
        self.state = state
        self.dynamics.set_phase(state.phase)

    def continue_from(self, other: "Simulation") -> None:
        """Take up ``other``'s state between steps: time, rod and pump state, pump phase, the drive's angle and
        the strokes so far, as if this Simulation had run to there.

        For a well whose parameters differ from ``other``'s only where the
        state's layout stays the same (the same elements, pump and drive:
        ``ValueError`` otherwise): the run then goes on with this
        Simulation's parameters (a model fit starts each candidate from a
        steady state nearby instead of from statics). Only one well of the
        built-in harmonic unit on both sides.
        """
        if self.wells != 1 or other.wells != 1 or other.x.shape != self.x.shape or \
                type(other.dynamics.pump) is not type(self.dynamics.pump) or \
                not (type(other.drive) is HarmonicUnit and type(self.drive) is HarmonicUnit):
            raise ValueError("continue_from: another layout of the state (elements, pump or drive) or more than one well")
        other.flush()
        self.flush()
        state = other.state.copy()
        state.start_at = None
        self.take_state(state)
        self.drive.continue_from(other.drive)
        self.drive.begin_step(self.t, self.h)
        u = self.drive.motion(self.t)
        # Observed and sampled again: with this Simulation's parameters the same state has other outputs.
        self.observed = self.dynamics.observe(self.t, self.x, u)
        self.latest = self.dynamics.sample(self.t, self.x, u, self.observed, self.drive.logged_state())
        self.drive.end_step(self.t)
        self.trackers = [other.trackers[0].continued()]

    @property
    def phase(self) -> np.ndarray:
        """The pump's phase of each well (the dynamics' discrete state)."""
        return self.dynamics.phase

    def update_parameters(self, params: WellParameters) -> None:
        """Apply parameters changed at run time (SPM, faults, ...) from the next step on.

        Only parameters declared ``runtime`` may differ from those in force; the
        state, time and strokes are kept.
        """
        specs = parameter_specs()
        changed = [name for name, spec in specs.items() if params.get(name) != self.params.get(name)]
        fixed = [name for name in changed if not specs[name].runtime]
        if fixed:
            raise ValueError(f"{', '.join(fixed)}: not changeable while running (needs a reset)")
        self.params = params
        self.dynamics.apply_runtime(params)
        if params.drive.spm != self.drive_spm:
            self.drive.set_spm(params.drive.spm)
        self.drive_spm = params.drive.spm
        self.observed = self.dynamics.observe(self.t, self.x, self.drive.motion(self.t))

    def set_running(self, running: bool) -> None:
        """Switch the unit on or off (``unit/run``) from the next step on; a pending ``drive.start_at`` is cancelled."""
        self.start_at = None
        self.drive.set_running(running)

    def step(self) -> np.ndarray:
        """Advance every well by one model step; returns the raw log rows (wells, dynamics.row_width)."""
        row = self.advance()
        self._log[self._log_len] = row  # append_rows, for one row
        self._log_len += 1
        if self._log_len == LOG_BLOCK:
            self.flush()
        return row

    def advance(self) -> np.ndarray:
        """One model step of every well without logging it (``step`` logs it); returns the raw rows.

        A batch of wells (``simulation_batch``) logs the rows itself and
        hands them on with :meth:`append_rows`. The state after it is
        ``state``, ``latest`` the rows returned.
        """
        dyn, drive, h, state = self.dynamics, self.drive, self.h, self.state
        t0 = state.t
        if state.start_at is not None and np.any(t0 >= state.start_at):
            # One well's switch-on; a batch's engine (one pending time per well) has switched its due wells
            # on before this step (SimulationBatch.step), so none of its is due here.
            self.set_running(True)
        t1 = t0 + h
        drive.begin_step(t0, h)
        u = drive.motion
        x0, g0 = state.x, state.observed.events
        x1 = self.integrator.step(dyn.rhs, u, t0, x0, h, dyn.stiff_part())
        u1 = u(t1)
        observed = dyn.observe(t1, x1, u1)
        if any_fired(g0, observed.events):
            x1, observed, events = self.locate_events(dyn, self.integrator, u, t0, h, x0, g0, x1, observed, u1)
            state.event_count += events
            state.phase = dyn.phase  # on_event set the dynamics' new phase
        dyn.constrain(t1, x1, u1)
        state.t = t1
        state.step_count += 1
        state.x, state.observed = x1, observed
        state.latest = row = dyn.sample(t1, x1, u1, observed, drive.logged_state())
        drive.end_step(t1)
        drive.observe_load(t1, observed.polished_rod_load)
        return row

    def append_rows(self, rows: np.ndarray) -> None:
        """Log the raw rows (steps, wells, row_width) of consecutive steps just taken, flushing every ``LOG_BLOCK``.

        The blocks handed on are the same however the rows arrive (one step
        at a time or many): a flush happens when the log is full.
        """
        done = 0
        while done < len(rows):
            take = min(LOG_BLOCK - self._log_len, len(rows) - done)
            self._log[self._log_len:self._log_len + take] = rows[done:done + take]
            self._log_len += take
            done += take
            if self._log_len == LOG_BLOCK:
                self.flush()
        self.latest = rows[-1].copy()  # rows may be a buffer the caller reuses

    def derive(self, raw: np.ndarray) -> np.ndarray:
        """Sample rows (..., SAMPLE_FIELDS + drive state + taper tops) from raw log rows."""
        return self.dynamics.derive(raw)

    def latest_sample(self) -> np.ndarray:
        """Sample rows (wells, SAMPLE_FIELDS) of the last step."""
        return self.derive(self.latest)

    def flush(self) -> list:
        """Hand the logged rows to the stroke trackers and listeners; returns completed strokes of well 0."""
        if self._log_len == 0:
            return []
        block = self.derive(self._log[:self._log_len])
        self._log_len = 0
        finished = []
        for w, tracker in enumerate(self.trackers):
            done = tracker.add_rows(block[:, w, :])
            if w == 0:
                finished = done
        for listener in self.listeners:
            listener(block)
        return finished

    def run(self, duration: float | None = None, strokes: int | None = None):
        """Step until ``duration`` seconds or ``strokes`` more complete strokes of well 0; flushes."""
        if duration is None and strokes is None:
            raise ValueError("run needs a duration or a number of strokes")
        if duration is not None:
            for _ in range(int(round(duration / self.h))):
                self.step()
        else:
            v_col = RAW_FIELDS.index("polished_rod_velocity")
            last = float(self.latest[0, v_col])
            done = 0
            while done < strokes:
                v = float(self.step()[0, v_col])
                if last < 0.0 <= v:
                    done += 1
                last = v
        self.flush()
        return self.trackers[0].strokes

