"""``bicycle_sim play``: a recording republished over DDS with its timing."""

import subprocess
import sys
import time

from conftest import ros_environment, RosContext, wait_until
import pytest

from bicycle_sim.interface import conventions as rc
from bicycle_sim.recording import runs
from bicycle_sim.ros import headless


def _play(*args):
    return subprocess.Popen([sys.executable, '-m', 'bicycle_sim.cli', 'play', *args],
                            env=ros_environment(), stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)


def _stamp(m):
    return m.header.stamp.sec + 1e-9 * m.header.stamp.nanosec


@pytest.fixture(scope='module')
def played(tmp_path_factory):
    """A 2 s recording played with --clock: (play's output, recording, states, clocks)."""
    pytest.importorskip('rclpy')
    from rclpy.qos import QoSProfile
    from rosgraph_msgs.msg import Clock
    from sensor_msgs.msg import JointState

    path = tmp_path_factory.mktemp('play') / 'run.mcap'
    headless.simulate_to_mcap(path, 2.0, {}, progress=False)
    recorded = runs.load_run(path)
    ros = RosContext('play_probe')
    got, clocks = [], []
    ros.node.create_subscription(JointState, '/state', lambda m: got.append((time.monotonic(), m)),
                                 QoSProfile(depth=500))
    ros.node.create_subscription(Clock, '/clock', lambda m: clocks.append(m),
                                 QoSProfile(depth=500))
    try:
        # Wait for discovery of the publishers before they start sending: play waits 1 s.
        proc = _play(str(path), '--clock', '--topics', '/state')
        out, err = proc.communicate(timeout=60)
        assert proc.returncode == 0, err
        # The last messages may still be on their way when play exits (fail-safe deadline:
        # the assertions below say what is missing).
        last = recorded.time[-1]
        try:
            wait_until(lambda: got and abs(_stamp(got[-1][1]) - last) < 5e-4 and clocks
                       and clocks[-1].clock.sec + 1e-9 * clocks[-1].clock.nanosec >= 2.0 - 0.011,
                       5.0, 'the last messages')
        except AssertionError:
            pass
    finally:
        ros.close()
    return out, recorded, got, clocks


def test_play_republishes_the_recording(played):
    out, recorded, got, clocks = played
    assert f'published {len(recorded.time)} messages' in out
    # Late joiners may miss the first messages while discovery completes; the rest arrive
    # in order, equal to the recording.
    assert len(got) >= 0.8 * len(recorded.time)
    by_stamp = {round(t * 1000): i for i, t in enumerate(recorded.time)}
    signs = None
    for _, m in got:
        i = by_stamp[round(_stamp(m) * 1000)]
        if signs is None:
            signs = [rc.STATE_SIGNS[n] for n in m.name]
        assert [p * s for p, s in zip(m.position, signs)] == list(recorded.q[i])
    ticks = [c.clock.sec + 1e-9 * c.clock.nanosec for c in clocks]
    assert ticks and ticks == sorted(ticks) and ticks[-1] == pytest.approx(2.0, abs=0.011)


@pytest.mark.timing
def test_play_republishes_with_the_recordings_timing(played):
    """The messages are spaced like the recording (wall clock)."""
    _, _, got, _ = played
    wall = got[-1][0] - got[0][0]
    recorded_span = _stamp(got[-1][1]) - _stamp(got[0][1])
    assert wall == pytest.approx(recorded_span, rel=0.1)


def test_play_rejects_bad_input(tmp_path):
    proc = _play(str(tmp_path / 'missing.mcap'))
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 2 and 'no such file' in err
    path = tmp_path / 'run.mcap'
    headless.simulate_to_mcap(path, 0.1, {}, progress=False)
    proc = _play(str(path), '--topics', '/nope')
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 2 and 'no topic /nope in the recording' in err
