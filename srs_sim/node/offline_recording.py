"""``srs-sim simulate --bag``: the bag the node would record, written from an offline Simulation.

No ROS graph and no ``rclpy.init``: the messages are built with the node's
builders (:mod:`srs_sim.node.messages`, :mod:`srs_sim.node.cards`, and
:class:`srs_sim.node.unit_topics.UnitTopics` for ``drive.mode: unit``),
most as CDR bytes, the rest serialized with ``rclpy.serialization``
(:func:`srs_sim.bag.cdr.serialize`), and written synchronously through
:class:`srs_sim.bag.BagWriter`, with the topics and QoS of
:mod:`srs_sim.node.topics`. What is published when follows the node (``WellNode._publish_outputs``): samples at
``publish_rate`` Hz of sim time, valves also on every change, the 10 Hz
profiles, a card pair and a summary per stroke, ``/clock`` when the node
would publish it. Differences: no received topics (no commands),
``/diagnostics`` at 1 Hz of *sim* time with the offline run's values, the
namespace is ``/``.
"""

from __future__ import annotations

import math
import time

import numpy as np

from srs_sim import __version__
from srs_sim.bag import BagError, BagWriter
from srs_sim.bag.cdr import serialize
from srs_sim.model.simulation import RAW_FIELDS
from srs_sim.model.steady_state import COLUMN

from . import cards, diagnostics, messages, topics
from .pacing import SimTimeSchedule
from .recording import nanoseconds

PROFILE_RATE = 10.0  # Hz of sim time, as the node (well_node.PROFILE_RATE)
DIAGNOSTICS_RATE = 1.0  # Hz of sim time
NODE_NAME = "/srs_sim"
_VALVE_COLUMNS = [COLUMN["standing_valve_open"], COLUMN["traveling_valve_open"]]


def selected_topics(names, params) -> set[str] | None:
    """Absolute names of ``record.topics`` (None: all); BagError for a name the node does not have."""
    if not names:
        return None
    wanted = {topics.resolved(n.strip()) for n in names}
    known = {topics.resolved(n) for n in (*topics.published(params), *topics.subscribed(params))}
    unknown = sorted(wanted - known)
    if unknown:
        raise BagError(f"record.topics: unknown topic(s) {', '.join(unknown)}; "
                       f"allowed are the node's topics: {', '.join(sorted(known))}")
    return wanted


class _Publisher:
    """What UnitTopics publishes through: a topic name."""

    def __init__(self, topic_name: str):
        self.topic_name = topic_name


class _NodeShim:
    """The two node methods :class:`UnitTopics` uses, writing into the offline recorder."""

    def __init__(self, pending: list):
        self._pending = pending

    def create_publisher(self, msg_type, name, qos):
        return _Publisher(topics.resolved(name))

    def _publish(self, publisher, msg, t: float) -> None:
        self._pending.append((t, publisher.topic_name, msg))


class OfflineRecorder:
    """Records a :class:`~srs_sim.model.simulation.Simulation` into a new bag folder from now on.

    Parameters
    ----------
    sim : Simulation
        The run to record; its pending rows are flushed first. Recording
        starts at its present sim time (0 for a new run).
    path : path-like
        Bag folder to create (must not exist, or be empty).
    params : WellParameters
        The run's parameters (well name, drive mode, publish rate, clock,
        and ``record.topics``: only those, as the node; empty = all).

    Notes
    -----
    Hooks into the run as a listener of flushed blocks (samples, strokes)
    and by wrapping ``sim.step`` on this instance (the rod's axial force
    profile is taken from the state at 10 Hz, and the unit's state every
    step, as the node does). Call ``sim.flush()`` before :meth:`close` so
    the last block is written.

    Raises
    ------
    BagError
        The folder exists and is not empty, or cannot be a bag folder, or
        ``record.topics`` names an unknown topic.
    OSError
        The file system refuses.
    """

    def __init__(self, sim, path, params):
        self.sim, self.params = sim, params
        wanted = selected_topics(params.record.topics, params)
        sim.flush()
        self.writer = BagWriter(path, custom_data={"well_name": params.well.name,
                                                   "recorded_by": "srs-sim simulate",
                                                   "srs_sim_version": __version__})
        self.path = self.writer.path
        self._clock = topics.clock_published(params)
        self._recorded = set()
        for name, topic in topics.published(params).items():
            name = topics.resolved(name)
            if wanted is None or name in wanted:
                self.writer.add_topic(name, topic.type, topic.qos)
                self._recorded.add(name)
        self._pending: list = []  # (sim time, topic, message) not yet written
        self._blocks: list = []
        self._samples = SimTimeSchedule(params.publish_rate, sim.t)
        self._profiles = SimTimeSchedule(PROFILE_RATE, sim.t)
        self._diagnostics = SimTimeSchedule(DIAGNOSTICS_RATE, sim.t)
        self._strokes = sim.trackers[0].count
        self._wall0, self._t0 = time.monotonic(), sim.t
        self.unit = None
        if params.drive.mode == "unit":
            from .unit_topics import UnitTopics
            self.unit = UnitTopics(_NodeShim(self._pending), params.publish_rate)
            self.unit.reset(sim)
        first = sim.latest_sample()[0]
        self._last_valves = first[_VALVE_COLUMNS].copy()
        self._capture_profile()
        self._add_samples(first[None, :], np.array([0]), np.array([0]))
        self._write()
        self._own_step = "step" in sim.__dict__  # already wrapped by someone else
        self._step = sim.step
        sim.step = self._stepped
        sim.listeners.append(self._blocks.append)
        self.closed = False

    def _stepped(self):
        row = self._step()
        if self._profiles.due(self.sim.t):
            self._capture_profile()
        if self.unit is not None:
            self.unit.after_step()
        if self._blocks:  # published once the step is complete, as the node does at the end of a tick
            self._publish_blocks()
        return row

    def _capture_profile(self) -> None:
        sim = self.sim
        t = float(sim.t)
        forces = messages.node_forces(sim.dynamics.axial_force(sim.x)[0], sim.dynamics.geometry.element_length)
        intake = float(sim.latest[0, RAW_FIELDS.index("intake_pressure")])
        self._pending += [(t, "/rod_string/axial_force", messages.axial_force_profile(forces)),
                          (t, "/pump/intake_pressure", messages.fluid_pressure(t, intake)),
                          (t, "/pump/discharge_pressure",
                           messages.fluid_pressure(t, sim.dynamics.pump.discharge_pressure))]

    def _add_samples(self, rows, picked, valve_rows) -> None:
        out = self._pending
        for i in picked:
            row = rows[i]
            t = float(row[COLUMN["t"]])
            out += [(t, "/polished_rod/state", messages.polished_rod_state(row)),
                    (t, "/plunger/state", messages.plunger_state(row)),
                    (t, "/pump/pressure", messages.fluid_pressure(t, row[COLUMN["pump_pressure"]]))]
            if self._clock:
                out.append((t, "/clock", messages.clock(t)))
        for i in valve_rows:
            row = rows[i]
            out.append((float(row[COLUMN["t"]]), "/pump/valves", messages.valves(row)))

    def _publish_blocks(self) -> None:
        blocks, self._blocks[:] = list(self._blocks), []
        for block in blocks:
            rows = block[:, 0, :]
            times = rows[:, COLUMN["t"]]
            valves = rows[:, _VALVE_COLUMNS]
            before = np.vstack((self._last_valves, valves[:-1]))
            changed = np.nonzero(np.any(valves != before, axis=1))[0]
            self._last_valves = valves[-1].copy()
            picked = self._samples.select(times)
            self._add_samples(rows, picked, np.union1d(picked, changed))
            for i in self._diagnostics.select(times):
                t = float(times[i])
                self._pending.append((t, "/diagnostics", self._diagnostics_message(t)))
        if self.unit is not None:
            self.unit.publish()
        self._add_strokes()
        self._write()

    def _add_strokes(self) -> None:
        tracker = self.sim.trackers[0]
        new = tracker.count - self._strokes
        if new <= 0:
            return
        self._strokes = tracker.count
        p = self.params
        plunger_area = math.pi * p.pump.plunger_diameter ** 2 / 4.0
        for stroke in tracker.strokes[-new:]:
            t = float(stroke.t[-1])
            surface, pump_card = cards.card_messages(stroke)
            values = cards.stroke_values(stroke, plunger_area, faults=p.active_faults())
            if self.unit is not None:
                values.update(self.unit.stroke_values(stroke.number))
            summary = cards.summary_message(values, t, f"{NODE_NAME}: stroke", p.well.name)
            self._pending += [(t, "/cards/surface", surface), (t, "/cards/pump", pump_card),
                              (t, "/stroke/summary", summary)]

    def _diagnostics_message(self, t: float):
        sim, p = self.sim, self.params
        wall = time.monotonic() - self._wall0
        values = {"real_time_factor": 0.0, "achieved_real_time_factor": (t - self._t0) / wall if wall > 0 else 0.0,
                  "sim_time": t, "time_step": sim.h, "steps": int(round(t / sim.h)), "late_steps": 0,
                  "resyncs": 0, "drive_mode": p.drive.mode, "strokes": sim.trackers[0].count,
                  "steady_at_stroke": sim.trackers[0].steady_at or 0, "command_timeout": False,
                  "command_timeout_s": p.drive.command_timeout, "recorder": "recording",
                  "recorder_path": str(self.path), "recorder_error": "", "source": "srs-sim simulate"}
        return diagnostics.report(t, f"{NODE_NAME}: simulation", p.well.name, values, timed_out=False,
                                  falling_behind=False)

    def _write(self) -> None:
        pending = sorted(self._pending, key=lambda item: item[0])  # stable: same-time messages keep their order
        self._pending.clear()
        for t, topic, msg in pending:
            if topic in self._recorded:
                self.writer.write(topic, msg if isinstance(msg, bytes) else serialize(msg), nanoseconds(t))

    def close(self) -> dict:
        """Write what is left, finish the bag (summary, metadata.yaml); return its information."""
        if self.closed:
            return self.writer.close()
        self.closed = True
        if self.sim.__dict__.get("step") == self._stepped:
            if self._own_step:
                self.sim.step = self._step
            else:
                del self.sim.step  # back to the class's method
        if self._blocks.append in self.sim.listeners:
            self.sim.listeners.remove(self._blocks.append)
        self._publish_blocks()
        return self.writer.close()
