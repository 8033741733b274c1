"""srs-sim bench --fit CARD: the report's shape and its arithmetic; no timing is asserted (a benchmark prints rates).

The card is a synthetic one of the paper's well with 16 m elements (quick
strokes), its damping factor 0.2 against the a-priori 0.1.
"""

import json

import pytest

from srs_sim.cli.main import main

from harness import CONFIG

QUICK = ["--set", "rod_string.element_length=16.0"]


def test_the_fit_bench_reports_its_cost_and_it_adds_up(tmp_path, capsys):
    card = tmp_path / "card.csv"
    assert main(["synthetic-card", "--params", str(CONFIG), *QUICK, "--set", "rod_damping.damping_factor=0.2",
                 "--points", "300", "--out", str(card)]) == 0
    capsys.readouterr()
    assert main(["bench", "--params", str(CONFIG), *QUICK, "--fit", str(card), "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert result["unknowns"] == 4 and result["goal_cpu_seconds"] == 300.0
    assert result["cpu_seconds"] > 0.0 and result["wall_seconds"] > 0.0
    assert result["cpu_seconds_per_stroke"] == pytest.approx(result["cpu_seconds"] / result["strokes"], rel=1e-12)
    assert result["evaluations"] >= 3 * result["iterations"] >= 3  # a Jacobian: two forward differences + base
    assert result["fitted"]["rod_damping.damping_factor"] == pytest.approx(0.2, rel=0.05)  # noise-free truth
    assert main(["bench", "--params", str(CONFIG), *QUICK, "--fit", str(card)]) == 0
    text = capsys.readouterr().out
    assert "CPU s on one core" in text and "model cards" in text


@pytest.mark.parametrize("args, named", [(["--fit", "c.csv", "--fleet", "2"], "--fit measures one fit"),
                                         (["--fit", "c.csv", "--against", "HEAD"], "--fit measures one fit"),
                                         (["--fit", "missing.csv"], "missing.csv: cannot read the card")])
def test_bad_fit_bench_options_are_refused(capsys, args, named):
    assert main(["bench", *args]) == 2
    assert named in capsys.readouterr().err
