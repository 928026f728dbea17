"""Recording faults: failed writes (disk full, file size limit), damaged files, other tools' files.

Figures: a failed write keeps exactly the N messages the error names (those flushed before
it), readable; headless chunks span less than 1 s of simulated time, and while recording as
fast as it can, the file on disk holds everything older than 1 s of log time (1 ms slack).
"""

import errno
import json
import os
import re
import resource
import signal
import subprocess
import sys

from conftest import ros_environment, stamp, wait_until
from mcap_ros2._dynamic import serialize_dynamic
import pytest

from bicycle_sim import cli, recording
from bicycle_sim.interface import conventions as rc
from bicycle_sim.loop.clock import ns_from_s
from bicycle_sim.recording import analysis, runs
from bicycle_sim.recording import writer as writer_module
from bicycle_sim.ros import headless

ENOSPC_TEXT = os.strerror(errno.ENOSPC)   # 'No space left on device'


def _encoder(msgtype):
    return serialize_dynamic(msgtype, recording.message_definition(msgtype))[msgtype]


class FullDisk:
    """A file that takes ``limit`` bytes, then fails like a full disk (partial write, ENOSPC)."""

    def __init__(self, file, limit):
        self.file, self.limit, self.written = file, limit, 0

    def write(self, data):
        if self.written + len(data) > self.limit:
            room = max(0, self.limit - self.written)
            self.file.write(bytes(data[:room]))
            self.written += room
            raise OSError(errno.ENOSPC, ENOSPC_TEXT)
        self.written += len(data)
        return self.file.write(data)

    def __getattr__(self, name):
        return getattr(self.file, name)


def _failed_after(text):
    match = re.search(r'writing (\S+) failed after (\d+) messages: (.+)$', text, re.M)
    assert match, text
    return match.group(1), int(match.group(2)), match.group(3).strip()


# ------------------------------------------------------------------------------------------
# 1. write faults while recording

def test_a_failed_write_is_reported_once_and_keeps_what_was_flushed(tmp_path, monkeypatch):
    monkeypatch.setattr(writer_module, 'open', lambda path, mode: FullDisk(
        open(path, mode), 30_000), raising=False)
    path = tmp_path / 'full.mcap'
    errors = []
    rec = recording.McapRecorder(path, flush_every_ns=ns_from_s(0.1), on_error=errors.append)
    rec.add_topic('/steer_torque', 'std_msgs/msg/Float64')
    enc = _encoder('std_msgs/msg/Float64')
    for i in range(20000):   # 10 ms apart: 200 s of log time, far more than 30 kB
        rec.write('/steer_torque', enc({'data': float(i)}), i * 10_000_000)
    wait_until(lambda: rec.failed, 30.0, 'the failed write')
    rec.write('/steer_torque', enc({'data': -1.0}), 10**12)   # the caller goes on
    with pytest.raises(recording.RecordingError) as info:
        rec.close()
    assert len(errors) == 1 and isinstance(errors[0], OSError)
    assert rec.error is errors[0]
    name, kept, reason = _failed_after(str(info.value))
    assert name == str(path) and reason == ENOSPC_TEXT and kept > 0
    assert str(info.value) == rec.error_text()
    contents = recording.read_mcap(path)
    assert not contents.complete and contents.damaged == 0
    assert [m.message.data for m in contents.messages] == [float(i) for i in range(kept)]


def test_headless_recording_flushes_every_second_of_simulated_time(tmp_path):
    path = tmp_path / 'run.mcap'
    headless.simulate_to_mcap(path, 3.0, {}, progress=False)
    from mcap.reader import make_reader
    with open(path, 'rb') as f:
        chunks = make_reader(f).get_summary().chunk_indexes
    assert len(chunks) >= 3
    for c in chunks:   # no chunk holds a second of simulated time
        assert c.message_end_time - c.message_start_time < ns_from_s(1.0)


def test_recording_as_fast_as_possible_keeps_all_but_the_last_second_on_disk(tmp_path):
    """What a kill would leave (a copy of the open file) at several points of a fast run."""
    path = tmp_path / 'fast.mcap'
    rec = recording.McapRecorder(path, flush_every_ns=ns_from_s(1.0))
    rec.add_topic('/steer_torque', 'std_msgs/msg/Float64')
    enc = _encoder('std_msgs/msg/Float64')
    checked = 0
    for i in range(6000):   # 1 ms apart: 6 s of log time, written as fast as possible
        rec.write('/steer_torque', enc({'data': float(i)}), i * 1_000_000)
        if i in (1500, 3700, 5999):
            snapshot = tmp_path / f'killed{i}.mcap'
            snapshot.write_bytes(path.read_bytes())
            kept = recording.read_mcap(snapshot).messages
            assert kept and kept[-1].log_time >= i * 1_000_000 - ns_from_s(1.0) - 1_000_000
            checked += 1
    rec.close()
    assert checked == 3 and len(recording.read_mcap(path).messages) == 6000


def _limited(limit):
    def preexec():
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))
    return preexec


@pytest.mark.slow
def test_simulate_output_past_the_file_size_limit_is_one_error_line(tmp_path):
    from bicycle_sim import Simulator
    Simulator()   # the generated code is built (and cached) before the limit applies
    path = tmp_path / 'limited.mcap'
    proc = subprocess.run(
        [sys.executable, '-m', 'bicycle_sim.cli', 'simulate', '--output', str(path),
         '--duration', '10', '--quiet'], preexec_fn=_limited(200_000),
        capture_output=True, text=True, timeout=300)
    lines = proc.stderr.strip().splitlines()
    assert proc.returncode == 2 and len(lines) == 1, proc.stderr
    assert lines[0].startswith('bicycle_sim simulate: error: writing ')
    name, kept, reason = _failed_after(lines[0])
    assert name == str(path) and reason == os.strerror(errno.EFBIG)   # 'File too large'
    contents = recording.read_mcap(path)
    assert len(contents.messages) == kept and kept > 500   # at least 1 s of the run
    run = runs.load_run(path)
    assert run.time[-1] >= 1.0


NODE_WITH_FULL_DISK = f"""
import errno, os, sys
sys.path.insert(0, {os.path.dirname(__file__)!r})
from test_faults_recording import FullDisk
import bicycle_sim.recording.writer as writer
limit = int(os.environ['TEST_DISK_BYTES'])
writer.open = lambda path, mode: FullDisk(open(path, mode), limit)
from bicycle_sim.ros.node import main
sys.exit(main())
"""


@pytest.mark.slow
def test_node_recording_on_a_full_disk_errors_once_and_runs_on(tmp_path, probe):
    pytest.importorskip('rclpy')
    from diagnostic_msgs.msg import DiagnosticStatus
    path = tmp_path / 'node.mcap'
    log = open(tmp_path / 'node.log', 'wb')
    proc = subprocess.Popen(
        [sys.executable, '-c', NODE_WITH_FULL_DISK, '--ros-args', '-p', f'record:={path}'],
        stdout=log, stderr=subprocess.STDOUT, env=ros_environment(TEST_DISK_BYTES='150000'))
    bike = probe()
    try:
        def error_diagnostics():
            return [m for _, m in bike.since('diagnostics', 0.0)
                    if m.status and m.status[0].level == DiagnosticStatus.ERROR]
        failed = wait_until(error_diagnostics, 120.0, 'diagnostics at ERROR')[0]
        assert 'recording failed' in failed.status[0].message
        bike.wait_for(lambda: bike.latest('state') is not None
                      and stamp(bike.latest('state')) > stamp(failed) + 1.0, 30.0,
                      'the simulation to go on after the failure')
    finally:
        bike.close()
        proc.send_signal(signal.SIGINT)
        try:
            code = proc.wait(20)
        except subprocess.TimeoutExpired:
            proc.kill()
            code = proc.wait()
        log.close()
    text = (tmp_path / 'node.log').read_text(errors='replace')
    assert code == 1, text
    assert 'Traceback' not in text
    errors = [line for line in text.splitlines() if 'failed after' in line]
    # one at the failure, one at the exit: both ERROR, both the same figures
    assert len(errors) == 2 and all('ERROR' in line for line in errors), text
    name, _, reason = _failed_after(errors[0].split(';')[0])
    assert reason.startswith(ENOSPC_TEXT) and name == str(path)
    _, kept, _ = _failed_after(errors[-1].split(' (')[0])   # at exit: the file's final count
    assert len(recording.read_mcap(path).messages) == kept > 0


# ------------------------------------------------------------------------------------------
# 2. damaged files

@pytest.fixture(scope='module')
def intact(tmp_path_factory):
    """A 4 s simulated run: (path, its bytes, messages (CDR), chunk indexes, summary start)."""
    from mcap.reader import make_reader
    path = tmp_path_factory.mktemp('damaged') / 'run.mcap'
    headless.simulate_to_mcap(path, 4.0, {}, progress=False)
    with open(path, 'rb') as f:
        chunks = sorted(make_reader(f).get_summary().chunk_indexes,
                        key=lambda c: c.chunk_start_offset)
    data = path.read_bytes()
    footer = data[-8 - 29:-8]
    summary_start = int.from_bytes(footer[9:17], 'little')
    return path, data, recording.read_mcap(path, decode=False).messages, chunks, summary_start


def _flipped(tmp_path, data, offsets, name='flipped.mcap'):
    damaged = bytearray(data)
    for offset in offsets:
        damaged[offset] ^= 0xFF
    path = tmp_path / name
    path.write_bytes(bytes(damaged))
    return path


def _rows(messages):
    return [(m.topic, m.log_time, bytes(m.message)) for m in messages]


def _check_block_missing(kept, intact_messages, damaged):
    """kept == the intact messages with blocks of `damaged` messages in all taken out."""
    kept, full = _rows(kept), _rows(intact_messages)
    assert damaged > 0 and len(kept) == len(full) - damaged and len(kept) > len(full) / 2
    rest = iter(full)
    assert all(row in rest for row in kept)   # kept is a subsequence: nothing altered


def test_a_flipped_byte_in_a_compressed_chunk_skips_that_chunk(tmp_path, intact):
    _, data, messages, chunks, _ = intact
    c = chunks[1]
    path = _flipped(tmp_path, data, [c.chunk_start_offset + c.chunk_length // 2])
    contents = recording.read_mcap(path, decode=False)
    assert contents.complete and contents.damaged_chunks == 1
    _check_block_missing(contents.messages, messages, contents.damaged)
    assert f'{contents.damaged} messages damaged, skipped' in contents.note


def test_a_damaged_chunk_length_skips_to_the_next_chunk(tmp_path, intact):
    _, data, messages, chunks, _ = intact
    path = _flipped(tmp_path, data, [chunks[2].chunk_start_offset + 8])   # length's top byte
    contents = recording.read_mcap(path, decode=False)
    _check_block_missing(contents.messages, messages, contents.damaged)
    # the following chunks are read
    assert contents.messages[-1].log_time == messages[-1].log_time


def test_a_damaged_summary_loses_nothing(tmp_path, intact):
    _, data, messages, _, summary_start = intact
    path = _flipped(tmp_path, data, [summary_start + 40])
    contents = recording.read_mcap(path, decode=False)
    assert contents.complete and contents.damaged == 0
    assert 'summary fails its CRC' in contents.note
    assert _rows(contents.messages) == _rows(messages)


def test_several_flipped_bytes_are_counted_and_analyze_reports_them(tmp_path, intact, capsys):
    _, data, messages, chunks, summary_start = intact
    offsets = [chunks[0].chunk_start_offset + chunks[0].chunk_length // 3,
               chunks[3].chunk_start_offset + 8, len(data) - 100]   # the summary's end
    path = _flipped(tmp_path, data, offsets)
    contents = recording.read_mcap(path, decode=False)
    _check_block_missing(contents.messages, messages, contents.damaged)
    assert cli.main(['analyze', str(path)]) == 0
    out = capsys.readouterr().out
    assert f'{contents.damaged} messages damaged, skipped' in out
    assert cli.main(['analyze', '--json', str(path)]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary['damaged_messages'] == contents.damaged
    assert summary['max_nonholonomic_residual_m_s'] < 1e-9


def test_a_flipped_byte_in_a_message_of_an_uncompressed_chunk_is_not_a_result(tmp_path, intact):
    """The message decodes (to a wrong number) but its chunk fails its CRC: it is damaged."""
    src, _, messages, _, _ = intact
    full = recording.read_mcap(src, decode=False)
    path = tmp_path / 'plain.mcap'
    rec = recording.McapRecorder(path, {k: v for k, v in full.metadata.items()
                                        if k != 'rosbag2'}, compression='none',
                                 flush_every_ns=ns_from_s(1.0))
    for topic, msgtype in full.topics.items():
        rec.add_topic(topic, msgtype)
    for m in full.messages:
        rec.write(m.topic, m.message, m.log_time, m.publish_time)
    rec.close()
    good = analysis.summarize(runs.load_run(path))
    data = path.read_bytes()
    state = [m for m in messages if m.topic == '/state'][150]   # at 1.5 s
    at = data.find(bytes(state.message))
    assert at > 0
    flipped = _flipped(tmp_path, data, [at + len(state.message) - 100])   # in a velocity
    contents = recording.read_mcap(flipped, decode=False)
    assert contents.damaged_chunks == 1
    _check_block_missing(contents.messages, messages, contents.damaged)
    assert (state.topic, state.log_time, bytes(state.message)) not in _rows(contents.messages)
    run = runs.load_run(flipped)
    assert run.damaged == contents.damaged
    summary = analysis.summarize(run)
    assert summary['max_nonholonomic_residual_m_s'] <= good['max_nonholonomic_residual_m_s']
    assert summary['damaged_messages'] == contents.damaged


# ------------------------------------------------------------------------------------------
# 8. files of other tools

def _json_run(path):
    from mcap.writer import Writer
    with open(path, 'wb') as f:
        w = Writer(f)
        w.start(profile='', library='another tool')
        schema = w.register_schema('sensor_msgs/msg/JointState', 'jsonschema', b'{}')
        channel = w.register_channel('/state', 'json', schema)
        for i in range(10):
            msg = {'header': {'stamp': {'sec': 0, 'nanosec': i * 10_000_000}},
                   'name': list(rc.STATE_NAMES), 'position': [0.0] * 8, 'velocity': [0.0] * 8,
                   'effort': []}
            w.add_message(channel, i * 10_000_000, json.dumps(msg).encode(), i * 10_000_000)
        w.finish()
    return path


def test_a_json_encoded_file_is_a_clear_error(tmp_path, capsys, monkeypatch):
    path = _json_run(tmp_path / 'json.mcap')
    with pytest.raises(runs.RunError, match=r'topic /state has message encoding .json.*cdr'):
        runs.load_run(path)
    for verb in ('analyze', 'replay'):
        assert cli.main([verb, str(path)]) == 2
        err = capsys.readouterr().err.strip()
        assert len(err.splitlines()) == 1 and '/state' in err and 'json' in err, err
    # play refuses it before starting ROS
    import bicycle_sim.ros.play as ros_play
    monkeypatch.setattr(ros_play, 'run', lambda *a, **k: pytest.fail('ROS was started'))
    from bicycle_sim.cli import play
    assert play.main([str(path)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and '/state (json)' in err and 'cdr' in err, err


def _joint_state(name, position, velocity, effort, t):
    return {'header': {'stamp': {'sec': t // 10**9, 'nanosec': t % 10**9}, 'frame_id': ''},
            'name': name, 'position': position, 'velocity': velocity, 'effort': effort}


ODD = {
    'fewer positions': ('state', dict(position=[0.0] * 5),
                        'topic /state: message 1 has 5 position values for 8 joints'),
    'empty effort': ('joint_states', dict(effort=[]),
                     'topic /joint_states: message 1 has 0 effort values for 3 joints'),
    'other names': ('state', dict(name=[f'joint{i}' for i in range(8)]),
                    'topic /state: message 1 has no joint x, y, yaw, roll, pitch'),
}


@pytest.mark.parametrize('case', sorted(ODD))
def test_joint_states_lacking_what_a_run_needs_are_a_clear_error(tmp_path, capsys, case):
    topic, change, message = ODD[case]
    enc = _encoder('sensor_msgs/msg/JointState')
    path = tmp_path / 'odd.mcap'
    rec = recording.McapRecorder(path)
    rec.add_topic('/state', 'sensor_msgs/msg/JointState')
    rec.add_topic('/joint_states', 'sensor_msgs/msg/JointState')
    for i in range(3):
        t = i * 10_000_000
        msgs = {'state': dict(name=list(rc.STATE_NAMES), position=[0.0] * 8,
                              velocity=[0.0] * 8, effort=[0.0] * 8),
                'joint_states': dict(name=list(rc.JOINT_NAMES), position=[0.0] * 3,
                                     velocity=[0.0] * 3, effort=[0.0] * 3)}
        msgs[topic].update(change)
        for name, fields in msgs.items():
            rec.write('/' + name, enc(_joint_state(t=t, **fields)), t)
    rec.close()
    with pytest.raises(runs.RunError) as info:
        runs.load_run(path)
    assert str(info.value).startswith(f'{path}: {message}'), info.value
    for verb in ('analyze', 'replay'):
        assert cli.main([verb, str(path)]) == 2
        err = capsys.readouterr().err.strip()
        assert err.splitlines() == [f'bicycle_sim {verb}: error: {info.value}']


def test_play_that_publishes_nothing_exits_non_zero(tmp_path, capsys, monkeypatch):
    path = tmp_path / 'run.mcap'
    headless.simulate_to_mcap(path, 0.1, {}, progress=False)
    import bicycle_sim.ros.play as ros_play
    monkeypatch.setattr(ros_play, 'run', lambda *a, **k: (0, None))
    from bicycle_sim.cli import play
    assert play.main([str(path)]) == 2
    assert 'no message was published' in capsys.readouterr().err


PLAY_FAILING = """
import sys
import bicycle_sim.ros.play as p
def boom(*args, **kwargs):
    raise TypeError('cannot publish this')
p.play = boom
from bicycle_sim.cli.play import main
sys.exit(main(sys.argv[1:]))
"""


@pytest.mark.slow
def test_play_whose_publishing_fails_is_one_line_and_non_zero(tmp_path):
    pytest.importorskip('rclpy')
    path = tmp_path / 'run.mcap'
    headless.simulate_to_mcap(path, 0.1, {}, progress=False)
    proc = subprocess.run([sys.executable, '-c', PLAY_FAILING, str(path), '--delay', '0'],
                          env=ros_environment(), capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2, proc.stderr
    assert 'Traceback' not in proc.stderr
    assert 'TypeError: cannot publish this' in proc.stderr.strip().splitlines()[-1]
