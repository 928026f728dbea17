"""A figure of a sweep's results: one metric over two varied inputs (ROS-free).

:func:`plot_map` draws the rows of :func:`bicycle_sim.sweep.read_results` on the grid of two
inputs (e.g. ``speed`` against the trail ``c``): each cell one run, coloured by a metric
(log scale for ``max_abs_roll_rad``), a mark where the run fell, and optional lines over it
(the linear weave and capsize speeds of the same bicycles,
:func:`bicycle_sim.dynamics.stability.self_stability`), in the package's plotting style
(:mod:`bicycle_sim.dynamics.plotting`).  ``docs/sweep/sweep_figure.py`` draws the README's.
"""

import numpy as np

from bicycle_sim.dynamics import plotting

__all__ = ['LABELS', 'plot_map']

#: Axis and colour bar labels of the usual inputs and metrics.
LABELS = {'speed': r'initial forward speed $v$ [m/s]', 'c': r'trail $c$ [m]',
          'lam': r'steer axis tilt $\lambda$ [rad]', 'w': r'wheelbase $w$ [m]',
          'mB': r'rear body mass $m_B$ [kg]',
          'max_abs_roll_rad': r'largest |roll| $|\phi|$ over the run [rad]',
          'max_abs_steer_rad': r'largest |steer| $|\delta|$ over the run [rad]',
          'settle_time_s': 'settle time [s]', 'final_speed_mps': 'final speed [m/s]'}


def _edges(values):
    mid = (values[1:] + values[:-1]) / 2
    return np.concatenate([[values[0] - (mid[0] - values[0])], mid,
                           [values[-1] + (values[-1] - mid[-1])]])


def plot_map(frame, path, x='speed', y='c', value='max_abs_roll_rad', lines=(), title=None):
    """Write the map of ``value`` over the inputs ``x`` and ``y`` of a results DataFrame to
    ``path`` (.png at 200 dpi, .pdf or .svg).

    ``lines``: (label, x values, y values) drawn over the map (a line each, in the style's
    colours).  Needs at least two distinct values of each input (ValueError otherwise).
    """
    from matplotlib import colors
    xs, ys = np.unique(frame[x]), np.unique(frame[y])
    if len(xs) < 2 or len(ys) < 2:
        raise ValueError(f'a map needs at least two values of {x} and of {y}')
    grid = frame.pivot_table(index=y, columns=x, values=value, aggfunc='max')
    fell = frame.pivot_table(index=y, columns=x, values='fell', aggfunc='max')
    c = plotting.COLORS
    with plotting.style():
        fig = plotting.figure(8.0, 4.8)
        ax = fig.add_subplot()
        norm = (colors.LogNorm(vmin=0.01, vmax=np.pi / 4) if value == 'max_abs_roll_rad'
                else None)
        mesh = ax.pcolormesh(_edges(xs), _edges(ys), grid.values, shading='flat', norm=norm,
                             cmap='viridis')
        fig.colorbar(mesh, ax=ax, label=LABELS.get(value, value))
        sx, sy = np.meshgrid(xs, ys)
        mask = fell.values.astype(bool)
        ax.plot(sx[mask], sy[mask], 'X', color='black', mec='white', mew=0.8, ms=6,
                label='fell', ls='')
        for (label, lx, ly), color in zip(lines, (c['vermillion'], c['orange'], c['sky'])):
            ax.plot(lx, ly, '-o', color=color, ms=3, label=label)
        ax.set_xlim(_edges(xs)[0], _edges(xs)[-1])
        ax.set_ylim(_edges(ys)[0], _edges(ys)[-1])
        ax.set_xlabel(LABELS.get(x, x))
        ax.set_ylabel(LABELS.get(y, y))
        ax.set_title(title or f'{len(frame)} runs')
        ax.grid(False)
        fig.legend(loc='outside lower center', ncols=1 + len(lines))   # off the cells
        plotting.save(fig, path)
    return int(mask.sum())
