"""``srs-sim simulate --bag`` on a full disk (issue #26 point 2): one line, exit 1, the bag repairable.

Two ways a write fails: a real OS limit (the process under RLIMIT_FSIZE
with SIGXFSZ ignored, so a write past 200 kB fails with EFBIG) and an
injected ENOSPC (the bag's file refuses every byte past 150 kB). Either
way the command prints one line naming the bag and the reason, and how to
recover it, no traceback, exit status 1; the bag keeps what it had up to
its last whole chunk, and ``srs-sim bag repair`` makes it readable by both
independent readers (rosbags, mcap) with the messages they agree on.
"""

import errno
import resource
import signal
import subprocess
import sys

import pytest

from srs_sim.bag import mcap_file
from srs_sim.cli.main import main

from bag_readers import assert_metadata_consistent, assert_readers_agree
from harness import CONFIG

COARSE = ["--set", "rod_string.element_length=25"]
LIMIT = 200_000


def _check_the_line_and_repair(err: str, bag, capsys=None) -> None:
    lines = [line for line in err.splitlines() if line.strip()]
    assert len(lines) == 1 and "Traceback" not in err, err
    assert lines[0].startswith(f"srs-sim: error: recording failed: {bag}: ")
    assert f"run `srs-sim bag repair {bag}` to make it readable" in lines[0]
    assert not (bag / "metadata.yaml").exists()
    assert main(["bag", "repair", str(bag)]) == 0
    messages = assert_readers_agree(bag)
    assert_metadata_consistent(bag)
    assert sum(len(m) for _, m in messages.values()) > 0  # what was written before the disk filled is kept


def _limit_file_size():
    signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
    resource.setrlimit(resource.RLIMIT_FSIZE, (LIMIT, LIMIT))


def test_a_file_size_limit_ends_simulate_with_one_line_and_a_repairable_bag(tmp_path):
    bag = tmp_path / "run"
    proc = subprocess.run([sys.executable, "-m", "srs_sim.cli", "simulate", "--params", str(CONFIG), *COARSE,
                           "--strokes", "2", "--bag", str(bag)], preexec_fn=_limit_file_size,
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 1, proc.stderr
    assert "File too large" in proc.stderr
    _check_the_line_and_repair(proc.stderr, bag)


def test_no_space_left_ends_simulate_with_one_line_and_a_repairable_bag(tmp_path, monkeypatch, capsys):
    write = mcap_file._Sink.write

    def full_disk(self, data):
        if self.position + len(data) > 150_000:
            raise OSError(errno.ENOSPC, "No space left on device")
        return write(self, data)

    monkeypatch.setattr(mcap_file._Sink, "write", full_disk)
    bag = tmp_path / "run"
    status = main(["simulate", "--params", str(CONFIG), *COARSE, "--strokes", "2", "--bag", str(bag)])
    err = capsys.readouterr().err
    monkeypatch.undo()
    assert status == 1 and "No space left on device" in err
    _check_the_line_and_repair(err, bag)
