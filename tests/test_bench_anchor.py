"""srs-sim bench --anchor PATH: the anchor gets this string and step, the ratio is ours over its; no timing asserted.

A stand-in for the C anchor (shared/bench/rod_anchor.c is outside this
repository) prints the anchor's line with a fixed us/step and its arguments,
so the test sees what the bench passes it and that the ratio is the
division it claims.
"""

import json
import stat

import pytest

from srs_sim.cli.main import main

from harness import CONFIG

QUICK = ["--set", "rod_string.element_length=25.0"]


def _stand_in(folder, body: str):
    path = folder / "rod_anchor"
    path.write_text("#!/bin/sh\n" + body)
    path.chmod(path.stat().st_mode | stat.S_IEXEC)
    return path


def test_the_anchor_gets_this_string_and_the_ratio_is_ours_over_its(tmp_path, capsys):
    anchor = _stand_in(tmp_path, 'echo "args $*"; echo "C n=$1 dt=$2 T=$3 peak=1 x0=0 wall=0.1s us/step=12.50 RTF=80"\n')
    assert main(["bench", "--params", str(CONFIG), *QUICK, "--anchor", str(anchor), "--seconds", "0.5",
                 "--rounds", "1", "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert result["elements"] == 80 and result["anchor_us_per_step"] == 12.5
    assert result["ratio_to_anchor"] == result["us_per_step"] / 12.5
    assert result["us_per_step"] == min(result["our_windows"]) and len(result["anchor_windows"]) == 2
    assert main(["bench", "--params", str(CONFIG), *QUICK, "--anchor", str(anchor), "--seconds", "0.5",
                 "--rounds", "1"]) == 0
    assert "C anchor (-O2, same string and step): 12.50 us/step; ratio" in capsys.readouterr().out


@pytest.mark.parametrize("body, named", [(None, "not an executable file"),
                                         ('echo "C n=1 UNSTABLE"; exit 3\n', "exit status 3, no us/step")])
def test_an_anchor_that_cannot_run_is_refused(tmp_path, capsys, body, named):
    anchor = tmp_path / "missing" if body is None else _stand_in(tmp_path, body)
    assert main(["bench", *QUICK, "--anchor", str(anchor), "--seconds", "0.2", "--rounds", "1"]) == 2
    assert named in capsys.readouterr().err


def test_anchor_is_one_comparison(capsys):
    assert main(["bench", "--anchor", "x", "--fleet", "2"]) == 2
    assert "--anchor compares" in capsys.readouterr().err
