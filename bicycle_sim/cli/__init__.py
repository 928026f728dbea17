"""The ``bicycle_sim`` command (``bicycle_sim --help`` lists its verbs).

Verbs: generate, simulate, analyze, replay, play, eig, urdf, demo, sweep, stability-map, view.
One module per verb (as ros2cli does); each only parses arguments and delegates to plain
functions that tests call directly.  ``play`` and ``demo`` parse their own arguments (they
start ROS processes).
"""

import importlib
import sys

from bicycle_sim.cli.common import finite_float, positive_float, run_verb  # noqa: F401
from bicycle_sim.cli.common import parse_verb_arguments, plain
from bicycle_sim.cli.simulate import format_summary, simulate_summary  # noqa: F401

#: Modules of the verbs with an argparse subparser: add_parser(subparsers), run(args).  The
#: module registers its verb's name (``stability_map`` registers ``stability-map``).
VERBS = ('generate', 'simulate', 'analyze', 'replay', 'eig', 'urdf', 'sweep', 'stability_map',
         'view', 'bicycles')
#: Verbs with their own argument parsers (they start ROS): verb -> help.
DELEGATED = {
    'play': 'republish a recording on its topics (needs rclpy)',
    'demo': 'the node (and controller) with a recording: make run',
}


def build_parser():
    """Return the argument parser of the ``bicycle_sim`` command."""
    import argparse
    parser = argparse.ArgumentParser(prog='bicycle_sim',
                                     description=plain(__doc__.splitlines()[0]))
    sub = parser.add_subparsers(dest='command', required=True)
    parser.verbs = sub.choices   # verb -> its parser (for its usage on an unknown argument)
    for verb in VERBS:
        importlib.import_module(f'bicycle_sim.cli.{verb}').add_parser(sub)
    for verb, text in DELEGATED.items():
        sub.add_parser(verb, help=text + f' (see bicycle_sim {verb} --help)', add_help=False)
    return parser


def main(argv=None):
    """Entry point of the ``bicycle_sim`` console script."""
    argv = sys.argv[1:] if argv is None else list(argv)
    if argv and argv[0] in DELEGATED:
        return importlib.import_module(f'bicycle_sim.cli.{argv[0]}').main(argv[1:])
    parser = build_parser()
    args = parse_verb_arguments(parser, parser.verbs, argv)
    return run_verb(args.command, args.func, args)


if __name__ == '__main__':
    sys.exit(main())
