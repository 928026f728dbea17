"""Soak test of the real-time node: a long run under disturbances and resets, with recording.

Three processes: the node (``bicycle_sim_node``, 1 kHz steps, ``on_fall: reset``, recording
to an MCAP file), the balance controller (``balance_controller``) in the node's namespace,
and this script, which publishes random bounded ``roll_torque`` disturbances (a new value
every 0.05..0.5 s, uniform in +/- ``--max-disturbance``), calls the ``reset`` service at
random (every 5..20 s), watches ``state`` and ``/diagnostics``, and samples the node's
resident memory (VmRSS of ``/proc/<pid>/status``) every second.

At the end (SIGINT to both processes) it reports, and checks:

* non-finite values: in the live ``state`` messages and in the recording's states, efforts
  and commands (must be 0);
* the maximum constraint residuals (holonomic [m], nonholonomic [m/s]) of every recorded
  state, ``Simulator.constraint_residuals(q, u)`` on the recorded bicycle (must stay below
  1e-12);
* the node's resident memory growth after the first minute (must be under 5 MB);
* dropped steps (the node's ``dropped_steps`` and ``resynchronisations``: its shutdown
  summary, else the last ``/diagnostics``; reported, checked only with ``--max-dropped``,
  since they measure the machine's load as much as the node);
* whether the recording reads back complete (``load_run(...).complete``), and the exit codes.

Usage: ``python benchmarks/soak.py [--minutes 60] [--json out] [--keep DIR] [--seed N]
[--max-dropped N]``; exit status 0 when every check passes.  ``ROS_DOMAIN_ID`` is used if
set, else one is derived from the pid.
"""

import argparse
import json
import math
import os
from pathlib import Path
import random
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time

from diagnostic_msgs.msg import DiagnosticArray
import numpy as np
import rclpy
from rclpy.context import Context
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.qos import QoSProfile
from rclpy.signals import SignalHandlerOptions
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64
from std_srvs.srv import Trigger

from bicycle_sim import Simulator
from bicycle_sim.recording.runs import load_run

RESIDUAL_LIMIT = 1e-12
RSS_LIMIT_MB = 5.0
WARM_UP = 60.0   # s: memory growth is measured after this much of the run


def domain_id():
    if os.environ.get('ROS_DOMAIN_ID'):
        return int(os.environ['ROS_DOMAIN_ID'])
    return 1 + (os.getpid() + 91) % 101


def executable(name):
    path = shutil.which(name, path=str(Path(sys.prefix) / 'bin')) or shutil.which(name)
    if path is None:
        sys.exit(f'{name} is not installed (pip install -e .)')
    return path


def rss_mb(pid):
    """Resident memory [MB] of a process (VmRSS), or None once it is gone."""
    try:
        for line in Path(f'/proc/{pid}/status').read_text().splitlines():
            if line.startswith('VmRSS:'):
                return int(line.split()[1]) / 1024.0
    except OSError:
        pass
    return None


class Observer:
    """This script's ROS side: disturbances, resets, state and diagnostics."""

    def __init__(self, namespace, domain):
        self.context = Context()
        rclpy.init(context=self.context, domain_id=domain,
                   signal_handler_options=SignalHandlerOptions.NO)
        self.node = rclpy.create_node(f'soak_{os.getpid()}', context=self.context)
        self.lock = threading.Lock()
        self.states = 0
        self.nonfinite_live = 0
        self.diagnostics = None
        self.hardware_id = f'{namespace}/bicycle_sim'
        self.node.create_subscription(JointState, f'{namespace}/state', self._on_state,
                                      QoSProfile(depth=100))
        self.node.create_subscription(DiagnosticArray, '/diagnostics', self._on_diagnostics, 10)
        self.roll = self.node.create_publisher(Float64, f'{namespace}/roll_torque', 10)
        self.reset_client = self.node.create_client(Trigger, f'{namespace}/reset')
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self.thread = threading.Thread(target=self._spin, daemon=True)
        self.thread.start()

    def _spin(self):
        try:
            self.executor.spin()
        except (ExternalShutdownException, KeyboardInterrupt):
            pass

    def _on_state(self, msg):
        values = list(msg.position) + list(msg.velocity) + list(msg.effort)
        bad = sum(not math.isfinite(v) for v in values)
        with self.lock:
            self.states += 1
            self.nonfinite_live += bad

    def _on_diagnostics(self, msg):
        for status in msg.status:
            if status.hardware_id == self.hardware_id:
                with self.lock:
                    self.diagnostics = {kv.key: kv.value for kv in status.values}

    def reset(self, timeout=5.0):
        """Call the reset service; True if it succeeded within timeout."""
        if not self.reset_client.service_is_ready():
            return False
        future = self.reset_client.call_async(Trigger.Request())
        done = threading.Event()
        future.add_done_callback(lambda _: done.set())
        return done.wait(timeout) and future.result() is not None and future.result().success

    def close(self):
        self.executor.shutdown(timeout_sec=1.0)
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)
        self.thread.join(timeout=2.0)


def start(cmd, log_path, env):
    log = open(log_path, 'wb')
    return subprocess.Popen(cmd, env=env, stdout=log, stderr=subprocess.STDOUT), log


def stop(proc, log, timeout=20.0):
    """SIGINT, wait (SIGKILL after timeout); the exit code."""
    if proc.poll() is None:
        proc.send_signal(signal.SIGINT)
    try:
        code = proc.wait(timeout)
    except subprocess.TimeoutExpired:
        proc.kill()
        code = proc.wait()
    log.close()
    return code


def drive(observer, node_pid, seconds, max_disturbance, rng):
    """Disturb and reset for ``seconds`` after the first state; return (rss samples, counts)."""
    deadline = time.monotonic() + 120.0
    while observer.states == 0 or not observer.reset_client.service_is_ready():
        if time.monotonic() > deadline or rss_mb(node_pid) is None:
            raise RuntimeError('the node did not come up')
        time.sleep(0.05)
    t0 = time.monotonic()
    samples, counts = [], {'disturbances': 0, 'resets': 0, 'failed_resets': 0}
    next_rss = next_disturbance = t0
    next_reset = t0 + rng.uniform(5.0, 20.0)
    while True:
        now = time.monotonic()
        if now - t0 >= seconds:
            break
        if now >= next_rss:
            rss = rss_mb(node_pid)
            if rss is None:
                raise RuntimeError(f'the node exited after {now - t0:.1f} s')
            samples.append((now - t0, rss))
            next_rss += 1.0
        if now >= next_disturbance:
            observer.roll.publish(Float64(data=rng.uniform(-max_disturbance, max_disturbance)))
            counts['disturbances'] += 1
            next_disturbance = now + rng.uniform(0.05, 0.5)
        if now >= next_reset:
            counts['resets' if observer.reset() else 'failed_resets'] += 1
            next_reset = time.monotonic() + rng.uniform(5.0, 20.0)
        time.sleep(max(0.0, min(next_rss, next_disturbance, next_reset) - time.monotonic()))
    return samples, counts


def memory_growth(samples, warm_up=WARM_UP):
    """(RSS at the end of the warm-up [MB], growth after it: max later RSS minus that)."""
    after = [rss for t, rss in samples if t >= warm_up]
    if not after:   # a run shorter than the warm-up: the second half
        after = [rss for t, rss in samples[len(samples) // 2:]]
    return after[0], max(after) - after[0]


def analyse_recording(path):
    """Non-finite values, maximum residuals and completeness of a recorded run."""
    run = load_run(path)
    sim = Simulator(run.bicycle or None, dt=1.0 / float(run.settings.get('rate_hz', 1000)))
    holonomic = nonholonomic = 0.0
    nonfinite = int(np.count_nonzero(~np.isfinite(run.q)) + np.count_nonzero(~np.isfinite(run.u))
                    + np.count_nonzero(~np.isfinite(run.efforts)))
    for series in run.commands.values():
        nonfinite += int(np.count_nonzero(~np.isfinite(series.values)))
    for q, u in zip(run.q, run.u):
        if np.all(np.isfinite(q)) and np.all(np.isfinite(u)):
            h, nh = sim.constraint_residuals(q, u)
            holonomic, nonholonomic = max(holonomic, h), max(nonholonomic, nh)
    return {'complete': bool(run.complete), 'note': run.note, 'samples': int(len(run.q)),
            'nonfinite': nonfinite, 'max_holonomic_residual': holonomic,
            'max_nonholonomic_residual': nonholonomic,
            'message_counts': dict(run.message_counts)}


def loop_statistic(key, log_text, diagnostics):
    """A counter of the node's loop statistics (dropped_steps, resynchronisations): its
    shutdown summary, else the last diagnostics, else None."""
    found = re.findall(rf'loop statistics: .*?\b{key}=(\d+)', log_text)
    if found:
        return int(found[-1])
    if diagnostics and key in diagnostics:
        return int(diagnostics[key])
    return None


def soak(args, workdir):
    """Run the soak in workdir; return the results dict."""
    domain, namespace = domain_id(), f'/soak_{os.getpid()}'
    os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    env = dict(os.environ, ROS_DOMAIN_ID=str(domain), PYTHONUNBUFFERED='1',
               RCUTILS_LOGGING_BUFFERED_STREAM='0')
    record = workdir / 'soak.mcap'
    ros = ['--ros-args', '-r', f'__ns:={namespace}']
    node_cmd = [executable('bicycle_sim_node'), *ros, '-p', f'rate_hz:={args.rate}',
                '-p', 'on_fall:=reset', '-p', f'record:={record}']
    rng = random.Random(args.seed)
    observer = Observer(namespace, domain)
    node, node_log = start(node_cmd, workdir / 'node.log', env)
    controller, controller_log = start([executable('balance_controller'), *ros],
                                       workdir / 'controller.log', env)
    try:
        samples, counts = drive(observer, node.pid, 60.0 * args.minutes,
                                args.max_disturbance, rng)
    finally:
        controller_code = stop(controller, controller_log)
        node_code = stop(node, node_log)
        with observer.lock:
            diagnostics, live_bad, states = (observer.diagnostics, observer.nonfinite_live,
                                             observer.states)
        observer.close()
    rss_start, growth = memory_growth(samples)
    log_text = (workdir / 'node.log').read_text(errors='replace')
    results = {'minutes': args.minutes, 'seed': args.seed, 'rate_hz': args.rate,
               'node_exit_code': node_code, 'controller_exit_code': controller_code,
               'live_states': states, 'nonfinite_live': live_bad,
               'rss_first_mb': samples[0][1], 'rss_after_warm_up_mb': rss_start,
               'rss_end_mb': samples[-1][1], 'rss_growth_mb': growth,
               'rss_mb_every_10_s': [round(rss, 2) for _, rss in samples[::10]],
               **{key: loop_statistic(key, log_text, diagnostics)
                  for key in ('dropped_steps', 'resynchronisations', 'missed_deadlines')},
               'falls': int(diagnostics['falls']) if diagnostics else None, **counts}
    rec = analyse_recording(record)
    results.update(rec, nonfinite=live_bad + rec['nonfinite'], recording=str(record))
    return results


def checks(r, max_dropped=None):
    """The pass/fail criteria: {name: passed}.  Dropped steps (the node fell more than
    MAX_LAG behind the wall clock: an overloaded machine) are checked only against
    ``max_dropped`` if given."""
    passed = {
        'no non-finite values': r['nonfinite'] == 0,
        f'residuals below {RESIDUAL_LIMIT:g}': (r['max_holonomic_residual'] < RESIDUAL_LIMIT
                                                and r['max_nonholonomic_residual']
                                                < RESIDUAL_LIMIT),
        f'memory growth under {RSS_LIMIT_MB:g} MB': r['rss_growth_mb'] < RSS_LIMIT_MB,
        'dropped steps reported': isinstance(r['dropped_steps'], int),
        'recording complete': r['complete'],
        'clean exits': r['node_exit_code'] == 0 and r['controller_exit_code'] == 0,
    }
    if max_dropped is not None:
        passed[f'at most {max_dropped} dropped steps'] = (r['dropped_steps'] or 0) <= max_dropped
    return passed


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--minutes', type=float, default=60.0, help='duration (default 60)')
    parser.add_argument('--rate', type=int, default=1000, help='rate_hz (default 1000)')
    parser.add_argument('--max-disturbance', type=float, default=5.0,
                        help='roll_torque disturbances within +/- this [N m] (default 5)')
    parser.add_argument('--seed', type=int, default=None, help='random seed (default: random)')
    parser.add_argument('--json', type=Path, help='also write the results to this file')
    parser.add_argument('--max-dropped', type=int, default=None,
                        help='fail with more dropped steps than this (default: report only)')
    parser.add_argument('--keep', type=Path, help='keep the recording and logs in this '
                        'directory (default: a temporary one, removed)')
    args = parser.parse_args(argv)
    if args.seed is None:
        args.seed = random.randrange(2**31)
    if args.keep:
        args.keep.mkdir(parents=True, exist_ok=True)
        results = soak(args, args.keep)
    else:
        with tempfile.TemporaryDirectory() as tmp:
            results = soak(args, Path(tmp))
    passed = checks(results, args.max_dropped)
    results['checks'] = passed
    for key, value in results.items():
        if key != 'checks':
            print(f'{key}: {value}')
    for name, ok in passed.items():
        print(f'{"PASS" if ok else "FAIL"}  {name}')
    if args.json:
        args.json.write_text(json.dumps(results, indent=2, default=str))
    return 0 if all(passed.values()) else 1


if __name__ == '__main__':
    sys.exit(main())
