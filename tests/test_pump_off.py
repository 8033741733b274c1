"""MODEL.md section 4: inflow, casing annulus, fillage and fluid pound from the chamber mechanism."""

import copy

import numpy as np
import pytest

from srs_sim.model.pump.pump_chamber import CLOSED, DISCHARGE, INTAKE, STATE_NAMES
from srs_sim.model.well.simulation import Simulation
from srs_sim.model.time.steady_state import COLUMN

from helpers import eq27_opening_height, pump_off_demo, valve_events

ANNULUS = STATE_NAMES.index("annulus_liquid")
INFLOW = STATE_NAMES.index("reservoir_inflow")
INTAKE_LIQUID = STATE_NAMES.index("standing_valve_liquid")
FAST = dict(rod_string__element_length=25.0)


def pump_state(sim, name_index):
    return sim.x[0, 2 * sim.dynamics.n + name_index]


def test_annulus_level_follows_inflow_minus_intake():
    # dV_a/dt = q_r - q_intake, so over any time V_a(t) - V_a(0) = Q_r - Q_intake;
    # the level depth is L_pd - V_a/A_ann. The intake is booked at the reference
    # pressure p_0 and taken from the annulus at the line pressure: they differ by
    # (p_line - p_0)/beta < 1e-3 relative, inside the 0.1 % bound.
    sim = Simulation(pump_off_demo(**FAST))
    a0, r0, i0 = (pump_state(sim, k) for k in (ANNULUS, INFLOW, INTAKE_LIQUID))
    sim.run(strokes=6)
    a1, r1, i1 = (pump_state(sim, k) for k in (ANNULUS, INFLOW, INTAKE_LIQUID))
    assert a1 - a0 == pytest.approx((r1 - r0) - (i1 - i0), rel=1e-3, abs=1e-3 * (i1 - i0))
    assert a1 < a0  # the pump takes more than flows in
    pump = sim.dynamics.pump
    level = sim.latest_sample()[0, COLUMN["fluid_level"]]
    assert level == pytest.approx(2000.0 - a1 / pump.annulus_area, rel=1e-9)


def test_inflow_above_displacement_keeps_the_pump_full():
    # A strong reservoir (J = 1e-9 m^3/s/Pa) delivers far more than the 3.5e-4 m^3/s
    # displaced: the level rises and, without free gas, every stroke fills (within the
    # liquid's compression between p_d and p_s, < 1 %).
    p = pump_off_demo(reservoir__productivity_index=1e-9, pump__gas_liquid_ratio=0.0, **FAST)
    sim = Simulation(p)
    a0 = pump_state(sim, ANNULUS)
    strokes = sim.run(strokes=5)
    area = sim.dynamics.pump.plunger_area
    assert all(s.fillage(area) > 0.99 for s in strokes[1:])
    assert pump_state(sim, ANNULUS) > a0


@pytest.fixture(scope="module")
def pumped_off_once():
    """The demo well with 2 m of submergence, run until it has pumped off and settled (eight strokes, once)."""
    sim = Simulation(pump_off_demo(well__dynamic_fluid_level=1998.0, pump__gas_liquid_ratio=0.0, **FAST))
    sim.run(strokes=8)
    return sim


@pytest.fixture
def pumped_off(pumped_off_once):
    """A copy of the pumped-off well for one test to run on: every state as the eight strokes left it."""
    return copy.deepcopy(pumped_off_once)


def test_pumped_off_fillage_is_inflow_over_displacement(pumped_off):
    # Pumped off, the pump takes each stroke exactly what flowed in during it:
    # fillage = Q_r(stroke) / (A_p * plunger stroke), within 2 %.
    sim = pumped_off
    area = sim.dynamics.pump.plunger_area
    r0 = pump_state(sim, INFLOW)
    stroke = sim.run(strokes=1)[-1]
    inflow = pump_state(sim, INFLOW) - r0
    expected = inflow / (area * stroke.plunger_stroke)
    assert 0.2 < expected < 0.8  # it did pump off
    assert stroke.fillage(area) == pytest.approx(expected, rel=0.02)
    assert stroke.fluid_level[-1] > 1999.0  # the level sits at the pump


def test_fluid_pound_delays_the_traveling_valve_to_the_liquid_surface(pumped_off):
    # After a partial fill the chamber holds liquid and casing gas at p_s; the TV
    # opens only when the plunger has compressed that gas to p_d (Eq. 27), i.e.
    # near the liquid surface: the card shows the delayed opening at the fillage.
    sim = pumped_off
    pump, n, c = sim.dynamics.pump, sim.dynamics.n, sim.dynamics.pump.constants
    area = pump.plunger_area
    closed = valve_events(sim, INTAKE, CLOSED)[1]
    opened = valve_events(sim, CLOSED, DISCHARGE)[1]
    z_open = c[6] + (c[7] - opened[n - 1])
    assert abs(z_open - eq27_opening_height(pump, n, closed, opened)) <= abs(opened[2 * n - 1]) * sim.h
    stroke = sim.run(strokes=1)[-1]
    z = stroke.plunger_position
    tv_from_bottom = (stroke.valve_positions()["traveling_valve_opens"] - z.min()) / (z.max() - z.min())
    fillage = stroke.fillage(area)
    # The TV opens a little above the liquid surface: the gas keeps (p_s/p_d)^(1/n_q) of its volume.
    assert fillage < tv_from_bottom < fillage + 0.1


def test_stopped_unit_lets_the_level_recover(pumped_off):
    # Unit stopped: no intake, the annulus gains exactly the reservoir inflow.
    sim = pumped_off
    a0, r0 = pump_state(sim, ANNULUS), pump_state(sim, INFLOW)
    level0 = sim.latest_sample()[0, COLUMN["fluid_level"]]
    sim.drive.set_running(False)
    sim.run(duration=300.0)
    assert np.max(np.abs(sim.latest_sample()[0, 2])) == 0.0  # the polished rod is at rest
    gained = pump_state(sim, ANNULUS) - a0
    assert gained == pytest.approx(pump_state(sim, INFLOW) - r0, rel=1e-3)
    assert sim.latest_sample()[0, COLUMN["fluid_level"]] < level0 - 5.0  # metres of recovery
