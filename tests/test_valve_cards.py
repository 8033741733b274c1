"""Issue #12 acceptance: clean cards on gas-free and gassy pumps, the step's convergence, the stroke's energy.

A card is clean when each valve opens and closes a few times at most in a
steady stroke (4 changes: one ringing re-opening at a stroke end is real), the
polished-rod load carries at most 1 % of its range above 20 Hz (the load minus
its 50 ms moving average, RMS), and successive strokes agree to the periodic
steady-state tolerance 1e-3 within 15 strokes.
"""

from pathlib import Path

import numpy as np
import pytest

from srs_sim.model.pump import pump_chamber as pc
from srs_sim.model.rods.coulomb_friction import coulomb_force
from srs_sim.model.parameters.table import load_parameters
from srs_sim.model.well.simulation import Simulation

CONFIG = Path(__file__).resolve().parent.parent / "config"

WELLS = {
    "paper_well_gas_free": ("well_62_39.yaml", {"pump.gas_liquid_ratio": 0.0}),
    "paper_well": ("well_62_39.yaml", {}),
    "pump_off_demo_gas_free": ("pump_off_demo.yaml", {"pump.gas_liquid_ratio": 0.0}),
    "water_well": ("water_well.yaml", {}),
}


def params(case, **more):
    name, overrides = WELLS[case]
    return load_parameters(str(CONFIG / name), {**overrides, **more})


def changes(stroke, valve):
    return int(np.count_nonzero(np.diff(getattr(stroke, f"{valve}_valve_open"))))


def high_frequency_share(stroke):
    """RMS of the polished-rod load above ~20 Hz (load less its 50 ms moving average) over the load range."""
    load = stroke.polished_rod_load
    window = max(int(round(0.05 / np.median(np.diff(stroke.t)))), 1)
    smooth = np.convolve(load, np.ones(window) / window, mode="same")
    core = slice(window, load.size - window)
    return np.sqrt(np.mean((load[core] - smooth[core]) ** 2)) / (load.max() - load.min())


@pytest.mark.parametrize("case", list(WELLS))
def test_cards_are_clean_and_periodic(case):
    # Steady within 15 strokes, and the cards of steady strokes clean: the stroke the tracker first finds
    # steady and the two after it (all within 1e-3 of their predecessors), no longer always strokes 13-15
    # (issue #21: the strokes after the steady state are more of the same periodic card, at 30 s each).
    sim = Simulation(params(case))
    tracker = sim.trackers[0]
    while tracker.steady_at is None and tracker.count < 15:
        sim.run(strokes=1)
    assert tracker.steady_at is not None and tracker.steady_at <= 15, [s.difference for s in tracker.strokes]
    sim.run(strokes=2)
    strokes = tracker.strokes
    assert [s.number for s in strokes[-3:]] == [tracker.steady_at + k for k in range(3)]
    for stroke in strokes[-3:]:
        for valve in ("standing", "traveling"):
            assert 2 <= changes(stroke, valve) <= 4, (stroke.number, valve, changes(stroke, valve))
        assert high_frequency_share(stroke) < 0.01


def test_gas_free_paper_well_converges_with_the_step():
    # h and h/4: the valve openings and closings (plunger positions) within 1 mm, the PPRL within 0.1 %. At h/4
    # the balls' rate limit (ball_valve: their inertia is raised where their own rates exceed what the step
    # resolves) is raised 4 times too, so the regularization is refined with the step and checked with it.
    base = params("paper_well_gas_free")
    h = Simulation(base).h
    results = []
    for refine in (1.0, 4.0):
        sim = Simulation(params("paper_well_gas_free", **{"numerics.time_step": h / refine}))
        sim.dynamics.pump.set_rate_limit(refine * sim.dynamics.pump.rate_limit)
        stroke = sim.run(strokes=5)[-1]
        results.append((stroke.valve_positions(), stroke.peak_load))
    (coarse, pprl_coarse), (fine, pprl_fine) = results
    for key in coarse:
        assert abs(coarse[key] - fine[key]) < 1e-3, (key, coarse[key], fine[key])
    assert pprl_coarse == pytest.approx(pprl_fine, rel=1e-3)


def test_polished_rod_work_is_pump_work_friction_and_drag_over_a_steady_stroke():
    # Over one steady stroke of the gas-free paper well (rigid top, Newtonian drag on the nodes):
    #   int PRL*v_pr dt = stuffing-box work + rod drag work + work into the pump (pressure, clearance
    #                     shear and dry friction on the plunger) + change of the rods' energy,
    # each integrated by the trapezoid rule over the model steps; within 1 % of the polished-rod work.
    # The stuffing box and the plunger's dry friction (the table's defaults, which the paper's config turns
    # off: 100 lbf each, a well-adjusted box and half of RODSTAR's default pump friction) are Coulomb: each
    # does 2*F*stroke per stroke, less its ramp's share.
    p = params("paper_well_gas_free", **{"wellhead.stuffing_box_friction": 445.0, "pump.mechanical_friction": 445.0})
    sim = Simulation(p)
    sim.run(strokes=6)
    dyn = sim.dynamics
    n, pump = dyn.n, dyn.pump
    form, coefficient, exponent, _ = dyn._drag
    assert p.fluid.flow_index == 1.0  # linear drag: F_i = -c_i*v_i
    box, box_inverse_scale = dyn._stuffing_box
    c = pump.constants
    names = ("prl", "box", "drag", "pump", "dry")
    power = {name: [] for name in names}
    times, energy = [], []
    start = sim.trackers[0].count
    plunger_travel = []

    def record():
        x = sim.x
        s, sv, _ = sim.drive.motion(sim.t)
        obs = sim.observed
        v = x[0, n:2 * n]
        v_bottom = v[-1]
        power["prl"].append(obs.polished_rod_load[0] * sv[0])
        power["box"].append(-coulomb_force(box, sv[0], box_inverse_scale, np.inf) * sv[0])
        power["drag"].append(float(np.sum(coefficient * v * v)))
        # The pump's force on the bottom node, downward +, less its constant part (in the rods' potential).
        power["pump"].append(-(obs.pump_force[0] - pump.static_force()) * v_bottom)
        power["dry"].append(-coulomb_force(c[pc.MECHANICAL_FRICTION], v_bottom, c[pc.MECHANICAL_INVERSE_VELOCITY_SCALE],
                                           c[pc.MECHANICAL_SLOPE_LIMIT]) * v_bottom)
        times.append(sim.t)
        energy.append(float(dyn.energy(x)[0]))
        plunger_travel.append(sim.latest[0, 4])

    record()
    while sim.trackers[0].count < start + 1:
        sim.step()
        record()
        sim.flush()
    work = {name: float(np.trapezoid(power[name], times)) for name in names}
    change = energy[-1] - energy[0]
    balance = work["box"] + work["drag"] + work["pump"] + change
    assert work["prl"] == pytest.approx(balance, rel=0.01), (work, change)
    assert box > 0.0 and work["box"] == pytest.approx(2 * box * p.drive.stroke_length, rel=0.02)
    stroke = np.ptp(plunger_travel)
    assert 0.0 < work["dry"] <= 2 * c[pc.MECHANICAL_FRICTION] * stroke * 1.001
    assert work["dry"] == pytest.approx(2 * c[pc.MECHANICAL_FRICTION] * stroke, rel=0.1)
