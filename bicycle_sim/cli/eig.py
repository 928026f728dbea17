"""``bicycle_sim eig``: eigenvalues of the upright bicycle against speed; weave, capsize speeds.

``bicycle_sim eig --speeds START:STOP:STEP [--plot FILE] [--json] [--bicycle FILE]`` parses
its arguments and delegates to :mod:`bicycle_sim.dynamics.stability` (``analyze``: the
eigenvalues at each speed, and ``self_stability``: the weave and capsize speeds and the
self-stable band, searched in [START, STOP] with the speeds as the bracketing grid).
"""

import sys

from bicycle_sim.cli.common import (add_bicycle_argument, add_force_argument, check_output,
                                    figure_path, report, speeds_argument, verb_main)
from bicycle_sim.dynamics import stability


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
    speeds_argument(eig, '0:10:0.01', 'the eigenvalues are listed at each, the weave and '
                    'capsize speeds searched in [START, STOP] on them')
    eig.add_argument('--plot', type=figure_path, default=None, metavar='FILE',
                     help='write the Meijaard 2007 Fig. 3 style plot to FILE: .png (200 dpi), '
                     '.pdf or .svg (not overwritten unless --force)')
    add_force_argument(eig)
    eig.add_argument('--json', action='store_true',
                     help='print the result as JSON (keys weave_speed, capsize_speed, '
                     'stable_intervals, speeds, eigenvalues, stable, parameters)')
    add_bicycle_argument(eig)
    eig.set_defaults(func=run)
    return eig


def main(argv=None):
    """Run ``bicycle_sim eig`` with the arguments ``argv`` (after ``eig``); return the status."""
    return verb_main('eig', add_parser, argv)


if __name__ == '__main__':
    sys.exit(main())
