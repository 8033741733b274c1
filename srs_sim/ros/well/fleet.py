"""``srs-sim fleet`` / ``fleet_node``: many wells in one process, each a well node with the whole interface.

Every well of a :class:`~srs_sim.field.field_file.Field` is a
:class:`~srs_sim.ros.well.well_node.WellNode` (``srs_sim``) in its own
namespace, built as ``srs-sim run`` builds one (its params file read by ROS
for ``<namespace>/srs_sim``, its overrides on top), so it has every topic,
service (``unit/run``, ``reset``, ``record``), parameter and ``/diagnostics``
status of docs/interface.md: a controller cannot tell it from a single node.
What the fleet adds:

- One :class:`~srs_sim.field.field_stepper.FieldStepper` for all wells and
  one timer: every ``TICK_PERIOD`` each well plans its due steps (its own
  pacer, ``real_time_factor`` and parameters), the stepper advances them
  all within one budget, and each well publishes what its steps made, its
  messages packed once (the CDR bytes go to DDS and the bags as they are).
- Its own node ``/<field name>/fleet``, with a ``/diagnostics`` status
  ``/<field name>/fleet: field``: how many wells run, which have stopped,
  how many step in batches, and where the process's time goes (physics,
  publishing, planning). Its 1 Hz timer also publishes every well's own
  status (the wells have no timers: the process has two in all).
- ``/clock`` (at a ``real_time_factor`` other than 1) from one well only, the
  first that runs: all wells start at sim time 0 together, so at one factor
  they share the sim time to within a step.
- With ``bag``, the whole field into one bag (:mod:`srs_sim.ros.well.field_recording`).

A well that fails (its step raises, its state stops being finite) stops
alone: its ``/diagnostics`` says why at level ERROR, it publishes no more
samples, the others go on. Several fleet processes share one ROS domain
(on one machine or several: DDS discovers them, no broker); their wells'
namespaces keep them apart.
"""

from __future__ import annotations

import argparse
import sys
import time

from diagnostic_msgs.msg import DiagnosticStatus
from rclpy.node import Node
from rclpy.utilities import remove_ros_args

from srs_sim.bag import BagError
from srs_sim.default_params import default_params_path
from srs_sim.field.field_file import Field, FieldError
from srs_sim.field.field_options import add_field_arguments, check_bag_folder, field_of, write_field
from srs_sim.field.field_stepper import FieldStepper
from srs_sim.model.parameters.table import ParameterError
from srs_sim.ros.common import messages, topics
from srs_sim.ros.common.process import spin_host_until_signal
from srs_sim.ros.common.wall_clock import WallClock
from srs_sim.ros.well.field_recording import FieldRecording
from srs_sim.ros.well.well_log import fleet_where_to_look
from srs_sim.ros.well.well_node import DIAGNOSTICS_PERIOD, FAST_BUDGET, TICK_BUDGET, TICK_PERIOD, WellNode

FLEET_NODE_NAME = "fleet"
PHASES = ("plan", "physics", "publish")


class TickProfile:
    """CPU seconds of the fleet's ticks by phase: planning (parameters, pacing), physics, publishing."""

    def __init__(self):
        self.ticks = 0
        self.seconds = dict.fromkeys(PHASES, 0.0)
        self.steps = 0

    def add(self, plan: float, physics: float, publish: float, steps: int) -> None:
        self.ticks += 1
        self.steps += steps
        for name, value in zip(PHASES, (plan, physics, publish)):
            self.seconds[name] += value

    def snapshot(self) -> dict:
        return {"ticks": self.ticks, "steps": self.steps, **{f"{k}_cpu_s": v for k, v in self.seconds.items()}}


class Fleet:
    """The wells of ``field`` as well nodes in ``context``, stepped together; spin :attr:`nodes`, then :meth:`destroy`.

    Parameters
    ----------
    field : Field
        The wells (namespaces, params files, overrides).
    context : rclpy.Context
    bag : path-like, optional
        A new bag folder for the whole field (every well's messages, from t = 0).
    wall_clock : rclpy.clock.Clock, optional
        The clock the field's ticks, status and every well's pacing run on
        (default: steady time; a test passes one it moves on itself,
        :mod:`srs_sim.ros.common.wall_clock`). A tick's CPU budget stays on
        the real clock.

    Raises
    ------
    FieldError
        A well its node refuses (the beam unit's limits, a step above the
        stability limit, ...), named by namespace; nothing is left running.
    BagError
        The bag folder cannot be created.
    """

    def __init__(self, field: Field, context, *, bag=None, wall_clock=None):
        self.field = field
        self.wall = WallClock(wall_clock)
        self.stepper = FieldStepper()
        self.profile = TickProfile()
        self.recording = None
        self.wells: list[WellNode] = []
        self.node = Node(FLEET_NODE_NAME, namespace=f"/{field.name}", context=context)
        try:
            if bag is not None:
                self.recording = FieldRecording(bag, custom_data={
                    "field_name": field.name, "wells": ",".join(w.namespace for w in field.wells)})
            hooks = (self.recording.hook,) if self.recording is not None else ()
            for i, well in enumerate(field.wells):
                self.wells.append(self._make_well(i, well, context, hooks))
        except BaseException:
            self.destroy()
            raise
        assert [w.stepped for w in self.wells] == self.stepper.wells  # limits go in the stepper's order
        if self.recording is not None:
            for well in self.wells:
                self.recording.tap(well, lambda well=well: well.sim.t)
        self._clock_well = None
        self._hand_over_clock()
        self.status_name = f"{self.node.get_fully_qualified_name()}: field"
        self._diagnostics = self.node.create_publisher(
            topics.PUBLISHED["/diagnostics"].type, "/diagnostics", topics.PUBLISHED["/diagnostics"].qos)
        self._tick_timer = self.node.create_timer(TICK_PERIOD, self._tick, clock=self.wall.clock)
        self._diagnostics_timer = self.node.create_timer(DIAGNOSTICS_PERIOD, self._publish_diagnostics,
                                                         clock=self.wall.clock)

    def _make_well(self, index: int, well, context, hooks) -> WellNode:
        cli = ["--ros-args"] + (["--params-file", well.params_file] if well.params_file is not None else [])
        try:
            return WellNode(overrides=well.overrides, context=context, namespace=well.namespace,
                            wall_clock=self.wall.clock, stepper=self.stepper, publish_hooks=hooks, cli_args=cli)
        except ParameterError as exc:
            raise FieldError(f"{self.field.source}: wells[{index}] ({well.namespace}): {exc}") from None

    @property
    def nodes(self) -> list:
        """The fleet's node and every well's, for one executor."""
        return [self.node, *self.wells]

    def get_logger(self):
        return self.node.get_logger()

    def well(self, namespace: str) -> WellNode:
        """The well node in ``namespace``."""
        return self.wells[[w.namespace for w in self.field.wells].index(namespace)]

    def describe(self) -> str:
        """The start-up line: the field, its wells and their steps, and where to look (``well_log``)."""
        kinds = ", ".join(f"{w.get_namespace()} ({w.params.well.name}, {w.sim.dynamics.n} nodes, "
                          f"{w.sim.h * 1e3:.3g} ms)" for w in self.wells)
        field_bag = str(self.recording.path) if self.recording is not None else None
        well_bags = {w.get_namespace(): str(w.recording.recorder.path) for w in self.wells if w.recording.recording}
        return (f"field {self.field.name} from {self.field.source}: {len(self.wells)} wells: {kinds}; "
                + fleet_where_to_look(self.status_name, self.wells[0].get_namespace(), field_bag, well_bags))

    # -- one tick for the whole field ----------------------------------------
    def _tick(self) -> None:
        now = self.wall()
        if self.profile.ticks == 0:
            # Field time 0 is the first tick for every well, not the moment each was built (seconds apart for a
            # large field): wells that share their pacers' anchor stay together in sim time, even falling behind.
            for well in self.wells:
                well.pacer.anchor(now, well.sim.t)
        c0 = time.thread_time()
        plans = [self._isolated(well, well.plan_tick, now) or (0, 0) for well in self.wells]
        limits = [steps for steps, _ in plans]
        c1 = time.thread_time()
        budget = FAST_BUDGET if all(steps is None for steps in limits) else TICK_BUDGET
        done = self.stepper.advance(limits, time.monotonic() + budget)
        c2 = time.thread_time()
        for well, steps, (_, late) in zip(self.wells, done, plans):
            self._isolated(well, well.finish_tick, steps, late)
        c3 = time.thread_time()
        self.profile.add(c1 - c0, c2 - c1, c3 - c2, sum(done))
        if self._clock_well is not None and self._clock_well.failure is not None:
            self._hand_over_clock()

    @staticmethod
    def _isolated(well, call, *args):
        """``call(*args)`` of one well; an error stops that well (its status says why), never the fleet."""
        try:
            return call(*args)
        except Exception as exc:  # noqa: BLE001 - one well's error is that well's failure
            well.stepped.fail(exc)
            well.report_failure()
            return None

    def _hand_over_clock(self) -> None:
        """/clock from the first well that runs (one publisher a fleet), none from the others."""
        running = [w for w in self.wells if w.failure is None]
        self._clock_well = running[0] if running else None
        for well in self.wells:
            well.publishes_clock = well is self._clock_well

    # -- /diagnostics ----------------------------------------------------------
    def diagnostic_values(self) -> dict:
        """Key -> value of the fleet's status: its wells and where its time goes."""
        failed = [w.get_namespace() for w in self.wells if w.failure is not None]
        times = [w.sim.t for w in self.wells]
        values = {"wells": len(self.wells), "running": len(self.wells) - len(failed), "failed": len(failed),
                  "failed_wells": ",".join(failed), "sim_time_min": min(times), "sim_time_max": max(times),
                  "clock_well": self._clock_well.get_namespace() if self._clock_well is not None else "",
                  "batched_wells": self.stepper.batched_wells,  # of the last tick (field_stepper: batches)
                  **self.profile.snapshot()}
        if self.recording is not None:
            status = self.recording.status()
            values.update({"bag": status["state"], "bag_path": status["path"], "bag_written": status["written"],
                           "bag_dropped": status["dropped"]})
        return values

    def _publish_diagnostics(self) -> None:
        for well in self.wells:  # their statuses (a hosted well has no timer of its own)
            self._isolated(well, well.publish_diagnostics)
        values = self.diagnostic_values()
        t = values["sim_time_min"]
        if values["failed"]:
            level = DiagnosticStatus.WARN  # the fleet runs, some of its wells do not
            text = f"{values['failed']} of {values['wells']} wells stopped: {values['failed_wells']}"
        else:
            level = DiagnosticStatus.OK
            text = f"{values['wells']} wells running, t = {t:.3f} s"
        msg = messages.status_array(t, self.status_name, self.field.name, level, text, values)
        payload = self.recording.hook(self._diagnostics, msg, t) if self.recording is not None else None
        self._diagnostics.publish(payload or msg)

    def destroy(self) -> None:
        """Destroy every well node (their own bags finished), finish the field's bag, destroy the fleet's node."""
        for well in self.wells:
            well.destroy_node()
        self.wells = []
        if self.recording is not None:
            self.recording.close()
        self.node.destroy_node()


def run_fleet(field: Field, bag=None, ros_args=None, program: str = "fleet_node", executor: str = "events") -> int:
    """Run the field until SIGINT/SIGTERM (every bag finished); returns the exit status (2: a refused well or bag).

    ``executor``: the rclpy executor that spins all the nodes (``process.make_executor``).
    """
    def make(context):
        try:
            return Fleet(field, context, bag=bag)
        except BagError as exc:
            raise ParameterError(f"--bag {bag}: {exc}") from None

    return spin_host_until_signal(program, list(ros_args or []), make, Fleet.describe, executor)


def main(argv=None) -> int:
    """Console script ``fleet_node``: ``ros2 run srs_sim fleet_node --config FIELD.yaml [--bag FOLDER]``."""
    argv = sys.argv if argv is None else argv
    parser = argparse.ArgumentParser(prog="fleet_node", description="many simulated wells in one process")
    add_field_arguments(parser)
    args = parser.parse_args(remove_ros_args(argv)[1:])
    try:
        field = field_of(args, default_params_path())
        if args.write_field is not None:
            write_field(field, args.write_field)
            return 0
        if args.bag is not None:
            check_bag_folder(args.bag)
    except (ParameterError, OSError) as exc:
        print(f"fleet_node: {exc}", file=sys.stderr)
        return 2
    return run_fleet(field, args.bag, argv[1:], executor=args.executor)


if __name__ == "__main__":  # python -m runs as the console script: the stop handlers first
    from srs_sim import stop_signals

    sys.exit(stop_signals.run(main, "fleet_node"))
