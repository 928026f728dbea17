"""``bicycle_sim eig``: eigenvalues of the upright bicycle against speed; weave, capsize speeds.

``bicycle_sim eig --speeds START:STOP:STEP [--plot FILE.png] [--json] [--bicycle FILE]``
parses its arguments and delegates to :mod:`bicycle_sim.dynamics.stability`.
"""

import argparse
import math
import sys

import numpy as np

from bicycle_sim.cli.common import (add_bicycle_argument, add_force_argument, check_output,
                                    png_path, report, verb_main)
from bicycle_sim.dynamics import stability

#: Most speeds one command evaluates (about 1 ms each).
MAX_SPEEDS = 100001
#: Largest speed [m/s] (STOP) evaluated, as the simulator's initial speeds.
MAX_SPEED = 1000.0


def parse_speeds(text):
    """Argparse type: ``START:STOP:STEP`` [m/s] -> the speeds START, START+STEP, ..., <= STOP.

    Needs 0 <= START < STOP <= :data:`MAX_SPEED`, STEP > 0, at most :data:`MAX_SPEEDS` speeds;
    STOP is included when it is on the grid (to 1e-9 of a step).
    """
    parts = str(text).split(':')
    if len(parts) != 3:
        raise argparse.ArgumentTypeError(f'{text!r} is not START:STOP:STEP')
    values = []
    for name, part in zip(('START', 'STOP', 'STEP'), parts):
        try:
            value = float(part)
        except ValueError:
            raise argparse.ArgumentTypeError(f'{name} {part!r} in {text!r} is not a number') \
                from None
        if not math.isfinite(value):
            raise argparse.ArgumentTypeError(f'{name} {part!r} in {text!r} is not finite')
        values.append(value)
    start, stop, step = values
    if start < 0:
        raise argparse.ArgumentTypeError(f'START {parts[0]!r} in {text!r} is negative')
    if not stop > start:
        raise argparse.ArgumentTypeError(f'STOP {parts[1]!r} in {text!r} is not > START')
    if stop > MAX_SPEED:
        raise argparse.ArgumentTypeError(f'STOP {parts[1]!r} in {text!r} is more than '
                                         f'{MAX_SPEED:g} m/s')
    if not step > 0:
        raise argparse.ArgumentTypeError(f'STEP {parts[2]!r} in {text!r} is not > 0')
    count = math.floor((stop - start) / step + 1e-9) + 1
    if count > MAX_SPEEDS:
        raise argparse.ArgumentTypeError(f'{text!r} gives {count} speeds, more than '
                                         f'{MAX_SPEEDS}')
    if count < 2:
        raise argparse.ArgumentTypeError(f'{text!r} gives fewer than 2 speeds')
    return start + step * np.arange(count)


def run(args):
    """Handler of the ``eig`` verb (``args`` from :func:`add_parser`); returns 0."""
    if args.plot:   # before any work
        check_output(args.plot, args.force, inputs=(args.bicycle,))
    report(args, stability.analyze(args.bicycle, args.speeds), stability)
    return 0


def add_parser(subparsers):
    """Register the ``eig`` verb on an argparse subparsers object; return its parser."""
    eig = subparsers.add_parser(
        'eig', help='eigenvalues of the upright bicycle against speed; weave, capsize speeds',
        description=__doc__.splitlines()[0])
    eig.add_argument('--speeds', type=parse_speeds, default='0:10:0.01',
                     metavar='START:STOP:STEP', help='speeds [m/s] (0:10:0.01); the weave and '
                     'capsize speeds are searched in [START, STOP]')
    eig.add_argument('--plot', type=png_path, default=None, metavar='FILE.png',
                     help='write the Meijaard 2007 Fig. 3 style plot to this PNG file (not '
                     'overwritten unless --force)')
    add_force_argument(eig)
    eig.add_argument('--json', action='store_true',
                     help='print the result as JSON (keys weave_speed, capsize_speed, speeds, '
                     'eigenvalues, stable, parameters)')
    add_bicycle_argument(eig)
    eig.set_defaults(func=run)
    return eig


def main(argv=None):
    """Run ``bicycle_sim eig`` with the arguments ``argv`` (after ``eig``); return the status."""
    return verb_main('eig', add_parser, argv)


if __name__ == '__main__':
    sys.exit(main())
