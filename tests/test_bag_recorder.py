"""BagRecorder: background writing, bounded queue, errors kept out of the caller's loop."""

import errno
import os
import shutil
import threading
import time

import pytest
from rclpy.qos import DurabilityPolicy, QoSProfile
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64

from srs_sim.bag import BagError, BagRecorder, BagWriter, bag_info, read_messages, repair_bag

QOS = QoSProfile(depth=10)


def wait_for(condition, timeout=30.0):
    """Poll until condition() is true; generous timeout, no timing assertion."""
    deadline = time.monotonic() + timeout
    while not condition():
        if time.monotonic() > deadline:
            return False
        time.sleep(0.01)
    return True


def test_records_in_order_and_closes(tmp_path):
    folder = tmp_path / 'rec'
    recorder = BagRecorder(folder)
    recorder.add_topic('/rate', 'std_msgs/msg/Float64', QOS)
    recorder.add_topic('/joint_states', JointState,
                       QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL))
    for k in range(500):
        assert recorder.record('/rate', Float64(data=float(k)), 1_000 * k)
        if k % 5 == 0:
            assert recorder.record('/joint_states', JointState(position=[0.01 * k]),
                                   1_000 * k + 10, publish_time_ns=1_000 * k + 3)
    status = recorder.close()
    assert status['state'] == 'closed' and status['error'] == '' and status['level'] == 0
    assert status['written'] == 600 and status['dropped'] == 0 and status['queued'] == 0
    assert recorder.close()['state'] == 'closed'  # idempotent
    info = bag_info(folder)
    assert {t['name']: t['message_count'] for t in info['topics']} == {
        '/rate': 500, '/joint_states': 100}
    joint = {t['name']: t for t in info['topics']}['/joint_states']
    assert joint['offered_qos_profiles'][0]['durability'] == 'transient_local'
    rates = [m.decoded.data for m in read_messages(folder, ['/rate'], decode='rclpy')]
    assert rates == [float(k) for k in range(500)]
    joints = list(read_messages(folder, ['/joint_states'], decode='rclpy'))
    assert [m.publish_time_ns for m in joints] == [1_000 * k + 3 for k in range(0, 500, 5)]
    assert [m.decoded.position[0] for m in joints] == [0.01 * k for k in range(0, 500, 5)]


def test_unwritable_path_is_a_state_not_an_exception(tmp_path):
    blocker = tmp_path / 'file'
    blocker.write_text('a file where a folder should go')
    recorder = BagRecorder(blocker / 'bag')
    assert recorder.state == 'error'
    assert str(blocker) in recorder.error and '\n' not in recorder.error
    recorder.add_topic('/rate', Float64, QOS)
    assert recorder.record('/rate', Float64(data=1.0), 0) is False
    status = recorder.close()
    assert status['level'] == 2 and status['state'] == 'error' and status['dropped'] == 1


class DiskFullAfter:
    """writer_factory: a real BagWriter whose file system fills after `budget` writes."""

    def __init__(self, budget):
        self.budget = budget
        self.writer = None

    def __call__(self, folder, **options):
        self.writer = BagWriter(folder, **options)
        sink = self.writer._file._file._sink  # McapFileWriter -> McapFile -> its file sink
        real_write = sink.write

        def write(data):
            self.budget -= 1
            if self.budget < 0:
                raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
            return real_write(data)
        sink.write = write
        return self.writer


def test_disk_full_mid_recording(tmp_path):
    folder = tmp_path / 'full'
    # Header and open metadata, one schema+channel, then room for a few chunks.
    recorder = BagRecorder(folder, chunk_size=512, writer_factory=DiskFullAfter(12))
    recorder.add_topic('/rate', Float64, QOS)
    accepted = 0
    for k in range(2000):
        accepted += recorder.record('/rate', Float64(data=float(k)), k)  # must never raise
    assert wait_for(lambda: recorder.state == 'error')
    assert 'No space left' in recorder.error and str(folder) in recorder.error
    status = recorder.close()
    assert status['state'] == 'error' and status['level'] == 2
    assert status['written'] + status['dropped'] == 2000
    assert not (folder / 'metadata.yaml').exists()  # not finalized; repair recovers it
    report = repair_bag(folder)
    values = [m.decoded.data for m in read_messages(folder, decode='rclpy')]
    assert 0 < len(values) == report.message_count <= status['written']
    assert values == [float(k) for k in range(len(values))]


class BlockedWriter(BagWriter):
    """A writer whose writes wait until released: a disk that has stalled."""

    release = None

    def write(self, *args, **kwargs):
        self.release.wait(timeout=60)
        return super().write(*args, **kwargs)


def test_bounded_queue_drops_and_counts(tmp_path):
    BlockedWriter.release = threading.Event()
    recorder = BagRecorder(tmp_path / 'slow', queue_size=5, writer_factory=BlockedWriter)
    recorder.add_topic('/rate', Float64, QOS)
    results = [recorder.record('/rate', Float64(data=float(k)), k) for k in range(50)]
    # queue_size waiting, give or take the topic declaration (which shares the
    # queue) and the message the blocked thread holds.
    assert 4 <= sum(results) <= 6
    assert recorder.dropped == 50 - sum(results)
    assert recorder.status()['level'] == 1  # WARN: data lost, recording goes on
    BlockedWriter.release.set()
    status = recorder.close()
    assert status['state'] == 'closed' and status['written'] == sum(results)
    kept = [m.decoded.data for m in read_messages(tmp_path / 'slow', decode='rclpy')]
    assert kept == [float(k) for k, ok in enumerate(results) if ok]


def test_periodic_flush_puts_data_on_disk_before_close(tmp_path):
    folder = tmp_path / 'live'
    recorder = BagRecorder(folder, flush_period_s=0.05)
    recorder.add_topic('/rate', Float64, QOS)
    for k in range(20):
        recorder.record('/rate', Float64(data=float(k)), k)
    snapshot = tmp_path / 'snapshot'

    def chunk_on_disk():
        # Copy the live folder as a crash would leave it, and recover it.
        shutil.rmtree(snapshot, ignore_errors=True)
        shutil.copytree(folder, snapshot)
        return repair_bag(snapshot).message_count == 20
    try:
        assert wait_for(chunk_on_disk)
    finally:
        recorder.close()


def test_caller_bugs_raise_at_once(tmp_path):
    recorder = BagRecorder(tmp_path / 'bugs')
    try:
        recorder.add_topic('/rate', Float64, QOS)
        with pytest.raises(BagError, match="unknown topic '/other'"):
            recorder.record('/other', Float64(), 0)
        with pytest.raises(BagError, match='std_msgs/msg/Float64'):
            recorder.record('/rate', JointState(), 0)
        with pytest.raises(BagError, match='already declared'):
            recorder.add_topic('/rate', JointState, QOS)
        with pytest.raises(BagError):
            recorder.add_topic('/x', 'std_msgs/msg/NoSuchType', QOS)
        with pytest.raises(BagError):
            BagRecorder(tmp_path / 'q', queue_size=0)
    finally:
        recorder.close()


def test_bad_time_is_a_warning(tmp_path):
    recorder = BagRecorder(tmp_path / 'warn')
    recorder.add_topic('/rate', Float64, QOS)
    recorder.record('/rate', Float64(data=1.0), -5)
    recorder.record('/rate', Float64(data=2.0), 5)
    status = recorder.close()
    assert status['state'] == 'closed' and status['written'] == 1 and status['dropped'] == 1
    assert 'log_time' in status['warning'] and status['level'] == 1
