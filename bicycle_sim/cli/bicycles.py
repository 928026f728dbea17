"""``bicycle_sim bicycles``: the shipped bicycles, their geometry and self-stable speeds.

``bicycle_sim bicycles [--bicycle NAME ...] [--speeds START:STOP:STEP] [--json] [--plot
FILE.png [--force]]`` prints a table of the shipped bicycles (or of those chosen with
``--bicycle``, shipped names or parameter files): mass, wheelbase, trail, head angle, wheel
radii, rider, weave and capsize speeds and the self-stable band from the exact linearisation;
``--plot`` draws the real parts of the eigenvalues against speed of the chosen bicycles (at
most six; without ``--bicycle`` a default few) side by side.  It parses its arguments and
delegates to :mod:`bicycle_sim.dynamics.catalogue`.
"""

import argparse
import sys

from bicycle_sim.cli.common import (add_force_argument, check_output, json_text, png_path,
                                    verb_main)
from bicycle_sim.dynamics import catalogue


def parse_speeds(text):
    """Argparse type: ``START:STOP:STEP`` [m/s] (:func:`catalogue.parse_speeds`), kept as
    text."""
    try:
        catalogue.parse_speeds(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None
    return text


def run(args):
    """Handler of the ``bicycles`` verb (``args`` from :func:`add_parser`); returns 0."""
    chosen = args.bicycle
    if args.plot:   # before any work
        check_output(args.plot, args.force, inputs=tuple(chosen or ()))
        drawn = list(chosen or catalogue.DEFAULT_PLOT)
        if len(drawn) > catalogue.MAX_PLOTTED:
            raise ValueError(f'--plot draws at most {catalogue.MAX_PLOTTED} bicycles side by '
                             f'side, got {len(drawn)} --bicycle')
    result = catalogue.catalogue(chosen, args.speeds)
    if args.plot:
        shown = dict(zip(chosen or [entry['name'] for entry in result['bicycles']],
                         result['bicycles']))
        catalogue.plot(dict(result, bicycles=[
            shown[name] if name in shown else catalogue.describe(name, args.speeds)
            for name in drawn]), args.plot)
    if args.json:
        for entry in result['bicycles']:
            del entry['real_parts'], entry['speeds']
        print(json_text(result, indent=None))
    else:
        print(catalogue.format_text(result))
        if args.plot:
            print(f'plot of {", ".join(drawn)} written to {args.plot}')
    return 0


def add_parser(subparsers):
    """Register the ``bicycles`` verb on an argparse subparsers object; return its parser."""
    parser = subparsers.add_parser(
        'bicycles', help='the shipped bicycles: geometry, weave and capsize speeds, '
        'self-stable band', description=__doc__.splitlines()[0])
    parser.add_argument('--bicycle', action='append', default=None, metavar='NAME',
                        help='a shipped bicycle (or a parameter file) to show; repeat for '
                        'several (default: every shipped bicycle)')
    parser.add_argument('--speeds', type=parse_speeds, default=catalogue.DEFAULT_SPEEDS,
                        metavar='START:STOP:STEP', help='the speeds [m/s] searched, the '
                        f'bracketing grid ({catalogue.DEFAULT_SPEEDS})')
    parser.add_argument('--plot', type=png_path, default=None, metavar='FILE.png',
                        help='write the real parts of the eigenvalues against speed of the '
                        f'chosen bicycles (at most {catalogue.MAX_PLOTTED}; default '
                        f'{", ".join(catalogue.DEFAULT_PLOT)}) side by side to this PNG file '
                        '(not overwritten unless --force)')
    add_force_argument(parser)
    parser.add_argument('--json', action='store_true',
                        help='print the result as JSON (keys bicycles: name, file, rider, mass, '
                        'wheelbase, trail, steer_axis_tilt, head_angle, rear_wheel_radius, '
                        'front_wheel_radius, weave_speed, capsize_speed, stable_intervals; '
                        'speeds)')
    parser.set_defaults(func=run)
    return parser


def main(argv=None):
    """Run ``bicycle_sim bicycles`` with ``argv`` (after the verb); return the status."""
    return verb_main('bicycles', add_parser, argv)


if __name__ == '__main__':
    sys.exit(main())
