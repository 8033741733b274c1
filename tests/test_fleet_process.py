"""Two fleet processes of three wells each in one ROS domain: every well answers, none crosses; SIGINT ends both."""

import os
import signal
import subprocess
import sys

from diagnostic_msgs.msg import DiagnosticArray
from rcl_interfaces.srv import GetParameters
from sensor_msgs.msg import JointState
from std_srvs.srv import SetBool

from srs_sim.bag import bag_info

from harness import Harness

DOMAIN = int(os.environ["ROS_DOMAIN_ID"])  # one domain for both processes and the probe: that is the point
# Short wells (50 elements, ideal pump) at the wall clock, quickly up to speed once their start_at comes.
SHORT = ["--set", "pump.model=ideal", "--set", "well.pump_depth=500", "--set", "well.dynamic_fluid_level=400",
         "--set", "rod_string.section_lengths=[300.0, 200.0]", "--set", "rod_string.element_length=10",
         "--set", "drive.spm=10", "--set", "drive.spm_rate=20", "--set", "real_time_factor=1"]
FIELDS = ("east", "west")
WELLS = [f"/{name}/well_{k}" for name in FIELDS for k in (1, 2, 3)]


def start(name: str, seed: int, *more, count: int = 3):
    env = dict(os.environ, ROS_DOMAIN_ID=str(DOMAIN), ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST")
    cmd = [sys.executable, "-m", "srs_sim.ros.well.fleet", "--count", str(count), "--seed", str(seed),
           "--name", name, *SHORT, *more]
    return subprocess.Popen(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def status_values(diagnostics, name) -> dict:
    found = [s for m in diagnostics for s in m.status if s.name == name]
    return {kv.key: kv.value for kv in found[-1].values} if found else {}


def test_two_fleets_share_a_domain_and_their_wells_do_not_cross(tmp_path):
    bag = tmp_path / "east_bag"
    procs = [start("east", 1, "--bag", str(bag)), start("west", 2)]
    try:
        with Harness() as h:  # the run's domain, the processes' too
            states = {ns: h.subscribe(JointState, f"{ns}/polished_rod/state") for ns in WELLS}
            diagnostics = h.subscribe(DiagnosticArray, "/diagnostics")
            assert h.spin_until(lambda: all(states.values()) or any(p.poll() is not None for p in procs), 120.0)
            assert all(p.poll() is None for p in procs), [p.communicate() for p in procs]
            assert all(states.values()), [ns for ns in WELLS if not states[ns]]
            # The graph (who publishes, who subscribes) reaches the probe by DDS discovery, on its own time:
            # waited for, not assumed complete once the first samples came.
            def counts(ns):
                return (h.probe.count_publishers(f"{ns}/polished_rod/state"),
                        h.probe.count_subscribers(f"{ns}/unit/speed_command"))

            assert h.spin_until(lambda: all(counts(ns) == (1, 1) for ns in WELLS), 30.0), \
                {ns: counts(ns) for ns in WELLS}
            for ns in WELLS:
                # Its own parameter service answers with its own well.
                reply = h.call(GetParameters, f"{ns}/srs_sim/get_parameters", GetParameters.Request(names=["well.name"]))
                field, _, k = ns[1:].partition("/well_")
                assert reply.values[0].string_value == f"{field}_{k}"
            assert h.probe.count_publishers("/polished_rod/state") == 0

            assert h.call(SetBool, "/east/well_2/unit/run", SetBool.Request(data=False)).success
            east, west = "/east/well_2/srs_sim: simulation", "/west/well_2/srs_sim: simulation"
            # The other wells run once their drive.start_at (up to one stroke, 6 s) has come.
            others = ("/east/well_1/srs_sim: simulation", west)
            assert h.spin_until(lambda: status_values(diagnostics, east).get("unit_running") == "false"
                                and all(status_values(diagnostics, o).get("unit_running") == "true"
                                        for o in others), 30.0)
            assert status_values(diagnostics, east)["unit_running"] == "false"  # stopped, not started late
            # Each fleet's own status, 1 Hz of wall time: waited for, not assumed to have come already.
            assert h.spin_until(lambda: {"/east/fleet: field", "/west/fleet: field"}
                                <= {s.name for m in diagnostics for s in m.status}, 10.0)
        for proc in procs:
            proc.send_signal(signal.SIGINT)
        for proc in procs:
            _, err = proc.communicate(timeout=30.0)
            assert proc.returncode == 0, err
            assert "Traceback" not in err, err
    finally:
        for proc in procs:
            if proc.poll() is None:
                proc.kill()
                proc.communicate()
    # The east fleet's bag is finished and holds its own wells only.
    names = {t["name"] for t in bag_info(bag)["topics"]}
    assert {f"/east/well_{k}/polished_rod/state" for k in (1, 2, 3)} <= names
    assert not any(n.startswith("/west/") for n in names)


def test_a_fleet_of_many_wells_publishes_every_status_from_its_own_two_timers():
    """Twelve wells: each well's 1 Hz status comes from the fleet's timer, and the EventsExecutor has no
    complaint (with a timer a well it warned twice a timer past six on one clock)."""
    proc = start("south", 5, count=12)
    try:
        with Harness() as h:
            diagnostics = h.subscribe(DiagnosticArray, "/diagnostics")
            names = {f"/south/well_{k:02d}/srs_sim: simulation" for k in range(1, 13)} | {"/south/fleet: field"}
            assert h.spin_until(lambda: names <= {s.name for m in diagnostics for s in m.status}
                                or proc.poll() is not None, 120.0)
            assert proc.poll() is None, proc.communicate()
        proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=30.0)
        assert proc.returncode == 0, err
        assert "Traceback" not in err, err
        assert "number of timers" not in out + err, out  # the executor prints it on stdout
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.communicate()
