"""``bicycle_sim urdf``: print the bicycle's robot description (URDF).

``bicycle_sim urdf [--bicycle FILE] [--output FILE] [--force]`` builds the model of
:mod:`bicycle_sim.interface.robot` from the bicycle's parameters (and its upright pitch) and
prints the XML, or writes it to FILE.
"""

import sys

from bicycle_sim.cli.common import add_bicycle_argument, add_force_argument, check_output


def urdf_text(bicycle=None, base_link='base_link'):
    """The URDF of the bicycle in the parameter file ``bicycle`` (None: the benchmark)."""
    from bicycle_sim.dynamics.simulator import Simulator
    from bicycle_sim.interface.robot import RobotModel
    return RobotModel.of(Simulator(bicycle), base_link).urdf()


def run(args):
    """Handler of the ``urdf`` verb (``args`` from :func:`add_parser`); returns 0."""
    if args.output:   # before any work
        check_output(args.output, args.force, inputs=(args.bicycle,))
    text = urdf_text(args.bicycle, args.base_link)
    if args.output:
        with open(args.output, 'w', encoding='utf-8') as f:
            f.write(text)
    else:
        sys.stdout.write(text)
    return 0


def add_parser(subparsers):
    """Register the ``urdf`` verb on an argparse subparsers object; return its parser."""
    urdf = subparsers.add_parser('urdf', help="print the bicycle's robot description (URDF)",
                                 description=__doc__.splitlines()[0])
    add_bicycle_argument(urdf)
    urdf.add_argument('--base-link', default='base_link', metavar='NAME',
                      help="name of the root link (the node's base_frame_id setting; base_link)")
    urdf.add_argument('--output', '-o', default=None, metavar='FILE',
                      help='write the URDF to this file instead of printing it (not '
                      'overwritten unless --force)')
    add_force_argument(urdf)
    urdf.set_defaults(func=run)
    return urdf
