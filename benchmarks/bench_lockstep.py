"""Benchmark: the node and the balance controller in lockstep, against the node alone.

Both runs are the installed node at ``real_time_factor`` 0 with recording at 100 Hz for
``--duration`` seconds of simulated time (default 20), started paused and resumed once the
run is ready, timed from the resume to the node's exit (wall clock):

1. baseline: the node alone (at 4.6 m/s, self-stable), as fast as possible (nothing to wait
   for);
2. lockstep: ``lockstep: true`` with ``balance_controller`` at 3 m/s in its own process; each
   100 Hz publication waits for the controller's stamped answer (joint_command) over DDS.

Prints simulated seconds per wall second of each, and their ratio (the price of the DDS round
trip per control period); and, as the bound of any lockstep with this controller, the round
trip of a state message from a probe to the controller alone and back (its joint_command):
at most 10 ms / that round trip times real time.

Usage: ``python benchmarks/bench_lockstep.py [--duration 20] [--json out]``.
"""

import argparse
import json
import os
from pathlib import Path
import shutil
import subprocess
import sys
import tempfile
import time

from diagnostic_msgs.msg import DiagnosticArray
import rclpy
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor
from rclpy.signals import SignalHandlerOptions
from sensor_msgs.msg import JointState
from std_srvs.srv import SetBool

DOMAIN_ID = 1 + (os.getpid() + 91) % 200
SPEED = 3.0


def _executable(name):
    path = shutil.which(name, path=str(Path(sys.prefix) / 'bin')) or shutil.which(name)
    if path is None:
        sys.exit(f'{name} is not installed (pip install -e .)')
    return path


def _spin_until(executor, predicate, timeout):
    deadline = time.monotonic() + timeout
    while not predicate():
        if time.monotonic() > deadline:
            raise SystemExit('timed out waiting for the run to be ready')
        executor.spin_once(timeout_sec=0.05)


def run(duration, lockstep, directory, env):
    """Simulated seconds per wall second of one run (resume to exit)."""
    ns = f'/bench_{"lockstep" if lockstep else "alone"}'
    node = subprocess.Popen(
        [_executable('bicycle_sim_node'), '--ros-args', '-r', f'__ns:={ns}',
         '-p', 'real_time_factor:=0.0', '-p', 'start_paused:=true',
         # Alone at 4.6 m/s, where the bicycle is self-stable (at 3 m/s it falls, and the
         # clock would stop there).
         '-p', f'initial_speed:={SPEED if lockstep else 4.6!r}',
         '-p', f'duration:={float(duration)!r}',
         '-p', f'record:={directory}/{ns[1:]}.mcap', '-p', f'lockstep:={str(lockstep).lower()}'],
        env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    procs = [node]
    if lockstep:   # on the node's clock: its watchdog stands while the node is paused
        procs.append(subprocess.Popen(
            [_executable('balance_controller'), '--ros-args', '-r', f'__ns:={ns}',
             '-p', f'target_speed:={SPEED!r}', '-p', 'use_sim_time:=true'],
            env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
    context = Context()
    rclpy.init(context=context, domain_id=DOMAIN_ID,
               signal_handler_options=SignalHandlerOptions.NO)
    try:
        probe = rclpy.create_node('bench_lockstep_probe', context=context)
        executor = SingleThreadedExecutor(context=context)
        executor.add_node(probe)
        # Ready once the node knows the controller's publisher and holds its answer to the
        # frozen state (published once, latched; stamp 0): its diagnostics say both.
        status = {}
        probe.create_subscription(DiagnosticArray, '/diagnostics', lambda m: status.update(
            {kv.key: kv.value for s in m.status if s.hardware_id == f'{ns}/bicycle_sim'
             for kv in s.values}), 10)
        pause = probe.create_client(SetBool, f'{ns}/pause')
        _spin_until(executor, lambda: pause.service_is_ready() and (not lockstep or (
            'joint_command=1' in status.get('lockstep_publishers', '')
            and status.get('joint_command_stamp_ns') == '0')), 120.0)
        future = pause.call_async(SetBool.Request(data=False))
        start = time.monotonic()
        _spin_until(executor, future.done, 30.0)
        code = node.wait(600.0)
        wall = time.monotonic() - start
    finally:
        rclpy.try_shutdown(context=context)
        for proc in procs:
            if proc.poll() is None:
                proc.terminate()
                proc.wait(10.0)
    if code != 0:
        raise SystemExit(f'the node exited with status {code}')
    return duration / wall


def round_trip(env, samples=300):
    """Median and 90th percentile [s] of state -> joint_command through the controller alone."""
    import threading
    from bicycle_sim.interface import conventions as rc
    ns = '/bench_round_trip'
    controller = subprocess.Popen(
        [_executable('balance_controller'), '--ros-args', '-r', f'__ns:={ns}',
         '-p', f'target_speed:={SPEED!r}'],
        env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    context = Context()
    rclpy.init(context=context, domain_id=DOMAIN_ID,
               signal_handler_options=SignalHandlerOptions.NO)
    try:
        probe = rclpy.create_node('bench_round_trip_probe', context=context)
        answered = threading.Event()
        probe.create_subscription(JointState, f'{ns}/joint_command', lambda m: answered.set(),
                                  10)
        from bicycle_sim.interface import topics
        from bicycle_sim.ros.messages import qos_profile
        publisher = probe.create_publisher(JointState, f'{ns}/state',   # latched, as the node's
                                           qos_profile(topics.topic('state').qos))
        executor = SingleThreadedExecutor(context=context)
        executor.add_node(probe)
        thread = threading.Thread(target=executor.spin, daemon=True)
        thread.start()
        deadline = time.monotonic() + 120.0
        while publisher.get_subscription_count() == 0 or not probe.count_publishers(
                f'{ns}/joint_command'):
            if time.monotonic() > deadline:
                raise SystemExit('the controller did not come up')
            time.sleep(0.05)
        time.sleep(1.0)
        msg = JointState(name=list(rc.STATE_NAMES),
                         position=[0.0, 0.0, 0.0, 0.01, 0.3, 0.0, 0.01, 0.0],
                         velocity=[SPEED, 0.0, 0.0, 0.1, 0.0, -10.0, 0.0, -10.0])
        times = []
        for k in range(samples):
            msg.header.stamp.nanosec = 10_000_000 * (k % 90)
            answered.clear()
            start = time.perf_counter()
            publisher.publish(msg)
            if answered.wait(1.0):
                times.append(time.perf_counter() - start)
        executor.shutdown(timeout_sec=1.0)
    finally:
        rclpy.try_shutdown(context=context)
        controller.terminate()
        controller.wait(10.0)
    times.sort()
    return times[len(times) // 2], times[int(0.9 * len(times))]


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--duration', type=float, default=20.0, help='simulated s (20)')
    parser.add_argument('--json', help='write the figures to this file')
    args = parser.parse_args(argv)
    env = dict(os.environ, ROS_DOMAIN_ID=str(DOMAIN_ID),
               ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST')
    os.environ.update(ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST')
    with tempfile.TemporaryDirectory() as directory:
        alone = run(args.duration, False, directory, env)
        lockstep = run(args.duration, True, directory, env)
    median, p90 = round_trip(env)
    print(f'node alone, real_time_factor 0, recording at 100 Hz: {alone:6.1f} x real time '
          '(baseline)')
    print(f'node + balance_controller in lockstep:              {lockstep:6.1f} x real time '
          f'({lockstep / alone:.2f} of the baseline)')
    print(f'round trip state -> balance_controller -> joint_command: median {median * 1e3:.2f} '
          f'ms, p90 {p90 * 1e3:.2f} ms: lockstep at 100 Hz is bound to '
          f'{0.01 / median:.1f} x real time')
    if args.json:
        Path(args.json).write_text(json.dumps({'alone_rtf': alone, 'lockstep_rtf': lockstep,
                                               'round_trip_median_s': median,
                                               'round_trip_p90_s': p90}))
    return 0


if __name__ == '__main__':
    sys.exit(main())
