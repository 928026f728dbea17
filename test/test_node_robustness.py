"""Robustness of the node processes: shutdown at any moment, memory under commands, a soak.

* Signals: SIGINT or SIGTERM at a random moment after start-up ends ``bicycle_sim_node``
  (recording, real_time_factor 0 and 1) with exit status 0 and a complete recording, and
  ``bicycle_sim play --loop`` with exit status 0 and no traceback.  (rclpy's own signal
  handler used to shut the context down under the stepping / publishing thread.)
* Memory: the node's resident memory stays flat while it takes commands at 500 Hz (rclpy's
  ``spin_until_future_complete`` added a done callback to the future at every callback it
  ran: about 0.11 MB/s at that rate).
* Soak: ``benchmarks/soak.py --minutes 2`` (node, controller, disturbances, resets).
"""

import json
from pathlib import Path
import random
import signal
import subprocess
import sys
import threading
import time

from conftest import NodeProcess, ros_domain_id, ros_environment, RosContext, wait_until
import pytest

rclpy = pytest.importorskip('rclpy')

from bicycle_sim.recording import read_mcap  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
TRIES = 20
STARTED = 'real_time_factor'   # in the node's start-up log line, logged as the thread starts


def rss_mb(pid):
    """Resident memory [MB] of a process (VmRSS of /proc/<pid>/status)."""
    for line in Path(f'/proc/{pid}/status').read_text().splitlines():
        if line.startswith('VmRSS:'):
            return int(line.split()[1]) / 1024.0
    raise AssertionError(f'no VmRSS for {pid}')


def cli_executable():
    return str(Path(sys.prefix) / 'bin' / 'bicycle_sim')


# ------------------------------------------------------------------------------------------
# the cause of the leak, in-process (quick)

def test_run_does_not_pile_callbacks_on_the_finished_future(monkeypatch):
    """run() spins without adding a done callback to ``finished`` per callback executed."""
    from rclpy.node import Node
    from rclpy.task import Future

    from bicycle_sim.ros.runner import run

    class CountingFuture(Future):
        added = 0

        def add_done_callback(self, callback):
            CountingFuture.added += 1
            super().add_done_callback(callback)

    class Ticking(Node):
        def __init__(self):
            super().__init__(f'robustness_{id(self)}')
            self.finished = CountingFuture()
            self.failure = None
            self.ticks = 0
            self.create_timer(0.001, self._tick)

        def _tick(self):
            self.ticks += 1
            if self.ticks == 300 and not self.finished.done():
                self.finished.set_result(True)

    monkeypatch.setenv('ROS_DOMAIN_ID', str(ros_domain_id()))
    monkeypatch.setenv('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    assert run(Ticking, 'robustness') == 0
    assert CountingFuture.added < 10, f'{CountingFuture.added} done callbacks for 300 ticks'


# ------------------------------------------------------------------------------------------
# signals


def _wait_started(node):
    wait_until(lambda: STARTED in node.log() or node.proc.poll() is not None, 60.0,
               'the node to start')
    assert node.proc.poll() is None, node.log()


@pytest.mark.slow
def test_signals_at_any_moment_exit_0_with_a_complete_recording(tmp_path):
    rng = random.Random(20240917)
    failures, outcomes = [], []
    for i in range(TRIES):
        sig = (signal.SIGINT, signal.SIGTERM)[i % 2]
        rtf = (0.0, 1.0)[(i // 2) % 2]
        delay = rng.uniform(0.0, 1.5)
        path = tmp_path / f'run{i}.mcap'
        node = NodeProcess(tmp_path / f'node{i}.log', ('record', path),
                           ('real_time_factor', rtf), ('publish_clock', 'true'))
        try:
            _wait_started(node)
            time.sleep(delay)
        finally:
            code, _ = node.stop(sig, timeout=20.0)
        what = f'try {i}: {sig.name} after {delay:.2f} s, rtf {rtf:g}: exit {code}'
        outcomes.append(code)
        log = node.log()
        bad = [word for word in ('stepping thread failed', 'RCLError', 'Traceback')
               if word in log]
        if code != 0 or bad:
            failures.append(f'{what}\n{log}')
            continue
        contents = read_mcap(path, decode=False)
        if not contents.complete or not contents.messages:
            failures.append(f'{what}, recording {contents.note}, '
                            f'{len(contents.messages)} messages')
    print(f'exit codes of {TRIES} tries: {outcomes}')
    assert not failures, f'exit codes {outcomes}\n' + '\n'.join(failures)


@pytest.fixture(scope='module')
def short_recording(tmp_path_factory):
    """A recording of 2 s of the node (it stops by itself: ``duration``)."""
    path = tmp_path_factory.mktemp('play') / 'short.mcap'
    node = NodeProcess(path.with_suffix('.log'), ('record', path), ('duration', 2.0))
    try:
        code = node.proc.wait(90.0)
    finally:
        node.stop()
    assert code == 0, node.log()
    assert read_mcap(path, decode=False).complete
    return path


class ClockWatcher(RosContext):
    """Counts /clock messages (play --clock publishes them while it plays)."""

    def __init__(self):
        super().__init__('clock_watcher')
        from rosgraph_msgs.msg import Clock
        self.count = 0
        self.node.create_subscription(Clock, '/clock', self._on_clock, 10)

    def _on_clock(self, msg):
        self.count += 1


@pytest.mark.slow
def test_play_loop_stops_cleanly_on_signals(short_recording, tmp_path):
    rng = random.Random(7)
    failures, outcomes = [], []
    watcher = ClockWatcher()
    try:
        for i in range(8):
            sig = (signal.SIGINT, signal.SIGTERM)[i % 2]
            log_path = tmp_path / f'play{i}.log'
            with open(log_path, 'wb') as log:
                proc = subprocess.Popen(
                    [cli_executable(), 'play', str(short_recording), '--loop', '--clock',
                     '--rate', '20', '--delay', '0.2'],
                    stdout=log, stderr=subprocess.STDOUT, env=ros_environment())
                seen = watcher.count
                wait_until(lambda: watcher.count > seen or proc.poll() is not None, 60.0,
                           'play to publish')
                assert proc.poll() is None, log_path.read_text()
                time.sleep(rng.uniform(0.0, 1.0))   # into the playback, looping at 20x
                proc.send_signal(sig)
                try:
                    code = proc.wait(20.0)
                except subprocess.TimeoutExpired:
                    proc.kill()
                    code = proc.wait()
            outcomes.append(code)
            text = log_path.read_text(errors='replace')
            if code != 0 or 'Traceback' in text or 'RCLError' in text:
                failures.append(f'try {i} ({sig.name}): exit {code}\n{text}')
    finally:
        watcher.close()
    print(f'play exit codes: {outcomes}')
    assert not failures, f'exit codes {outcomes}\n' + '\n'.join(failures)


# ------------------------------------------------------------------------------------------
# memory under commands

class CommandSender(RosContext):
    """Publishes random torques (in range, clamped and non-finite) at ``rate`` Hz."""

    def __init__(self, rate):
        super().__init__('commands')
        from std_msgs.msg import Float64
        self.float64 = Float64
        self.pubs = [self.node.create_publisher(Float64, name, 10)
                     for name in ('roll_torque', 'steer_torque', 'rear_wheel_torque')]
        self.rate, self.sent = rate, 0
        self.stop = threading.Event()
        self.sender = threading.Thread(target=self._send, daemon=True)

    def _send(self):
        rng = random.Random(3)
        period, next_t = 1.0 / self.rate, time.monotonic()
        while not self.stop.is_set():
            kind = rng.random()
            value = (float('nan') if kind < 0.01 else rng.uniform(-1e3, 1e3) if kind < 0.05
                     else rng.uniform(-5.0, 5.0))
            self.pubs[self.sent % 3].publish(self.float64(data=value))
            self.sent += 1
            next_t += period
            self.stop.wait(max(0.0, next_t - time.monotonic()))

    def close(self):
        self.stop.set()
        self.sender.join(timeout=2.0)
        super().close()


@pytest.mark.slow
def test_memory_stays_flat_under_commands_at_500_hz(tmp_path):
    duration, settle = 90.0, 30.0
    node = NodeProcess(tmp_path / 'node.log', ('on_fall', 'reset'))
    sender = CommandSender(500.0)
    samples = []
    try:
        _wait_started(node)
        wait_until(lambda: all(p.get_subscription_count() > 0 for p in sender.pubs), 30.0,
                   'the command subscriptions')
        sender.sender.start()
        t0 = time.monotonic()
        while time.monotonic() - t0 < duration:
            assert node.proc.poll() is None, node.log()
            samples.append((time.monotonic() - t0, rss_mb(node.proc.pid)))
            time.sleep(1.0)
        rate = sender.sent / (time.monotonic() - t0)
    finally:
        sender.close()
        code, _ = node.stop()
    assert code == 0, node.log()
    assert rate > 400.0, f'only {rate:.0f} commands/s sent'
    late = [(t, m) for t, m in samples if t >= settle]
    growth = late[-1][1] - late[0][1]
    # Least-squares slope [MB/s] over the late samples: the leak was 0.11 MB/s here.
    tm = sum(t for t, _ in late) / len(late)
    mm = sum(m for _, m in late) / len(late)
    slope = (sum((t - tm) * (m - mm) for t, m in late)
             / sum((t - tm) ** 2 for t, _ in late))
    report = (f'RSS {samples[0][1]:.1f} -> {late[0][1]:.1f} (at {settle:g} s) -> '
              f'{late[-1][1]:.1f} MB, slope {slope * 1e3:.1f} kB/s at {rate:.0f} commands/s')
    print(report)
    assert growth < 5.0, report
    assert slope < 0.02, report


# ------------------------------------------------------------------------------------------
# soak

@pytest.mark.slow
def test_soak_two_minutes(tmp_path):
    out = tmp_path / 'soak.json'
    proc = subprocess.run(
        [sys.executable, str(REPO / 'benchmarks' / 'soak.py'), '--minutes', '2',
         '--json', str(out), '--keep', str(tmp_path / 'soak')],
        env=ros_environment(), capture_output=True, text=True, timeout=400)
    assert out.exists(), proc.stdout + proc.stderr
    r = json.loads(out.read_text())
    report = proc.stdout + proc.stderr
    assert r['nonfinite'] == 0, report
    assert r['max_holonomic_residual'] < 1e-12, report
    assert r['max_nonholonomic_residual'] < 1e-12, report
    assert r['rss_growth_mb'] < 5.0, report
    # Reported (a figure of the machine's load as much as of the node): an overloaded test
    # machine resynchronises now and then (500 steps each at 1 kHz).
    assert isinstance(r['dropped_steps'], int), report
    assert r['complete'], report
    assert r['node_exit_code'] == 0 and r['controller_exit_code'] == 0, report
    assert r['live_states'] > 0.9 * 120 * 100, report
    assert proc.returncode == 0, report
