"""The shipped bicycles side by side: geometry, weave and capsize speeds, self-stable band.

``bicycle_sim bicycles [--bicycle NAME ...] [--speeds START:STOP:STEP] [--json] [--plot
FILE.png]`` (:mod:`bicycle_sim.cli.bicycles`) shows these results.  For each bicycle (a
shipped name, :func:`bicycle_sim.dynamics.parameters.shipped_bicycles`, or a parameter file)
:func:`describe` gives its mass, wheelbase, trail, head angle and wheel radii
(:func:`bicycle_sim.dynamics.measured.geometry`), its rider (the file's ``# rider:`` line,
:func:`bicycle_sim.dynamics.measured.file_header`) and its weave and capsize speeds and
self-stable band from the model's exact linearisation: the state matrix
A(v) = [[0, I], [S0 + v^2 S2, v D1]] of the linearised Carvallo-Whipple bicycle (Meijaard et
al. 2007, eq. 2) from the complex-step Jacobians of the nonlinear model at 0 and 1 m/s
(:meth:`bicycle_sim.Simulator.linear_model`), checked against a third at
:data:`CHECK_SPEED` to :data:`CHECK_TOLERANCE`; the weave and capsize speeds by Brent's
method bracketed on the speed grid
(:func:`bicycle_sim.dynamics.linearisation.critical_speeds`), the band's ends (where the
largest real part changes sign) likewise, each to :data:`XTOL`.

:func:`plot` draws the real parts of the eigenvalues against speed of a few bicycles side by
side; :func:`plot_speeds` the weave and capsize speeds of many (the README's figure).
"""

import math
import os

import numpy as np

__all__ = ['DEFAULT_PLOT', 'DEFAULT_SPEEDS', 'MAX_PLOTTED', 'catalogue', 'describe',
           'format_text', 'parse_speeds', 'plot', 'plot_speeds', 'self_stable',
           'state_matrix_function']

#: The bicycles ``--plot`` draws when none is chosen.
DEFAULT_PLOT = ('benchmark', 'browser_jason', 'stratos_jason', 'gyro_child')
#: Most bicycles drawn side by side.
MAX_PLOTTED = 6
#: The speeds (START:STOP:STEP) [m/s] searched by default: every shipped bicycle's
#: self-stable band ends below 12 m/s (rigid_jason's at 10.14).
DEFAULT_SPEEDS = '0:12:0.05'
#: Largest STOP [m/s] and most speeds of a speed grid.
MAX_SPEED, MAX_SPEEDS = 100.0, 100001
#: Speed [m/s] of the third linearisation that checks the form of A(v), and the largest
#: |A(CHECK_SPEED) - form| allowed relative to 1 + max |A(CHECK_SPEED)|.
CHECK_SPEED, CHECK_TOLERANCE = 5.0, 1e-9
#: Tolerance [m/s] of the speeds found by root finding.
XTOL = 1e-13


def parse_speeds(text):
    """The speeds START, START + STEP, ... <= STOP of ``START:STOP:STEP`` [m/s] (STOP
    included when on the grid, to 1e-9 of a step); ValueError naming what is wrong.  Needs
    0 <= START < STOP <= :data:`MAX_SPEED`, STEP > 0, 2 to :data:`MAX_SPEEDS` speeds."""
    parts = str(text).split(':')
    try:
        start, stop, step = (float(part) for part in parts) if len(parts) == 3 else ()
    except ValueError:
        start = None
    if start is None or not all(map(math.isfinite, (start, stop, step))):
        raise ValueError(f'{text!r} is not START:STOP:STEP (three finite numbers, e.g. '
                         f'{DEFAULT_SPEEDS})')
    count = math.floor((stop - start) / step + 1e-9) + 1 if step > 0 else 0
    if not (0.0 <= start < stop <= MAX_SPEED and step > 0 and 2 <= count <= MAX_SPEEDS):
        raise ValueError(f'{text!r}: need 0 <= START < STOP <= {MAX_SPEED:g} m/s, STEP > 0 '
                         f'and 2 to {MAX_SPEEDS} speeds')
    return start + step * np.arange(count)


def state_matrix_function(sim):
    """A(v) of a :class:`~bicycle_sim.Simulator`'s bicycle from its exact linearisations at 0
    and 1 m/s (see the module docstring); ValueError when the one at :data:`CHECK_SPEED`
    differs from the form by more than :data:`CHECK_TOLERANCE`."""
    A0, A1 = (sim.linear_model(v)[0] for v in (0.0, 1.0))
    S0, S2, D1 = A0[2:, :2], A1[2:, :2] - A0[2:, :2], A1[2:, 2:]

    def matrix(speed):
        A = np.zeros((4, 4))
        A[0, 2] = A[1, 3] = 1.0
        A[2:, :2], A[2:, 2:] = S0 + speed * speed * S2, speed * D1
        return A

    exact = sim.linear_model(CHECK_SPEED)[0]
    error = float(np.max(np.abs(exact - matrix(CHECK_SPEED))))
    if not error <= CHECK_TOLERANCE * (1.0 + float(np.max(np.abs(exact)))):
        raise ValueError(f'the linearisation at {CHECK_SPEED:g} m/s differs from the form '
                         f'S0 + v^2 S2, v D1 by {error:.3g}')
    return matrix


def self_stable(matrix, grid):
    """{'weave_speed', 'capsize_speed' (None if not found), 'stable_intervals' ([from, to]
    where every real part is negative, cut at the grid's ends)} of A(v) = ``matrix(v)``."""
    from bicycle_sim.dynamics.linearisation import critical_speeds, sorted_eigenvalues
    from bicycle_sim.dynamics.stability import stable_intervals
    memo = {}

    def eig(v):
        v = float(v)
        if v not in memo:
            memo[v] = sorted_eigenvalues(matrix(v))
        return memo[v]

    def margin(v):
        return float(np.max(eig(v).real))

    result = critical_speeds(eig, grid, xtol=XTOL)
    result['stable_intervals'] = stable_intervals(margin, grid)
    return result


def _rider(path):
    """The rider of a parameter file: the first word of its ``# rider:`` line, None if none,
    '?' if the file does not say."""
    from bicycle_sim.dynamics.measured import file_header
    text = file_header(path).get('rider')
    if text is None:
        return '?'
    word = text.split()[0] if text.split() else '?'
    return None if word == 'none' else word


def describe(bicycle, speeds=DEFAULT_SPEEDS):
    """Geometry and self-stability of one bicycle (a shipped name or a parameter file).

    ``speeds``: ``START:STOP:STEP`` [m/s] (:func:`parse_speeds`), the grid the eigenvalues
    are given on and the critical speeds bracketed on.  Returns a JSON-ready dict: ``name``,
    ``file``, ``rider`` (None: no rider; '?': the file does not say), the
    :func:`~bicycle_sim.dynamics.measured.geometry` numbers, ``weave_speed``,
    ``capsize_speed`` [m/s] (None where not found in the range), ``stable_intervals``
    ([from, to] [m/s] where every real part is negative, cut at the range's ends), and
    ``speeds`` with ``real_parts`` (the four real parts at each, sorted, 1/s).
    """
    from bicycle_sim.dynamics.measured import geometry
    from bicycle_sim.dynamics.parameters import bicycle_path
    from bicycle_sim.dynamics.simulator import Simulator
    grid = parse_speeds(speeds)
    path = bicycle_path(bicycle)
    sim = Simulator(str(path))
    matrix = state_matrix_function(sim)
    result = self_stable(matrix, grid)
    real = np.sort(np.linalg.eigvals(np.array([matrix(v) for v in grid])).real, axis=1)
    name = os.fspath(bicycle)
    return dict(
        name=os.path.splitext(os.path.basename(name))[0] if os.sep in name else name,
        file=str(path), rider=_rider(path), **geometry(sim.parameters),
        weave_speed=result['weave_speed'], capsize_speed=result['capsize_speed'],
        stable_intervals=result['stable_intervals'], speeds=grid.tolist(),
        real_parts=real.tolist())


def catalogue(bicycles=None, speeds=DEFAULT_SPEEDS):
    """:func:`describe` of each bicycle (None: every shipped one), as {'bicycles': [...],
    'speeds': {'start', 'stop', 'count'}}."""
    from bicycle_sim.dynamics.parameters import shipped_bicycles
    names = shipped_bicycles() if bicycles is None else list(bicycles)
    grid = parse_speeds(speeds)
    return {'bicycles': [describe(name, speeds) for name in names],
            'speeds': {'start': float(grid[0]), 'stop': float(grid[-1]), 'count': len(grid)}}


def _speed(value):
    return '-' if value is None else f'{value:.3f}'


def band_text(entry, stop):
    """The self-stable band as text: ``4.292-6.024``, ``6.1-10+`` (stable at the range's
    end), ``none``."""
    parts = []
    for low, high in entry['stable_intervals']:
        parts.append(f'{low:.3f}-' + (f'{high:g}+' if high >= stop else f'{high:.3f}'))
    return ', '.join(parts) or 'none'


COLUMNS = (('bicycle', 22), ('rider', 8), ('mass', 6), ('w', 6), ('c', 6), ('head', 5),
           ('rR', 6), ('rF', 6), ('weave', 6), ('capsize', 7))


def format_text(result):
    """The table of a :func:`catalogue` result, one bicycle a line."""
    stop = result['speeds']['stop']
    head = ' '.join(name.ljust(width) if i < 2 else name.rjust(width)
                    for i, (name, width) in enumerate(COLUMNS)) + '  self-stable'
    units = ' '.join(unit.ljust(width) if i < 2 else unit.rjust(width) for i, (unit, width) in
                     enumerate(zip(('', '', 'kg', 'm', 'm', 'deg', 'm', 'm', 'm/s', 'm/s'),
                                   (w for _, w in COLUMNS)))) + '  m/s'
    lines = [head, units]
    for entry in result['bicycles']:
        rider = '-' if entry['rider'] is None else entry['rider']
        cells = (entry['name'], rider, f'{entry["mass"]:.2f}', f'{entry["wheelbase"]:.3f}',
                 f'{entry["trail"]:.3f}', f'{entry["head_angle"]:.1f}',
                 f'{entry["rear_wheel_radius"]:.3f}', f'{entry["front_wheel_radius"]:.3f}',
                 _speed(entry['weave_speed']), _speed(entry['capsize_speed']))
        lines.append(' '.join(cell.ljust(width) if i < 2 else cell.rjust(width)
                              for i, (cell, (_, width)) in enumerate(zip(cells, COLUMNS)))
                     + '  ' + band_text(entry, stop))
    speeds = result['speeds']
    lines.append(f'weave, capsize speeds and the self-stable band searched in '
                 f'[{speeds["start"]:g}, {speeds["stop"]:g}] m/s ({speeds["count"]} speeds); '
                 "'+': still stable at the end; head angle = 90 deg - steer axis tilt")
    return '\n'.join(lines)


def _save(fig, path):
    try:
        fig.savefig(path, format='png')
    except OSError as exc:
        raise ValueError(f'cannot write {path}: {exc.strerror or exc}') from None


def plot(result, path):
    """Write the real parts of the eigenvalues against speed of each bicycle of ``result``
    (at most :data:`MAX_PLOTTED`), side by side, to a PNG file ``path``; the self-stable band
    shaded.  ValueError when there are too many or the file cannot be written."""
    entries = result['bicycles']
    if not 1 <= len(entries) <= MAX_PLOTTED:
        raise ValueError(f'--plot draws 1 to {MAX_PLOTTED} bicycles side by side, got '
                         f'{len(entries)}; choose them with --bicycle NAME')
    import matplotlib
    matplotlib.use('Agg')
    from matplotlib.figure import Figure
    fig = Figure(figsize=(3.0 * len(entries) + 1.0, 4.2), dpi=120)
    axes = fig.subplots(1, len(entries), sharey=True, squeeze=False)[0]
    low = min(float(np.percentile(np.asarray(e['real_parts'])[:, 0], 20)) for e in entries)
    for ax, entry in zip(axes, entries):
        speeds, real = np.asarray(entry['speeds']), np.asarray(entry['real_parts'])
        for k in range(real.shape[1]):
            ax.plot(speeds, real[:, k], color='tab:blue', lw=1.4)
        for i, (a, b) in enumerate(entry['stable_intervals']):
            ax.axvspan(a, b, color='0.88', zorder=0, label='self-stable' if i == 0 else None)
        ax.axhline(0.0, color='k', lw=0.8)
        ax.set_xlim(speeds[0], speeds[-1])
        rider = '' if entry['rider'] in (None, '?') else f' + {entry["rider"]}'
        ax.set_title(f'{entry["name"]}{rider}', fontsize=10)
        ax.set_xlabel('speed v [m/s]')
        ax.text(0.97, 0.97, f'weave {_speed(entry["weave_speed"])}\ncapsize '
                f'{_speed(entry["capsize_speed"])} m/s', transform=ax.transAxes, fontsize=8,
                va='top', ha='right', bbox={'facecolor': 'white', 'edgecolor': '0.7'})
        ax.grid(True, lw=0.3)
    axes[0].set_ylabel('real parts of the eigenvalues [1/s]')
    axes[0].set_ylim(max(-20.0, low - 1.0), 10.0)
    if any(entry['stable_intervals'] for entry in entries):
        next(ax for ax, e in zip(axes, entries) if e['stable_intervals']).legend(
            loc='lower right', fontsize=8)
    fig.suptitle('Upright bicycles: real parts of the eigenvalues against speed', fontsize=11)
    fig.tight_layout()
    _save(fig, path)


def plot_speeds(result, path):
    """Write the weave and capsize speeds and the self-stable band of every bicycle of
    ``result``, one row each, to a PNG file ``path``."""
    import matplotlib
    matplotlib.use('Agg')
    from matplotlib.figure import Figure
    entries = result['bicycles']
    stop = result['speeds']['stop']
    fig = Figure(figsize=(7.5, 0.32 * len(entries) + 1.4), dpi=120)
    ax = fig.add_subplot()
    for row, entry in enumerate(entries):
        for i, (a, b) in enumerate(entry['stable_intervals']):
            ax.barh(row, b - a, left=a, height=0.6, color='0.8',
                    label='self-stable' if row == 0 and i == 0 else None)
        for key, marker, colour, label in (('weave_speed', 'o', 'tab:blue', 'weave speed'),
                                           ('capsize_speed', 's', 'tab:red', 'capsize speed')):
            if entry[key] is not None:
                ax.plot(entry[key], row, marker=marker, color=colour, ls='',
                        label=label if not any(e[key] is not None for e in entries[:row])
                        else None)
    names = [entry['name'] + ('' if entry['rider'] in (None, '?') else f' ({entry["rider"]})')
             for entry in entries]
    ax.set_yticks(range(len(entries)), names, fontsize=8)
    ax.invert_yaxis()
    ax.set_xlim(result['speeds']['start'], stop)
    ax.set_xlabel('speed v [m/s]')
    ax.set_title('Weave and capsize speeds of the shipped bicycles (exact linearisation)',
                 fontsize=10)
    ax.legend(loc='upper right', fontsize=8)
    ax.grid(True, axis='x', lw=0.3)
    fig.tight_layout()
    _save(fig, path)
