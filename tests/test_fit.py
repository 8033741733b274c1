"""``srs-sim fit`` (issue #23): a synthetic card of known truth is fitted back, and FITTED.yaml loads.

The truth is the default well (config/well_62_39.yaml) with the damping
factor twice the a-priori 0.1, the fluid level 50 m below the a-priori
1600 m, a load cell of gain 0.97 and offset +2 % of the true load range, and
Gaussian noise of sigma 1 % of that range (seed 23), 1500 samples at equal
times (100 Hz, the node's publish rate, at 4 SPM; with 250 the gain's
1-sigma is 0.0032 and the offset's 0.5 % of the range, the issue's
tolerances, so one noise draw in three would miss them). Truth and fit use the same model with 16 m elements (126 nodes
instead of 501: the same equations, a quicker test; ``srs-sim fit`` on the
file's 4 m elements is the README's example). Tolerances are the issue's:
damping and level within 5 % of the truth, gain within 0.005, offset within
0.5 % of the range, the residual at the noise level.

The same on the deviated demo (config/deviated_demo.yaml, its own 4 m
elements) with the rod-tubing friction coefficient fitted too, one value for
both tapers (the table's "one value for all"): truth damping 0.2, the level
(a TVD) 50 m below the a-priori 630 m, mu 0.3 (guided rods) against the
a-priori 0.2 (plain steel on steel), and the same load cell and noise; mu
within 5 % as well.
"""

import numpy as np
import pytest

from srs_sim.analysis.card_compare import branch_loads, grid_points, position_grid
from srs_sim.analysis.card_file import read_card, write_card
from srs_sim.analysis.card_fit import (CORRELATED, GAIN, OFFSET, SINGULAR, fit_card, fit_unknowns, format_fit,
                                       uncertainty)
from srs_sim.analysis.fitted_params import set_values, write_fitted
from srs_sim.analysis.synthetic_card import synthetic_card
from srs_sim.model.parameters.table import load_parameters

PARAMS = "config/well_62_39.yaml"
COARSE = {"rod_string.element_length": 16.0}
TRUTH = {"rod_damping.damping_factor": 0.2, "well.dynamic_fluid_level": 1650.0}
TRUE_GAIN, OFFSET_FRACTION, NOISE_FRACTION = 0.97, 0.02, 0.01


DEVIATED = "config/deviated_demo.yaml"
MU = "rod_string.section_friction_coefficients"
DEVIATED_TRUTH = {"rod_damping.damping_factor": 0.2, "well.dynamic_fluid_level": 680.0, MU: (0.3,)}


def _fit(folder, params, truth, names=None):
    card_truth = synthetic_card(params, truth, gain=TRUE_GAIN, offset_fraction=OFFSET_FRACTION,
                                noise_fraction=NOISE_FRACTION, points=1500, seed=23)
    path = str(folder / "card.csv")
    write_card(path, card_truth["position"], card_truth["load"], card_truth["time"])
    card = read_card(path, drive_spm=params.drive.spm)
    lines = []
    result = fit_card(params, card, progress=lines.append, **({"names": names} if names else {}))
    print(format_fit(result))
    return params, card_truth, card, result, lines


@pytest.fixture(scope="module")
def fitted(tmp_path_factory):
    return _fit(tmp_path_factory.mktemp("fit"), load_parameters(PARAMS, COARSE), TRUTH)


@pytest.fixture(scope="module")
def fitted_deviated(tmp_path_factory):
    return _fit(tmp_path_factory.mktemp("fit_deviated"), load_parameters(DEVIATED, {MU: [0.2]}), DEVIATED_TRUTH,
                ("rod_damping.damping_factor", "well.dynamic_fluid_level", MU))


def _unknown(result, name):
    return next(u for u in result.unknowns if u.name == name)


def test_the_fit_gives_back_the_truth(fitted):
    _, truth, _, result, _ = fitted
    damping = _unknown(result, "rod_damping.damping_factor")
    level = _unknown(result, "well.dynamic_fluid_level")
    assert damping.a_priori == 0.1 and level.a_priori == 1600.0
    assert damping.fitted == pytest.approx(0.2, rel=0.05)
    assert level.fitted == pytest.approx(1650.0, rel=0.05)
    assert abs(_unknown(result, GAIN).fitted - TRUE_GAIN) < 0.005
    assert abs(_unknown(result, OFFSET).fitted - truth["offset"]) < 0.005 * truth["load_range"]
    for u in result.unknowns:
        assert u.bound_hit == ""
        assert 0.0 < u.sigma < np.inf
        assert abs(u.fitted - {"rod_damping.damping_factor": 0.2, "well.dynamic_fluid_level": 1650.0,
                               GAIN: TRUE_GAIN, OFFSET: truth["offset"]}[u.name]) < 4.0 * u.sigma


def test_the_deviated_demo_gives_back_its_friction_too(fitted_deviated):
    _, truth, card, result, _ = fitted_deviated
    assert [u.a_priori for u in result.unknowns[:3]] == [0.1, 630.0, 0.2]
    assert _unknown(result, "rod_damping.damping_factor").fitted == pytest.approx(0.2, rel=0.05)
    assert _unknown(result, "well.dynamic_fluid_level").fitted == pytest.approx(680.0, rel=0.05)
    assert _unknown(result, f"{MU}[0]").fitted == pytest.approx(0.3, rel=0.05)
    assert abs(_unknown(result, GAIN).fitted - TRUE_GAIN) < 0.005
    assert abs(_unknown(result, OFFSET).fitted - truth["offset"]) < 0.005 * truth["load_range"]
    assert 0.95 * _noise_rms(truth, card) < result.rms_fitted < 1.001 * _noise_rms(truth, card)
    assert all(u.bound_hit == "" for u in result.unknowns)


def test_the_level_of_a_deviated_well_is_bounded_by_the_pumps_tvd():
    """The level is a TVD: the fit may move it down to the pump's TVD (784.5 m on the J profile), not its MD."""
    params = load_parameters(DEVIATED)
    level = next(u for u in fit_unknowns(params, ["well.dynamic_fluid_level"]) if u.name == "well.dynamic_fluid_level")
    assert level.high == pytest.approx(784.5, abs=0.05) and params.well.pump_depth == 884.0


def _noise_rms(truth, card) -> float:
    """RMS of the noise alone on the fit's grid (measured minus the true measured card), of the measured range."""
    grid = position_grid(card.stroke, grid_points(len(card.load)))
    position = truth["position"] - truth["position"].min()
    noise = (branch_loads(position, truth["load"], grid)
             - branch_loads(position, TRUE_GAIN * truth["true_load"] + truth["offset"], grid)) / card.load_range
    return float(np.sqrt(np.mean(noise ** 2)))


def test_the_residual_is_the_noise(fitted):
    """The fitted residual is the noise's own on the grid (measured minus the true measured card), less what
    four unknowns can take of it."""
    _, truth, card, result, _ = fitted
    assert 0.95 * _noise_rms(truth, card) < result.rms_fitted < 1.001 * _noise_rms(truth, card)
    assert result.rms_a_priori > 3.0 * result.rms_fitted


def test_progress_and_counts(fitted):
    _, _, _, result, lines = fitted
    assert len(lines) == result.iterations  # one a Jacobian of least_squares (not the covariance's at the end)
    assert lines[0].startswith("iteration 1: residual RMS")
    assert result.evaluations >= 3 * result.iterations
    print(f"fit: {result.iterations} iterations, {result.evaluations} model cards, {result.strokes} strokes, "
          f"{result.seconds:.1f} s")


def test_fitted_yaml_loads_with_the_fitted_values(fitted, tmp_path):
    _, _, card, result, _ = fitted
    out = tmp_path / "FITTED.yaml"
    write_fitted(PARAMS, str(out), result.fitted_values, {name: "fitted" for name in result.fitted_values},
                 [f"fitted to {card.source}", f"residual {result.rms_fitted * 100:.3f} %"])
    loaded = load_parameters(str(out))
    original = load_parameters(PARAMS)
    assert loaded.rod_damping.damping_factor == pytest.approx(result.fitted_values["rod_damping.damping_factor"],
                                                              rel=1e-7)
    assert loaded.well.dynamic_fluid_level == pytest.approx(result.fitted_values["well.dynamic_fluid_level"],
                                                            rel=1e-7)
    assert loaded.with_values({"rod_damping.damping_factor": original.rod_damping.damping_factor,
                               "well.dynamic_fluid_level": original.well.dynamic_fluid_level}) == original
    text = out.read_text()
    assert text.startswith(f"# fitted to {card.source}\n")
    assert "dynamic_fluid_level: " in text and "# fitted; was: paper 4" in text


def test_set_values_inserts_a_missing_key_and_replaces_a_block_list():
    text = ("/**:\n  ros__parameters:\n    rod_string:\n      section_lengths:\n        - 1200.0\n        - 800.0\n"
            "      element_length: 4.0  # paper\n    drive:\n      spm: 4.0\n")
    out = set_values(text, {"rod_string.section_friction_coefficients": (0.25,), "rod_string.section_lengths":
                            (1100.0, 900.0), "pump.mechanical_friction": 50.0}, {"pump.mechanical_friction": "fit"})
    assert "      section_friction_coefficients: [0.25]\n" in out
    assert "      section_lengths: [1100.0, 900.0]\n      element_length: 4.0  # paper\n" in out
    assert "    pump:\n      mechanical_friction: 50.0  # fit\n" in out
    assert "- 1200.0" not in out


def test_uncertainty_of_independent_columns_is_the_closed_form():
    """Orthogonal columns: sigma_i = s / |J_i|, s^2 = |r|^2 / (m - p), no correlation, condition 1."""
    m = 200
    rng = np.random.default_rng(5)
    J = np.zeros((m, 2))
    J[:100, 0] = 2.0
    J[100:, 1] = 0.5
    r = rng.normal(0.0, 0.01, m)
    sigma, correlated, condition = uncertainty(J, r, ["a", "b"])
    s = np.sqrt(r @ r / (m - 2))
    np.testing.assert_allclose(sigma, [s / np.sqrt(100 * 4.0), s / np.sqrt(100 * 0.25)], rtol=1e-12)
    assert correlated == [] and condition == pytest.approx(1.0)


def test_uncertainty_reports_what_the_card_cannot_tell_apart():
    """Two unknowns that move the card alike (columns 1e-5 apart): near-singular, correlation -1."""
    x = np.linspace(0.0, 1.0, 200)
    J = np.column_stack((np.sin(3 * x), np.sin(3 * x) + 1e-5 * np.cos(7 * x), np.ones_like(x)))
    sigma, correlated, condition = uncertainty(J, 0.01 * np.cos(11 * x), ["a", "b", "c"])
    assert condition > SINGULAR
    assert [(a, b) for a, b, _ in correlated] == [("a", "b")]
    assert correlated[0][2] < -CORRELATED
