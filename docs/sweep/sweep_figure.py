"""Draw the README's sweep figure: a stability map of the bicycle without torque, trail x speed.

``python docs/sweep/sweep_figure.py RESULTS.parquet OUT.png``: RESULTS is the output of
``bicycle_sim sweep config/sweeps/trail_speed.yaml`` (a trail x speed grid, each run 10 s from a
roll rate of 0.5 rad/s, no torque).  Each cell is one nonlinear run: its largest |roll| (colour,
log scale) and a cross where it fell.  The lines are the linear theory of the same bicycles
(``bicycle_sim eig``: the weave and capsize speeds of the upright bicycle at each trail), drawn
independently of the sweep: between them the bicycle is self-stable.
"""

import argparse
import sys

import matplotlib
matplotlib.use('Agg')
import matplotlib.colors as colors  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import yaml  # noqa: E402

from bicycle_sim.dynamics import parameters, stability  # noqa: E402
from bicycle_sim.sweep import read_results  # noqa: E402


def critical_speeds(trails):
    """(weave, capsize) speeds [m/s] of the benchmark bicycle at each trail (NaN if none)."""
    with open(parameters.default_parameter_file()) as stream:
        base = yaml.safe_load(stream)
    out = []
    for c in trails:
        values = dict(base['parameters'], c=float(c))
        result = stability.analyze({'parameterisation': 'benchmark', 'parameters': values},
                                   np.arange(0.0, 10.0 + 1e-9, 0.02))
        out.append([np.nan if result[k] is None else result[k]
                    for k in ('weave_speed', 'capsize_speed')])
    return np.array(out)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('results')
    parser.add_argument('output')
    args = parser.parse_args(argv)
    frame, info = read_results(args.results)
    trails, speeds = np.unique(frame['c']), np.unique(frame['speed'])
    roll = frame.pivot(index='c', columns='speed', values='max_abs_roll_rad')
    fell = frame.pivot(index='c', columns='speed', values='fell')
    fig, ax = plt.subplots(figsize=(8, 4.8), dpi=110)

    def edges(x):
        mid = (x[1:] + x[:-1]) / 2
        return np.concatenate([[x[0] - (mid[0] - x[0])], mid, [x[-1] + (x[-1] - mid[-1])]])

    mesh = ax.pcolormesh(edges(speeds), edges(trails), roll.values, shading='flat',
                         norm=colors.LogNorm(vmin=0.01, vmax=np.pi / 4), cmap='viridis')
    fig.colorbar(mesh, ax=ax, label='max |roll| over 10 s [rad]')
    s, c = np.meshgrid(speeds, trails)
    mask = fell.values.astype(bool)
    ax.plot(s[mask], c[mask], 'x', color='white', markersize=5, label='fell')
    critical = critical_speeds(trails)
    ax.plot(critical[:, 0], trails, 'r-o', markersize=3, label='weave speed (linear)')
    ax.plot(critical[:, 1], trails, '-o', color='orange', markersize=3,
            label='capsize speed (linear)')
    ax.set_xlim(edges(speeds)[0], edges(speeds)[-1])
    ax.set_ylim(edges(trails)[0], edges(trails)[-1])
    ax.set_xlabel('speed [m/s]')
    ax.set_ylabel('trail c [m]')
    ax.set_title(f'benchmark bicycle, no torque, roll rate 0.5 rad/s: {len(frame)} runs')
    ax.legend(loc='lower right', fontsize=8, framealpha=0.8)
    fig.tight_layout()
    fig.savefig(args.output)
    print(f'{args.output}: {len(frame)} runs, {int(mask.sum())} fell (model key '
          f'{info["model_key"]})')
    return 0


if __name__ == '__main__':
    sys.exit(main())
