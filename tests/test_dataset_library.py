"""The card library as files (issue #25): Parquet rows in index order with units, the same rows for the same seed
whatever the workers, a run stopped by SIGINT at five random moments that ends equal to an uninterrupted one,
the stratified classes of ``--count 500 --seed 1`` and the refusals of a bad SPACE.yaml (exit 2, naming it)."""

import json
import os
from collections import Counter
import random
import signal
import subprocess
import sys
import time

import pyarrow.parquet as pq
import pytest

from srs_sim.cli.main import main
from srs_sim.dataset.card_classes import CONDITIONS
from srs_sim.dataset.card_table import PART, read_library
from srs_sim.dataset.library_run import run_library
from srs_sim.dataset.sample_draw import class_of, draw_sample
from srs_sim.dataset.space_file import read_space

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SMALL = os.path.join(ROOT, "tests", "data", "card_space_small.yaml")
DEFAULT = os.path.join(ROOT, "config", "card_space.yaml")
COUNT, SEED = 6, 5

pytestmark = pytest.mark.xdist_group("dataset_library")


def rows_of(folder):
    """Every row as JSON text (NaN compares equal to NaN as text)."""
    return json.dumps(read_library(folder).to_pylist())


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """The library of (COUNT, SEED) over the small space, run uninterrupted on two workers."""
    folder = str(tmp_path_factory.mktemp("reference"))
    run_library(SMALL, COUNT, SEED, folder, workers=2)
    return folder


def test_the_rows_are_one_a_card_in_index_order_with_units_in_the_schema(reference):
    table = read_library(reference)
    assert table.column("index").to_pylist() == list(range(COUNT))
    part = next(name for name in sorted(os.listdir(reference)) if PART.match(name))
    schema = pq.read_schema(os.path.join(reference, part))
    assert json.loads(schema.metadata[b"srs_sim.units"])["pprl"] == "N"
    assert schema.field("surface_load").metadata[b"unit"] == b"N"
    row = table.slice(0, 1).to_pylist()[0]
    space = read_space(SMALL)
    assert len(row["surface_position"]) == len(row["pump_load"]) == space.card_samples
    assert row["class"] == class_of(space, SEED, 0)
    assert json.loads(row["parameters"])["well.pump_depth"] == 600.0


def test_the_same_command_on_one_worker_gives_the_same_rows(reference, tmp_path):
    run_library(SMALL, COUNT, SEED, str(tmp_path), workers=1)
    assert rows_of(str(tmp_path)) == rows_of(reference)


def test_stopped_by_sigint_at_five_random_moments_and_restarted_it_ends_equal(reference, tmp_path):
    out = str(tmp_path / "library")
    command = [sys.executable, "-m", "srs_sim.cli", "dataset", "--count", str(COUNT), "--seed", str(SEED),
               "--out", out, "--space", SMALL, "--quiet"]
    moments = random.Random(25).sample([x / 10.0 for x in range(15, 80)], 5)  # [s] after each start
    stopped = 0
    for moment in moments:
        process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        time.sleep(moment)
        process.send_signal(signal.SIGINT)
        _, err = process.communicate(timeout=300)
        assert process.returncode in (0, 128 + signal.SIGINT), err
        stopped += process.returncode != 0
        leftovers = [name for name in os.listdir(out) if name.endswith(".parquet") and not PART.match(name)]
        assert leftovers == []
        for name in os.listdir(out):
            if PART.match(name):
                pq.read_table(os.path.join(out, name))  # every part under its final name is whole
    finished = subprocess.run(command, capture_output=True, text=True, timeout=600)
    assert finished.returncode == 0, finished.stderr
    assert rows_of(out) == rows_of(reference)
    assert stopped >= 1  # at least one of the moments fell inside a run


def test_a_library_refuses_to_be_continued_with_other_arguments(reference, capsys):
    assert main(["dataset", "--count", str(COUNT + 1), "--seed", str(SEED), "--out", reference,
                 "--space", SMALL, "--quiet"]) == 2
    assert "count" in capsys.readouterr().err


def test_count_500_seed_1_of_the_default_space_draws_every_class_and_only_table_values():
    space = read_space(DEFAULT)
    classes = [class_of(space, 1, i) for i in range(500)]
    assert set(classes) == set(space.class_names)
    assert {c for name in space.class_names for c in space.classes[name].conditions} == set(CONDITIONS)
    counts = [classes.count(name) for name in space.class_names]
    assert max(counts) - min(counts) <= 1  # stratified: blocks of one of each class
    for i in range(0, 500, 7):  # every drawn set passes the table's checks (load_parameters raises otherwise)
        sample = draw_sample(space, 1, i)
        params = sample.parameters(space)
        assert params.well.dynamic_fluid_level <= params.well.pump_depth
        if "parted_rod" in sample.conditions:
            assert 0.0 < params.faults.parted_rod_depth < params.well.pump_depth


def test_the_draws_do_not_depend_on_the_count_or_the_order():
    space = read_space(DEFAULT)
    assert draw_sample(space, 1, 37) == draw_sample(space, 1, 37)
    assert draw_sample(space, 1, 37).values != draw_sample(space, 2, 37).values


BAD = {
    "unknown top key": ("colour: red\nclasses: {full_pump: {reason: x}}\n", "colour: unknown key"),
    "unknown parameter": ("design:\n  well.pump_dept: {range: [600, 900], source: s}\nclasses: {full_pump: {reason: x}}\n",
                          "well.pump_dept: unknown key"),
    "empty range": ("design:\n  drive.spm: {range: [5, 5], source: s}\nclasses: {full_pump: {reason: x}}\n",
                    "drive.spm.range = [5, 5]: an empty or inverted range"),
    "inverted range": ("design:\n  drive.spm: {range: [9, 5], source: s}\nclasses: {full_pump: {reason: x}}\n",
                       "drive.spm.range = [9, 5]: an empty or inverted range"),
    "unknown class": ("classes: {full_pump: {reason: x}, fluid_pond: {reason: y}}\n", "'fluid_pond' is not a class"),
    "outside the table": ("design:\n  drive.spm: {range: [4, 30], source: s}\nclasses: {full_pump: {reason: x}}\n",
                          "drive.spm = 30.0 is not allowed"),
    "no source": ("design:\n  drive.spm: {range: [4, 8]}\nclasses: {full_pump: {reason: x}}\n",
                  "design.drive.spm: a source: or reason: string is required"),
    "a class without its size": ("classes: {worn_pump: {reason: x}}\n", "missing faults.worn_pump_clearance"),
    "an empty choice": ("design:\n  pump.plunger_diameter: {choices: [], source: s}\nclasses: {full_pump: {reason: x}}\n",
                        "an empty choice"),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_a_bad_space_is_exit_2_naming_it_and_nothing_written(case, tmp_path, capsys):
    text, fragment = BAD[case]
    space = tmp_path / "SPACE.yaml"
    space.write_text(text, encoding="utf-8")
    out = tmp_path / "out"
    assert main(["dataset", "--count", "3", "--seed", "1", "--out", str(out), "--space", str(space)]) == 2
    err = capsys.readouterr().err
    assert fragment in err and err.count("\n") == 1, err
    assert not out.exists()


def test_dataset_help_names_the_options(capsys):
    with pytest.raises(SystemExit) as stop:
        main(["dataset", "--help"])
    assert stop.value.code == 0
    out = capsys.readouterr().out
    for option in ("--count", "--seed", "--out", "--space", "--workers"):
        assert option in out


def test_twins_stepped_as_one_batch_give_the_rows_they_give_alone():
    from srs_sim.dataset.design_run import run_design
    from srs_sim.dataset.space_file import parse_space
    from srs_sim.model.parameters.params_file import read_yaml
    from srs_sim.model.well.simulation import Simulation
    from srs_sim.model.well.simulation_batch import batch_key
    with open(SMALL, encoding="utf-8") as stream:
        doc = read_yaml(stream)
    doc["samples_per_design"] = 4
    space = parse_space(doc, SMALL)
    indices = range(4)
    keys = [batch_key(Simulation(draw_sample(space, SEED, i).parameters(space))) for i in indices]
    assert max(Counter(k[0] for k in keys if k is not None).values()) >= 2  # some of them do batch
    batched, alone = run_design(space, SEED, indices), run_design(space, SEED, indices, batch=False)

    def text(rows):
        return json.dumps([{k: v.tolist() if hasattr(v, "tolist") else v for k, v in r.items()} for r in rows])
    assert text(batched) == text(alone)


def test_mcap_writes_each_samples_run_whose_last_stroke_is_the_rows_card(tmp_path, capsys):
    from srs_sim.bag.reader import read_messages
    out = str(tmp_path / "library")
    assert main(["dataset", "--count", "2", "--seed", str(SEED), "--out", out, "--space", SMALL, "--quiet",
                 "--mcap"]) == 0
    assert "2 bags written" in capsys.readouterr().out
    for row in read_library(out).to_pylist():
        bag = os.path.join(out, "bags", f"sample_{row['index']:07d}")
        samples = [(m.log_time_ns * 1e-9, m.decoded.effort[0])
                   for m in read_messages(bag, ["/polished_rod/state"], decode="mcap_ros2")]
        t_end = samples[-1][0]
        last = [load for t, load in samples if t >= t_end - row["period"]]
        # The bag's samples (100 Hz) of the last stroke against the row's peak and minimum load (every step).
        assert max(last) == pytest.approx(row["pprl"], rel=0.01)
        assert min(last) == pytest.approx(row["mprl"], rel=0.01)
    assert main(["dataset", "--count", "2", "--seed", str(SEED), "--out", out, "--space", SMALL, "--quiet",
                 "--mcap"]) == 0
    assert "0 bags written" in capsys.readouterr().out  # a second run finds them all there


def test_dataset_plot_draws_every_class_of_the_library(reference, tmp_path, capsys):
    out = tmp_path / "grid.png"
    assert main(["dataset-plot", reference, "--out", str(out), "--per-class", "2"]) == 0
    with open(out, "rb") as stream:
        assert stream.read(8) == b"\x89PNG\r\n\x1a\n"
    printed = capsys.readouterr().out
    for name in set(read_library(reference).column("class").to_pylist()):
        assert f"{name} (" in printed
    assert main(["dataset-plot", str(tmp_path / "none"), "--out", str(tmp_path / "x.png")]) == 2
