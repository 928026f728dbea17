"""Honest analysis (issue 9, item 13): resets, pauses and live setting changes are recorded as
events on the ``events`` topic, and analysis and replay honour them; ``--json`` is strict JSON;
``play --loop`` does not spin over a recording that spans no time.

Tolerances: replay reproduces a run across resets to 1e-9 (the issue's bound); distances are
compared to 1e-12 relative (the same samples summed in another order); the CPU bound of
``play --loop`` is 30 % of a core (a busy loop takes about 100 %).
"""

import json
import math
import os
import signal
import subprocess
import sys
import time

from conftest import ros_environment, RosContext, stamp, wait_until
import numpy as np
import pytest

from bicycle_sim import cli, recording
from bicycle_sim.interface import settings as st
from bicycle_sim.recording import analysis, replay, runs
from bicycle_sim.ros import headless


def _strict_json(text):
    """Parse JSON as the standard says: NaN and Infinity are not JSON."""
    def reject(constant):
        raise ValueError(f'not JSON: {constant}')
    return json.loads(text, parse_constant=reject)


def _jumps(run):
    """{sample index: (length [m] of the segment from the state before a recorded reset to
    the first one after it, length from the state reset to to that first state)}: what a
    distance across the reset counts, and what the new episode travelled instead."""
    out = {}
    for e in run.events:
        if e.kind == 'reset' and 0 < e.samples < len(run.q):
            first = run.q[e.samples, :2]
            out[e.samples] = (float(np.hypot(*(first - run.q[e.samples - 1, :2]))),
                              float(np.hypot(*(first - np.array(e.info['state']['q'][:2])))))
    return out


def _episode_distance(run):
    """The distance of the run's states without the jumps back at the resets."""
    jumps = _jumps(run).values()
    return _all_segments(run) - sum(j for j, _ in jumps) + sum(d for _, d in jumps)


def _all_segments(run):
    return float(np.sum(np.hypot(*np.diff(run.q[:, :2], axis=0).T)))


# ------------------------------------------------------------------------------------------
# the loop reports its events


def test_loop_reports_resets_pauses_and_setting_changes():
    from bicycle_sim import Simulator
    from bicycle_sim.loop.simulation import SimulationLoop
    settings = dict(st.defaults(), rate_hz=1000)
    loop = SimulationLoop(Simulator(dt=0.001), settings)
    got = []
    loop.on_event = lambda kind, info: got.append((kind, info))
    loop.advance(100)
    loop.pause(True)
    loop.pause(True)                       # no change: no event
    loop.configure({'max_steer_torque': 1.5})
    loop.reset()
    loop.pause(False)
    assert [kind for kind, _ in got] == ['pause', 'settings', 'reset', 'resume']
    assert all(info['clock_ns'] == 100_000_000 for _, info in got)
    assert got[1][1]['settings'] == {'max_steer_torque': 1.5}
    reset = got[2][1]
    assert reset['cause'] == 'request'
    assert reset['state']['q'] == loop.sim.q.tolist() and reset['state']['u'] == \
        loop.sim.u.tolist()
    json.dumps(got, allow_nan=False)       # what the recorders write


# ------------------------------------------------------------------------------------------
# headless runs: resets after falls


@pytest.fixture(scope='module')
def resetting(tmp_path_factory):
    """A headless run of 6 s at 1 m/s with on_fall=reset: it falls and restarts every 0.74 s.

    In a subprocess with a deadline: before the fix the run never ended (its steps restart at
    each reset, and it stopped at a step count).
    """
    path = tmp_path_factory.mktemp('resetting') / 'run.mcap'
    code = ('import sys; from bicycle_sim.ros import headless; '
            'headless.simulate_to_mcap(sys.argv[1], 6.0, '
            "{'initial_speed': 1.0, 'on_fall': 'reset'}, progress=False)")
    try:
        subprocess.run([sys.executable, '-c', code, str(path)], check=True, timeout=120,
                       env=dict(os.environ))
    except subprocess.TimeoutExpired:
        pytest.fail('simulate with on_fall=reset did not end within 120 s')
    return path


def test_headless_resets_are_recorded_and_analysis_counts_distance_per_episode(resetting):
    run = runs.load_run(resetting)
    resets = [e for e in run.events if e.kind == 'reset']
    assert len(resets) >= 5 and all(e.info['cause'] == 'fall' for e in resets)
    assert run.time[-1] == pytest.approx(6.0, abs=1e-12)   # the run lasts 6 s of clock
    for e in resets:   # each episode starts at the initial state
        assert e.info['state']['q'] == run.initial_q.tolist()
    summary = analysis.summarize(run)
    assert summary['resets'] == len(resets) and summary['pauses'] == 0
    jumps = [j for j, _ in _jumps(run).values()]
    assert len(jumps) == len(resets) and min(jumps) > 0.5   # each fall is ~0.7 m from the start
    assert summary['distance_m'] == pytest.approx(_episode_distance(run), rel=1e-12)
    assert summary['distance_m'] < _all_segments(run) - 0.5 * len(resets)
    assert summary['torque_free'] is True
    assert abs(summary['energy_relative_change']) < 1e-6   # per episode
    assert f'{len(resets)} resets' in analysis.format_summary(summary)


def test_headless_run_with_resets_replays_exactly(resetting):
    run = runs.load_run(resetting)
    result = replay.replay(run)
    assert result['resets'] == sum(1 for e in run.events if e.kind == 'reset')
    assert result['samples_compared'] == len(run.time)
    assert result['max_state_deviation'] < 1e-9
    assert result['duration_s'] == pytest.approx(6.0, abs=1e-12)


def test_recordings_without_events_are_read_and_replay_says_what_it_cannot_do(
        tmp_path, monkeypatch, capsys):
    """A file from before the events topic: no events, and replay says resets are not
    replayed."""
    path = tmp_path / 'old.mcap'
    recorded = headless.topics.recorded
    monkeypatch.setattr(headless.topics, 'recorded', lambda *a, **k: tuple(
        spec for spec in recorded(*a, **k) if spec.name != 'events'))
    headless.simulate_to_mcap(path, 1.0, {}, progress=False)
    run = runs.load_run(path)
    assert run.events == () and '/events' not in run.topics
    assert analysis.summarize(run)['events_recorded'] is False
    assert cli.main(['replay', str(path)]) == 0
    out = capsys.readouterr().out
    assert 'resets, pauses and setting changes are not replayed' in out
    assert cli.main(['replay', str(path), '--json']) == 0
    result = _strict_json(capsys.readouterr().out)
    assert result['events_recorded'] is False and result['max_state_deviation'] < 1e-9


# ------------------------------------------------------------------------------------------
# torques that did not act


def test_dropped_commands_are_not_torques(tmp_path):
    (tmp_path / 'nan.csv').write_text('time,steer_torque,roll_torque\n0.2,nan,\n0.5,nan,nan\n')
    path = tmp_path / 'nan.mcap'
    headless.simulate_to_mcap(path, 1.0, {}, torques=tmp_path / 'nan.csv', progress=False)
    run = runs.load_run(path)
    assert len(run.commands['steer_torque'].values) == 2   # recorded as received
    summary = analysis.summarize(run)
    assert summary['torque_free'] is True
    assert abs(summary['energy_relative_change']) < 1e-6
    assert 'no torque acted' in analysis.format_summary(summary)

    # A roll torque acts although joint_states' efforts (rear wheel, steer) do not show it.
    (tmp_path / 'roll.csv').write_text('time,roll_torque\n0.2,1.0\n')
    path = tmp_path / 'roll.mcap'
    headless.simulate_to_mcap(path, 1.0, {}, torques=tmp_path / 'roll.csv', progress=False)
    summary = analysis.summarize(runs.load_run(path))
    assert summary['torque_free'] is False and summary['energy_relative_change'] is None

    # A limit of 0 clamps every command to 0: nothing acts.
    path = tmp_path / 'clamped.mcap'
    headless.simulate_to_mcap(path, 1.0, {'max_roll_torque': 0.0},
                              torques=tmp_path / 'roll.csv', progress=False)
    assert analysis.summarize(runs.load_run(path))['torque_free'] is True


# ------------------------------------------------------------------------------------------
# strict JSON


def test_json_text_maps_non_finite_values_to_null():
    from bicycle_sim.cli.common import json_text
    value = {'a': math.nan, 'b': [1.0, math.inf, -math.inf], 'c': np.array([np.nan, 2.0]),
             'd': np.float64('inf'), 'e': (np.int64(3), True, None, 'x')}
    assert _strict_json(json_text(value)) == {'a': None, 'b': [1.0, None, None],
                                              'c': [None, 2.0], 'd': None,
                                              'e': [3, True, None, 'x']}


def test_json_output_of_analyze_replay_and_eig_is_strict(tmp_path, monkeypatch, capsys):
    path = tmp_path / 'run.mcap'
    headless.simulate_to_mcap(path, 0.5, {}, progress=False)
    real = analysis.summarize
    monkeypatch.setattr(analysis, 'summarize',
                        lambda run, signs='rep103': dict(real(run, signs),
                                                         energy_relative_change=math.nan,
                                                         distance_m=math.inf))
    assert cli.main(['analyze', str(path), '--json']) == 0
    summary = _strict_json(capsys.readouterr().out)
    assert summary['energy_relative_change'] is None and summary['distance_m'] is None

    monkeypatch.setattr(replay, 'replay', lambda run: {
        'max_state_deviation': math.nan, 'samples_compared': 0, 'commands_applied': 0,
        'duration_s': math.inf, 'resets': 0, 'pauses': 0, 'settings_changes': 0,
        'events_recorded': True})
    assert cli.main(['replay', str(path), '--json']) == 0
    result = _strict_json(capsys.readouterr().out)
    assert result['max_state_deviation'] is None and result['duration_s'] is None

    from bicycle_sim.dynamics import stability
    monkeypatch.setattr(stability, 'analyze', lambda bicycle, speeds: {
        'weave_speed': math.nan, 'capsize_speed': None, 'speeds': np.array([0.0, 1.0]),
        'eigenvalues': np.array([[math.inf, 1.0], [2.0, -math.inf]])})
    assert cli.main(['eig', '--speeds', '0:1:1', '--json']) == 0
    result = _strict_json(capsys.readouterr().out)
    assert result['weave_speed'] is None and result['eigenvalues'] == [[None, 1.0],
                                                                       [2.0, None]]


# ------------------------------------------------------------------------------------------
# play --loop over a recording that spans no time


def _cpu_seconds(pid):
    with open(f'/proc/{pid}/stat') as f:
        fields = f.read().rsplit(')', 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf('SC_CLK_TCK')


@pytest.mark.slow
@pytest.mark.timing
def test_play_loop_over_a_recording_without_duration_does_not_spin(tmp_path):
    pytest.importorskip('rclpy')
    if not os.path.exists(f'/proc/{os.getpid()}/stat'):
        pytest.skip('needs /proc')
    from rclpy.qos import QoSProfile
    from sensor_msgs.msg import JointState
    path = tmp_path / 'instant.mcap'
    headless.simulate_to_mcap(path, 0.0, {}, progress=False)   # every message at clock 0
    contents = recording.read_mcap(path)
    assert len({m.log_time for m in contents.messages}) == 1
    ros = RosContext('spin_probe')
    got = []
    ros.node.create_subscription(JointState, '/state', got.append, QoSProfile(depth=10))
    proc = subprocess.Popen([sys.executable, '-m', 'bicycle_sim.cli', 'play', str(path),
                             '--loop', '--delay', '0'], env=ros_environment(),
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    try:
        wait_until(lambda: got or proc.poll() is not None, 60.0, 'the played states')
        assert proc.poll() is None, proc.stderr.read()
        cpu0, wall0 = _cpu_seconds(proc.pid), time.monotonic()
        time.sleep(3.0)
        share = (_cpu_seconds(proc.pid) - cpu0) / (time.monotonic() - wall0)
        assert got, 'no state played'
    finally:
        ros.close()
        proc.send_signal(signal.SIGINT)
        try:
            proc.wait(10)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
    print(f'play --loop: {100 * share:.1f} % of a core', file=sys.stderr)
    assert share < 0.30, f'play --loop used {100 * share:.0f} % of a core'


# ------------------------------------------------------------------------------------------
# the node: two resets, a pause and live setting changes, replayed


def _node_run(path, node_process, probe):
    """Record a node run: steer, reset, a live max_steer_torque, pause, a roll command, a live
    command_timeout and a reset while paused, a steer command, resume.  Returns the pause
    clock [s]."""
    node = node_process(('record', str(path)), ('command_timeout', 0.3))
    bike = probe()

    def wait_steer(value):
        bike.wait_for(lambda: bike.latest('joint_states').effort[1] == value, 10.0,
                      f'the applied steer torque {value}')

    def run_for(seconds):
        clock = stamp(bike.fresh_state())
        bike.wait_for(lambda: stamp(bike.latest('state')) >= clock + seconds, 30.0,
                      f'{seconds} s of simulation')
    try:
        bike.wait_ready()
        bike.publish('steer_torque', 1.0)
        wait_steer(1.0)
        bike.publish('rear_wheel_torque', 4.0)
        run_for(0.4)
        bike.reset()                                   # reset 1, running
        bike.set_ok(max_steer_torque=0.5)              # live change 1
        bike.publish('steer_torque', 2.0)              # clamped to 0.5
        wait_steer(0.5)
        run_for(0.3)
        paused_at = bike.pause(True)
        bike.publish_taken('roll_torque', 3.0)         # at the frozen clock...
        bike.set_ok(command_timeout=0.1)               # live change 2
        bike.reset()                                   # reset 2, paused: clears the roll
        bike.publish_taken('steer_torque', -1.0)       # after the reset, at the same clock
        bike.pause(False)
        run_for(0.5)
    finally:
        bike.close()
        code, _ = node.stop(signal.SIGINT)
    assert code == 0, node.log()
    return paused_at


@pytest.mark.slow
def test_node_run_with_resets_pause_and_live_settings_replays_exactly(
        tmp_path, node_process, probe, capsys):
    pytest.importorskip('rclpy')
    path = tmp_path / 'node.mcap'
    paused_at = _node_run(path, node_process, probe)
    run = runs.load_run(path)

    # the events, in order, at their clocks
    assert [e.kind for e in run.events] == ['reset', 'settings', 'pause', 'settings', 'reset',
                                            'resume']
    settings = [e.info['settings'] for e in run.events if e.kind == 'settings']
    assert settings == [{'max_steer_torque': 0.5}, {'command_timeout': 0.1}]
    frozen = [e.clock_ns for e in run.events[2:]]
    assert len(set(frozen)) == 1 and frozen[0] * 1e-9 == pytest.approx(paused_at, abs=1e-6)
    assert all(e.info['cause'] == 'request' for e in run.events if e.kind == 'reset')
    assert run.message_counts['/events'] == 6

    # replay goes through them and reproduces the whole run
    result = replay.replay(run)
    assert result['resets'] == 2 and result['pauses'] == 1
    assert result['settings_changes'] == 2
    assert result['samples_compared'] == len(run.time)
    assert result['commands_applied'] == sum(len(s.values) for s in run.commands.values())
    assert result['max_state_deviation'] < 1e-9, result
    # without the events (as before) it does not
    blind = replay.replay(run._replace(events=(), topics={
        t: v for t, v in run.topics.items() if not t.endswith('/events')}))
    assert blind['max_state_deviation'] > 1e-3
    assert cli.main(['replay', str(path), '--json']) == 0
    assert _strict_json(capsys.readouterr().out)['max_state_deviation'] < 1e-9
    print(f"replay deviation across 2 resets: {result['max_state_deviation']:.3e} "
          f"(without the events: {blind['max_state_deviation']:.3f})", file=sys.stderr)

    # analysis counts them and the distance is per episode
    summary = analysis.summarize(run)
    assert summary['resets'] == 2 and summary['pauses'] == 1
    assert summary['settings_changes'] == 2 and summary['torque_free'] is False
    jumps = [j for j, _ in _jumps(run).values()]
    assert len(jumps) == 2 and min(jumps) > 0.5   # at 4.6 m/s it was well away from the start
    assert summary['distance_m'] == pytest.approx(_episode_distance(run), rel=1e-12)


@pytest.mark.slow
def test_node_started_paused_waits_for_the_pause_service(tmp_path, node_process, probe):
    pytest.importorskip('rclpy')
    path = tmp_path / 'paused.mcap'
    node = node_process(('record', str(path)), ('start_paused', 'true'))
    bike = probe()
    try:
        bike.wait_ready()
        # The state at the clock 0 of the initial conditions, once (latched: the probe came
        # later), and no other while paused (no stamp twice).
        time.sleep(1.0)
        assert [stamp(m) for _, m in bike.messages['state']] == [0.0]
        assert bike.pause(False) == 0.0
        bike.wait_for(lambda: stamp(bike.latest('state')) >= 0.2, 10.0, 'the clock to run')
    finally:
        bike.close()
        code, _ = node.stop()
    assert code == 0, node.log()
    run = runs.load_run(path)
    # (the initial state is the run's metadata, not an event)
    assert [(e.kind, e.clock_ns) for e in run.events] == [('pause', 0), ('resume', 0)]
    assert replay.replay(run)['max_state_deviation'] < 1e-9
