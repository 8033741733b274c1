"""The state a Simulation carries between steps is the one declared object, BetweenStepState (issue #21 point 1).

A batch of wells (``simulation_batch``) moves states only as these objects,
so what the object does not declare a batch would silently drop. The first
test is the guard: it steps Simulations of every kind of well through valve
events and a delayed switch-on and fails when anything of a Simulation or of
the objects it owns changes across ``advance`` that is neither a declared
field nor in the short list below of what a step recomputes before reading
it. The others show the declared state is enough: a fresh Simulation given
it (and the unit's own state) goes on bit for bit, and join/part round-trip
every field.
"""

import dataclasses

import numpy as np
import pytest

from srs_sim.model.parameters.table import load_parameters
from srs_sim.model.time.between_steps import RULES, BetweenStepState, declared_fields, join, part
from srs_sim.model.well.simulation import Simulation

from helpers import well_62_39

FAST = dict(rod_string__element_length=25.0)

# What a step changes in the objects a Simulation owns that is not state carried to the next step, and why.
NOT_CARRIED = {
    "dynamics.phase": "the state's phase itself (take_state: the dynamics' phase is state.phase)",
    "dynamics._bottom_force": "set_phase: the pump's force in the phase, recomputed from it",
    "dynamics._free_bottom": "set_phase: whether the phase holds the plunger, recomputed from it",
    "dynamics._bottom_buffer": "scratch: the pump's force, written by rhs before chain_rhs reads it",
    "dynamics._coulomb_buffers": "scratch: side loads, written by every sample before it reads them",
    "dynamics.internal_damping._scratch": "scratch of the implicit damping step",
    "integrator._cache": "memo of ETDRK4's coefficients for (stiff part, step): recomputed on a miss",
    "integrator._cache_key": "the (stiff part, step) of that memo",
}
# The drive carries its own state between steps (HarmonicUnit.take_wells, give_well, continue_from).
OWN_STATE = ("state", "drive")


def walk(obj, path="", seen=None):
    """(path, value) of every attribute reachable from obj through srs_sim objects and containers, copied."""
    seen = set() if seen is None else seen
    if id(obj) in seen:
        return
    seen.add(id(obj))
    items = vars(obj).items() if hasattr(obj, "__dict__") else ()
    for name, value in items:
        here = f"{path}{name}"
        if not path and name in OWN_STATE:
            continue
        yield from value_of(value, here, seen)


def value_of(value, here, seen):
    if isinstance(value, np.ndarray):
        yield here, value.copy()
    elif isinstance(value, (list, tuple)):
        for k, item in enumerate(value):
            yield from value_of(item, f"{here}[{k}]", seen)
    elif isinstance(value, dict):
        for key, item in value.items():
            yield from value_of(item, f"{here}[{key!r}]", seen)
    elif type(value).__module__.startswith("srs_sim") and hasattr(value, "__dict__") \
            and not isinstance(value, type) and not dataclasses.is_dataclass(value):
        yield from walk(value, here + ".", seen)
    else:
        yield here, value


def same(a, b) -> bool:
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        return isinstance(a, np.ndarray) and isinstance(b, np.ndarray) and a.shape == b.shape and \
            np.array_equal(a, b, equal_nan=a.dtype.kind == "f")
    return a is b or a == b


def assert_same_state(a: BetweenStepState, b: BetweenStepState) -> None:
    """Every field equal, bit for bit (NaN where NaN)."""
    for name in declared_fields():
        mine, theirs = getattr(a, name), getattr(b, name)
        if mine is None or theirs is None:
            assert mine is theirs, name
            continue
        pairs = zip(mine, theirs) if isinstance(mine, tuple) else [(mine, theirs)]  # an Observation: each array
        for x, y in pairs:
            np.testing.assert_array_equal(np.asarray(x), np.asarray(y), err_msg=name)


def deviated(**more):
    return load_parameters("config/deviated_demo.yaml", {"rod_string.element_length": 50.0, **more})


WELLS = {
    "chamber pump, vertical": lambda: well_62_39(**FAST),
    "ideal pump, absorber": lambda: well_62_39(pump__model="ideal", absorber__enabled=True, **FAST),
    "chamber pump, deviated": lambda: deviated(),
    "switched on at 0.5 s": lambda: well_62_39(drive__start_at=0.5, **FAST),
    "beam unit": lambda: well_62_39(drive__mode="unit", **FAST),
}


@pytest.mark.parametrize("well", WELLS)
def test_a_step_changes_nothing_of_a_simulation_but_its_declared_state(well):
    sim = Simulation(WELLS[well]())
    before = dict(walk(sim))
    events, t0 = sim.event_count, sim.t
    for _ in range(int(round((1.0 + 120.0 / sim.params.drive.spm) / sim.h))):  # two strokes: the valves move
        sim.advance()
    assert sim.event_count - events >= 4 and sim.t > t0
    after = dict(walk(sim))
    changed = {path for path in before.keys() | after.keys()
               if path not in before or path not in after or not same(before[path], after[path])}
    undeclared = sorted(path for path in changed
                        if not any(path == known or path.startswith((known + "[", known + ".")) for known in NOT_CARRIED))
    assert not undeclared, (f"{undeclared} changed across Simulation.advance: state carried between steps "
                            f"belongs in BetweenStepState (srs_sim/model/time/between_steps.py)")


@pytest.mark.parametrize("well", ["chamber pump, vertical", "chamber pump, deviated", "switched on at 0.5 s"])
def test_a_fresh_simulation_given_the_state_goes_on_bit_for_bit(well):
    params = WELLS[well]()
    ran, fresh = Simulation(params), Simulation(params)
    for _ in range(int(round(0.3 / ran.h))):  # before the switch-on of the delayed well: it carries the pending
        ran.step()
    fresh.take_state(ran.state.copy())
    fresh.drive.continue_from(ran.drive)
    steps = int(round(120.0 / params.drive.spm / ran.h))  # two strokes: the valves move
    rows = np.array([ran.step().copy() for _ in range(steps)])
    again = np.array([fresh.step().copy() for _ in range(steps)])
    assert ran.event_count >= 4
    np.testing.assert_array_equal(again, rows)
    assert_same_state(fresh.state, ran.state)


def test_join_and_part_carry_every_field_of_every_well():
    assert set(declared_fields().values()) <= set(RULES)
    params = well_62_39(**FAST)
    sims = [Simulation(params.with_values({"drive.start_at": start})) for start in (0.0, 2.0, 0.0)]
    for k, sim in enumerate(sims):  # three different states at one time
        sim.x = sim.x + 1e-4 * k
        sim.step_count, sim.event_count = 10 * k, k
    joined = join([sim.state for sim in sims])
    assert joined.x.shape == (3, sims[0].x.shape[1]) and list(joined.step_count) == [0, 10, 20]
    assert np.isinf(joined.start_at[0]) and joined.start_at[1] == 2.0
    for w, sim in enumerate(sims):
        back = part(joined, w)
        assert_same_state(back, sim.state)
        assert back.x is not joined.x and not np.shares_memory(back.x, joined.x)


def test_wells_at_different_times_are_not_joined():
    params = well_62_39(**FAST)
    a, b = Simulation(params), Simulation(params)
    b.step()
    with pytest.raises(ValueError, match="differ in t"):
        join([a.state, b.state])


def test_the_harmonic_unit_carries_all_it_changes_across_a_step_through_a_batch():
    # The drive's own state between steps is the drive's (not in BetweenStepState): a batch moves it with
    # take_wells and give_well. Whatever a step changes in a unit must arrive in the unit a well gets back.
    sim = Simulation(well_62_39(drive__start_at=0.5, **FAST))
    unit = sim.drive
    before = dict(walk(unit))
    for _ in range(int(round(2.0 / sim.h))):  # through the switch-on and into the stroke
        sim.advance()
    after = dict(walk(unit))
    changed = sorted(path for path in after if not same(before.get(path), after[path]))
    assert {"phase", "omega", "running"} <= {path.split("[")[0] for path in changed}
    engine = Simulation(well_62_39(**FAST), wells=2, drive=type(unit)(unit.stroke_length, unit.target_spm, 2))
    engine.drive.take_wells([unit, Simulation(well_62_39(**FAST)).drive])
    back = Simulation(well_62_39(**FAST)).drive
    engine.drive.give_well(0, back)
    received = dict(walk(back))
    lost = [path for path in changed if not same(received.get(path), after[path])]
    assert not lost, f"{lost}: changed by a step but not carried by HarmonicUnit.take_wells/give_well"
