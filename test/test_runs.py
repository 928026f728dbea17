"""Recorded runs end to end: simulate and the node write them; three readers, analyze, replay.

Tolerances: decoded states equal the Simulator's to 1e-12 (the same compiled model, the same
steps); replay reproduces a run to 1e-9 (the issue's bound); counts are exact for simulate
(rate x duration + 1) and within 5 % for the real-time node.
"""

import json
import math
import os
import signal
import subprocess
import sys
import time

from conftest import stamp, wait_until
import numpy as np
import pytest

from bicycle_sim import cli, recording, Simulator
from bicycle_sim.recording import analysis
from bicycle_sim.recording import replay
from bicycle_sim.recording import runs
from bicycle_sim.ros import headless

TORQUES = """time,roll_torque,rear_wheel_torque,steer_torque
0.5,,,1.5
0.6,,,0
1.0,,5,
2.0,,-2,nan
"""


@pytest.fixture(scope='module')
def simulated(tmp_path_factory):
    d = tmp_path_factory.mktemp('simulated')
    (d / 'torques.csv').write_text(TORQUES)
    out = d / 'run.mcap'
    # a schedule with the live commands' timeout: each value counts as zero 0.5 s after it
    result = headless.simulate_to_mcap(out, 3.0, {'initial_speed': 4.0, 'command_timeout': 0.5},
                                       torques=d / 'torques.csv', progress=False)
    return out, result


def test_simulate_writes_every_topic_readable_by_independent_readers(simulated):
    path, result = simulated
    assert not result['fell'] and result['steps'] == 3000
    from rosbags.highlevel import AnyReader
    with AnyReader([path]) as reader:
        counts = {c.topic: c.msgcount for c in reader.connections}
        types = {c.topic: c.msgtype for c in reader.connections}
        states = [reader.deserialize(raw, c.msgtype)
                  for c, _, raw in reader.messages(
                      connections=[c for c in reader.connections if c.topic == '/state'])]
    assert types == {'/joint_states': 'sensor_msgs/msg/JointState',
                     '/state': 'sensor_msgs/msg/JointState',
                     '/pose': 'geometry_msgs/msg/PoseStamped',
                     '/odom': 'nav_msgs/msg/Odometry',
                     '/markers': 'visualization_msgs/msg/MarkerArray',
                     '/tf': 'tf2_msgs/msg/TFMessage',
                     '/tf_static': 'tf2_msgs/msg/TFMessage',
                     '/robot_description': 'std_msgs/msg/String',
                     '/fallen': 'std_msgs/msg/Bool',
                     '/events': 'std_msgs/msg/String',
                     '/roll_torque': 'std_msgs/msg/Float64',
                     '/rear_wheel_torque': 'std_msgs/msg/Float64',
                     '/steer_torque': 'std_msgs/msg/Float64'}
    for topic in ('/joint_states', '/state', '/pose', '/odom', '/markers', '/tf'):
        assert counts[topic] == 301   # 100 Hz x 3 s, plus the initial state
    assert counts['/tf_static'] == counts['/robot_description'] == 1
    assert counts['/steer_torque'] == 3 and counts['/rear_wheel_torque'] == 2
    stamps = [s.header.stamp.sec + 1e-9 * s.header.stamp.nanosec for s in states]
    assert np.all(np.diff(stamps) > 0) and stamps[-1] == pytest.approx(3.0, abs=1e-12)

    # The same values with mcap + mcap-ros2-support; log times are the stamps.
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory
    with open(path, 'rb') as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        decoded = list(reader.iter_decoded_messages('/state'))
    assert [m.log_time * 1e-9 for _, _, m, _ in decoded] == pytest.approx(stamps, abs=1e-12)
    assert [list(d.position) for _, _, _, d in decoded] == [list(s.position) for s in states]


def test_recorded_states_are_the_simulators(simulated):
    """Decoded values equal what the Simulator gives for the same commands."""
    run = runs.load_run(simulated[0])
    sim = Simulator()
    sim.reset(speed=4.0, roll_rate=0.5)
    np.testing.assert_array_equal(run.q[0], sim.q)
    steer = {500: 1.5, 600: 0.0}
    rear = {1000: 5.0, 1500: 0.0, 2000: -2.0, 2500: 0.0}   # command_timeout 0.5 s
    t6 = t7 = 0.0
    for k in range(3000):
        t7 = -steer.get(k, -t7)        # ROS steer command -> Moore T7 = -cmd
        t6 = -rear.get(k, -t6)
        sim.step(1, rear_wheel_torque=t6, steer_torque=t7)
        if (k + 1) % 10 == 0:
            i = (k + 1) // 10
            np.testing.assert_allclose(run.q[i], sim.q, rtol=0, atol=1e-12)
            np.testing.assert_allclose(run.u[i], sim.u, rtol=0, atol=1e-12)
    # commands as received (the NaN too), at the clock they arrived
    assert run.commands['steer_torque'].time.tolist() == pytest.approx([0.5, 0.6, 2.0], abs=1e-12)
    assert math.isnan(run.commands['steer_torque'].values[-1])
    assert run.info['source'] == 'simulate' and run.bicycle == sim.parameters
    frame = run.dataframe()
    assert list(frame.columns[:3]) == ['x', 'y', 'yaw'] and len(frame) == 301


def test_replay_reproduces_a_simulated_run(simulated):
    result = replay.replay(runs.load_run(simulated[0]))
    assert result['samples_compared'] == 301 and result['commands_applied'] == 5
    assert result['max_state_deviation'] < 1e-9


def test_analyze_agrees_with_the_simulator(tmp_path, capsys):
    path = tmp_path / 'free.mcap'
    headless.simulate_to_mcap(path, 5.0, {'initial_speed': 4.6}, progress=False)
    assert cli.main(['analyze', str(path), '--json', '--plots', str(tmp_path / 'plots'),
                     '--csv', str(tmp_path / 'run.csv')]) == 0
    summary = json.loads(capsys.readouterr().out)
    sim = Simulator()
    sim.reset(speed=4.6, roll_rate=0.5)
    e0 = sim.energy()
    xy, rolls = [sim.q[:2]], [abs(sim.q[3])]
    for _ in range(500):
        sim.step(10)
        xy.append(sim.q[:2])
        rolls.append(abs(sim.q[3]))
    assert summary['duration_s'] == pytest.approx(5.0, abs=1e-12)
    assert summary['distance_m'] == pytest.approx(
        np.sum(np.hypot(*np.diff(np.array(xy), axis=0).T)), rel=1e-12)
    assert summary['max_abs_roll_rad'] == pytest.approx(max(rolls), rel=1e-12)
    assert summary['fell'] is False and summary['fall_time_s'] is None
    assert summary['torque_free'] is True
    assert summary['energy_relative_change'] == pytest.approx((sim.energy() - e0) / e0,
                                                              abs=1e-15)
    assert summary['max_holonomic_residual_m'] < 1e-12
    for name in ('states', 'torques', 'track'):
        png = tmp_path / 'plots' / f'{name}.png'
        assert png.read_bytes()[:8] == b'\x89PNG\r\n\x1a\n' and png.stat().st_size > 10_000
        import matplotlib.image
        pixels = matplotlib.image.imread(png)
        assert pixels.std() > 0.01   # not a blank image
    assert (tmp_path / 'run.csv').read_text().startswith('time,x,y,yaw')


def test_analyze_reports_a_fall(tmp_path):
    path = tmp_path / 'fall.mcap'
    result = headless.simulate_to_mcap(path, 10.0, {'initial_speed': 1.0}, progress=False)
    assert result['fell']
    summary = analysis.summarize(runs.load_run(path))
    assert summary['fell'] and summary['fall_time_s'] == pytest.approx(result['fall_time_s'],
                                                                       abs=0.011)


@pytest.mark.parametrize('verb', ['analyze', 'replay'])
def test_commands_reject_files_they_cannot_use(verb, tmp_path, capsys):
    missing = tmp_path / 'missing.mcap'
    text = tmp_path / 'text.mcap'
    text.write_text('not mcap')
    other = tmp_path / 'other.mcap'   # a valid MCAP file of another tool: no state topic
    rec = recording.McapRecorder(other)
    rec.add_topic('/chatter', 'std_msgs/msg/String')
    rec.close()
    for path, message in ((missing, 'no such file'), (text, 'not an MCAP file'),
                          (other, 'not a bicycle_sim run')):
        assert cli.main([verb, str(path)]) == 2
        err = capsys.readouterr().err.strip()
        assert len(err.splitlines()) == 1 and message in err, err


def test_torques_file_is_validated(tmp_path):
    bad = tmp_path / 'bad.csv'
    bad.write_text('time,steer\n0,1\n')
    with pytest.raises(ValueError, match='header must be time'):
        headless.read_torques(bad)
    bad.write_text('time,steer_torque\nsoon,1\n')
    with pytest.raises(ValueError, match=r'bad.csv:2: time must be a finite number'):
        headless.read_torques(bad)
    with pytest.raises(ValueError, match='unknown settings no_such'):
        headless.simulate_to_mcap(tmp_path / 'x.mcap', 1.0, {'no_such': 1}, progress=False)


# ------------------------------------------------------------------------------------------
# the node (separate process) records


def test_node_recording_round_trip_and_replay(tmp_path, node_process, probe):
    pytest.importorskip('rclpy')
    path = tmp_path / 'node.mcap'
    node = node_process(('record', str(path)), ('command_timeout', 0.2))
    bike = probe()
    try:
        bike.wait_ready()
        # Past start-up, when discovery has settled.
        bike.fresh_state(after_clock=0.5, timeout=30.0)
        bike.publish('steer_torque', 2.0)
        bike.wait_for(lambda: bike.latest('joint_states').effort[1] == 2.0, 10.0,
                      'the steer command to act')
        t0 = time.monotonic()
        bike.publish('rear_wheel_torque', 10.0)
        bike.publish('roll_torque', float('nan'))
        bike.wait_for(lambda: 'non-finite roll_torque' in node.log(), 10.0,
                      'the non-finite roll_torque in the log')
        bike.wait_for(lambda: any(m.effort[0] == 10.0 for _, m in
                                  bike.since('joint_states', t0)), 10.0,
                      'the rear wheel command to act')
        bike.wait_for(lambda: len(bike.messages['diagnostics']) >= 2, 10.0,
                      'two diagnostics messages')
    finally:
        bike.close()
        code, _ = node.stop(signal.SIGINT)
    assert code == 0, node.log()
    contents = recording.read_mcap(path)
    assert contents.complete
    run = runs.load_run(path)
    duration = run.time[-1] - run.time[0]
    for topic in ('/state', '/joint_states', '/pose', '/odom', '/markers'):
        assert run.message_counts[topic] == pytest.approx(100 * duration, rel=0.05)
    assert run.message_counts['/diagnostics'] >= 2
    assert run.commands['steer_torque'].values.tolist() == [2.0]
    assert math.isnan(run.commands['roll_torque'].values[0])
    assert np.any(run.efforts[:, 1] != 0)   # the steer command acted
    from rosbags.highlevel import AnyReader
    with AnyReader([path]) as reader:
        assert {c.topic for c in reader.connections} >= {'/state', '/steer_torque', '/fallen'}
        assert sum(1 for _ in reader.messages()) == sum(run.message_counts.values())
    result = replay.replay(run)
    assert result['commands_applied'] == 3
    assert result['max_state_deviation'] < 1e-9


@pytest.mark.timing
def test_killed_node_leaves_all_but_the_last_second(tmp_path, node_process, probe):
    pytest.importorskip('rclpy')
    path = tmp_path / 'killed.mcap'
    node = node_process(('record', str(path)))
    bike = probe()
    try:
        wait_until(lambda: path.exists() and path.stat().st_size > 0, 60.0, 'the recording')
        started = time.monotonic()
        # 4 s of simulation time after the file appeared (the clock starts at 0).
        clock0 = stamp(bike.fresh_state(timeout=60.0))
        bike.wait_for(lambda: stamp(bike.latest('state')) >= clock0 + 4.0, 30.0,
                      '4 s of simulation')
        elapsed = time.monotonic() - started
    finally:
        bike.close()
        node.stop(signal.SIGKILL)
    assert not recording.read_mcap(path).complete
    out = subprocess.run([sys.executable, '-m', 'bicycle_sim.cli', 'analyze', str(path),
                          '--json'], capture_output=True, text=True, env=dict(os.environ))
    assert out.returncode == 0, out.stderr
    summary = json.loads(out.stdout)
    assert summary['complete'] is False and 'truncated' in summary['note']
    # everything older than about a second survived
    assert summary['duration_s'] >= elapsed - 1.5


def _loop_statistics(log):
    """The ``loop statistics: key=value, ...`` the node logged at exit, as a dict of str."""
    import re
    line = re.search(r'loop statistics: ([^;\n]*)', log)
    assert line, log
    return dict(item.split('=', 1) for item in line.group(1).split(', '))


def test_a_node_run_with_a_duration_ends_at_a_fall(tmp_path, node_process):
    """``duration: 6`` at 3 m/s (it falls alone at 1.646 s), as fast as possible: the node
    exits by itself with status 0 at the fall, as simulate ends, the recording complete; the
    analysis says it fell, when, and the statistics count the steps taken, not the ticks."""
    pytest.importorskip('rclpy')
    path = tmp_path / 'fall.mcap'
    node = node_process(('record', str(path)), ('duration', 6.0), ('initial_speed', 3.0),
                        ('real_time_factor', 0.0))
    try:
        code = node.proc.wait(60.0)
    except subprocess.TimeoutExpired:
        pytest.fail(f'the node did not end by itself within 60 s:\n{node.log()}')
    log = node.log()
    assert code == 0, log
    assert 'on_fall=stop: the run ends' in log and 'fell at clock 1.646 s (duration 6 s' in log
    reference = headless.simulate_to_mcap(tmp_path / 'sim.mcap', 6.0, {'initial_speed': 3.0},
                                          progress=False)
    assert reference['fell'] and reference['fall_time_s'] == pytest.approx(1.646, abs=1e-9)
    fall_ns = round(reference['fall_time_s'] * 1e9)
    assert recording.read_mcap(path).complete
    run = runs.load_run(path)
    assert run.fallen_ns == [fall_ns] and run.time_ns[-1] == fall_ns   # the state at the fall
    summary = analysis.summarize(run)
    assert summary['fell'] and summary['complete']
    # Times from the first recorded state (the node's is at the first publication).
    assert summary['fall_time_s'] == pytest.approx(1.646 - run.time[0], abs=1e-9)
    assert f"fell at {summary['fall_time_s']:.3f} s" in analysis.format_summary(summary)
    assert replay.replay(run)['max_state_deviation'] < 1e-9
    stats = _loop_statistics(log)
    assert stats['state'] == 'fallen' and float(stats['sim_time']) == pytest.approx(1.646)
    assert int(stats['steps']) == 1646 <= int(stats['ticks'])


def test_the_demo_of_a_bicycle_that_falls_ends_by_itself(tmp_path):
    """``make run SPEED=2.0``: it falls alone at 0.92 s (real time), so the demo ends in a few
    seconds with the analysis of its recording."""
    pytest.importorskip('rclpy')
    from conftest import ros_environment
    cmd = [sys.executable, '-m', 'bicycle_sim.cli', 'demo', '--speed', '2.0', '--duration',
           '6', '--record-dir', str(tmp_path)]
    try:
        out = subprocess.run(cmd, capture_output=True, text=True, timeout=60.0,
                             env=ros_environment())
    except subprocess.TimeoutExpired:
        pytest.fail('the demo did not end by itself within 60 s')
    assert out.returncode == 0, out.stdout + out.stderr
    assert 'fell at 0.9' in out.stdout and 'recorded ' in out.stdout, out.stdout
    assert 'the bicycle fell at clock 0.920 s' in out.stderr, out.stderr
    assert len(list(tmp_path.glob('*.mcap'))) == 1
