"""``bicycle_sim demo`` (what ``make run`` does): the node, optionally the controller, a recording.

Starts ``balance_controller`` (with ``--controller``) and then ``bicycle_sim_node`` as separate
processes over DDS, records the run to ``<record-dir>/<timestamp>.mcap``, and when the node
stops (after ``--duration`` seconds, or on Ctrl-C) stops the controller and prints the analysis
summary of the recording.  Without ros2 launch this is the launch file.
"""

import argparse
import pathlib
import shutil
import signal
import subprocess
import sys
import time

from bicycle_sim.cli.common import bounded_float
from bicycle_sim.interface.settings import SPECS

#: Time [s] the controller gets to design its gains and start before the simulator starts.
CONTROLLER_HEAD_START = 3.0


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


def main(argv=None):
    parser = argparse.ArgumentParser(prog='bicycle_sim demo', description=__doc__.splitlines()[0])
    parser.add_argument('--duration', type=bounded_float(*SPECS['duration'].range, ' s'),
                        default=10.0,
                        help='wall-clock seconds to run (0: until Ctrl-C) (10)')
    parser.add_argument('--speed', type=bounded_float(*SPECS['initial_speed'].range, ' m/s'),
                        default=4.6,
                        help='initial speed, and the controller target [m/s] (4.6)')
    parser.add_argument('--controller', action='store_true', help='run balance_controller')
    parser.add_argument('--record-dir', default='runs', help='where the recording goes (runs)')
    args = parser.parse_args(argv)
    record_dir = pathlib.Path(args.record_dir)
    try:
        record_dir.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        parser.error(f'--record-dir {record_dir}: {exc.strerror or exc}')
    path = record_dir / time.strftime('%Y%m%d-%H%M%S.mcap')

    procs = []
    try:
        if args.controller:
            procs.append(subprocess.Popen([
                _executable('balance_controller'), '--ros-args',
                '-p', f'target_speed:={float(args.speed)!r}']))
            time.sleep(CONTROLLER_HEAD_START)
        node = subprocess.Popen([
            _executable('bicycle_sim_node'), '--ros-args',
            '-p', f'record:={path}', '-p', f'initial_speed:={float(args.speed)!r}',
            '-p', f'duration:={float(args.duration)!r}'])
        procs.append(node)
        try:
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
    return 0
