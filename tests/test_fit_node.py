"""A fitted FITTED.yaml runs in the node, and its card is the fit's physical card (issue #23).

``srs-sim fit`` writes FITTED.yaml and, with ``--fitted-card``, the fitted
well's physical surface card (before the load cell's gain and offset): the
well as the file holds it, run from its initial state, at the stroke the
file's header names. A well node started on that file must publish, as that
stroke on ``cards/surface``, the same points to the last bit of their float32
(the message type's). The well is the paper's #62-39 with 16 m elements
instead of 4 (``--set``, as tests/test_fit.py), so the file must carry the
command line's values too; the truth of the card is damping factor 0.2 and
the level 50 m deeper than the a-priori 1600 m, load cell gain 0.98.
"""

import contextlib
import io
import json

import numpy as np
import pytest
from geometry_msgs.msg import PolygonStamped

from srs_sim.cli.main import main
from srs_sim.model.parameters.table import load_parameters

from harness import CONFIG, LATCHED_DEEP, Harness

SHORT = ["rod_string.element_length=16.0"]


def _sets(values) -> list[str]:
    return [a for v in values for a in ("--set", v)]


@pytest.fixture(scope="module")
def fitted(tmp_path_factory):
    folder = tmp_path_factory.mktemp("fit_node")
    card, out, model_card, report = (folder / name for name in ("card.csv", "FITTED.yaml", "fitted_card.csv",
                                                                  "fit.json"))
    truth = SHORT + ["rod_damping.damping_factor=0.2", "well.dynamic_fluid_level=1650.0"]
    assert main(["synthetic-card", "--params", str(CONFIG), *_sets(truth), "--out", str(card), "--gain", "0.98",
                 "--offset", "0.01", "--noise", "0.005", "--points", "400", "--seed", "3"]) == 0
    with contextlib.redirect_stdout(io.StringIO()) as stdout:
        assert main(["fit", "--params", str(CONFIG), *_sets(SHORT), "--card", str(card), "--out", str(out),
                     "--fitted-card", str(model_card), "--json"]) == 0
    return card, out, model_card, json.loads(stdout.getvalue())


def test_fitted_yaml_runs_in_the_node_and_publishes_the_fits_card(fitted):
    card, out, model_card, result = fitted
    stroke = result["fitted_stroke"]
    assert stroke >= 2
    assert f"of this file's card at stroke {stroke} of a run from its initial state" in out.read_text()
    expected = np.loadtxt(model_card, delimiter=",", skiprows=1).astype(np.float32)
    params = load_parameters(str(out))
    assert params.rod_string.element_length == 16.0  # --set went in
    assert params.rod_damping.damping_factor == result["fitted_values"]["rod_damping.damping_factor"]
    with Harness() as h:
        h.add_well({"real_time_factor": 0.0}, params_file=out)
        cards = h.subscribe(PolygonStamped, "/cards/surface", LATCHED_DEEP)
        assert h.spin_until(lambda: len(cards) >= stroke, 120.0)
        msg = list(cards)[stroke - 1]
    points = np.array([(p.x, p.y) for p in msg.polygon.points], dtype=np.float32)
    np.testing.assert_array_equal(points, expected)


def test_compare_on_fitted_yaml_leaves_only_the_load_cell_and_the_noise(fitted, capsys):
    """``srs-sim compare`` of FITTED.yaml against the card it was fitted to: the shape RMS (after the mean
    offset) left is what the load cell's gain 0.98 and the noise make of the true card: with F the card's load,
    measured - (F + mean) = -0.02 (F - mean F) + noise, at most 0.02 * range + 0.5 % of the range in RMS."""
    card, out, _, _ = fitted
    capsys.readouterr()
    assert main(["compare", "--params", str(out), "--card", str(card), "--json"]) == 0
    after = json.loads(capsys.readouterr().out)
    assert main(["compare", "--params", str(CONFIG), *_sets(SHORT), "--card", str(card), "--json"]) == 0
    before = json.loads(capsys.readouterr().out)
    assert after["shape_rms_percent"] < 2.0 + 0.5
    assert after["shape_rms_percent"] < before["shape_rms_percent"]
