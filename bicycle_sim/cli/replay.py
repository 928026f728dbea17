"""``bicycle_sim replay RUN.mcap``: re-simulate a recorded run and compare."""

import json


def add_parser(subparsers):
    """Register the verb."""
    parser = subparsers.add_parser('replay', help='re-simulate a recorded run and compare')
    parser.add_argument('path', help='RUN.mcap')
    parser.add_argument('--json', action='store_true', help='print the result as JSON')
    parser.set_defaults(func=run)
    return parser


def run(args):
    """Replay the run; print the largest deviation."""
    from bicycle_sim.recording.replay import replay
    from bicycle_sim.recording.runs import load_run
    result = replay(load_run(args.path))
    if args.json:
        print(json.dumps(result, indent=2))
    else:
        print(f"replayed {result['duration_s']:.3f} s with {result['commands_applied']} "
              f"commands: largest deviation from the {result['samples_compared']} recorded "
              f"states {result['max_state_deviation']:.3e}")
    return 0
