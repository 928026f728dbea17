"""Foxglove's own JavaScript libraries decode our recordings (test/js/decode_mcap.mjs).

``decode_mcap.mjs`` reads an MCAP file with ``@mcap/core`` (indexed reader over a file handle,
or stream reader over the bytes) and ``@mcap/support``'s decompression, parses the ``ros2msg``
schemas with ``@foxglove/rosmsg`` and decodes the CDR with ``@foxglove/rosmsg2-serialization``
(the versions pinned in test/js/package.json).  Every message of a headless recording (with
commands) and of a node recording must decode, and to exactly the values the project's reader
(:func:`bicycle_sim.recording.read_mcap`) gives.

Needs Node.js (``node``) and the npm packages: ``make test`` installs them (``npm ci`` in
test/js); without them this test runs ``npm ci`` itself, and skips only when node is missing,
or the packages are and npm is too.
"""

import json
import math
from pathlib import Path
import shutil
import subprocess

import pytest

from bicycle_sim import recording

JS = Path(__file__).resolve().parent / 'js'
SCRIPT = JS / 'decode_mcap.mjs'
TORQUES = ('time,steer_torque,rear_wheel_torque,roll_torque\n'
           '0.05,0.1,,\n'
           '0.1,,2.5,\n'
           '0.15,-0.3,,1e-7\n'
           '0.2,0,,-0.0\n'
           '0.25,,,nan\n')
#: The command values above, per topic in time order; checked against both decoders.
COMMANDS = {'/steer_torque': [0.1, -0.3, 0.0], '/rear_wheel_torque': [2.5],
            '/roll_torque': [1e-7, -0.0, math.nan]}


def _installed():
    """True if node_modules holds every dependency of package.json at its pinned version."""
    wanted = json.loads((JS / 'package.json').read_text())['dependencies']
    for name, version in wanted.items():
        meta = JS / 'node_modules' / name / 'package.json'
        if not meta.is_file() or json.loads(meta.read_text()).get('version') != version:
            return False
    return True


@pytest.fixture(scope='module')
def node():
    """The node executable, with test/js's packages installed (npm ci if they are not)."""
    exe = shutil.which('node')
    if exe is None:
        pytest.skip('node (Node.js >= 20) is not on PATH: cannot run test/js/decode_mcap.mjs')
    if not _installed():
        npm = shutil.which('npm')
        if npm is None:
            pytest.skip('test/js/node_modules is missing and npm is not on PATH '
                        '(run npm ci in test/js)')
        out = subprocess.run([npm, 'ci', '--no-audit', '--no-fund'], cwd=JS,
                             capture_output=True, text=True, timeout=600)
        assert out.returncode == 0, f'npm ci in {JS} failed:\n{out.stdout}{out.stderr}'
        assert _installed()
    return exe


def decode(node, path, mode):
    """The messages decode_mcap.mjs prints (dicts) and its end record."""
    out = subprocess.run([node, str(SCRIPT), str(path), '--mode', mode],
                         capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, f'decode_mcap.mjs --mode {mode} failed: {out.stderr}'
    lines = [json.loads(line) for line in out.stdout.splitlines()]
    assert lines and 'end' in lines[-1], out.stdout[-2000:]
    return lines[:-1], lines[-1]['end']


# ------------------------------------------------------------------------------------------
# exact comparison of a JS value (decoded JSON) with the project's decoded value

_FLOATS = {'nan': math.nan, 'inf': math.inf, '-inf': -math.inf, '-0': -0.0}


def _same_float(js, py):
    if isinstance(js, dict) and set(js) == {'$float'}:
        js = _FLOATS[js['$float']]
    if not isinstance(js, (int, float)) or isinstance(js, bool):
        return False
    js = float(js)
    if math.isnan(py) or math.isnan(js):
        return math.isnan(py) and math.isnan(js)
    return js == py and math.copysign(1.0, js) == math.copysign(1.0, py)


def difference(js, py, where='message'):
    """'' if the JS value equals the Python one exactly, else where and how they differ."""
    if hasattr(py, '__slots__'):            # a message (mcap_ros2's generated class)
        if not isinstance(js, dict) or list(js) != list(py.__slots__):
            return f'{where}: fields {list(js) if isinstance(js, dict) else js!r} vs ' \
                   f'{list(py.__slots__)}'
        for name in py.__slots__:
            found = difference(js[name], getattr(py, name), f'{where}.{name}')
            if found:
                return found
        return ''
    if isinstance(py, (bytes, bytearray)):
        py = list(py)
    if isinstance(py, (list, tuple)):
        if not isinstance(js, list) or len(js) != len(py):
            return f'{where}: {js!r} vs {py!r}'
        for i, (a, b) in enumerate(zip(js, py)):
            found = difference(a, b, f'{where}[{i}]')
            if found:
                return found
        return ''
    if isinstance(py, bool) or isinstance(py, str):
        same = type(js) is type(py) and js == py
    elif isinstance(py, int):
        same = (type(js) is int and js == py) or (isinstance(js, str) and js == str(py))
    elif isinstance(py, float):
        same = _same_float(js, py)
    else:
        return f'{where}: unexpected Python value {py!r}'
    return '' if same else f'{where}: {js!r} vs {py!r}'


def _by_topic(items, key):
    out = {}
    for item in items:
        out.setdefault(key(item), []).append(item)
    return out


def check_decodes_exactly(node, path):
    """Both JS reading modes decode every message to the project reader's values; the
    messages (JS dicts, file order).

    read_mcap gives the messages sorted by log time, ties in file order; so does the indexed
    reader (ties broken by offset), and so does a stable sort of the stream reader's (file
    order): message i of each is the same message.
    """
    contents = recording.read_mcap(path)
    assert contents.complete and contents.damaged == 0, contents.note
    ours = contents.messages
    assert ours and all(not isinstance(m.message, bytes) for m in ours)
    counts = {t: len(ms) for t, ms in _by_topic(ours, lambda m: m.topic).items()}
    stream = None
    for mode in ('indexed', 'stream'):
        js, end = decode(node, path, mode)
        assert end['messages'] == len(js) == len(ours)
        assert end['statisticsMessageCount'] == str(len(ours))
        assert end['topics'] == counts
        if mode == 'stream':
            stream = js
            js = sorted(js, key=lambda m: int(m['logTime']))
        assert [(m['topic'], int(m['logTime'])) for m in js] == \
            [(m.topic, m.log_time) for m in ours], f'{mode}: not the same messages'
        for i, (a, b) in enumerate(zip(js, ours)):
            what = f'{mode} message {i} ({b.topic} at {b.log_time} ns)'
            assert (a['schema'], int(a['publishTime'])) == (b.msgtype, b.publish_time), what
            # All of the CDR is read but the final alignment padding.
            assert 0 <= a['bytes'] - a['decodedBytes'] < 4, f'{what}: {a}'
            found = difference(a['message'], b.message)
            assert not found, f'{what}: {found}'
    return stream


def _values(messages, topic, field):
    return [m['message'] for m in messages if m['topic'] == topic] if field is None else \
        [m['message'][field] for m in messages if m['topic'] == topic]


def test_headless_recording_with_commands_decodes_exactly(node, tmp_path):
    from bicycle_sim.ros.headless import simulate_to_mcap
    torques = tmp_path / 'torques.csv'
    torques.write_text(TORQUES)
    path = tmp_path / 'headless.mcap'
    simulate_to_mcap(path, 0.5, torques=torques, progress=False)
    js = check_decodes_exactly(node, path)
    # The commands, known without either decoder (NaN and -0.0 included).
    for topic, want in COMMANDS.items():
        got = [m['message']['data'] for m in js if m['topic'] == topic]
        assert len(got) == len(want) and all(map(_same_float, got, want)), (topic, got)
    # Spot checks of what was compared: a moving bicycle, named joints, markers in odom.
    joints = _values(js, '/joint_states', None)
    assert len(joints) == 51 and joints[0]['name'] == \
        ['rear_wheel_joint', 'steer_joint', 'front_wheel_joint']
    assert joints[-1]['velocity'][0] != 0.0
    odom = _values(js, '/odom', None)
    assert odom[-1]['pose']['pose']['position']['x'] > 1.0
    assert len(odom[-1]['pose']['covariance']) == 36
    markers = _values(js, '/markers', 'markers')
    assert markers[-1] and all(m['header']['frame_id'] == 'odom' for m in markers[-1])
    assert _values(js, '/fallen', 'data') == [False]


def test_headless_recording_with_resets_decodes_exactly(node, tmp_path):
    # Falls at once (fall angle 0.05 rad) and resets: events (String) and fallen (Bool).
    from bicycle_sim.ros.headless import simulate_to_mcap
    path = tmp_path / 'resets.mcap'
    simulate_to_mcap(path, 0.5, {'on_fall': 'reset', 'fall_angle': 0.05}, progress=False)
    js = check_decodes_exactly(node, path)
    events = [json.loads(data) for data in _values(js, '/events', 'data')]
    resets = [e for e in events if e['event'] == 'reset']   # each after a 'fall' (its reason)
    assert len(resets) >= 2 and {e['event'] for e in events} == {'fall', 'reset'}
    assert [e['reason'] for e in events if e['event'] == 'fall'] == ['roll'] * len(resets)
    assert _values(js, '/fallen', 'data') == [False] + [True, False] * len(resets)


def test_node_recording_decodes_exactly(node, tmp_path, node_process):
    pytest.importorskip('rclpy')
    path = tmp_path / 'node.mcap'
    proc = node_process(('record', str(path)), ('duration', 2.0))
    code = proc.proc.wait(120.0)
    assert code == 0, proc.log()
    js = check_decodes_exactly(node, path)
    topics = {m['topic'] for m in js}
    assert {'/joint_states', '/state', '/pose', '/odom', '/markers',
            '/diagnostics'} <= topics, topics
    # /clock is published, not recorded: the log times are the clock (ros2 bag play --clock)
    assert '/clock' not in topics
    covariance = [m['message']['pose']['covariance'] for m in js if m['topic'] == '/odom'][-1]
    assert [covariance[i] for i in range(0, 36, 7)] == [1e-9] * 6   # exact, not unknown


def test_the_old_schema_layout_does_not_decode(node, tmp_path, monkeypatch):
    # Dependencies named 'std_msgs/msg/Header' while the fields say 'std_msgs/Header': the
    # layout before rosbag2's, which Foxglove cannot parse (so the tests above can fail).
    from bicycle_sim.recording import writer
    right = writer.message_definition
    monkeypatch.setattr(writer, 'message_definition', lambda t: right(t).replace(
        'MSG: std_msgs/Header', 'MSG: std_msgs/msg/Header'))
    from mcap_ros2._dynamic import serialize_dynamic
    msgtype = 'geometry_msgs/msg/PoseStamped'
    encode = serialize_dynamic(msgtype, right(msgtype))[msgtype]
    path = tmp_path / 'old.mcap'
    rec = recording.McapRecorder(path)
    rec.add_topic('/pose', msgtype, recording.qos_profile())
    rec.write('/pose', encode({'header': {'frame_id': 'odom'}}), 1)
    rec.close()
    out = subprocess.run([node, str(SCRIPT), str(path)], capture_output=True, text=True,
                         timeout=120)
    assert out.returncode == 1 and out.stdout == ''
    assert "Expected 1 top level type definition for 'std_msgs/Header'" in out.stderr
    assert out.stderr.startswith('decode_mcap: ') and out.stderr.count('\n') == 1


class _Msg:
    __slots__ = ('x', 'flag', 'stamp', 'data')

    def __init__(self, x, flag=True, stamp=7, data=b'\x01\x02'):
        self.x, self.flag, self.stamp, self.data = x, flag, stamp, data


def test_the_value_comparison_is_exact():
    def js(x, flag=True, stamp=7, data=(1, 2)):
        return {'x': x, 'flag': flag, 'stamp': stamp, 'data': list(data)}
    assert difference(js(0.1), _Msg(0.1)) == ''
    assert difference(js(1), _Msg(1.0)) == ''            # JSON prints 1.0 as 1
    assert difference(js(0.1, stamp='7'), _Msg(0.1)) == ''   # an int64 (bigint) as a string
    assert difference(js({'$float': 'nan'}), _Msg(math.nan)) == ''
    assert difference(js({'$float': '-0'}), _Msg(-0.0)) == ''
    for other, mine in ((js(math.nextafter(0.1, 1.0)), _Msg(0.1)), (js(0), _Msg(-0.0)),
                        (js({'$float': 'nan'}), _Msg(1.0)), (js(1.0), _Msg(math.nan)),
                        (js(0.1, flag=1), _Msg(0.1)), (js(0.1, data=(1, 3)), _Msg(0.1)),
                        (js(0.1, stamp=8), _Msg(0.1)), ({'x': 0.1}, _Msg(0.1)),
                        (js('0.1'), _Msg(0.1))):
        assert difference(other, mine), (other, mine.x)
