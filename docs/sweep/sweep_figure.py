"""Draw the README's sweep figure: a stability map of the bicycle without torque, trail x speed.

``python docs/sweep/sweep_figure.py RESULTS.parquet OUT.png`` (or OUT.pdf, OUT.svg): RESULTS
is the output of ``bicycle_sim sweep config/sweeps/trail_speed.yaml`` (a trail x speed grid,
each run 10 s from a roll rate of 0.5 rad/s, no torque).  Each cell is one nonlinear run: its
largest |roll| (colour, log scale) and a cross where it fell.  The lines are the linear theory
of the same bicycles (``bicycle_sim.self_stability``, as ``bicycle_sim eig``: the weave and
capsize speeds of the upright bicycle at each trail), drawn independently of the sweep: between
them the bicycle is self-stable.  The drawing is :func:`bicycle_sim.sweep.figure.plot_map`.
"""

import argparse
import sys

import numpy as np

from bicycle_sim import self_stability
from bicycle_sim.sweep import read_results
from bicycle_sim.sweep.figure import plot_map


def critical_speeds(trails):
    """(weave, capsize) speeds [m/s] of the benchmark bicycle at each trail (NaN if none),
    from the stability API (one call for the whole sweep of c)."""
    found = self_stability(speeds=np.arange(0.0, 10.0 + 1e-9, 0.02), vary=('c', trails))
    return np.array([[np.nan if v is None else v for v in (f.weave_speed, f.capsize_speed)]
                     for f in found])


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('results')
    parser.add_argument('output', help='OUT.png (200 dpi), .pdf or .svg')
    args = parser.parse_args(argv)
    frame, info = read_results(args.results)
    trails = np.unique(frame['c'])
    critical = critical_speeds(trails)
    fell = plot_map(frame, args.output, x='speed', y='c', value='max_abs_roll_rad',
                    lines=[('weave speed (linear)', critical[:, 0], trails),
                           ('capsize speed (linear)', critical[:, 1], trails)],
                    title=f'benchmark bicycle, no torque, from a roll rate of 0.5 rad/s: '
                    f'{len(frame)} runs of 10 s')
    print(f'{args.output}: {len(frame)} runs, {fell} fell (model key {info["model_key"]})')
    return 0


if __name__ == '__main__':
    sys.exit(main())
