"""What every verb of the ``bicycle_sim`` command shares: argument types and error handling."""

import argparse
import math
import sys

from bicycle_sim.errors import BicycleSimError


def finite_float(text):
    """Argparse type: a finite real number."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f'{text!r} is not a number') from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f'{text!r} is not finite')
    return value


def positive_float(text):
    """Argparse type: a finite number > 0."""
    value = finite_float(text)
    if value <= 0:
        raise argparse.ArgumentTypeError(f'{text!r} is not > 0')
    return value


def add_bicycle_argument(parser):
    """``--bicycle FILE`` (like the node setting), with ``--parameters`` as an alias."""
    parser.add_argument('--bicycle', '--parameters', dest='bicycle', default=None,
                        metavar='FILE',
                        help='bicycle parameter file (default: the benchmark bicycle)')


#: What a verb reports as ``error: ...`` with exit status 2 instead of a traceback.
EXPECTED_ERRORS = (BicycleSimError, ValueError, FileNotFoundError)


def run_verb(command, func, args):
    """Run a verb's handler; print an expected error as one line and return 2."""
    try:
        return func(args)
    except EXPECTED_ERRORS as exc:
        print(f'bicycle_sim {command}: error: {exc}', file=sys.stderr)
        return 2
