"""``bicycle_sim analyze RUN.mcap``: summary, plots and CSV of a recorded run."""

import json


def add_parser(subparsers):
    """Register the verb."""
    parser = subparsers.add_parser('analyze', help='summary, plots and CSV of a recorded run')
    parser.add_argument('path', help='RUN.mcap')
    parser.add_argument('--plots', metavar='DIR',
                        help='write states.png, torques.png, track.png')
    parser.add_argument('--csv', metavar='FILE', help='write the state series as CSV')
    parser.add_argument('--json', action='store_true', help='print the summary as JSON')
    parser.set_defaults(func=run)
    return parser


def run(args):
    """Analyze the run; print the summary."""
    from bicycle_sim.recording import analysis
    from bicycle_sim.recording.runs import load_run
    recorded = load_run(args.path)
    summary = analysis.summarize(recorded)
    if args.csv:
        analysis.write_csv(recorded, args.csv)
    if args.plots:
        analysis.plot(recorded, args.plots)
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        print(analysis.format_summary(summary))
        if args.plots:
            print(f'plots written to {args.plots}')
    return 0
