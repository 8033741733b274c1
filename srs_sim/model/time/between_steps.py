"""What a time loop carries from one model step to the next, declared once: ``BetweenStepState``.

A :class:`~srs_sim.model.well.simulation.Simulation` keeps its state
between steps in one of these, and a batch of wells
(``simulation_batch``) moves states between its members and its engine
only through :func:`join` and :func:`part`, field by field by the rule each
field declares. So a piece of state added to the loop is a field here, and
a batch carries it without being told: there is no second list of names to
forget it in (``tests/test_between_steps.py`` fails when a Simulation
changes anything across a step that is not declared here or owned by its
drive).

The rules (each field's ``metadata["wells"]``):

``shared``   one value for all wells of a batch: time (``batch_key``: a batch's
             members are at the same time).
``rows``     one row per well on the first axis (an ``Observation``: each of its
             arrays): concatenated by ``join``, one row taken by ``part``.
``count``    a per-well counter, an int in a Simulation of one well's own: a
             (wells,) int array in a batch's engine, which counts each well
             (the steps, each well's own events).
``pending``  a per-well time or none (``None`` in one well, ``inf`` in a batch's
             (wells,) array): the unit's pending switch-on, which a batch makes
             per well itself.

Not in it: the parameters in force (``update_parameters`` sets them, never a
step), the strokes tracked and the log not yet flushed (each well keeps its
own; a batch hands the rows on with ``Simulation.append_rows``), and the
drive's own state, which the drive carries with its own protocol
(``HarmonicUnit.take_wells``, ``give_well``, ``continue_from``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields, replace

import numpy as np

from .step_contract import Observation

RULES = ("shared", "rows", "count", "pending")


def _declared(rule: str, doc: str):
    return field(metadata={"wells": rule, "doc": doc})


@dataclass
class BetweenStepState:
    """The state of a time loop between two steps; the arrays are shaped (wells, ...)."""

    t: float = _declared("shared", "time  [s]")
    step_count: int | np.ndarray = _declared("count", "model steps taken since time 0")
    event_count: int | np.ndarray = _declared("count", "pump events (valve openings and closings) located so far")
    start_at: float | np.ndarray | None = _declared("pending", "time of a pending switch-on of the unit  [s]")
    x: np.ndarray = _declared("rows", "the dynamics' continuous state: rod nodes, then the pump's states")
    phase: np.ndarray = _declared("rows", "the pump's phase, the dynamics' discrete state (set_phase)")
    observed: Observation = _declared("rows", "the dynamics' Observation at (t, x): the next step's event values")
    latest: np.ndarray = _declared("rows", "the raw log rows of the last step (or of time 0)")

    def copy(self) -> "BetweenStepState":
        """A state that shares no array with this one."""
        return replace(self, **{f.name: _copy(getattr(self, f.name)) for f in fields(self)})


def declared_fields(doc: bool = False) -> dict[str, str]:
    """Field name -> its rule (with ``doc``: its description), in declaration order."""
    return {f.name: f.metadata["doc" if doc else "wells"] for f in fields(BetweenStepState)}


class _InState:
    """An attribute of a loop that is the field of the same name of its ``state``."""

    def __init__(self, name: str, doc: str):
        self.name, self.__doc__ = name, doc

    def __get__(self, owner_instance, owner=None):
        return self if owner_instance is None else getattr(owner_instance.state, self.name)

    def __set__(self, owner_instance, value) -> None:
        setattr(owner_instance.state, self.name, value)


def state_attributes(but: tuple = ()):
    """Class decorator: every declared field (but those named) becomes an attribute of the class, read from and
    written to its instances' ``state``; a new field needs no line in the class."""
    def decorate(cls):
        for name, doc in declared_fields(doc=True).items():
            if name not in but:
                setattr(cls, name, _InState(name, doc))
        return cls
    return decorate


def _copy(value):
    if isinstance(value, np.ndarray):
        return value.copy()
    if isinstance(value, tuple):
        return type(value)(*(_copy(v) for v in value))
    return value


def _concatenate(values):
    first = values[0]
    if isinstance(first, tuple):  # an Observation: each of its arrays
        return type(first)(*(np.concatenate(parts) for parts in zip(*values)))
    return np.concatenate(values)


def _row(value, w: int):
    if isinstance(value, tuple):
        return type(value)(*(v[w:w + 1].copy() for v in value))
    return value[w:w + 1].copy()


def join(states) -> BetweenStepState:
    """The states of one-well loops (a batch's members, in order) as one state of as many wells."""
    joined = {}
    for name, rule in declared_fields().items():
        values = [getattr(s, name) for s in states]
        if rule == "shared":
            if any(v != values[0] for v in values):
                raise ValueError(f"join: the states differ in {name}, which a batch's wells share")
            joined[name] = values[0]
        elif rule == "rows":
            joined[name] = _concatenate(values)
        elif rule == "count":
            joined[name] = np.array(values, dtype=np.int64)
        elif rule == "pending":
            joined[name] = np.array([math.inf if v is None else v for v in values], dtype=float)
        else:
            raise ValueError(f"{name}: no rule {rule!r} (one of {RULES})")
    return BetweenStepState(**joined)


def part(state: BetweenStepState, w: int) -> BetweenStepState:
    """Well w of a joined state, as the state of a one-well loop (copies, sharing nothing with ``state``)."""
    parted = {}
    for name, rule in declared_fields().items():
        value = getattr(state, name)
        if rule == "shared":
            parted[name] = value
        elif rule == "rows":
            parted[name] = _row(value, w)
        elif rule == "count":
            parted[name] = int(value[w])
        elif rule == "pending":
            parted[name] = None if math.isinf(value[w]) else float(value[w])
        else:
            raise ValueError(f"{name}: no rule {rule!r} (one of {RULES})")
    return BetweenStepState(**parted)
