"""Draw docs/demo/states.png and track.png: the controlled 2 m/s demo run (README, Quick start).

Runs ``make run CONTROLLER=1 SPEED=2.0 DURATION=12`` as the demo verb does (the node and the
balance controller as separate processes over DDS, a recording), then ``bicycle_sim analyze
RUN.mcap --plots DIR`` (REP-103 signs).  Usage: ``python docs/demo/draw.py [DIR]`` (default:
this script's directory; needs the ROS 2 packages of requirements.txt).  A ROS_DOMAIN_ID of
its own keeps it apart from other ROS graphs on the machine.
"""

import os
import pathlib
import subprocess
import sys
import tempfile

HERE = pathlib.Path(__file__).resolve().parent


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    out = pathlib.Path(argv[0]) if argv else HERE
    command = pathlib.Path(sys.prefix) / 'bin' / 'bicycle_sim'
    env = dict(os.environ, ROS_DOMAIN_ID=os.environ.get('ROS_DOMAIN_ID', '87'))
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run([str(command), 'demo', '--controller', '--speed', '2.0', '--duration',
                        '12', '--record-dir', tmp], check=True, env=env)
        run = next(pathlib.Path(tmp).glob('*.mcap'))
        subprocess.run([str(command), 'analyze', str(run), '--plots', str(out), '--force'],
                       check=True)
    for name in ('torques.png',):   # the README shows the states and the track
        (out / name).unlink(missing_ok=True)
    return 0


if __name__ == '__main__':
    sys.exit(main())
