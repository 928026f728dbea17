"""Benchmark of the real-time ROS 2 node (``bicycle_sim_node``) as a separate process.

Two runs of the installed executable, each observed over DDS by a small probe node:

1. real time (``real_time_factor`` 1, default 1 kHz steps / 100 Hz publications) for
   ``--duration`` seconds (default 60):
   - sim-time drift against the wall clock, measured outside the node: for every ``/clock``
     message the offset ``arrival wall time - stamp``; the change of its minimum (the message
     with the least transport delay) between the first and last 5 s windows is the drift
     (transport jitter cancels out; target < 1 ms over the run);
   - the node's own loop statistics, from its last ``diagnostics`` message and the summary it
     logs at shutdown: lateness p50 / p99 / max of the wake-ups for publications (the loop
     wakes for the steps anybody sees and for commands), missed deadlines (caught up: no drift),
     resynchronisations / dropped steps (the only source of drift);
   - the node's CPU share of one core, from ``/proc/<pid>/stat`` (utime + stime) over the
     measurement window (goal <= 8 %, with p99 lateness <= 0.5 ms); the probe subscribes to
     ``/clock`` only, so the node builds no state messages (nobody would receive them);
   then again for ``--state-duration`` s with the probe subscribed to ``state`` as a
   controller is: the node builds every state message at each publication.
2. as fast as possible (``real_time_factor`` 0, with ``/clock``) for ``--afap-duration``
   seconds: the real-time factor reached (simulation seconds per wall second, publishing
   included), from ``/clock`` and the node's diagnostics.
3. real time again with ``record`` on, for ``--record-duration`` seconds: the recording's
   cost, as the change in CPU share and lateness against run 1.
4. throughput as fast as possible with recording, ``--throughput-duration`` simulated seconds
   (default 20; 0 skips) at 1 kHz steps / 100 Hz publications, best of ``--repeats``:
   - the node (``real_time_factor`` 0, ``record``), simulated seconds per wall second from
     the loop statistics it logs at the end (sim_time / wall_time);
   - ``bicycle_sim simulate`` in process (``simulate_to_mcap``), and the same run with the
     state messages built as message objects and serialised by rclpy (the path before the
     CDR templates) as its baseline;
   - the upper bound: ``Simulator.step`` alone, 10 steps a call; and the message building of
     one publication, templates against objects + rclpy.

Usage: ``python benchmarks/bench_node.py [--duration 60] [--afap-duration 10]
[--record-duration 30] [--throughput-duration 20] [--repeats 3] [--only-throughput]
[--json out]``.
"""

import argparse
import json
import os
from pathlib import Path
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time

from diagnostic_msgs.msg import DiagnosticArray
import rclpy
from rclpy.context import Context
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.qos import QoSProfile
from rclpy.signals import SignalHandlerOptions
from rosgraph_msgs.msg import Clock

DOMAIN_ID = 1 + (os.getpid() + 57) % 200
WINDOW = 5.0   # s, the windows that estimate the initial and final clock offsets


def node_executable():
    path = (shutil.which('bicycle_sim_node', path=str(Path(sys.prefix) / 'bin'))
            or shutil.which('bicycle_sim_node'))
    if path is None:
        sys.exit('bicycle_sim_node is not installed (pip install -e .)')
    return path


def cpu_seconds(pid):
    """utime + stime [s] of a process, from /proc/<pid>/stat (None if unavailable)."""
    try:
        text = Path(f'/proc/{pid}/stat').read_text()
    except OSError:
        return None
    fields = text[text.rindex(')') + 2:].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf('SC_CLK_TCK')


class Probe:
    """Records /clock arrivals and the latest diagnostics of the node."""

    def __init__(self):
        self.context = Context()
        rclpy.init(context=self.context, domain_id=DOMAIN_ID,
                   signal_handler_options=SignalHandlerOptions.NO)
        self.node = rclpy.create_node('bench_probe', context=self.context)
        self.clock = []       # (arrival monotonic [s], stamp [s])
        self.diagnostics = None
        self.node.create_subscription(Clock, '/clock', self._on_clock, QoSProfile(depth=100))
        self.node.create_subscription(DiagnosticArray, 'diagnostics', self._on_diagnostics, 10)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self.thread = threading.Thread(target=self._spin, daemon=True)
        self.thread.start()

    def _spin(self):
        try:
            self.executor.spin()
        except (ExternalShutdownException, KeyboardInterrupt):
            pass

    def subscribe_state(self):
        """Subscribe to ``state`` as a controller does (the node then builds the state
        messages at every publication)."""
        from sensor_msgs.msg import JointState
        self.states = 0
        self.node.create_subscription(JointState, 'state', self._on_state, 10)

    def _on_state(self, msg):
        self.states += 1

    def _on_clock(self, msg):
        self.clock.append((time.monotonic(), msg.clock.sec + 1e-9 * msg.clock.nanosec))

    def _on_diagnostics(self, msg):
        self.diagnostics = {kv.key: kv.value for kv in msg.status[0].values}

    def close(self):
        self.executor.shutdown(timeout_sec=1.0)
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)
        self.thread.join(timeout=2.0)


def run_node(probe, duration, params, log_path):
    """Run the node for ``duration`` s of measurement; return a dict of results."""
    env = dict(os.environ, ROS_DOMAIN_ID=str(DOMAIN_ID),
               ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST', PYTHONUNBUFFERED='1')
    cmd = [node_executable(), '--ros-args']
    for name, value in params.items():
        cmd += ['-p', f'{name}:={value}']
    probe.clock.clear()
    probe.diagnostics = None
    with open(log_path, 'wb') as log:
        proc = subprocess.Popen(cmd, env=env, stdout=log, stderr=subprocess.STDOUT)
        try:
            deadline = time.monotonic() + 120
            while not probe.clock and time.monotonic() < deadline:
                if proc.poll() is not None:
                    sys.exit(f'the node exited:\n{Path(log_path).read_text()}')
                time.sleep(0.05)
            time.sleep(1.0)   # settle: discovery, first diagnostics
            start_wall, start_cpu = time.monotonic(), cpu_seconds(proc.pid)
            start_index = len(probe.clock)
            time.sleep(duration)
            end_wall, end_cpu = time.monotonic(), cpu_seconds(proc.pid)
            diagnostics = probe.diagnostics
            samples = probe.clock[start_index:]
        finally:
            proc.send_signal(signal.SIGINT)
            try:
                proc.wait(10)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()
    wall = end_wall - start_wall
    result = {'wall_s': wall, 'messages': len(samples), 'diagnostics': diagnostics}
    if start_cpu is not None and end_cpu is not None:
        result['cpu_percent_of_one_core'] = 100.0 * (end_cpu - start_cpu) / wall
    if len(samples) >= 2:
        (ta, sa), (tb, sb) = samples[0], samples[-1]
        result['real_time_factor'] = (sb - sa) / (tb - ta)
        first = [t - s for t, s in samples if t - samples[0][0] <= WINDOW]
        last = [t - s for t, s in samples if samples[-1][0] - t <= WINDOW]
        result['drift_ms'] = 1e3 * (min(last) - min(first))
        result['sim_span_s'] = sb - sa
        result['wall_span_s'] = tb - ta
    text = Path(log_path).read_text(errors='replace')
    summary = re.search(r'loop statistics: (.*)', text)
    if summary:
        result['shutdown_summary'] = dict(item.split('=', 1)
                                          for item in summary.group(1).split(', '))
    return result


def node_afap(duration, log_path, record):
    """Run the node as fast as possible for ``duration`` simulated seconds (it stops itself);
    return its simulated seconds per wall second (its final loop statistics)."""
    env = dict(os.environ, ROS_DOMAIN_ID=str(DOMAIN_ID),
               ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST', PYTHONUNBUFFERED='1')
    cmd = [node_executable(), '--ros-args', '-p', 'real_time_factor:=0.0',
           '-p', f'duration:={duration}']
    if record is not None:
        cmd += ['-p', f'record:={record}']
    with open(log_path, 'wb') as log:
        subprocess.run(cmd, env=env, stdout=log, stderr=subprocess.STDOUT, timeout=300,
                       check=False)
    text = Path(log_path).read_text(errors='replace')
    summary = re.search(r'loop statistics: (.*?)(;|$)', text, re.M)
    if summary is None:
        sys.exit(f'the node did not log its loop statistics:\n{text}')
    values = dict(item.split('=', 1) for item in summary.group(1).split(', '))
    return float(values['sim_time']) / float(values['wall_time'])


def _object_path_update(self, snap):
    """BicycleMessages.update as before the templates: objects, serialised by rclpy."""
    from rclpy.serialization import serialize_message
    return {topic: serialize_message(msg)
            for topic, msg in self.update_messages(snap).items()}


def headless_rate(duration, path, object_path=False):
    """Simulated seconds per wall second of simulate_to_mcap (in this process)."""
    from bicycle_sim.ros import headless, messages
    fast = messages.BicycleMessages.update
    if object_path:
        messages.BicycleMessages.update = _object_path_update
    try:
        if path.exists():
            path.unlink()
        start = time.perf_counter()
        headless.simulate_to_mcap(path, duration, progress=False)
        return duration / (time.perf_counter() - start)
    finally:
        messages.BicycleMessages.update = fast


def step_rate(duration):
    """Simulated seconds per wall second of Simulator.step(10) alone (the upper bound)."""
    from bicycle_sim.dynamics.simulator import Simulator
    sim = Simulator()
    sim.reset(speed=4.6, roll_rate=0.5)
    calls = int(round(duration * 100))
    start = time.perf_counter()
    for _ in range(calls):
        sim.step(10)
    return duration / (time.perf_counter() - start)


def publication_cost(count=2000):
    """Wall time [us] of building one publication's state messages: (templates, objects)."""
    from bicycle_sim.dynamics.simulator import Simulator
    from bicycle_sim.ros.messages import BicycleMessages, Snapshot
    sim = Simulator()
    messages = BicycleMessages(sim)
    sim.reset(speed=4.6, roll=0.05, roll_rate=0.5)
    sim.step(300)
    out = []
    for update in (messages.update, lambda snap: _object_path_update(messages, snap)):
        start = time.perf_counter()
        for i in range(count):
            update(Snapshot(sim, i))
        out.append((time.perf_counter() - start) / count * 1e6)
    return tuple(out)


def throughput(duration, repeats, tmp):
    """Measurement 4 (see the module docstring): a dict of rates, best of ``repeats``."""
    tmp = Path(tmp)
    node = [node_afap(duration, tmp / 'afap_record.log', tmp / f'afap{i}.mcap')
            for i in range(repeats)]
    node_bare = [node_afap(duration, tmp / 'afap_bare.log', None) for _ in range(repeats)]
    fast = [headless_rate(duration, tmp / 'headless.mcap') for _ in range(repeats)]
    objects = [headless_rate(duration, tmp / 'headless.mcap', True) for _ in range(repeats)]
    steps = [step_rate(duration) for _ in range(repeats)]
    costs = [publication_cost() for _ in range(repeats)]
    return {'node_record': max(node), 'node_no_record': max(node_bare),
            'headless': max(fast), 'headless_object_path': max(objects),
            'step_only': max(steps), 'publication_us_templates': min(c[0] for c in costs),
            'publication_us_objects': min(c[1] for c in costs), 'duration_s': duration,
            'repeats': repeats}


def print_throughput(t):
    print(f'as fast as possible, {t["duration_s"]:g} s simulated, best of {t["repeats"]} '
          '(simulated s per wall s)')
    rows = (('node, recording at 100 Hz', t['node_record'], '(target >= 100)'),
            ('node, not recording', t['node_no_record'], ''),
            ('simulate_to_mcap (headless)', t['headless'], ''),
            ('  baseline: message objects + rclpy', t['headless_object_path'], ''),
            ('  upper bound: Simulator.step(10) alone', t['step_only'], ''))
    for label, value, note in rows:
        print(f'  {label:<44}{value:>10.1f}   {note}')
    print(f'  {"state messages of one publication [us]":<44}'
          f'{t["publication_us_templates"]:>10.1f}   (objects + rclpy: '
          f'{t["publication_us_objects"]:.1f})')


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--duration', type=float, default=60.0,
                        help='real-time measurement [s] (default 60)')
    parser.add_argument('--state-duration', type=float, default=30.0,
                        help='real time with a subscriber on state [s] (default 30; 0 skips)')
    parser.add_argument('--afap-duration', type=float, default=10.0,
                        help='as-fast-as-possible measurement [s] (default 10; 0 skips)')
    parser.add_argument('--rate', type=int, default=1000, help='rate_hz (default 1000)')
    parser.add_argument('--publish-rate', type=float, default=100.0,
                        help='publish_rate_hz (default 100)')
    parser.add_argument('--record-duration', type=float, default=30.0,
                        help='real time with recording [s] (default 30; 0 skips)')
    parser.add_argument('--throughput-duration', type=float, default=20.0,
                        help='as fast as possible with recording [s simulated] (default 20; '
                        '0 skips)')
    parser.add_argument('--repeats', type=int, default=3,
                        help='repeats of the throughput measurements (default 3, best kept)')
    parser.add_argument('--only-throughput', action='store_true',
                        help='measure the throughput only (no real-time runs)')
    parser.add_argument('--json', type=Path, help='also write the results to this file')
    args = parser.parse_args(argv)
    if args.duration <= 2 * WINDOW and not args.only_throughput:
        parser.error(f'--duration must exceed {2 * WINDOW:g} s')
    if args.only_throughput:
        with tempfile.TemporaryDirectory() as tmp:
            results = {'throughput': throughput(args.throughput_duration or 20.0,
                                                args.repeats, tmp)}
        print()
        print_throughput(results['throughput'])
        if args.json:
            args.json.write_text(json.dumps(results, indent=2))
        return 0

    probe = Probe()
    results = {}
    try:
        with tempfile.TemporaryDirectory() as tmp:
            base = {'rate_hz': args.rate, 'publish_rate_hz': args.publish_rate,
                    'publish_clock': 'true'}
            print(f'real time: {args.duration:g} s at {args.rate} Hz / {args.publish_rate:g} Hz'
                  ' ...', flush=True)
            results['real_time'] = run_node(probe, args.duration,
                                            {**base, 'real_time_factor': 1.0},
                                            Path(tmp) / 'rt.log')
            if args.state_duration > 0:
                print(f'real time, a subscriber on state: {args.state_duration:g} s ...',
                      flush=True)
                probe.subscribe_state()
                results['state_subscriber'] = run_node(
                    probe, args.state_duration, {**base, 'real_time_factor': 1.0},
                    Path(tmp) / 'state.log')
            if args.afap_duration > 0:
                print(f'as fast as possible: {args.afap_duration:g} s ...', flush=True)
                results['as_fast_as_possible'] = run_node(
                    probe, args.afap_duration, {**base, 'real_time_factor': 0.0},
                    Path(tmp) / 'afap.log')
            if args.record_duration > 0:
                print(f'real time, recording: {args.record_duration:g} s ...', flush=True)
                results['recording'] = run_node(
                    probe, args.record_duration,
                    {**base, 'real_time_factor': 1.0, 'record': str(Path(tmp) / 'run.mcap')},
                    Path(tmp) / 'rec.log')
                results['recording']['file_bytes'] = (Path(tmp) / 'run.mcap').stat().st_size
            if args.throughput_duration > 0:
                print(f'throughput: {args.throughput_duration:g} s simulated ...', flush=True)
                results['throughput'] = throughput(args.throughput_duration, args.repeats, tmp)
    finally:
        probe.close()

    rt = results['real_time']
    d = rt.get('diagnostics') or {}
    s = rt.get('shutdown_summary') or {}
    print()
    print(f'{"real time":<40}{"":>14}')
    print(f'{"  wall / sim span [s]":<40}{rt["wall_span_s"]:>14.3f} / {rt["sim_span_s"]:.3f}')
    print(f'{"  drift of sim time vs wall [ms]":<40}{rt["drift_ms"]:>14.3f}   (target < 1)')
    print(f'{"  real-time factor":<40}{rt["real_time_factor"]:>14.6f}')
    for key in ('lateness_p50_us', 'lateness_p99_us', 'lateness_max_us', 'missed_deadlines',
                'resynchronisations', 'dropped_steps', 'steps'):
        value = s.get(key, d.get(key, '?'))
        print(f'  {key:<38}{value:>14}')
    print(f'{"  node CPU [% of one core]":<40}'
          f'{rt.get("cpu_percent_of_one_core", float("nan")):>14.1f}   (goal <= 8; '
          'p99 lateness goal <= 500 us)')
    if 'state_subscriber' in results:
        sub = results['state_subscriber']
        s3 = sub.get('shutdown_summary') or {}
        print(f'{"real time, a subscriber on state":<40}')
        print(f'{"  node CPU [% of one core]":<40}'
              f'{sub.get("cpu_percent_of_one_core", float("nan")):>14.1f}   (goal <= 8)')
        print(f'  {"lateness_p99_us":<38}{s3.get("lateness_p99_us", "?"):>14}')
    if 'as_fast_as_possible' in results:
        af = results['as_fast_as_possible']
        print(f'{"as fast as possible":<40}')
        rtf = af.get('real_time_factor', float('nan'))
        print(f'{"  real-time factor (/clock)":<40}{rtf:>14.2f}')
        print(f'{"  node CPU [% of one core]":<40}'
              f'{af.get("cpu_percent_of_one_core", float("nan")):>14.1f}')
    if 'recording' in results:
        rec = results['recording']
        s2 = rec.get('shutdown_summary') or {}
        print(f'{"real time with recording":<40}')
        print(f'{"  node CPU [% of one core]":<40}'
              f'{rec.get("cpu_percent_of_one_core", float("nan")):>14.1f}   (without: '
              f'{rt.get("cpu_percent_of_one_core", float("nan")):.1f})')
        for key in ('lateness_p50_us', 'lateness_p99_us', 'missed_deadlines', 'dropped_steps'):
            print(f'  {key:<38}{s2.get(key, "?"):>14}   (without: {s.get(key, "?")})')
        print(f'{"  drift of sim time vs wall [ms]":<40}{rec["drift_ms"]:>14.3f}')
        print(f'{"  file size [MB/min]":<40}'
              f'{rec["file_bytes"] / 1e6 / rec["wall_s"] * 60:>14.2f}')
    if 'throughput' in results:
        print_throughput(results['throughput'])
    if args.json:
        args.json.write_text(json.dumps(results, indent=2))
    return 0


if __name__ == '__main__':
    sys.exit(main())
