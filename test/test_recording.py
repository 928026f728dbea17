"""MCAP recording (ROS-free): rosbag2 layout, independent readers, crash safety."""

import shutil
import time

from mcap_ros2._dynamic import serialize_dynamic
import pytest

from bicycle_sim import recording


def _encoder(msgtype):
    return serialize_dynamic(msgtype, recording.message_definition(msgtype))[msgtype]


def test_message_definition_has_every_nested_type_in_rosbag2_layout():
    text = recording.message_definition('nav_msgs/msg/Odometry')
    blocks = text.split('=' * 80 + '\n')
    assert blocks[0].rstrip().endswith('geometry_msgs/TwistWithCovariance twist')
    names = [b.splitlines()[0] for b in blocks[1:]]
    # rosbag2's order (depth first, sorted) and names (as the fields spell them)
    assert names == [f'MSG: {t}' for t in (
        'geometry_msgs/PoseWithCovariance', 'geometry_msgs/Pose',
        'geometry_msgs/Point', 'geometry_msgs/Quaternion',
        'geometry_msgs/TwistWithCovariance', 'geometry_msgs/Twist',
        'geometry_msgs/Vector3', 'std_msgs/Header', 'builtin_interfaces/Time')]
    # An independent parser (rosbags) accepts every block and finds the same fields.
    from rosbags.typesys import get_types_from_msg
    types = get_types_from_msg(blocks[0], 'nav_msgs/msg/Odometry')
    assert [f[0] for f in types['nav_msgs/msg/Odometry'][1]] == \
        ['header', 'child_frame_id', 'pose', 'twist']


def test_marker_array_definition_resolves_relative_names():
    text = recording.message_definition('visualization_msgs/msg/MarkerArray')
    assert 'MSG: visualization_msgs/Marker\n' in text
    assert 'MSG: visualization_msgs/MeshFile\n' in text   # 'MeshFile mesh_file' in Marker
    assert 'MSG: geometry_msgs/Pose\n' in text and 'MSG: std_msgs/ColorRGBA\n' in text
    # constants (e.g. ARROW=0) are not mistaken for field types
    assert 'ARROW\n' not in text


def test_unknown_type_is_a_clear_error():
    with pytest.raises(recording.RecordingError, match='no .msg file for nosuch_msgs/msg/X'):
        recording.message_definition('nosuch_msgs/msg/X')
    with pytest.raises(recording.RecordingError, match='not a ROS message type name'):
        recording.message_definition('Float64')


def _record(path, n=500, flush_period=1.0):
    enc = _encoder('std_msgs/msg/Float64')
    rec = recording.McapRecorder(path, metadata={'bicycle_sim': {'source': 'test'}},
                                 flush_period=flush_period)
    rec.add_topic('/steer_torque', 'std_msgs/msg/Float64',
                  recording.qos_profile(depth=10))
    rec.add_topic('/fallen', 'std_msgs/msg/Bool',
                  recording.qos_profile(depth=1, durability='transient_local'))
    for i in range(n):
        rec.write('/steer_torque', enc({'data': i * 0.5}), 1_000_000_000 + i * 10_000_000)
    return rec


def test_round_trip_with_three_independent_readers(tmp_path):
    path = tmp_path / 'run.mcap'
    rec = _record(path)
    rec.write('/fallen', _encoder('std_msgs/msg/Bool')({'data': True}), 6_000_000_000)
    rec.close()

    ours = recording.read_mcap(path)
    assert ours.complete and ours.profile == 'ros2'
    assert ours.topics == {'/steer_torque': 'std_msgs/msg/Float64',
                           '/fallen': 'std_msgs/msg/Bool'}
    values = [m.message.data for m in ours.messages if m.topic == '/steer_torque']
    assert values == [i * 0.5 for i in range(500)]
    assert ours.metadata['bicycle_sim'] == {'source': 'test'}

    # mcap + mcap-ros2-support, using the summary
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory
    with open(path, 'rb') as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        summary = reader.get_summary()
        assert summary.statistics.message_count == 501
        assert {c.topic: c.message_encoding for c in summary.channels.values()} == \
            {'/steer_torque': 'cdr', '/fallen': 'cdr'}
        assert {s.encoding for s in summary.schemas.values()} == {'ros2msg'}
        times = [m.log_time for _, _, m, _ in reader.iter_decoded_messages('/steer_torque')]
        assert times == sorted(times) and len(times) == 500
        meta = {m.name: m.metadata for m in reader.iter_metadata()}
    import yaml
    bag = yaml.safe_load(meta['rosbag2']['serialized_metadata'])
    assert bag['version'] == 9 and bag['storage_identifier'] == 'mcap'
    assert bag['message_count'] == 501
    counts = {t['topic_metadata']['name']: t['message_count']
              for t in bag['topics_with_message_count']}
    assert counts == {'/steer_torque': 500, '/fallen': 1}

    # rosbags: a separate implementation of rosbag2, MCAP and CDR; QoS parseable
    from rosbags.highlevel import AnyReader
    from rosbags.interfaces import QosDurability
    with AnyReader([path]) as reader:
        conns = {c.topic: c for c in reader.connections}
        assert conns['/fallen'].ext.offered_qos_profiles[0].durability == \
            QosDurability.TRANSIENT_LOCAL
        got = [reader.deserialize(raw, c.msgtype).data
               for c, _, raw in reader.messages(connections=[conns['/steer_torque']])]
    assert got == values


def test_a_killed_recording_keeps_all_but_the_last_second(tmp_path):
    """Copy the file while the recorder is still open: what a SIGKILL would leave."""
    path = tmp_path / 'run.mcap'
    rec = _record(path, n=200, flush_period=0.2)
    time.sleep(0.6)   # more than the flush period: the first batch is on disk
    enc = _encoder('std_msgs/msg/Float64')
    for i in range(200, 300):
        rec.write('/steer_torque', enc({'data': i * 0.5}), 1_000_000_000 + i * 10_000_000)
    crashed = tmp_path / 'crashed.mcap'
    shutil.copy(path, crashed)
    rec.close()
    contents = recording.read_mcap(crashed)
    assert not contents.complete and contents.note.startswith('truncated')
    values = [m.message.data for m in contents.messages]
    assert values[:200] == [i * 0.5 for i in range(200)]


def test_truncated_last_chunk_is_tolerated(tmp_path):
    """Cut the file inside its last chunk: exactly the messages of the earlier chunks remain."""
    path = tmp_path / 'run.mcap'
    enc = _encoder('std_msgs/msg/Float64')
    rec = _record(path, n=100, flush_period=0.05)
    for batch in (1, 2):
        time.sleep(0.2)   # more than the flush period: the messages so far are in chunks
        for i in range(100 * batch, 100 * (batch + 1)):
            rec.write('/steer_torque', enc({'data': i * 0.5}), 1_000_000_000 + i * 10_000_000)
    rec.close()
    full = recording.read_mcap(path)
    assert full.complete and len(full.messages) == 300
    from mcap.reader import make_reader
    with open(path, 'rb') as f:
        chunks = sorted(make_reader(f).get_summary().chunk_indexes,
                        key=lambda c: c.chunk_start_offset)
    assert len(chunks) >= 3   # one per batch at least
    last = chunks[-1]
    cut = tmp_path / 'cut.mcap'
    cut.write_bytes(path.read_bytes()[:last.chunk_start_offset + last.chunk_length // 2])

    contents = recording.read_mcap(cut)
    assert not contents.complete and contents.note.startswith('truncated')
    kept = [m for m in full.messages
            if any(c.message_start_time <= m.log_time <= c.message_end_time
                   for c in chunks[:-1])]
    # the first two batches were flushed before the third was written; the last chunk is lost
    assert 200 <= len(kept) < 300

    def rows(messages):
        return [(m.topic, m.msgtype, m.log_time, m.publish_time, m.message.data)
                for m in messages]
    assert rows(contents.messages) == rows(kept) == rows(full.messages[:len(kept)])
    assert [m.log_time for m in contents.messages] == \
        [1_000_000_000 + i * 10_000_000 for i in range(len(kept))]
    assert [m.message.data for m in contents.messages] == [i * 0.5 for i in range(len(kept))]
    assert contents.topics == full.topics and contents.qos == full.qos
    assert contents.metadata['bicycle_sim'] == {'source': 'test'}   # written at the start


def test_reader_rejects_what_is_not_mcap(tmp_path):
    with pytest.raises(recording.RecordingError, match='no such file'):
        recording.read_mcap(tmp_path / 'missing.mcap')
    bad = tmp_path / 'bad.mcap'
    bad.write_text('hello')
    with pytest.raises(recording.RecordingError, match='not an MCAP file'):
        recording.read_mcap(bad)


def test_recorder_refuses_bad_paths_and_unknown_topics(tmp_path):
    with pytest.raises(recording.RecordingError, match='must end in .mcap'):
        recording.McapRecorder(tmp_path / 'run.bag')
    with pytest.raises(recording.RecordingError, match='directory does not exist'):
        recording.McapRecorder(tmp_path / 'nope' / 'run.mcap')
    path = tmp_path / 'run.mcap'
    rec = recording.McapRecorder(path)
    with pytest.raises(recording.RecordingError, match="topic '/x' was not added"):
        rec.write('/x', b'', 0)
    rec.close()
    with pytest.raises(recording.RecordingError, match='cannot create'):
        recording.McapRecorder(path)   # never overwrites a recording


@pytest.mark.parametrize('records', [('bicycle_sim.settings',), ('bicycle_sim.parameters',),
                                     ('bicycle_sim.settings', 'bicycle_sim.parameters')])
def test_run_settings_are_read_from_either_record_name(tmp_path, records):
    """bicycle_sim.settings; files recorded before hold them as bicycle_sim.parameters."""
    from bicycle_sim.interface.conventions import STATE_NAMES
    from bicycle_sim.recording import runs
    metadata = {name: {'rate_hz': '100' if name == records[0] else '1'} for name in records}
    path = tmp_path / 'run.mcap'
    rec = recording.McapRecorder(path, metadata=metadata)
    rec.add_topic('/state', 'sensor_msgs/msg/JointState')
    rec.add_topic('/steer_torque', 'std_msgs/msg/Float64')
    state = _encoder('sensor_msgs/msg/JointState')
    stamps = [(1, 999_999_999), (1_000_000, 1), (1_700_000_000, 123_456_789)]
    for sec, nanosec in stamps:
        rec.write('/state', state({'header': {'stamp': {'sec': sec, 'nanosec': nanosec}},
                                   'name': list(STATE_NAMES), 'position': [0.0] * 8,
                                   'velocity': [0.0] * 8}), sec * 10**9 + nanosec)
    rec.write('/steer_torque', _encoder('std_msgs/msg/Float64')({'data': 1.0}),
              1_700_000_000_123_456_790)
    rec.close()
    run = runs.load_run(path)
    assert run.settings == {'rate_hz': 100}
    # the integer clocks are exactly the stamps and log times; seconds are derived from them
    assert run.time_ns.dtype == 'int64'
    assert run.time_ns.tolist() == [sec * 10**9 + nanosec for sec, nanosec in stamps]
    assert run.time.tolist() == [t * 1e-9 for t in run.time_ns.tolist()]
    steer = run.commands['steer_torque']
    assert steer.time_ns.dtype == 'int64' and steer.time_ns.tolist() == [1_700_000_000_123_456_790]
    assert run.fallen == run.fallen_ns == []
