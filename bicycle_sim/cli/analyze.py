"""``bicycle_sim analyze RUN.mcap``: summary, plots and CSV of a recorded run."""

from bicycle_sim.cli.common import (add_force_argument, check_output, check_output_directory,
                                    json_text)
from bicycle_sim.dynamics.plotting import DPI, FORMATS


def add_parser(subparsers):
    """Register the verb."""
    parser = subparsers.add_parser('analyze', help='summary, plots and CSV of a recorded run')
    parser.add_argument('path', help='RUN.mcap')
    parser.add_argument('--plots', metavar='DIR',
                        help='write the figures states, torques, track (and imu, the IMU '
                        'against the truth, when the run recorded it) into DIR')
    parser.add_argument('--format', choices=FORMATS, default='png',
                        help=f'file format of the --plots figures: png ({DPI} dpi, the '
                        'default), or pdf or svg (vector)')
    parser.add_argument('--csv', metavar='FILE', help='write the state series and the applied '
                        'torques as CSV (the columns of the Python DataFrame, in --signs)')
    parser.add_argument('--json', action='store_true', help='print the summary as JSON')
    parser.add_argument('--signs', choices=('rep103', 'model'), default='rep103',
                        help='sign convention of the text, JSON, CSV and figures: rep103 (the '
                        'default, as every topic: y, yaw, steer positive to the left) or model '
                        '(Moore 2012: positive to the right; CSV columns q1..u8, T4, T6, T7)')
    add_force_argument(parser)
    parser.set_defaults(func=run)
    return parser


def run(args):
    """Analyze the run; print the summary."""
    from bicycle_sim.recording import analysis, figures
    from bicycle_sim.recording.runs import load_run
    if args.csv:   # before any work: nothing is half-written
        check_output(args.csv, args.force, inputs=(args.path,))
    if args.plots:
        check_output_directory(args.plots, figures.plot_files(args.format)
                               + (f'imu.{args.format}',), args.force, inputs=(args.path,))
    recorded = load_run(args.path)
    summary = analysis.summarize(recorded, args.signs)
    if args.csv:
        analysis.write_csv(recorded, args.csv, args.signs)
    if args.plots:
        analysis.plot(recorded, args.plots, args.format, args.signs)
    if args.json:
        print(json_text(summary))
    else:
        print(analysis.format_summary(summary))
        if args.plots:
            print(f'plots written to {args.plots}')
    return 0
