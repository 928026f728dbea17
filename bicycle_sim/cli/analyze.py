"""``bicycle_sim analyze RUN.mcap``: summary, plots and CSV of a recorded run."""

from bicycle_sim.cli.common import (add_force_argument, check_output, check_output_directory,
                                    json_text)


def add_parser(subparsers):
    """Register the verb."""
    parser = subparsers.add_parser('analyze', help='summary, plots and CSV of a recorded run')
    parser.add_argument('path', help='RUN.mcap')
    parser.add_argument('--plots', metavar='DIR',
                        help='write states.png, torques.png, track.png (and imu.png, '
                        'the IMU against the truth, when the run recorded it) into DIR')
    parser.add_argument('--csv', metavar='FILE', help='write the state series as CSV')
    parser.add_argument('--json', action='store_true', help='print the summary as JSON')
    add_force_argument(parser)
    parser.set_defaults(func=run)
    return parser


def run(args):
    """Analyze the run; print the summary."""
    from bicycle_sim.recording import analysis
    from bicycle_sim.recording.runs import load_run
    if args.csv:   # before any work: nothing is half-written
        check_output(args.csv, args.force, inputs=(args.path,))
    if args.plots:
        check_output_directory(args.plots, analysis.PLOT_FILES + ('imu.png',), args.force,
                               inputs=(args.path,))
    recorded = load_run(args.path)
    summary = analysis.summarize(recorded)
    if args.csv:
        analysis.write_csv(recorded, args.csv)
    if args.plots:
        analysis.plot(recorded, args.plots)
    if args.json:
        print(json_text(summary))
    else:
        print(analysis.format_summary(summary))
        if args.plots:
            print(f'plots written to {args.plots}')
    return 0
