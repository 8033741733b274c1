"""Wall-clock pacing of the fixed model steps, the factor achieved, and sim-time publish schedules (no ROS).

The model always advances by whole steps ``h``; pacing only decides how many
steps one tick of the node's wall-clock timer runs, so the physics (and
every sample) is the same as an offline run at any real-time factor.

Pacing: with real-time factor ``r > 0`` the sim time due at wall time ``w``
is ``t_anchor + r*(w - w_anchor)``; a tick runs every step whose time has
come. A step run more than ``late_tolerance`` wall seconds after it was due
(a late tick: the machine was busy, a callback took long) is a late step:
the tick catches up by running more steps, and counts them. When the node
falls more than ``max_backlog`` wall seconds behind (the well is too big for
this factor on this machine), it gives up the backlog and re-anchors, and
counts a resync; the achieved factor in the diagnostics then says what the
machine manages. With ``r = 0`` there is no due time: each tick runs as many
steps as its wall budget allows.
"""

from __future__ import annotations

import math

import numpy as np


class Pacer:
    """How many model steps a tick runs, and how many of them are late.

    Parameters
    ----------
    h : float
        Model step  [s].
    real_time_factor : float
        Simulated seconds per wall second; 0 = as fast as possible.
    late_tolerance : float
        A step run later than this after its due wall time is late  [s].
    max_backlog : float
        Wall seconds of lag after which the backlog is dropped  [s].
    """

    def __init__(self, h: float, real_time_factor: float, *, late_tolerance: float = 0.05,
                 max_backlog: float = 1.0):
        self.h = h
        self.real_time_factor = real_time_factor
        self.late_tolerance = late_tolerance
        self.max_backlog = max_backlog
        self.late_steps = 0
        self.resyncs = 0
        self._anchor_wall = 0.0
        self._anchor_sim = 0.0

    def anchor(self, wall: float, sim_time: float) -> None:
        """Sim time ``sim_time`` is due at wall time ``wall`` (start, reset, factor change)."""
        self._anchor_wall = wall
        self._anchor_sim = sim_time

    def set_factor(self, real_time_factor: float, wall: float, sim_time: float) -> None:
        self.real_time_factor = real_time_factor
        self.anchor(wall, sim_time)

    def _steps_until(self, wall: float, sim_time: float) -> int:
        target = self._anchor_sim + (wall - self._anchor_wall) * self.real_time_factor
        return max(0, int(math.floor((target - sim_time) / self.h + 1e-9)))

    def plan(self, wall: float, sim_time: float) -> tuple[int | None, int]:
        """(steps due now, how many of the oldest of them are late); None steps = no limit (r = 0)."""
        if self.real_time_factor <= 0.0:
            return None, 0
        due = self._steps_until(wall, sim_time)
        if due * self.h > self.max_backlog * self.real_time_factor:
            self.resyncs += 1
            self.anchor(wall, sim_time)
            return 0, 0
        late = min(due, self._steps_until(wall - self.late_tolerance, sim_time))
        return due, late

    def done(self, steps: int, late: int) -> None:
        """Record that a tick ran ``steps`` of the planned steps, the ``late`` oldest first."""
        self.late_steps += min(steps, late)


class AchievedFactor:
    """Simulated seconds per wall second over the last report period."""

    def __init__(self, wall: float):
        self._wall = wall
        self._sim = 0.0
        self.value = 0.0

    def update(self, wall: float, simulated: float) -> float:
        """``simulated``: total sim seconds advanced so far (steps times h, across resets)."""
        if wall > self._wall:
            self.value = (simulated - self._sim) / (wall - self._wall)
        self._wall, self._sim = wall, simulated
        return self.value


class SimTimeSchedule:
    """Picks the samples to publish at ``rate`` Hz of sim time.

    A sample is picked when it is the first at or after a multiple of the
    period ``1/rate``: stamps are model-step times (never interpolated), at
    most one step after the multiple, and the mean rate is exactly ``rate``
    (a rate above ``1/h`` publishes every step).
    """

    def __init__(self, rate: float, start: float = 0.0):
        self.period = 1.0 / rate
        self._last = self._index(start)  # the start sample counts as published

    def _index(self, t):
        return np.floor(np.asarray(t) / self.period + 1e-9)

    def select(self, t: np.ndarray) -> np.ndarray:
        """Indices into consecutive sample times ``t`` of the samples to publish."""
        if t.size == 0:
            return np.empty(0, dtype=int)
        k = self._index(t)
        before = np.concatenate(([self._last], k[:-1]))
        self._last = float(k[-1])
        return np.nonzero(k > before)[0]

    def next_time(self) -> float:
        """A sim time at or before the next sample :meth:`due` picks  [s] (a hair early: never late)."""
        return (self._last + 1.0 - 1e-6) * self.period

    def due(self, t: float) -> bool:
        """One sample at a time: True if the sample at ``t`` is to be published."""
        k = math.floor(t / self.period + 1e-9)
        if k > self._last:
            self._last = k
            return True
        return False


class CommandWait:
    """External mode: a tick does not step past the newest command while the stream is live.

    A command stream that is a little late (a busy machine, a controller
    in another process whose callbacks waited behind a catch-up tick) is
    waited for instead of being overtaken: overtaken, its next samples
    would be refused as late, the rod braked and held, and the stream's
    return refused again as a jump. Once the well has run into the newest
    sample, it waits up to ``patience`` wall seconds for a newer one; a
    stream that stays silent longer is left behind: the well runs on, and
    the rod is braked, held and timed out as without this wait. With
    real-time factor 0 the well so runs at the stream's pace.

    Parameters
    ----------
    patience : float
        Wall seconds the well waits at the newest sample before it runs on  [s].
    """

    def __init__(self, patience: float):
        self.patience = float(patience)
        self.waited = 0.0  # wall seconds the well was held back, in total
        self._horizon: float | None = None
        self._since: float | None = None  # wall time the well ran into the present horizon
        self._held_at: float | None = None  # wall time of the last tick that was held back

    def limit(self, steps: int | None, wall: float, sim_time: float, h: float, horizon: float,
              live: bool) -> int | None:
        """The steps a tick may run (``steps``: the pacer's plan, None = no limit).

        ``horizon`` is the newest accepted command's time; ``live``: the
        stream has started and has not timed out.
        """
        if horizon != self._horizon:  # a newer sample: a new wait, if any
            self._horizon, self._since = horizon, None
        room = max(0, int(math.floor((horizon - sim_time) / h + 1e-9)))
        if not live or (steps is not None and steps <= room):
            self._held_at = None
            return steps
        if self._since is None:
            self._since = wall
        if wall - self._since > self.patience:  # the stream is gone: run on
            self._held_at = None
            return steps
        if self._held_at is not None:
            self.waited += wall - self._held_at
        self._held_at = wall
        return room
