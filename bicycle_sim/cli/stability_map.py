"""``bicycle_sim stability-map``: weave and capsize speeds against one or two parameters.

``bicycle_sim stability-map --vary NAME=START:STOP:COUNT [--vary NAME=START:STOP:COUNT]
[--speeds START:STOP:STEP] [--bicycle FILE] [--plot FILE] [--force] [--json]`` parses its
arguments and delegates to :mod:`bicycle_sim.dynamics.stability_map` (each point by
:func:`bicycle_sim.dynamics.stability.self_stability`, as ``eig``).
"""

import argparse
import sys

from bicycle_sim.cli.common import (add_bicycle_argument, add_force_argument, check_output,
                                    figure_path, report, speeds_argument, verb_main)
from bicycle_sim.dynamics import stability_map

#: The verb (the module's name has an underscore, the verb a hyphen).
VERB = 'stability-map'


def parse_vary(text):
    """Argparse type: ``NAME=START:STOP:COUNT`` -> (NAME, the COUNT values START..STOP)."""
    try:
        return stability_map.parameter_range(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def run(args):
    """Handler of the ``stability-map`` verb (``args`` from :func:`add_parser`); returns 0."""
    if args.plot:   # before any work
        check_output(args.plot, args.force, inputs=(args.bicycle,))
    report(args, stability_map.stability_map(args.vary, args.bicycle, args.speeds), stability_map)
    return 0


def add_parser(subparsers):
    """Register the ``stability-map`` verb on an argparse subparsers object; return it."""
    parser = subparsers.add_parser(
        VERB, help='weave and capsize speeds and the self-stable band against one or two '
        'parameters', description=__doc__.splitlines()[0])
    parser.add_argument('--vary', type=parse_vary, action='append', required=True,
                        metavar='NAME=START:STOP:COUNT',
                        help='a parameter of the bicycle (the names of its file: benchmark '
                        'names for the default bicycle, e.g. c, lam, w, mB) and its COUNT '
                        'values; once or twice (a map)')
    speeds_argument(parser, stability_map.DEFAULT_SPEEDS, 'the range searched and its '
                    'bracketing grid')
    parser.add_argument('--plot', type=figure_path, default=None, metavar='FILE',
                        help='write the map to FILE: .png (200 dpi), .pdf or .svg (not '
                        'overwritten unless --force)')
    add_force_argument(parser)
    parser.add_argument('--json', action='store_true',
                        help='print the result as JSON (keys vary, speeds, weave_speed, '
                        'capsize_speed, stable_from, stable_to, stable_width, '
                        'stable_intervals, problems, bicycle, parameters, parameterisation)')
    add_bicycle_argument(parser)
    parser.set_defaults(func=run)
    return parser


def main(argv=None):
    """Run ``bicycle_sim stability-map`` with ``argv`` (after the verb); return the status."""
    return verb_main(VERB, add_parser, argv)


if __name__ == '__main__':
    sys.exit(main())
