"""The simulator in a deviated well: weight and hydrostatics by TVD, side loads, rod-tubing Coulomb drag.

Closed forms: the buoyant axial weight of a J-well at rest, the slant well's
normal weight, the capstan law over an arc, the energy the drag dissipates;
and a vertical survey is no survey, bit for bit.
"""

import math

import numpy as np
import pytest

from srs_sim.model.time.integrators import RK4
from srs_sim.model.parameters.parameter_declaration import GRAVITY, ParameterError
from srs_sim.model.parameters.table import load_parameters
from srs_sim.model.drive.polished_rod_motion import HarmonicUnit
from srs_sim.model.rods.rod_tubing_friction import LOAD_BOUND_FACTOR
from srs_sim.model.rods.side_load import side_load_per_length
from srs_sim.model.well.simulation import Simulation
from srs_sim.model.time.steady_state import COLUMN
from srs_sim.model.rods.survey import survey_of

from helpers import well_62_39

DEMO = "config/deviated_demo.yaml"
SLANT = {"survey.measured_depths": [0.0, 2000.0], "survey.inclinations": [30.0, 30.0],
         "survey.azimuths": [0.0, 0.0]}


def demo(**overrides):
    return load_parameters(DEMO, {k.replace("__", "."): v for k, v in overrides.items()})


def areas(p):
    return np.pi * np.array(p.rod_string.section_diameters) ** 2 / 4.0


def buoyed_per_length(p):
    """w_b = (rho - rho_l)*A*g of each section  [N/m]."""
    return (np.array(p.rod_string.section_densities) - p.fluid.density) * GRAVITY * areas(p)


def card_area(position, load):
    """Work around a closed card, the trapezoidal integral of load d(position)  [J]."""
    return float(np.trapezoid(load, position))


def test_a_vertical_survey_is_no_survey_bit_for_bit():
    # cos(0) = 1, TVD = MD with no round-off (the shortfall MD - TVD is an exact 0), no side
    # load, so every deviated term adds an exact zero: the same sample rows to the last bit,
    # through the chamber pump's valve events (azimuths of a vertical hole mean nothing, and
    # one crosses north). 25 m elements keep three strokes short.
    p = well_62_39(rod_string__element_length=25.0)
    vertical = p.with_values({"survey.measured_depths": [0.0, 700.0, 2100.0], "survey.inclinations": [0.0] * 3,
                              "survey.azimuths": [10.0, 359.0, 3.0]})
    runs = []
    for params in (p, vertical):
        sim = Simulation(params)
        rows = []
        sim.listeners.append(rows.append)
        sim.run(strokes=3)
        runs.append(np.concatenate(rows))
    assert Simulation(vertical).dynamics.tubing_friction.enabled  # the friction code really ran
    assert runs[0].shape == runs[1].shape
    assert np.array_equal(runs[0], runs[1], equal_nan=True)


def test_j_well_at_rest_carries_the_buoyant_axial_weight():
    # At rest the polished rod carries each section's buoyant weight times its rise in
    # TVD (w*cos(I) integrated), the plunger's along the hole at the pump, less P_o on
    # the polished rod: Archimedes by TVD out of the true-force form (weights in air along the
    # rod, p_t by TVD on the shoulder and the bottom). A direct linear solve: round-off only.
    p = demo()
    path = survey_of(p)
    bounds = np.cumsum([0.0] + list(p.rod_string.section_lengths))
    rises = np.diff(path.tvd(bounds))
    plunger = p.pump.plunger_mass * GRAVITY * (1.0 - p.fluid.density / 7850.0) * math.cos(math.radians(40.0))
    polished_rod = math.pi * p.wellhead.polished_rod_diameter ** 2 / 4.0
    expected = float(np.sum(buoyed_per_length(p) * rises)) + plunger - p.wellhead.tubing_pressure * polished_rod
    assert expected < 0.9 * float(np.sum(buoyed_per_length(p) * p.rod_string.section_lengths))  # well off vertical
    sim = Simulation(p, drive=HarmonicUnit(p.drive.stroke_length, p.drive.spm, running=False))
    assert sim.latest_sample()[0, 3] == pytest.approx(expected, rel=1e-9)
    # The pump's pressures by TVD: discharge P_o + rho*g*TVD_pump, intake P_c + rho*g*(TVD_pump - H_dl).
    pump, tvd = sim.dynamics.pump, float(path.tvd(p.well.pump_depth))
    gradient = p.fluid.density * GRAVITY
    assert pump.discharge_pressure == pytest.approx(p.wellhead.tubing_pressure + gradient * tvd, rel=1e-12)
    assert pump.intake_pressure == pytest.approx(
        p.wellhead.casing_pressure + gradient * (tvd - p.well.dynamic_fluid_level), rel=1e-12)


def test_annulus_column_in_the_hold_is_its_height_over_cos_inclination():
    # With inflow the annulus holds V_a of liquid, a column of measured length V_a/A_ann on
    # the pump. The demo's level (630 m TVD) lies in the 40 deg hold, so the column is
    # straight: its length is its height over cos(40 deg), exactly, and the intake pressure
    # and level the model reports at the start are those of the configured level (the
    # table's linear pieces are exact on a straight hole: round-off only).
    p = demo(reservoir__inflow="linear")
    sim = Simulation(p)
    pump = sim.dynamics.pump
    tvd = float(survey_of(p).tvd(p.well.pump_depth))
    height = tvd - p.well.dynamic_fluid_level
    annulus = sim.x[0, 2 * sim.dynamics.n + 5]
    assert annulus == pytest.approx(pump.annulus_area * height / math.cos(math.radians(40.0)), rel=1e-12)
    sample = sim.latest_sample()[0]
    assert sample[COLUMN["fluid_level"]] == pytest.approx(p.well.dynamic_fluid_level, rel=1e-12)
    assert sample[COLUMN["intake_pressure"]] == pytest.approx(
        p.wellhead.casing_pressure + p.fluid.density * GRAVITY * height, rel=1e-12)


def test_a_level_below_the_pumps_tvd_is_refused():
    with pytest.raises(ParameterError, match=r"well\.dynamic_fluid_level = 800\.0: allowed is at most the pump's "
                                             r"true vertical depth 784\.49"):
        Simulation(demo(well__dynamic_fluid_level=800.0))


def test_slant_hole_side_load_is_the_normal_weight_whatever_the_tension():
    # A straight hole: no curvature, so Eq. 1 of rod_tubing_friction leaves w_b*sin(I) on
    # every element, whatever its tension (checked at rest and in motion). Round-off only.
    p = well_62_39(rod_string__element_length=25.0, **{k.replace(".", "__"): v for k, v in SLANT.items()})
    sim = Simulation(p)
    sections = sim.dynamics.geometry.element_section
    expected = buoyed_per_length(p)[sections] * math.sin(math.radians(30.0))
    np.testing.assert_allclose(sim.dynamics.side_load(sim.x)[0], expected, rtol=1e-12)
    sim.run(duration=4.0)
    np.testing.assert_allclose(sim.dynamics.side_load(sim.x)[0], expected, rtol=1e-12)
    assert sim.latest_sample()[0, COLUMN["peak_side_load"]] == pytest.approx(expected.max(), rel=1e-12)


def test_kernel_side_load_is_johancsiks_formula_in_a_j_well():
    # The compiled node loop against the reference formula (srs_sim.model.rods.side_load) on
    # every piece of every element (elements cut at the stations inside them), with the
    # element's effective tension: the true tension of the state plus p_t(TVD)*A. The
    # tension is the elastic one: the rods' internal damping acts in its own half of the
    # split step (srs_sim.model.rods.internal_damping), the drag's load bound does not see it.
    p = demo()
    sim = Simulation(p)
    sim.run(duration=3.0)
    dyn = sim.dynamics
    g, path = dyn.geometry, survey_of(p)
    owner, pieces = path.element_pieces(np.minimum(g.depth, path.measured_depths[-1]))
    middle_tvd = path.tvd(0.5 * (g.depth[:-1] + g.depth[1:]))
    effective = dyn.k * np.diff(sim.x[0, :dyn.n]) + g.element_area * (p.wellhead.tubing_pressure
                                                              + p.fluid.density * GRAVITY * middle_tvd)
    weight = buoyed_per_length(p)[g.element_section]
    piece = side_load_per_length(effective[owner], weight[owner], pieces.inclination, pieces.build_rate,
                                 pieces.turn_rate) * pieces.lengths / g.element_length[owner]
    expected = np.zeros(g.element_length.size)
    np.add.at(expected, owner, piece)
    np.testing.assert_allclose(dyn.side_load(sim.x)[0], expected, rtol=1e-12, atol=1e-9)
    assert np.count_nonzero(np.bincount(owner) > 1) >= 5  # elements across stations were checked


def test_a_survey_across_north_drags_as_one_across_south():
    # Azimuths 359 -> 1 deg and 179 -> 181 deg are the same 2 deg turn: the same side loads.
    stations = [0.0, 300.0, 600.0, 2000.0]
    loads = []
    for azimuths in ([359.0, 359.0, 1.0, 1.0], [179.0, 179.0, 181.0, 181.0]):
        p = well_62_39(rod_string__element_length=25.0, survey__measured_depths=stations,
                       survey__inclinations=[0.0, 30.0, 30.0, 30.0], survey__azimuths=azimuths)
        sim = Simulation(p)
        loads.append(sim.dynamics.side_load(sim.x)[0])
    np.testing.assert_allclose(loads[0], loads[1], rtol=1e-9)


def test_the_step_takes_the_drags_damping_rate_at_its_load_bound():
    # Eq. 2's linear part damps node i at C_max,i/(m_i*v_s), C_max at an effective tension of
    # LOAD_BOUND_FACTOR times the static top load, its slope capped at m_i*omega_max. At
    # v_s = 5 cm/s the J-well's build gives a rate below the cap: reported as it is, and RK4's
    # step stays the wave limit 2.83/omega_max. At 1 mm/s the cap holds the rate at
    # omega_max: the step is RK4's real-axis limit 2.785/rate, 1.5 % below the wave limit,
    # and the ramp of the nodes in the build is widened to C_max/(m*omega_max).
    smooth = Simulation(demo(rod_string__friction_velocity_scale=0.05))
    dyn = smooth.dynamics
    friction = dyn.tubing_friction
    mass, omega = dyn.geometry.node_mass, dyn.highest_frequency()
    static = (float(np.sum(dyn.geometry.static_force)) + dyn.pump.static_force() + dyn.pump.fluid_load
              + smooth.params.wellhead.tubing_pressure * math.pi * smooth.params.wellhead.polished_rod_diameter ** 2 / 4)
    assert friction.tension_bound == pytest.approx(LOAD_BOUND_FACTOR * static, rel=1e-12)
    rate = float(np.max(friction.node_capacity_bound / (mass * 0.05)))
    assert 0.1 * omega < rate < omega
    # The rods' fluid drag plus the plunger's Newtonian fluid friction on the bottom node, lambda_pl/m with
    # lambda_pl = L_p * 2*pi*K / ln(r_b/r_p) (Eq. 17), as the step limit counts it (test_fuzz_input.py).
    pump = smooth.params.pump
    r_p = pump.plunger_diameter / 2.0
    plunger = (pump.plunger_length * 2.0 * math.pi * smooth.params.fluid.consistency
               / math.log((r_p + pump.clearance) / r_p)) / mass[-1]
    drag_rate = dyn.friction.linearized_rate(mass) + plunger
    assert dyn.decay_rate() == pytest.approx(drag_rate + rate, rel=1e-12)
    assert smooth.stability_limit == pytest.approx(RK4.imaginary_limit / omega, rel=1e-12)

    sharp = Simulation(demo(rod_string__friction_velocity_scale=1e-3))
    friction = sharp.dynamics.tubing_friction
    assert sharp.dynamics.decay_rate() == pytest.approx(drag_rate + omega, rel=1e-12)
    assert sharp.stability_limit == pytest.approx(RK4.real_limit / (drag_rate + omega), rel=1e-12)
    assert sharp.stability_limit > 0.98 * smooth.stability_limit
    widened = friction.node_capacity_bound / (mass * omega) > 1e-3
    assert widened.any() and np.allclose(friction.node_slope_limit[widened], mass[widened] * omega, rtol=1e-12)
    np.testing.assert_allclose(friction.node_slope_limit[~widened], friction.node_capacity_bound[~widened] / 1e-3,
                               rtol=1e-12)
    # Both runs stay bounded at their steps: the loads of a pumping well.
    for sim in (smooth, sharp):
        stroke = sim.run(strokes=2)[-1]
        assert 0.0 < stroke.min_load < stroke.peak_load < 2.0 * static


def test_weightless_string_over_an_arc_follows_the_capstan_law():
    # Rods as dense as the liquid weigh nothing in it (w_b = 0), so the only side load is
    # T*kappa and the drag grows the effective tension along the bend as dT/ds = mu*kappa*T
    # (capstan, Euler-Eytelwein): across an arc of angle beta the upstroke tension rises by
    # exp(mu*beta) from below the arc to above it. A 500 kg plunger hanging on a free string
    # end (pump.model none) is the constant pull. Quasi-static at 0.5 SPM: the rods'
    # inertia is m*a ~ 1 N against 2 kN; the lumped drag (half of each element's at each
    # node) is the (1 + x/2)/(1 - x/2) Pade form of exp(x) per element, x = mu*kappa*l =
    # 0.005: 1e-8 over the arc. 1 % is the bound; what remains is the ringing the
    # start-up leaves in an undamped string (measured: 0.6 % at worst, 1e-5 on the mean).
    mu, beta, radius = 0.2, math.radians(60.0), 30.0 / math.radians(4.0)
    arc_end = 100.0 + radius * beta
    p = load_parameters(None, {
        "well.pump_depth": 1000.0, "well.dynamic_fluid_level": 0.0, "rod_string.section_lengths": [1000.0],
        "rod_string.section_diameters": [0.022], "rod_string.section_youngs_moduli": [2.1e11],
        "rod_string.section_densities": [1000.0], "rod_string.element_length": 10.0, "fluid.density": 1000.0,
        "rod_string.section_friction_coefficients": [mu], "pump.model": "none", "pump.plunger_mass": 500.0,
        "rod_friction.form": "none", "wellhead.tubing_pressure": 0.0, "reservoir.mid_perforation_depth": 1000.0,
        "drive.spm": 0.5, "survey.measured_depths": [0.0, 100.0, arc_end, 1100.0],
        "survey.inclinations": [0.0, 0.0, 60.0, 60.0], "survey.azimuths": [0.0] * 4})
    sim = Simulation(p)
    g = sim.dynamics.geometry
    above = int(np.searchsorted(g.depth, 100.0)) - 1  # the element ending at the arc's top
    below = int(np.searchsorted(g.depth, arc_end))  # the first element wholly below it
    pressure_area = g.element_area * p.fluid.density * GRAVITY * 0.5 * (g.node_tvd[:-1] + g.node_tvd[1:])
    ratios = []

    def record(s):
        t = (s.t % 120.0) / 120.0
        if 0.15 < t < 0.35 or 0.65 < t < 0.85:  # mid-stroke, rods faster than 0.1 m/s > v_s
            tension = s.dynamics.axial_force(s.x)[0] + pressure_area
            ratios.append((t < 0.5, tension[above] / tension[below]))

    sim.run(duration=120.0)  # the first stroke: the friction takes the load from the static start
    for _ in range(int(round(120.0 / sim.h))):
        sim.step()
        record(sim)
    up = np.array([r for rising, r in ratios if rising])
    down = np.array([r for rising, r in ratios if not rising])
    assert up.size > 1000 and down.size > 1000
    np.testing.assert_allclose(up, math.exp(mu * beta), rtol=0.01)
    np.testing.assert_allclose(down, math.exp(-mu * beta), rtol=0.01)
    assert np.mean(up) == pytest.approx(math.exp(mu * beta), rel=1e-3)


def test_friction_work_is_the_card_area_it_adds():
    # Over a steady stroke the rods' energy returns to itself and gravity and the constant
    # pressure forces do no net work, so the polished rod's card area less the pump card's
    # (the work the rods deliver to the plunger) is what friction took: with the rod-fluid
    # drag, the rods' internal damping and the stuffing box off, only the Coulomb drag (the stroke's friction_energy). Checked against the
    # same well with mu = 0, whose two cards enclose the same work: to 0.1 %, the
    # trapezoidal card areas and power integral at ~7700 steps a stroke (measured 0.03 %).
    # The surface card alone grows by the drag's work less what the drag's extra rod
    # stretch takes off the plunger stroke, and so off the pump card: measured 1.7 % less,
    # inside the 2 %.
    results = {}
    for mu in (0.0, 0.2):
        p = demo(pump__model="ideal", rod_friction__form="none", wellhead__stuffing_box_friction=0.0,
                 rod_string__section_friction_coefficients=[mu], rod_damping__damping_factor=0.0)
        stroke = Simulation(p).run(strokes=5)[-1]
        surface = card_area(stroke.polished_rod_position, stroke.polished_rod_load)
        pump = card_area(stroke.plunger_position, stroke.plunger_load)
        results[mu] = (surface, pump, stroke.friction_energy)
    (surface_0, pump_0, work_0), (surface, pump, work) = results[0.0], results[0.2]
    assert work_0 == 0.0 and work > 0.3 * (surface - surface_0 + 1.0)  # the drag is a real part of the card
    assert abs(surface_0 - pump_0) < 1e-3 * surface_0
    assert (surface - pump) - (surface_0 - pump_0) == pytest.approx(work, rel=1e-3)
    assert surface - surface_0 == pytest.approx(work, rel=0.02)
    assert pump < pump_0  # the plunger stroke is shorter with the drag
