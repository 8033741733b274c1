"""What the well node says in its log, so a running simulator can be told from a hung one.

- At start-up, one INFO line saying where to look (:func:`where_to_look`):
  ``ros2 topic echo`` of the stroke summary, the bag being recorded. A
  fleet's line (``Fleet.describe``) names its wells' namespaces, then
  :func:`fleet_where_to_look`: its status on ``/diagnostics``, one well's
  ``ros2 topic echo``, the bags.
- Per completed stroke, one INFO line (:func:`stroke_line`) while
  ``log_strokes`` is true (a single node's default; ``srs-sim fleet`` sets it
  false for its wells): stroke number, PPRL, MPRL, fillage, SPM, steady or
  not, the active faults.
- A WARN whenever the well changes state, whatever ``log_strokes`` says: a
  fault set or cleared (:meth:`WellLog.faults_changed`, at the step the
  parameter applies) and each of the :data:`STROKE_CONDITIONS` a stroke
  summary enters or leaves (:meth:`WellLog.on_stroke`). The recorder warns
  of its own starts and stops (:mod:`srs_sim.ros.well.recording`) and logs
  its failures as errors, as the node does a failed step.

A new state that the stroke summary shows is one more :class:`StrokeCondition`
in :data:`STROKE_CONDITIONS` (pump-off, a stall).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

from srs_sim.control.poc_logic import ControllerSettings
from srs_sim.ros.common import topics

# A stroke that fills the pump less than this has pumped off: the example pump-off controller's default set point.
PUMP_OFF_FILLAGE = ControllerSettings().fillage_setpoint


def stroke_line(values: dict) -> str:
    """The INFO line of one stroke summary (``values``: the key/values of ``stroke/summary``)."""
    return (f"stroke {values['stroke']}: PPRL {values['peak_polished_rod_load'] / 1e3:.2f} kN, "
            f"MPRL {values['min_polished_rod_load'] / 1e3:.2f} kN, fillage {values['pump_fillage']:.2f}, "
            f"{values['spm']:.2f} SPM, {'steady' if values['steady'] else 'not steady'}, "
            f"faults: {values['faults'] or 'none'}" + (", STALLED" if values.get("stalled") else ""))


@dataclass(frozen=True)
class StrokeCondition:
    """A state of the well that a stroke summary shows; WARN at the stroke that enters it and at the one that leaves it.

    Attributes
    ----------
    name : the state, as the log says it
    holds : (summary values) -> bool, whether the stroke is in the state
    entered, left : (summary values) -> str, the warning's text after ``name:``
    """

    name: str
    holds: Callable[[dict], bool]
    entered: Callable[[dict], str]
    left: Callable[[dict], str]


STROKE_CONDITIONS = (
    StrokeCondition(
        "pump-off", lambda v: v["pump_fillage"] < PUMP_OFF_FILLAGE,
        lambda v: (f"stroke {v['stroke']} filled the pump to {v['pump_fillage']:.2f}, below {PUMP_OFF_FILLAGE:.2f} "
                   f"(fluid pound, or gas): fluid level {v['fluid_level']:.1f} m"),
        lambda v: f"ended, stroke {v['stroke']} filled the pump to {v['pump_fillage']:.2f}"),
    StrokeCondition(
        "stall", lambda v: bool(v.get("stalled", False)),
        lambda v: f"the crank stopped or reversed with the motor on in stroke {v['stroke']}: {v['stall_reason']}",
        lambda v: f"ended, the crank turned through stroke {v['stroke']}"),
)


class WellLog:
    """The log lines of one well node (``node``: its logger, its ``params.log_strokes``)."""

    def __init__(self, node, conditions=STROKE_CONDITIONS):
        self.node = node
        self.conditions = conditions
        self.states = {condition.name: False for condition in conditions}  # the last stroke's

    def on_stroke(self, values: dict, t: float) -> None:
        """A stroke summary was published at sim time ``t`` [s]: its line, and a warning for each change of state."""
        logger = self.node.get_logger()
        if self.node.params.log_strokes:
            logger.info(stroke_line(values))
        for condition in self.conditions:
            holds = bool(condition.holds(values))
            if holds != self.states[condition.name]:
                self.states[condition.name] = holds
                text = condition.entered(values) if holds else condition.left(values)
                logger.warning(f"{condition.name}: {text} (t = {t:.1f} s)")

    def faults_changed(self, before: tuple, after: tuple, t: float) -> None:
        """Warn of the fault labels set and cleared between ``before`` and ``after``, applied at sim time ``t`` [s]."""
        set_now = [label for label in after if label not in before]
        cleared = [label for label in before if label not in after]
        if not set_now and not cleared:
            return
        changes = [f"fault set: {label}" for label in set_now] + [f"fault cleared: {label}" for label in cleared]
        self.node.get_logger().warning(f"{', '.join(changes)} (t = {t:.1f} s); active faults: "
                                       f"{', '.join(after) or 'none'}")


def where_to_look(namespace: str, bag_path: str | None, log_strokes: bool) -> str:
    """The start-up line of a node in ``namespace``: where the strokes show, the bag it records (or how to start it)."""
    summary, record = topics.resolved("stroke/summary", namespace), topics.resolved("record", namespace)
    lines = "a line a stroke follows here; " if log_strokes else ""
    bag = f"recording to {bag_path}" if bag_path else \
        f"not recording (ros2 service call {record} std_srvs/srv/SetBool '{{data: true}}' starts a bag)"
    return f"{lines}the whole stroke summary: ros2 topic echo {summary}; {bag}"


def fleet_where_to_look(status_name: str, namespace: str, field_bag: str | None, well_bags: dict[str, str]) -> str:
    """Where to look, for a fleet's start-up line (after its wells' namespaces): its status, one well's strokes
    (the well in ``namespace``), the bags recorded.

    ``status_name`` is the fleet's ``/diagnostics`` status (``/<field>/fleet: field``), ``field_bag`` the
    field's bag (``--bag``) or None, ``well_bags`` namespace -> bag of the wells that record their own.
    """
    status = topics.resolved("/diagnostics", "/")
    summary = topics.resolved("stroke/summary", namespace)
    bags = ([f"recording the field to {field_bag}"] if field_bag else []) + \
        [f"{well} recording to {bag}" for well, bag in well_bags.items()]
    return (f"the field's status: ros2 topic echo {status} (status '{status_name}', each well's its own); "
            f"one well's strokes: ros2 topic echo {summary}; "
            + ("; ".join(bags) if bags else "not recording (--bag FOLDER records the whole field)"))
