"""Self-stability of the upright bicycle: eigenvalues against speed (ROS-free).

``bicycle_sim eig --speeds START:STOP:STEP [--plot FILE.png] [--json] [--bicycle FILE]``
(:mod:`bicycle_sim.cli.eig`) shows these results.

The eigenvalues at each speed are those of the model's exact linearisation
(:meth:`bicycle_sim.dynamics.simulator.Simulator.eigenvalues`, complex-step differentiation of
the nonlinear model) about the upright, straight-ahead state, state (roll, steer, roll_rate,
steer_rate).  The weave speed (the weave pair's real part crosses zero to negative) and the
capsize speed (a real eigenvalue crosses zero to positive, a root of det(J)) are found by
Brent's method (:func:`bicycle_sim.dynamics.linearisation.critical_speeds`) inside [START,
STOP]; the bicycle is self-stable between them.  The plot follows Meijaard et al. (2007)
Fig. 3: real parts (solid) and imaginary parts (dashed) against speed, the stable range shaded.

:func:`analyze` returns the result as a dict (also the ``--json`` output, see its docstring).
"""

import os

import numpy as np

__all__ = ['ROOT_GRID', 'analyze', 'format_text', 'plot']

#: Bracketing grid of the root finding: this many points over [START, STOP].
ROOT_GRID = 201


def analyze(parameters=None, speeds=None):
    """Eigenvalues against speed and the weave and capsize speeds.

    ``parameters``: a parameter file path (None: the benchmark bicycle) or a mapping accepted
    by :func:`bicycle_sim.dynamics.parameters.load_parameters`; ``speeds`` [m/s], increasing
    (default 0 to 10 in steps of 0.01).  Returns a JSON-ready dict:

    ``parameters``  the file (or None for the benchmark bicycle, ``'mapping'`` for a dict);
    ``speeds``      list of n speeds [m/s];
    ``eigenvalues`` n lists of 4 ``[real, imag]`` pairs [1/s], each sorted by real then
                    imaginary part;
    ``weave_speed``, ``capsize_speed``  [m/s] found in [speeds[0], speeds[-1]], or None;
    ``stable``      n booleans: all real parts < 0.
    """
    from bicycle_sim.dynamics import linearisation as linear
    from bicycle_sim.dynamics.simulator import Simulator
    speeds = np.arange(0.0, 10.0 + 5e-3, 0.01) if speeds is None else np.asarray(
        speeds, dtype=float)
    if speeds.ndim != 1 or len(speeds) < 2 or not np.all(np.isfinite(speeds)) or np.any(
            np.diff(speeds) <= 0):
        raise ValueError('speeds must be at least 2 finite, strictly increasing numbers')
    sim = Simulator(parameters)

    memo = {}   # the root finding evaluates weave and det on the same grid

    def eig(v):
        v = float(v)
        if v not in memo:
            memo[v] = sim.eigenvalues(v)
        return memo[v]

    values = np.array([eig(v) for v in speeds])
    critical = linear.critical_speeds(eig, np.linspace(speeds[0], speeds[-1], ROOT_GRID))
    if parameters is None or isinstance(parameters, (str, os.PathLike)):
        source = None if parameters is None else str(parameters)
    else:
        source = 'mapping'
    return {
        'parameters': source,
        'speeds': speeds.tolist(),
        'eigenvalues': [[[z.real, z.imag] for z in row] for row in values],
        'weave_speed': critical['weave_speed'],
        'capsize_speed': critical['capsize_speed'],
        'stable': [bool(np.all(row.real < 0)) for row in values],
    }


def _complex(result):
    return np.array([[complex(re, im) for re, im in row] for row in result['eigenvalues']])


def format_text(result):
    """A short human-readable summary of an :func:`analyze` result."""
    speeds = result['speeds']
    name = result['parameters'] or 'the benchmark bicycle'

    def show(value):
        return 'not found' if value is None else f'{value:.6f} m/s'

    lines = [f'{name}: eigenvalues at {len(speeds)} speeds {speeds[0]:g} to {speeds[-1]:g} '
             f'm/s',
             f'weave speed {show(result["weave_speed"])}, capsize speed '
             f'{show(result["capsize_speed"])} (searched in [{speeds[0]:g}, {speeds[-1]:g}] '
             f'm/s)']
    if result['weave_speed'] is not None and result['capsize_speed'] is not None:
        lines.append(f'self-stable from {result["weave_speed"]:.4f} to '
                     f'{result["capsize_speed"]:.4f} m/s')
    values = _complex(result)
    grid = np.linspace(0, len(speeds) - 1, min(len(speeds), 6))
    marks = sorted({0, len(speeds) - 1} | {int(i) for i in grid})
    for i in marks:
        eig = ', '.join(f'{z.real:.4f}{z.imag:+.4f}j' if z.imag else f'{z.real:.4f}'
                        for z in values[i])
        lines.append(f'  v = {speeds[i]:7.3f} m/s: {eig}')
    return '\n'.join(lines)


def plot(result, path):
    """Write the eigenvalue plot (Meijaard et al. 2007 Fig. 3 style) to a PNG file ``path``.

    ValueError naming the file when it cannot be written.
    """
    import matplotlib
    matplotlib.use('Agg')
    from matplotlib.figure import Figure

    speeds = np.array(result['speeds'])
    values = _complex(result)
    # Sorted values are continuous in speed: sorted real parts (solid) and the positive
    # imaginary parts, largest first (dashed, blank where the eigenvalues are real).
    real = np.sort(values.real, axis=1)
    imag = -np.sort(-np.abs(values.imag), axis=1)[:, ::2]
    imag[imag < 1e-9] = np.nan
    fig = Figure(figsize=(7.0, 4.5), dpi=120)
    ax = fig.add_subplot()
    for k in range(real.shape[1]):
        ax.plot(speeds, real[:, k], color='tab:blue', lw=1.5,
                label='real part' if k == 0 else None)
    for k in range(imag.shape[1]):
        ax.plot(speeds, imag[:, k], color='tab:orange', lw=1.5, ls='--',
                label='imaginary part' if k == 0 else None)
    weave, capsize = result['weave_speed'], result['capsize_speed']
    if weave is not None and capsize is not None:
        ax.axvspan(weave, capsize, color='0.9', zorder=0,
                   label=f'self-stable {weave:.3f} to {capsize:.3f} m/s')
    for value, label in ((weave, 'v_w'), (capsize, 'v_c')):
        if value is not None:
            ax.axvline(value, color='0.4', lw=0.8, ls=':')
            ax.annotate(label, (value, 1.0), xycoords=('data', 'axes fraction'),
                        xytext=(2, -12), textcoords='offset points', fontsize=9)
    ax.axhline(0.0, color='k', lw=0.8)
    low = np.nanpercentile(real, 5)
    high = float(np.nanmax(imag)) if np.any(np.isfinite(imag)) else 10.0
    ax.set_ylim(max(-10.0, low - 1.0), max(10.0, high))
    ax.set_xlim(speeds[0], speeds[-1])
    ax.set_xlabel('speed v [m/s]')
    ax.set_ylabel('eigenvalue parts [1/s]')
    ax.set_title('Upright bicycle: eigenvalues against speed'
                 + (f' ({os.path.basename(result["parameters"])})'
                    if result['parameters'] not in (None, 'mapping') else ''))
    ax.legend(loc='lower left', fontsize=8)
    ax.grid(True, lw=0.3)
    fig.tight_layout()
    try:
        fig.savefig(path, format='png')
    except OSError as exc:
        raise ValueError(f'cannot write {path}: {exc.strerror or exc}') from None
