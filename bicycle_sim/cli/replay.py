"""``bicycle_sim replay RUN.mcap``: re-simulate a recorded run and compare."""

from bicycle_sim.cli.common import json_text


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
        print(json_text(result))
    else:
        print(f"replayed {result['duration_s']:.3f} s with {result['commands_applied']} "
              f"commands, {result['resets']} resets, {result['pauses']} pauses and "
              f"{result['settings_changes']} setting changes: largest deviation from the "
              f"{result['samples_compared']} recorded states {result['max_state_deviation']:.3e}")
        if not result['events_recorded']:
            print('note: the recording has no events topic (recorded before it existed): '
                  'resets, pauses and setting changes are not replayed, the deviation after '
                  'the first of them is not a replay error')
    return 0
