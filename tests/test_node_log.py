"""The node says what it is doing (issue #21 point 3): a line a stroke, a WARN at each change of state, where to look.

The processes (``srs-sim run``) run flat out (``real_time_factor`` 0), so
a busy machine makes them take longer, never changes what they log; each
waits for the lines it needs, with a timeout far above what they take on
an idle machine (the default well's three strokes: about 15 s).
"""

import os
import re
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest
from rclpy.parameter import Parameter

from srs_sim.field.field_file import field_from_document
from srs_sim.ros.well.well_log import PUMP_OFF_FILLAGE, WellLog, fleet_where_to_look, stroke_line, where_to_look

from harness import SHORT_WELL, Harness

CONFIG = Path(__file__).resolve().parents[1] / "config"
SRS_SIM = [sys.executable, "-m", "srs_sim.cli"]
WAIT = 600.0  # real seconds a process may take for its lines on a busy machine
NUMBER = r"-?\d+\.\d+"
STROKE_LINE = re.compile(rf"\[INFO\] \[[\d.]+\] \[srs_sim\]: stroke (\d+): PPRL ({NUMBER}) kN, MPRL ({NUMBER}) kN, "
                         rf"fillage ({NUMBER}), ({NUMBER}) SPM, (steady|not steady), faults: (\S+)$")


class Process:
    """``srs-sim ARGS`` with its log (stderr) read line by line on a thread of its own."""

    def __init__(self, args):
        env = {"RCUTILS_COLORIZED_OUTPUT": "0", "RCUTILS_LOGGING_BUFFERED_STREAM": "0"}
        self.proc = subprocess.Popen(SRS_SIM + list(args), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                                     text=True, env={**os.environ, **env})
        self.lines: list[str] = []
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()

    def _read(self):
        for line in self.proc.stderr:
            self.lines.append(line.rstrip("\n"))

    def wait_for(self, predicate, timeout: float = WAIT) -> list[str]:
        """The log lines once ``predicate(lines)`` holds; fails if the process ends or the time runs out first."""
        end = time.monotonic() + timeout
        while not predicate(list(self.lines)):
            assert self.proc.poll() is None, "\n".join(self.lines)
            assert time.monotonic() < end, "\n".join(self.lines)
            time.sleep(0.1)
        return list(self.lines)

    def stop(self) -> None:
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGINT)
            try:
                self.proc.wait(timeout=60.0)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        self._reader.join(timeout=10.0)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.stop()


def strokes(lines):
    return [m for m in map(STROKE_LINE.search, lines) if m]


def test_the_default_well_logs_where_to_look_and_a_line_for_each_of_three_strokes():
    with Process(["run", "--params", str(CONFIG / "well_62_39.yaml"), "--set", "real_time_factor=0"]) as p:
        lines = p.wait_for(lambda lines: len(strokes(lines)) >= 3)
    start = [line for line in lines if "ros2 topic echo /stroke/summary" in line]
    assert len(start) == 1 and "[INFO]" in start[0] and "well well_62_39: 501 nodes" in start[0]
    assert "a line a stroke follows here" in start[0] and "not recording" in start[0]
    assert lines.index(start[0]) < lines.index(strokes(lines)[0].string)
    found = strokes(lines)[:3]
    assert [int(m.group(1)) for m in found] == [1, 2, 3]
    for m in found:
        pprl, mprl, fillage, spm = (float(m.group(k)) for k in (2, 3, 4, 5))
        assert 60.0 < pprl < 90.0 and 20.0 < mprl < pprl  # kN: the paper's well at 4 SPM
        assert 0.9 < fillage <= 1.0 and spm == 4.0
        assert m.group(6) == "not steady" and m.group(7) == "none"  # the first strokes leave the static start
    assert not [line for line in lines if "[WARN]" in line or "[ERROR]" in line]


def test_a_well_that_pumps_off_warns_once_and_a_recording_says_where_its_bag_is(tmp_path):
    # The pump-off demo with half a metre of liquid above the pump pumps off in its second stroke (test_fleet).
    with Process(["run", "--params", str(CONFIG / "pump_off_demo.yaml"), "--set", "real_time_factor=0",
                  "--set", "well.dynamic_fluid_level=1999.5", "--set", "rod_string.element_length=25.0",
                  "--set", "record.enabled=true", "--set", f"record.path={tmp_path}"]) as p:
        lines = p.wait_for(lambda lines: any("pump-off:" in line for line in lines) and len(strokes(lines)) >= 4)
    bag = next(tmp_path.iterdir())
    recording = [line for line in lines if f"recording to {bag}" in line]
    assert len(recording) == 2 and "[WARN]" in recording[0]  # the recorder's warning, then the start-up line
    assert "[INFO]" in recording[1] and "ros2 topic echo /stroke/summary" in recording[1]
    warnings = [line for line in lines if "pump-off" in line]
    assert len(warnings) == 1 and "[WARN]" in warnings[0]
    stroke = int(re.search(r"pump-off: stroke (\d+) filled the pump to ([\d.]+)", warnings[0]).group(1))
    fillage = {int(m.group(1)): float(m.group(4)) for m in strokes(lines)}
    assert fillage[stroke] < PUMP_OFF_FILLAGE and all(fillage[k] >= PUMP_OFF_FILLAGE for k in range(1, stroke))
    assert all(fillage[k] < PUMP_OFF_FILLAGE for k in fillage if k > stroke)  # pumped off it stays: no more warnings
    assert lines.index(warnings[0]) > lines.index(strokes(lines)[stroke - 1].string)  # after its stroke's line


class FakeLogger:
    def __init__(self):
        self.lines = []

    def info(self, text):
        self.lines.append(("INFO", text))

    def warning(self, text):
        self.lines.append(("WARN", text))


class FakeNode:
    def __init__(self, log_strokes=True):
        self.logger = FakeLogger()
        self.params = type("Params", (), {"log_strokes": log_strokes})()

    def get_logger(self):
        return self.logger


def summary(stroke, fillage, faults=""):
    return {"stroke": stroke, "peak_polished_rod_load": 71234.0, "min_polished_rod_load": 32104.0,
            "pump_fillage": fillage, "spm": 4.0, "steady": stroke > 5, "faults": faults, "fluid_level": 1999.83}


def test_the_stroke_line_says_number_loads_fillage_spm_steady_and_faults():
    assert stroke_line(summary(6, 0.988, "worn_pump,gas_lock")) == (
        "stroke 6: PPRL 71.23 kN, MPRL 32.10 kN, fillage 0.99, 4.00 SPM, steady, faults: worn_pump,gas_lock")
    assert stroke_line(summary(2, 0.5)).endswith("fillage 0.50, 4.00 SPM, not steady, faults: none")


@pytest.mark.parametrize("log_strokes", [True, False])
def test_pump_off_warns_when_it_begins_and_when_it_ends_whatever_log_strokes_says(log_strokes):
    node = FakeNode(log_strokes)
    log = WellLog(node)
    for k, fillage in enumerate([0.99, 0.98, 0.49, 0.5, 0.5, 0.97, 0.99], start=1):
        log.on_stroke(summary(k, fillage), 15.0 * k)
    warnings = [text for level, text in node.logger.lines if level == "WARN"]
    assert warnings == [
        "pump-off: stroke 3 filled the pump to 0.49, below 0.80 (fluid pound, or gas): fluid level 1999.8 m "
        "(t = 45.0 s)",
        "pump-off: ended, stroke 6 filled the pump to 0.97 (t = 90.0 s)"]
    infos = [text for level, text in node.logger.lines if level == "INFO"]
    assert len(infos) == (7 if log_strokes else 0)


def test_a_stall_warns_with_its_reason_when_it_begins_and_when_the_crank_turns_again():
    node = FakeNode()
    log = WellLog(node)
    reason = "peak net torque 129.0 kN*m beat the motor's breakdown torque 118.5 kN*m at the crank"
    for k, stalled in enumerate([False, True, True, False], start=1):
        log.on_stroke({**summary(k, 0.99), "stalled": stalled, "stall_reason": reason if stalled else ""}, 10.0 * k)
    assert [text for level, text in node.logger.lines if level == "WARN"] == [
        f"stall: the crank stopped or reversed with the motor on in stroke 2: {reason} (t = 20.0 s)",
        "stall: ended, the crank turned through stroke 4 (t = 40.0 s)"]
    infos = [text for level, text in node.logger.lines if level == "INFO"]
    assert [line.endswith(", STALLED") for line in infos] == [False, True, True, False]


def test_a_fault_set_or_cleared_is_one_warning_naming_it_and_what_stays_active():
    node = FakeNode()
    log = WellLog(node)
    log.faults_changed((), (), 1.0)
    log.faults_changed((), ("worn_pump",), 2.0)
    log.faults_changed(("worn_pump",), ("worn_pump", "gas_lock"), 3.0)
    log.faults_changed(("worn_pump", "gas_lock"), ("gas_lock",), 4.0)
    assert node.logger.lines == [
        ("WARN", "fault set: worn_pump (t = 2.0 s); active faults: worn_pump"),
        ("WARN", "fault set: gas_lock (t = 3.0 s); active faults: worn_pump, gas_lock"),
        ("WARN", "fault cleared: worn_pump (t = 4.0 s); active faults: gas_lock")]


def test_the_start_up_line_names_the_namespaced_summary_and_the_bag():
    line = where_to_look("/field/well_7", "bags/w_20261225T050000Z", True)
    assert "ros2 topic echo /field/well_7/stroke/summary" in line and "recording to bags/w_20261225T050000Z" in line
    line = where_to_look("/", None, False)
    assert "a line a stroke" not in line and "ros2 topic echo /stroke/summary" in line
    assert "ros2 service call /record std_srvs/srv/SetBool" in line


def test_a_fleets_start_up_line_names_its_wells_its_status_one_echo_and_its_bags():
    line = fleet_where_to_look("/north/fleet: field", "/north/well_01", "bags/north", {})
    assert "ros2 topic echo /diagnostics (status '/north/fleet: field'" in line
    assert "ros2 topic echo /north/well_01/stroke/summary" in line and "recording the field to bags/north" in line
    line = fleet_where_to_look("/f/fleet: field", "/f/a", None, {"/f/a": "bags/a_1"})
    assert "/f/a recording to bags/a_1" in line and "recording the field" not in line
    line = fleet_where_to_look("/f/fleet: field", "/f/a", None, {})
    assert "not recording (--bag FOLDER records the whole field)" in line


def test_a_fleet_process_logs_where_to_look_once_at_start_up(tmp_path):
    field = tmp_path / "FIELD.yaml"
    field.write_text(f"field: {{name: north, overrides: {{real_time_factor: 0.0}}}}\n"
                     f"wells:\n  - {{namespace: /north/w1, params: {CONFIG / 'pump_off_demo.yaml'}}}\n"
                     f"  - {{namespace: /north/w2, params: {CONFIG / 'pump_off_demo.yaml'}}}\n", encoding="utf-8")
    bag = tmp_path / "field_bag"
    with Process(["fleet", "--config", str(field), "--bag", str(bag)]) as p:
        lines = p.wait_for(lambda lines: any("the field's status" in line for line in lines))
    start = [line for line in lines if "the field's status" in line]
    assert len(start) == 1 and "[INFO]" in start[0] and "[north.fleet]" in start[0]  # the fleet node's logger
    assert ": 2 wells: /north/w1 (" in start[0] and "), /north/w2 (" in start[0]  # their namespaces
    assert "ros2 topic echo /diagnostics (status '/north/fleet: field'" in start[0]
    assert "ros2 topic echo /north/w1/stroke/summary" in start[0]
    assert f"recording the field to {bag}" in start[0]


def test_the_node_warns_of_a_fault_set_at_run_time_and_log_strokes_switches_the_lines(monkeypatch):
    with Harness() as h:
        well = h.add_short_well({"real_time_factor": 10.0})
        logger = FakeLogger()
        monkeypatch.setattr(well, "get_logger", lambda: logger)
        assert h.spin_until(lambda: len(logger.lines) >= 2, 60.0)  # 3 s strokes at 10x
        assert all(level == "INFO" and text.startswith("stroke ") for level, text in logger.lines)
        assert well.set_parameters([Parameter("faults.pump_tagging", value=True),
                                    Parameter("log_strokes", value=False)])[0].successful
        assert h.spin_until(lambda: len(logger.lines) >= 3, 60.0)
        assert logger.lines[2][0] == "WARN" and logger.lines[2][1].startswith("fault set: pump_tagging (t = ")
        strokes_then = well.sim.trackers[0].count
        assert h.spin_until(lambda: well.sim.trackers[0].count >= strokes_then + 2, 60.0)
        assert all(level == "WARN" for level, _ in logger.lines[2:])  # no stroke lines with log_strokes false


def test_a_fleets_wells_log_no_stroke_lines_unless_their_overrides_ask(tmp_path):
    doc = {"field": {"overrides": {**SHORT_WELL, "real_time_factor": 0.0}},
           "wells": [{"namespace": "/f/quiet", "params": str(CONFIG / "well_62_39.yaml")},
                     {"namespace": "/f/loud", "params": str(CONFIG / "well_62_39.yaml"),
                      "overrides": {"log_strokes": True}}]}
    with Harness() as h:
        fleet = h.add_fleet(field_from_document(doc, "FIELD.yaml", str(tmp_path)))
        assert [w.params.log_strokes for w in fleet.wells] == [False, True]
        assert fleet.wells[0].get_parameter("log_strokes").value is False
