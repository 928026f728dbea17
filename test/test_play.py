"""``bicycle_sim play``: a recording republished over DDS with its timing."""

import os
import subprocess
import sys
import threading
import time

import pytest

from bicycle_sim.ros import headless
from bicycle_sim.interface import conventions as rc
from bicycle_sim.recording import runs

rclpy = pytest.importorskip('rclpy')
from rclpy.context import Context  # noqa: E402
from rclpy.executors import SingleThreadedExecutor  # noqa: E402
from rclpy.qos import QoSProfile  # noqa: E402
from rclpy.signals import SignalHandlerOptions  # noqa: E402
from rosgraph_msgs.msg import Clock  # noqa: E402
from sensor_msgs.msg import JointState  # noqa: E402

DOMAIN_ID = 1 + (os.getpid() + 101) % 200


def _play(*args):
    env = dict(os.environ, ROS_DOMAIN_ID=str(DOMAIN_ID),
               ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST')
    return subprocess.Popen([sys.executable, '-m', 'bicycle_sim.cli', 'play', *args],
                            env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def test_play_republishes_the_recording_with_its_timing(tmp_path):
    path = tmp_path / 'run.mcap'
    headless.simulate_to_mcap(path, 2.0, {}, progress=False)
    recorded = runs.load_run(path)

    context = Context()
    rclpy.init(context=context, domain_id=DOMAIN_ID,
               signal_handler_options=SignalHandlerOptions.NO)
    node = rclpy.create_node('play_probe', context=context)
    got, clocks = [], []
    node.create_subscription(JointState, '/state',
                             lambda m: got.append((time.monotonic(), m)), QoSProfile(depth=500))
    node.create_subscription(Clock, '/clock', lambda m: clocks.append(m), QoSProfile(depth=500))
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(node)
    thread = threading.Thread(target=executor.spin, daemon=True)
    thread.start()
    try:
        # Wait for discovery of the publishers before they start sending: play waits 1 s.
        proc = _play(str(path), '--clock', '--topics', '/state')
        out, err = proc.communicate(timeout=60)
        assert proc.returncode == 0, err
        time.sleep(0.2)
    finally:
        executor.shutdown(timeout_sec=1.0)
        thread.join(timeout=2.0)
        node.destroy_node()
        rclpy.try_shutdown(context=context)
    assert f'published {len(recorded.time)} messages' in out
    # Late joiners may miss the first messages while discovery completes; the rest arrive
    # in order, equal to the recording, spaced like the recording.
    assert len(got) >= 0.8 * len(recorded.time)
    by_stamp = {round(t * 1000): i for i, t in enumerate(recorded.time)}
    signs = None
    for _, m in got:
        i = by_stamp[round((m.header.stamp.sec + 1e-9 * m.header.stamp.nanosec) * 1000)]
        if signs is None:
            signs = [rc.STATE_SIGNS[n] for n in m.name]
        assert [p * s for p, s in zip(m.position, signs)] == list(recorded.q[i])
    wall = got[-1][0] - got[0][0]
    recorded_span = (got[-1][1].header.stamp.sec + 1e-9 * got[-1][1].header.stamp.nanosec
                     - got[0][1].header.stamp.sec - 1e-9 * got[0][1].header.stamp.nanosec)
    assert wall == pytest.approx(recorded_span, rel=0.1)
    ticks = [c.clock.sec + 1e-9 * c.clock.nanosec for c in clocks]
    assert ticks and ticks == sorted(ticks) and ticks[-1] == pytest.approx(2.0, abs=0.011)


def test_play_rejects_bad_input(tmp_path):
    proc = _play(str(tmp_path / 'missing.mcap'))
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 2 and 'no such file' in err
    path = tmp_path / 'run.mcap'
    headless.simulate_to_mcap(path, 0.1, {}, progress=False)
    proc = _play(str(path), '--topics', '/nope')
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 2 and 'no topic /nope in the recording' in err
