"""srs-sim simulate: output format, printed step, and bad input (exit 2, nothing written)."""

import csv
import subprocess
import sys

import pytest

SRS_SIM = [sys.executable, "-m", "srs_sim.cli"]
FAST = ["--set", "rod_string.element_length=25", "--set", "drive.spm=10"]


def run(*args):
    return subprocess.run(SRS_SIM + list(args), capture_output=True, text=True, timeout=300)


def test_simulate_prints_step_and_strokes_and_writes_the_csv(tmp_path):
    out = tmp_path / "run.csv"
    r = run("simulate", "--params", "config/well_62_39.yaml", *FAST, "--strokes", "2", "--out", str(out))
    assert r.returncode == 0, r.stderr
    assert "time step" in r.stdout and "stability limit" in r.stdout
    lines = [l for l in r.stdout.splitlines() if l.startswith("stroke")]
    assert len(lines) == 2 and "PPRL" in lines[0] and "plunger stroke" in lines[0]
    with open(out) as fh:
        rows = list(csv.reader(fh))
    assert rows[0] == ["t", "polished_rod_position", "polished_rod_velocity", "polished_rod_load",
                       "plunger_position", "plunger_velocity", "plunger_load", "pump_pressure",
                       "standing_valve_open", "traveling_valve_open"]
    times = [float(r[0]) for r in rows[1:]]
    assert times == sorted(times) and times[-1] == pytest.approx(2 * 6.0, abs=0.05)  # two 6 s strokes


@pytest.mark.parametrize("args, fragment", [
    (["--set", "drive.spm=99"], "drive.spm = 99 is not allowed"),
    (["--set", "drive.speed=4"], "drive.speed: unknown parameter"),
    (["--set", "absorber.enabled=maybe"], "absorber.enabled = 'maybe' is not allowed"),
    (["--set", "rod_string.section_lengths=[1000,800]"], "allowed is a sum equal to well.pump_depth"),
    (["--set", "numerics.time_step=0.01"], "above the stability limit"),
    (["--params", "no/such/file.yaml"], "cannot read parameters file"),
    (["--set", "survey.measured_depths=[0.0,1200.0,1100.0]", "--set", "survey.inclinations=[0,10,20]",
      "--set", "survey.azimuths=[0,0,0]"], "survey.measured_depths[2] = 1100.0: allowed is more than"),
])
def test_bad_input_is_one_line_exit_2_and_nothing_written(tmp_path, args, fragment):
    out = tmp_path / "run.csv"
    r = run("simulate", *args, "--strokes", "1", "--out", str(out))
    assert r.returncode == 2
    assert fragment in r.stderr and len(r.stderr.strip().splitlines()) == 1
    assert not out.exists() and list(tmp_path.iterdir()) == []


def test_sweep_prints_a_row_per_value():
    r = run("sweep", "--sweep", "pump.clearance=5e-5,2.5e-4", "--max-strokes", "2", *FAST)
    assert r.returncode == 0, r.stderr
    rows = [l.split() for l in r.stdout.splitlines()[1:] if l.strip()]
    assert [row[0] for row in rows] == ["5e-05", "0.00025"]
    # the worn gap lets more leak in while the standing valve is open: a smaller card
    assert float(rows[1][7]) < float(rows[0][7])


def test_sweep_without_a_key_is_a_usage_error():
    r = run("sweep")
    assert r.returncode == 2 and "--sweep KEY=V1,V2" in r.stderr


@pytest.mark.parametrize("args, fragment", [
    (["--seconds", "0"], "--seconds 0.0: allowed is a number of seconds > 0"),
    (["--record"], "--record measures the node recording: use it with --node"),
    (["--against", "no-such-revision"], "--against no-such-revision: not a commit of the repository"),
    (["--rounds", "2"], "--rounds counts the turns of --against, --vertical or --anchor: use it with one of them"),
    (["--against", "HEAD", "--node"], "--against compares the offline model of two revisions: not with --node"),
    (["--against", "HEAD", "--rounds", "0"], "--rounds 0: allowed is a whole number >= 1"),
])
def test_bench_refuses_bad_options_in_one_line(args, fragment):
    r = run("bench", *args)
    assert r.returncode == 2
    assert fragment in r.stderr and len(r.stderr.strip().splitlines()) == 1
