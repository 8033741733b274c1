"""A Simulation that takes up another's state (``Simulation.continue_from``) and the warm-started steady cards."""

import numpy as np
import pytest

from srs_sim.analysis.card_compare import branch_loads, position_grid
from srs_sim.analysis.steady_cards import SteadyCards
from srs_sim.model.parameters.table import load_parameters
from srs_sim.model.well.simulation import Simulation

COARSE = {"rod_string.element_length": 16.0}  # 126 nodes: the same equations, a quicker test


@pytest.fixture(scope="module")
def well():
    return load_parameters("config/well_62_39.yaml", COARSE)


def test_continue_from_goes_on_as_the_original(well):
    original = Simulation(well)
    original.run(strokes=2)
    follower = Simulation(well)
    follower.continue_from(original)
    a = original.run(strokes=1)[-1]
    b = follower.run(strokes=1)[-1]
    assert b.number == a.number == 3
    np.testing.assert_array_equal(a.rows, b.rows)
    assert b.difference == a.difference


def test_continue_from_refuses_another_layout(well):
    original = Simulation(well)
    other = Simulation(well.with_values({"rod_string.element_length": 8.0}))
    with pytest.raises(ValueError, match="layout"):
        other.continue_from(original)


def test_a_warm_start_gives_the_cold_start_card(well):
    """The same parameters from statics and from another well's steady state: one periodic card, to the
    tolerance (the transient falls by more than 10x a stroke), in fewer strokes."""
    values = {"rod_damping.damping_factor": 0.2, "well.dynamic_fluid_level": 1650.0}
    cold = SteadyCards(well, {}, tolerance=1e-4).card(values)
    cards = SteadyCards(well, {"rod_damping.damping_factor": 0.1, "well.dynamic_fluid_level": 1600.0}, tolerance=1e-4)
    cards.card({"rod_damping.damping_factor": 0.1, "well.dynamic_fluid_level": 1600.0})
    warm = cards.card(values)
    assert warm.strokes < cold.strokes
    grid = position_grid(5.0)
    difference = branch_loads(warm.position, warm.load, grid) - branch_loads(cold.position, cold.load, grid)
    assert np.max(np.abs(difference)) < 3e-4 * np.ptp(cold.load)


def test_a_floor_above_the_tolerance_is_steady_not_an_error():
    """On 25 m elements #62-39's stroke-to-stroke difference settles at a floor of 1.0-2.1e-4 (the steps do not
    divide the period), above the 1e-4 tolerance: the card is taken once four strokes agree no better than the
    ones before, instead of running 30 strokes and failing; a real transient (falling) is not cut short."""
    from srs_sim.analysis.steady_cards import at_its_floor
    coarse = load_parameters("config/well_62_39.yaml", {"rod_string.element_length": 25.0,
                                                        "well.dynamic_fluid_level": 1632.0})
    card = SteadyCards(coarse, {}, tolerance=1e-4).card({})
    assert 1e-4 <= card.difference < 1e-3 and card.strokes < 12
    assert not at_its_floor([np.inf, 4e-2, 3e-3, 9e-4, 3e-4, 1.1e-4, 4e-5], 1e-4)  # still falling
    assert at_its_floor([np.inf, 4e-2, 3e-3, 2e-4, 2e-4, 1e-4, 1e-4, 2e-4, 1e-4], 1e-4)
