"""Draw the README's stability maps (``python docs/stability_map/draw.py [DIR]``).

Both through the ``stability-map`` command, in DIR (default: this script's directory):

* ``trail.png``: ``bicycle_sim stability-map --vary c=0.0:0.2:41 --speeds 0:10:0.05
  --plot trail.png``, weave and capsize speeds of the benchmark bicycle against the trail;
* ``trail_tilt.png``: ``--vary c=-0.02:0.2:23 --vary lam=0.0:0.6:31``, the width of the
  self-stable band against trail and steer axis tilt (about a minute).
"""

from pathlib import Path
import sys
import time

from bicycle_sim.cli import stability_map


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    out = Path(argv[0]) if argv else Path(__file__).resolve().parent
    for name, vary in (('trail.png', ['--vary', 'c=0.0:0.2:41']),
                       ('trail_tilt.png', ['--vary', 'c=-0.02:0.2:23',
                                           '--vary', 'lam=0.0:0.6:31'])):
        start = time.perf_counter()
        status = stability_map.main(vary + ['--speeds', '0:10:0.05', '--plot',
                                            str(out / name), '--force'])
        if status:
            return status
        print(f'{name}: {time.perf_counter() - start:.1f} s')
    return 0


if __name__ == '__main__':
    sys.exit(main())
