"""``bicycle_sim play RUN.mcap``: republish a recording on its topics (starts a ROS node).

Parses the arguments and checks the file without ROS, then plays it with
:func:`bicycle_sim.ros.play.run` (which needs rclpy).
"""

import argparse
import sys

from bicycle_sim.cli.common import bounded_float, plain_help, positive_float
from bicycle_sim.recording import read_mcap, RecordingError


def main(argv=None):
    """``bicycle_sim play RUN.mcap [--rate X] [--clock] [--loop] [--topics ...]``."""
    parser = argparse.ArgumentParser(prog='bicycle_sim play', description=__doc__.splitlines()[0])
    parser.add_argument('path')
    parser.add_argument('--rate', type=positive_float, default=1.0,
                        help='playback speed factor (1: recorded timing)')
    parser.add_argument('--clock', action='store_true', help='publish /clock')
    parser.add_argument('--loop', action='store_true', help='start over at the end')
    parser.add_argument('--topics', nargs='+', help='only these topics (absolute names)')
    parser.add_argument('--delay', type=bounded_float(0.0, 3600.0, ' s'), default=1.0,
                        help='seconds between creating the publishers and the first message, '
                        'for discovery (1.0)')
    args = plain_help(parser).parse_args(argv)
    try:   # validate the file before starting ROS
        contents = read_mcap(args.path, decode=False)
    except RecordingError as exc:
        print(f'bicycle_sim play: error: {exc}', file=sys.stderr)
        return 2
    wanted = set(args.topics) if args.topics else set(contents.topics)
    other = sorted(f'{topic} ({contents.encodings[topic]})' for topic in wanted
                   if contents.encodings.get(topic, 'cdr') != 'cdr')
    if other:
        print(f'bicycle_sim play: error: {args.path}: play republishes cdr (ROS 2) messages; '
              f'other encodings: {", ".join(other)}', file=sys.stderr)
        return 2
    if contents.damaged:
        print(f'bicycle_sim play: warning: {contents.note}', file=sys.stderr)
    from bicycle_sim.ros.play import run
    published, error = run(args.path, args.rate, args.clock, args.loop, args.topics,
                           max(0.0, args.delay))
    if error is None and published == 0:
        error = f'{args.path}: no message was published'
    if error is not None:   # nothing (or not all) published: exit status 2
        print(f'bicycle_sim play: error: {error}', file=sys.stderr)
        return 2
    print(f'published {published} messages')
    return 0
