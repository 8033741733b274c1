"""``srs-sim compare`` and ``fit`` take a recorded bag and a stroke number as the card (issue #23).

The bag is ``srs-sim simulate --bag`` of the paper's well (16 m elements):
its ``cards/surface`` of stroke 8 is the model's own steady card in float32,
so compared with the same well's a-priori model it must agree to the steady
tolerance (1e-4 of the load range, the stroke-to-stroke difference at which
``steady_cards`` stops) plus float32's rounding (6e-8 relative): mean offset
and shape RMS below 0.01 % of the range. The SPM comes from the stroke's
summary. Bad input: a bag without ``--stroke``, a stroke the bag does not
hold, ``--stroke`` with a CSV, exit 2 naming it.
"""

import json

import pytest

from srs_sim.cli.main import main

from harness import CONFIG

SETS = ["--set", "rod_string.element_length=16.0"]


@pytest.fixture(scope="module")
def bag(tmp_path_factory):
    folder = tmp_path_factory.mktemp("fit_bag") / "run"
    assert main(["simulate", "--params", str(CONFIG), *SETS, "--strokes", "9", "--bag", str(folder)]) == 0
    return folder


def test_compare_with_a_bags_stroke_is_the_model_itself(bag, capsys):
    capsys.readouterr()
    assert main(["compare", "--params", str(CONFIG), *SETS, "--card", str(bag), "--stroke", "8", "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert result["card"] == f"{bag} stroke 8"
    assert result["spm"] == pytest.approx(4.0, rel=1e-3)  # the summary's: the stroke's own period
    assert abs(result["mean_offset_percent"]) < 0.01
    assert result["shape_rms_percent"] < 0.01


@pytest.mark.parametrize("arguments, message", [
    ([], "is a bag: give the stroke to fit with --stroke N (it has strokes 1..9)"),
    (["--stroke", "12"], "stroke(s) 12 not in the bag (it has strokes 1..9)"),
    (["--stroke", "0"], "--stroke 0: allowed is a stroke number >= 1"),
])
def test_a_bag_without_that_stroke_is_refused(bag, capsys, arguments, message):
    capsys.readouterr()
    assert main(["compare", "--params", str(CONFIG), "--card", str(bag), *arguments]) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err


def test_stroke_with_a_csv_is_refused(tmp_path, capsys):
    card = tmp_path / "card.csv"
    card.write_text("position_m,load_N\n0,1\n")
    assert main(["fit", "--params", str(CONFIG), "--card", str(card), "--stroke", "3",
                 "--out", str(tmp_path / "F.yaml")]) == 2
    assert f"--stroke 3: only for a bag; --card {card} is a card CSV" in capsys.readouterr().err
