"""Make the README's screenshot of ``bicycle_sim view`` from a real recorded run.

``python docs/view/make_screenshot.py [OUT.png] [--time T]``: records the torque-free
benchmark bicycle at 3 m/s from a roll rate of 0.5 rad/s (what ``bicycle_sim simulate --speed
3 --duration 10 --output RUN.mcap`` records; the bicycle is weave-unstable at this speed and
falls by roll after 1.646 s), writes its page with ``bicycle_sim view``, renders it in headless
Chromium (1000x620) at time T (default: the fall) and saves the screenshot (default
``docs/view/fall.png``).
"""

import argparse
import pathlib
import sys
import tempfile

from bicycle_sim import cli
from bicycle_sim.recording.view_browser import HeadlessChromium
from bicycle_sim.ros import headless

HERE = pathlib.Path(__file__).parent


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('output', nargs='?', default=str(HERE / 'fall.png'))
    parser.add_argument('--time', type=float, default=None,
                        help='time [s] from the start to show (default: the fall)')
    parser.add_argument('--azimuth', type=float, default=2.5,
                        help='camera azimuth [rad] from forward towards the right (2.5: '
                        'behind, on the right)')
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        run = pathlib.Path(tmp) / 'weave-3ms.mcap'
        result = headless.simulate_to_mcap(run, 10.0, {'initial_speed': 3.0}, progress=False)
        print(f'recorded {run}: {result["duration_s"]:.3f} s, fell: {result["fell"]} '
              f'({result["fall_reason"]})')
        page = pathlib.Path(tmp) / 'page'
        if cli.main(['view', str(run), '--output', str(page)]) != 0:
            return 1
        with HeadlessChromium(pathlib.Path(tmp) / 'profile', width=1000, height=620) as b:
            b.load((page / 'index.html').as_uri(),
                   'window.bicycleView && window.bicycleView.ready')
            t = args.time if args.time is not None else 'BICYCLE_RUN.fall.time'
            b.evaluate(f'bicycleView.orbit.azimuth = {args.azimuth!r}; bicycleView.seek({t})')
            pathlib.Path(args.output).write_bytes(b.screenshot())
            if b.errors:
                print('page errors:', *b.errors, sep='\n  ', file=sys.stderr)
                return 1
    print(f'wrote {args.output}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
