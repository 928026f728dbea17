"""``bicycle_sim demo`` (what ``make run`` does): the node, optionally the controller, a recording.

Starts ``balance_controller`` (with ``--controller``) and ``bicycle_sim_node`` as separate
processes over DDS, records the run to ``<record-dir>/<timestamp>.mcap``; with the controller
the node starts paused (``start_paused``) and is resumed once the controller answers its state
messages, so the ride is controlled from its first step.  When the node stops (after
``--duration`` seconds of simulated time, or on Ctrl-C) it stops the controller and prints the
analysis summary of the recording.  Without ros2 launch this is the launch file.
"""

import argparse
import pathlib
import shutil
import signal
import subprocess
import sys
import time

from bicycle_sim.cli.common import bounded_float, plain_help
from bicycle_sim.interface.settings import SPECS

#: How long [s] the demo waits for the controller to answer the (paused) simulator.
CONTROLLER_TIMEOUT = 60.0


def _executable(name):
    path = shutil.which(name, path=str(pathlib.Path(sys.prefix) / 'bin')) or shutil.which(name)
    if path is None:
        raise FileNotFoundError(f'{name} is not installed (pip install -e . or colcon build)')
    return path


def _stop(proc, timeout=5.0):
    if proc.poll() is None:
        proc.send_signal(signal.SIGINT)
        try:
            proc.wait(timeout)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
    return proc.returncode


def _start_when_controlled(node_process):
    """Resume the paused simulator once the controller answers its states; False if the
    controller does not within :data:`CONTROLLER_TIMEOUT` (or the simulator exits)."""
    import rclpy
    from rclpy.signals import SignalHandlerOptions

    from bicycle_sim.ros.starter import resume_when_controlled

    context = rclpy.Context()
    rclpy.init(context=context, signal_handler_options=SignalHandlerOptions.NO,
               args=['--ros-args', '-p', f'timeout:={CONTROLLER_TIMEOUT!r}'])
    try:
        return resume_when_controlled(context, lambda: node_process.poll() is None)
    finally:
        rclpy.try_shutdown(context=context)


def _port(text):
    """argparse type of a TCP port (0 = off)."""
    low, high = SPECS['foxglove_port'].range
    try:
        value = int(text)
    except ValueError:
        value = None
    if value is None or not low <= value <= high:
        raise argparse.ArgumentTypeError(f'must be an integer in [{low}, {high}], got {text!r}')
    return value


def _foxglove_missing():
    """Why the live Foxglove view cannot be served here (foxglove-sdk is missing), or None."""
    from bicycle_sim.errors import MissingDependencyError
    try:
        import bicycle_sim.ros.foxglove  # noqa: F401
    except MissingDependencyError as exc:
        return f'--foxglove-port: {exc}'
    return None


def main(argv=None):
    parser = argparse.ArgumentParser(prog='bicycle_sim demo', description=__doc__.splitlines()[0])
    parser.add_argument('--duration', type=bounded_float(*SPECS['duration'].range, ' s'),
                        default=10.0,
                        help='seconds of simulated time to run (0: until Ctrl-C) (10)')
    parser.add_argument('--speed', type=bounded_float(*SPECS['initial_speed'].range, ' m/s'),
                        default=4.6,
                        help='initial speed, and the controller target [m/s] (4.6)')
    parser.add_argument('--controller', action='store_true', help='run balance_controller')
    parser.add_argument('--record-dir', default='runs', help='where the recording goes (runs)')
    parser.add_argument('--foxglove-port', type=_port, default=0, metavar='PORT',
                        help='serve the run live to the Foxglove app on ws://127.0.0.1:PORT '
                        '(0: off) (0)')
    args = plain_help(parser).parse_args(argv)
    if args.foxglove_port and (missing := _foxglove_missing()):
        print(f'bicycle_sim demo: error: {missing}', file=sys.stderr)
        return 2
    record_dir = pathlib.Path(args.record_dir)
    try:
        record_dir.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        parser.error(f'--record-dir {record_dir}: {exc.strerror or exc}')
    path = record_dir / time.strftime('%Y%m%d-%H%M%S.mcap')

    procs = []
    try:
        if args.controller:
            procs.append(subprocess.Popen([   # on the simulator's /clock: see its watchdog
                _executable('balance_controller'), '--ros-args', '-p', 'use_sim_time:=true',
                '-p', f'target_speed:={float(args.speed)!r}']))
        node = subprocess.Popen([
            _executable('bicycle_sim_node'), '--ros-args',
            '-p', f'record:={path}', '-p', f'initial_speed:={float(args.speed)!r}',
            # Simulated time: with the controller the paused start does not count.
            '-p', f'duration:={float(args.duration)!r}',
            '-p', f'start_paused:={"true" if args.controller else "false"}',
            '-p', f'foxglove_port:={args.foxglove_port}'])
        procs.append(node)
        try:
            if args.controller and not _start_when_controlled(node):
                print('bicycle_sim demo: error: the controller did not answer the simulator '
                      f'within {CONTROLLER_TIMEOUT:g} s', file=sys.stderr)
                return 1
            node.wait()
        except KeyboardInterrupt:   # Ctrl-C reaches the children too; wait for them
            node.wait()
    finally:
        for proc in reversed(procs):
            _stop(proc)
    if node.returncode != 0:
        print(f'bicycle_sim demo: the simulator exited with status {node.returncode}',
              file=sys.stderr)
        return node.returncode
    from bicycle_sim.recording import analysis
    from bicycle_sim.recording import runs
    print(f'\nrecorded {path}')
    print(analysis.format_summary(analysis.summarize(runs.load_run(path))))
    print(f'see it ride in a browser: {view_command(path)}')
    return 0


def view_command(path, program=None):
    """The ``bicycle_sim view`` command that shows the recording ``path`` in a browser.

    ``program`` is the command as this process was started (``sys.argv[0]``, e.g.
    ``.venv/bin/bicycle_sim`` under ``make run``) when it is the ``bicycle_sim`` script, else
    plain ``bicycle_sim``.
    """
    import os
    import shlex
    program = sys.argv[0] if program is None else program
    if os.path.basename(program) != 'bicycle_sim':
        program = 'bicycle_sim'
    return f'{shlex.quote(program)} view {shlex.quote(str(path))} --open'
