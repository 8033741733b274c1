"""Each class of the card library (issue #25) from its physics: the label against a closed form or a conservation law.

The samples come from the generator itself (``tests/data/card_space_small.yaml``:
a 600 m well of 3/4 in rods, 20 m elements), drawn and run as ``srs-sim
dataset`` draws and runs them; a twin is the same sample with its fault
removed. Every expected number is computed here from the physics named in the
test, never taken from the generator's own labels.
"""

import math
import os

import numpy as np
import pytest

from srs_sim.dataset.card_classes import CONDITIONS
from srs_sim.dataset.sample_draw import class_of, draw_sample
from srs_sim.dataset.sample_run import card_row, run_to_steady
from srs_sim.dataset.space_file import read_space
from srs_sim.model.well.simulation import Simulation

SPACE = os.path.join(os.path.dirname(__file__), "data", "card_space_small.yaml")
SEED = 3
GRAVITY = 9.81
LEAK_DISCHARGE_COEFFICIENT = 0.6  # the sharp-edged orifice of the model's leak (pump_chamber.py)
TAG_STIFFNESS = 2e7  # [N/m] the model's cage contact stiffness (pump_chamber.TAG_STIFFNESS_DEFAULT)

pytestmark = pytest.mark.xdist_group("dataset_classes")


@pytest.fixture(scope="module")
def space():
    return read_space(SPACE)


def _steady(params, exact_strokes=None):
    sim = Simulation(params)
    stroke, strokes, steady = run_to_steady(sim, 3, 25, exact_strokes)
    assert steady or exact_strokes
    return sim, stroke, strokes


def sample_of(space, name):
    """(params, sim, stroke, row) of the first sample of class ``name`` in the library of SEED."""
    index = next(i for i in range(len(space.class_names)) if class_of(space, SEED, i) == name)
    sample = draw_sample(space, SEED, index)
    params = sample.parameters(space)
    exact = space.classes[name].strokes
    sim, stroke, strokes = _steady(params, exact)
    return params, sim, stroke, card_row(sample, params, sim, stroke, strokes, True, space.card_samples)


def plunger_area(params):
    return math.pi * params.pump.plunger_diameter ** 2 / 4.0


def discharge_pressure(params):
    """Tubing pressure at the pump: P_o + rho*g*TVD (vertical well here)."""
    return params.wellhead.tubing_pressure + params.fluid.density * GRAVITY * params.well.pump_depth


def while_closed(stroke, valve):
    """Time steps [s] and chamber pressure [Pa] of the stroke's steps with ``valve`` closed."""
    dt = np.diff(stroke.t)
    closed = stroke.rows[1:, 0] == stroke.rows[1:, 0]  # all True, the shape of the steps
    closed &= getattr(stroke, valve + "_open")[1:] < 0.5
    return dt[closed], stroke.pump_pressure[1:][closed]


def test_every_condition_of_the_issue_has_a_class_in_the_small_space(space):
    drawn = {c for name in space.class_names for c in space.classes[name].conditions}
    assert drawn == set(CONDITIONS)


def test_full_pump_fills_and_passes_what_it_takes_in(space):
    # Conservation of the liquid over a periodic stroke: what enters the chamber leaves it.
    params, _, stroke, row = sample_of(space, "full_pump")
    assert row["fillage"] > 0.98
    assert row["produced_liquid"] == pytest.approx(row["intake_liquid"], rel=0.01)
    assert abs(row["pump_card_fillage"] - row["fillage"]) < 0.02


def test_fluid_pound_intake_equals_the_inflow_and_the_card_reads_the_compressed_gas(space):
    params, _, stroke, row = sample_of(space, "fluid_pound")
    area = plunger_area(params)
    # Steady state mass balance with the linear IPR: liquid in per stroke = J*(p_r - p_wf)*T, p_wf the intake
    # pressure plus the liquid head from the pump down to the perforations.
    p_wf = row["pump_intake_pressure"] + params.fluid.density * GRAVITY * (
        params.reservoir.mid_perforation_depth - params.well.pump_depth)
    inflow = params.reservoir.productivity_index * (params.reservoir.pressure - p_wf) * row["period"]
    assert row["fillage"] * area * row["plunger_stroke"] == pytest.approx(inflow, rel=0.01)
    assert row["fillage"] < 0.7
    # The card's fillage (net/intake stroke at the mid-load crossing, diagnostics.fillage): the liquid plus the
    # gas that filled the rest of the stroke at intake pressure, compressed polytropically (p*V^n constant) to
    # the mid-load pressure (p_s + p_d)/2 where the travelling valve's load release is read.
    f, n = row["fillage"], params.pump.polytropic_exponent
    p_s, p_d = row["pump_intake_pressure"], discharge_pressure(params)
    card = f + (1.0 - f) * (p_s / (0.5 * (p_s + p_d))) ** (1.0 / n)
    assert row["pump_card_fillage"] == pytest.approx(card, abs=0.01)


def test_gas_interference_splits_the_intake_by_the_gas_liquid_ratio(space):
    params, _, stroke, row = sample_of(space, "gas_interference")
    r = params.pump.gas_liquid_ratio
    # Free gas enters with the liquid at r m^3 per m^3 at intake pressure: of the barrel volume swept, 1/(1+r)
    # is liquid (less what the gas left in the dead volume takes when it re-expands).
    assert row["gas_fraction"] == pytest.approx(r / (1.0 + r))
    assert 1.0 / (1.0 + r) - 0.05 < row["fillage"] <= 1.0 / (1.0 + r) + 0.005
    assert row["produced_liquid"] == pytest.approx(row["intake_liquid"], rel=0.01)


def test_gas_lock_produces_no_more_than_the_liquid_of_the_slug(space):
    params, _, stroke, row = sample_of(space, "gas_lock")
    area = plunger_area(params)
    # A slug of r m^3 gas per m^3 liquid brings at most A_p*S/(1+r) of liquid a stroke; at steady state the
    # chamber passes on what it takes in (conservation of the liquid), so the pump produces no more than that,
    # the travelling valve opening only at the bottom of the stroke, where the compressed slug reaches p_d.
    r = params.faults.gas_slug_ratio
    assert row["produced_liquid"] == pytest.approx(row["intake_liquid"], rel=0.02, abs=1e-8)
    assert row["intake_liquid"] <= area * row["plunger_stroke"] / (1.0 + r)
    open_time = float(np.sum(np.diff(stroke.t)[stroke.traveling_valve_open[1:] > 0.5]))
    assert open_time < 0.05 * row["period"]
    assert row["fillage"] < 0.02 and row["gas_fraction"] == pytest.approx(r / (1.0 + r))


def _twin(params, exact_strokes=None, **values):
    return _steady(params.with_values(values), exact_strokes)[1]


def test_travelling_valve_leak_loses_the_orifice_flow_on_the_upstroke(space):
    params, _, stroke, row = sample_of(space, "traveling_valve_leak")
    tight = _twin(params, **{"faults.traveling_valve_leak_area": 0.0})
    area = plunger_area(params)
    # Torricelli's orifice Q = C_d*A*sqrt(2*dp/rho) from the tubing (p_d) into the chamber while the travelling
    # valve is closed (the upstroke): the production lost against the tight twin.
    dt, p = while_closed(stroke, "traveling_valve")
    dp = np.maximum(discharge_pressure(params) - p, 0.0)
    leaked = float(np.sum(LEAK_DISCHARGE_COEFFICIENT * params.faults.traveling_valve_leak_area
                          * np.sqrt(2.0 * dp / params.fluid.density) * dt))
    lost = tight.discharged_liquid(area) - row["produced_liquid"]
    assert lost == pytest.approx(leaked, rel=0.1)


def test_standing_valve_leak_loses_the_orifice_flow_on_the_downstroke(space):
    params, _, stroke, row = sample_of(space, "standing_valve_leak")
    tight = _twin(params, **{"faults.standing_valve_leak_area": 0.0})
    area = plunger_area(params)
    # Torricelli's orifice from the chamber back to the intake (p_s) while the standing valve is closed.
    dt, p = while_closed(stroke, "standing_valve")
    dp = np.maximum(p - row["pump_intake_pressure"], 0.0)
    leaked = float(np.sum(LEAK_DISCHARGE_COEFFICIENT * params.faults.standing_valve_leak_area
                          * np.sqrt(2.0 * dp / params.fluid.density) * dt))
    lost = tight.discharged_liquid(area) - row["produced_liquid"]
    assert lost == pytest.approx(leaked, rel=0.1)


def test_worn_pump_slips_the_annular_poiseuille_flow(space):
    params, _, stroke, row = sample_of(space, "worn_pump")
    new = _twin(params, **{"faults.worn_pump_clearance": 0.0})
    area = plunger_area(params)
    # Newtonian flow in the narrow gap (MODEL.md 2, Eq. 20 with eps = 0): Q = pi*D*delta^3*dp/(12*mu*L_p) down
    # the gap, less the plunger wall's drag pi*D*delta*v_p/2, while the travelling valve is closed; the slip of
    # the new pump's gap taken off the same way.
    d, mu, length = params.pump.plunger_diameter, params.fluid.consistency, params.pump.plunger_length
    dt, p = while_closed(stroke, "traveling_valve")
    closed = stroke.traveling_valve_open[1:] < 0.5
    v = stroke.plunger_velocity[1:][closed]
    dp = discharge_pressure(params) - p

    def slip(delta):
        return float(np.sum((math.pi * d * delta ** 3 * dp / (12.0 * mu * length) - math.pi * d * delta * v / 2.0) * dt))

    expected = slip(params.faults.worn_pump_clearance) - slip(params.pump.clearance)
    lost = new.discharged_liquid(area) - row["produced_liquid"]
    assert lost == pytest.approx(expected, rel=0.15)


def test_pump_tagging_holds_the_plunger_at_the_cage_by_its_contact_force(space):
    params, _, stroke, row = sample_of(space, "pump_tagging")
    spaced = _twin(params, space.classes["pump_tagging"].strokes, **{"faults.pump_tagging": False})
    # The spaced twin's plunger overtravels below its static bottom (position 0) by d; the tagging plunger,
    # spaced at its lowest position, is stopped there by the cage, a stiff spring (Hooke: F = k_tag*penetration,
    # k_tag the model's cage stiffness), which pushes the string's bottom up by that force.
    overtravel = -float(np.min(spaced.plunger_position))
    penetration = -float(np.min(stroke.plunger_position))
    assert overtravel > 0.005 and 0.0 < penetration < 0.1 * overtravel
    assert row["tag_contact_force"] == pytest.approx(TAG_STIFFNESS * penetration)
    push = float(np.min(spaced.plunger_load)) - float(np.min(stroke.plunger_load))
    assert push == pytest.approx(row["tag_contact_force"], rel=0.2)


def test_parted_rod_carries_the_buoyant_string_above_the_break(space):
    params, _, stroke, row = sample_of(space, "parted_rod")
    # Archimedes: the stroke-mean polished-rod load is the buoyant weight of the rods above the break,
    # L_b*A_r*(rho_s - rho_f)*g, less the tubing pressure on the polished rod P_o*A_pr (dynamic and friction
    # terms average out over the stroke).
    rod_area = math.pi * params.rod_string.section_diameters[0] ** 2 / 4.0
    polished_rod_area = math.pi * params.wellhead.polished_rod_diameter ** 2 / 4.0
    buoyant = params.faults.parted_rod_depth * rod_area * (params.rod_string.section_densities[0]
                                                           - params.fluid.density) * GRAVITY
    mean_load = float(np.trapezoid(stroke.polished_rod_load, stroke.t) / row["period"])
    assert mean_load == pytest.approx(buoyant - params.wellhead.tubing_pressure * polished_rod_area, rel=0.02)
    assert row["parted_rod_depth"] == params.faults.parted_rod_depth
    assert abs(row["produced_liquid"]) < 1e-3 * plunger_area(params) * params.drive.stroke_length


def test_unanchored_tubing_loses_the_tubing_stretch_of_eq_26(space):
    params, _, stroke, row = sample_of(space, "unanchored_tubing")
    anchored = _twin(params, **{"tubing.anchored": True})
    # Eq. 26: the fluid load A_p*dp moves from tubing to rods and back each stroke, stretching the free tubing by
    # A_p*dp*L_t/(E_t*A_t): the plunger's stroke relative to the barrel is that much shorter.
    tubing_area = math.pi / 4.0 * (params.tubing.outer_diameter ** 2 - params.tubing.inner_diameter ** 2)
    dp = discharge_pressure(params) - row["pump_intake_pressure"]
    stretch = plunger_area(params) * dp * params.well.pump_depth / (params.tubing.youngs_modulus * tubing_area)
    area = plunger_area(params)
    lost = (anchored.intake_liquid(area) - row["intake_liquid"]) / area
    assert lost == pytest.approx(stretch, rel=0.15)
    assert not row["tubing_anchored"]


def test_heavy_rod_friction_costs_the_surface_its_friction_work(space):
    params, _, stroke, row = sample_of(space, "heavy_rod_friction")
    frictionless = _twin(params, **{"rod_string.section_friction_coefficients": (0.0,)})
    # Energy over a periodic stroke: the polished rod's work (the surface card's area) less the pump's work goes
    # into friction; the Coulomb drag's work (the model's friction power integrated) is what the surface card
    # gains over the frictionless twin.
    def card_work(s):
        return float(np.trapezoid(s.polished_rod_load, s.polished_rod_position))
    assert row["friction_energy"] > 0.0
    gained = card_work(stroke) - card_work(frictionless)
    assert gained == pytest.approx(row["friction_energy"], rel=0.1)


def test_a_combination_carries_both_labels_and_both_physics(space):
    params, _, stroke, row = sample_of(space, "fluid_pound+unanchored_tubing")
    assert row["conditions"] == ["fluid_pound", "unanchored_tubing"] and not row["tubing_anchored"]
    p_wf = row["pump_intake_pressure"] + params.fluid.density * GRAVITY * (
        params.reservoir.mid_perforation_depth - params.well.pump_depth)
    inflow = params.reservoir.productivity_index * (params.reservoir.pressure - p_wf) * row["period"]
    assert row["intake_liquid"] == pytest.approx(inflow, rel=0.01)  # the same IPR balance as fluid_pound
