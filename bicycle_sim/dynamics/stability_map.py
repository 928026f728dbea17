"""Stability maps: weave and capsize speeds against one or two bicycle parameters (ROS-free).

``bicycle_sim stability-map --vary NAME=START:STOP:COUNT [--vary ...] --speeds
START:STOP:COUNT [--bicycle FILE] [--plot FILE.png] [--json]``
(:mod:`bicycle_sim.cli.stability_map`) shows these results; :func:`stability_map` computes
them.

For every parameter value (every pair, for two) the bicycle is the given one with that
parameter changed, in the form its file uses (benchmark names, Meijaard et al. 2007 Table 1,
for the default bicycle; Moore names for a Moore file).  Its upright, straight-ahead state
matrix A(v) is the model's exact (complex-step) linearisation
(:meth:`bicycle_sim.dynamics.simulator.Simulator.linear_model`), taken at v = 0 and v = 1 m/s
only: the linearised Carvallo-Whipple bicycle is M q'' + v C1 q' + (g K0 + v^2 K2) q = 0
(Meijaard et al. 2007, eq. 2), so

    A(v) = [[0, I], [S0 + v^2 S2, v D1]],   S0 = A(0)[2:, :2], S2 = A(1)[2:, :2] - S0,
                                            D1 = A(1)[2:, 2:]

exactly.  That form is checked at every point against a third exact linearisation, at
:data:`CHECK_SPEED` (to :data:`CHECK_TOLERANCE` relative; measured about 1e-16 on the
benchmark); a point that fails it is reported with the reason instead of numbers.  The weave
and capsize speeds are found as ``bicycle_sim eig`` finds them
(:func:`bicycle_sim.dynamics.linearisation.critical_speeds`: Brent's method bracketed on the
COUNT speeds), and the self-stable band, the speeds at which
every eigenvalue has a negative real part, from the sign changes of the largest real part on
the same grid, each end refined by Brent's method (the band is cut at the ends of the speed
range).

A parameter value for which the bicycle is not valid (a negative mass, no upright
configuration, ...: :func:`bicycle_sim.dynamics.parameters.load_parameters`) gives NaN
speeds (``null`` in JSON) and the reason in ``problems``; when no point is valid the map is
an error.
"""

from collections.abc import Mapping
import math
import os
import re

import numpy as np

from bicycle_sim.dynamics import linearisation as linear
from bicycle_sim.errors import BuildError, IntegrationError, ParameterError

__all__ = ['CHECK_SPEED', 'CHECK_TOLERANCE', 'LinearForm', 'MAX_POINTS', 'MAX_SPEEDS',
           'bicycle_values', 'critical', 'format_text', 'linear_form',
           'parameter_range', 'plot', 'speed_grid', 'stability_map']

#: Speed [m/s] of the third linearisation that checks the quadratic form of A(v).
CHECK_SPEED = 5.0
#: Largest allowed |A(CHECK_SPEED) - form| relative to 1 + max |A(CHECK_SPEED)|.
CHECK_TOLERANCE = 1e-9
#: Most parameter points of one map (a point costs about 15 ms) and speeds per point.
MAX_POINTS = 10201
MAX_SPEEDS = 10001
#: Largest speed [m/s] of the range, as the simulator's initial speeds.
MAX_SPEED = 1000.0
#: Tolerance [m/s] of every speed found by root finding.
XTOL = 1e-13


class LinearForm:
    """The speed dependence of the linearised bicycle: A(v) from S0, S2 and D1 (2x2 each)."""

    def __init__(self, S0, S2, D1):
        self.S0, self.S2, self.D1 = (np.array(m, dtype=float) for m in (S0, S2, D1))

    def state_matrix(self, speed):
        """The 4x4 state matrix of (roll, steer, roll_rate, steer_rate) at ``speed`` [m/s]."""
        A = np.zeros((4, 4))
        A[0, 2] = A[1, 3] = 1.0
        A[2:, :2] = self.S0 + speed * speed * self.S2
        A[2:, 2:] = speed * self.D1
        return A

    def eigenvalues(self, speed):
        """Eigenvalues at ``speed``, sorted by real then imaginary part."""
        return linear.sorted_eigenvalues(self.state_matrix(speed))


def linear_form(sim):
    """The :class:`LinearForm` of a :class:`~bicycle_sim.dynamics.simulator.Simulator`'s bicycle.

    From its exact linearisations at 0 and 1 m/s; raises ValueError when the one at
    :data:`CHECK_SPEED` differs from the form by more than :data:`CHECK_TOLERANCE`.
    """
    A0, A1 = (sim.linear_model(v)[0] for v in (0.0, 1.0))
    form = LinearForm(A0[2:, :2], A1[2:, :2] - A0[2:, :2], A1[2:, 2:])
    exact = sim.linear_model(CHECK_SPEED)[0]
    error = float(np.max(np.abs(exact - form.state_matrix(CHECK_SPEED))))
    if not error <= CHECK_TOLERANCE * (1.0 + float(np.max(np.abs(exact)))):
        raise ValueError(f'the linearisation at {CHECK_SPEED:g} m/s differs from the form '
                         f'S0 + v^2 S2, v D1 by {error:.3g}')
    return form


def critical(form, speeds):
    """Weave, capsize speeds and the self-stable band of a :class:`LinearForm`.

    ``speeds``: the bracketing grid (increasing).  Returns a dict: ``weave_speed``,
    ``capsize_speed`` [m/s] (None if not found in the range) and ``stable_intervals``, a list
    of [from, to] [m/s] where every eigenvalue's real part is negative (cut at the range's
    ends).
    """
    from scipy.optimize import brentq
    grid = [float(v) for v in speeds]
    # The grid's eigenvalues in one batched call (np.sort orders complex numbers by real,
    # then imaginary part, as sorted_eigenvalues does).
    stack = np.array([form.state_matrix(v) for v in grid])
    memo = dict(zip(grid, np.sort(np.linalg.eigvals(stack), axis=1)))

    def eig(v):
        v = float(v)
        if v not in memo:
            memo[v] = form.eigenvalues(v)
        return memo[v]

    def margin(v):
        return float(np.max(eig(v).real))

    result = linear.critical_speeds(eig, grid, xtol=XTOL)
    stable = [margin(v) < 0.0 for v in grid]
    intervals, start = [], grid[0] if stable[0] else None
    for i in range(len(grid) - 1):
        if stable[i] != stable[i + 1]:
            edge = brentq(margin, grid[i], grid[i + 1], xtol=XTOL, rtol=1e-15)
            if stable[i + 1]:
                start = edge
            else:
                intervals.append([start, edge])
    if start is not None and stable[-1]:
        intervals.append([start, grid[-1]])
    result['stable_intervals'] = intervals
    return result


def speed_grid(start, stop, count):
    """The COUNT speeds START..STOP [m/s]; ValueError unless 0 <= START < STOP <= 1000 and
    2 <= COUNT <= :data:`MAX_SPEEDS`."""
    if not (math.isfinite(start) and math.isfinite(stop) and 0.0 <= start < stop <= MAX_SPEED):
        raise ValueError(f'speeds {start:g}:{stop:g}: need 0 <= START < STOP <= '
                         f'{MAX_SPEED:g} m/s')
    if isinstance(count, bool) or int(count) != count or not 2 <= count <= MAX_SPEEDS:
        raise ValueError(f'speeds COUNT {count!r}: need an integer in [2, {MAX_SPEEDS}]')
    return np.linspace(float(start), float(stop), int(count))


def parameter_range(text):
    """Parse ``NAME=START:STOP:COUNT`` into (NAME, COUNT values START..STOP).

    COUNT is an integer >= 1 (1: START alone, and STOP must equal START); START and STOP
    finite numbers, START != STOP for COUNT > 1.  ValueError naming what is wrong.  Whether
    NAME is a parameter of the bicycle is checked by :func:`stability_map`.
    """
    match = re.fullmatch(r'\s*([A-Za-z_][A-Za-z0-9_]*)\s*=\s*([^:]+):([^:]+):([^:]+)', text)
    if not match:
        raise ValueError(f'{text!r} is not NAME=START:STOP:COUNT (e.g. c=0.0:0.2:41)')
    name, *parts = match.groups()
    try:
        start, stop = float(parts[0]), float(parts[1])
        count = int(parts[2])
    except ValueError:
        raise ValueError(f'{text!r}: START and STOP must be numbers and COUNT an integer') \
            from None
    if not (math.isfinite(start) and math.isfinite(stop)):
        raise ValueError(f'{text!r}: START and STOP must be finite')
    if count < 1 or (count == 1) != (start == stop):
        raise ValueError(f'{text!r}: COUNT must be >= 2 with START != STOP, or 1 with '
                         'START == STOP')
    return name, np.linspace(start, stop, count)


def bicycle_values(parameters=None):
    """Return (parameterisation, {name: value}) of a bicycle in the form of its source.

    ``parameters``: None (the benchmark bicycle), a parameter file or a mapping, as
    :func:`bicycle_sim.dynamics.parameters.load_parameters` takes them (which validates
    them first: ParameterError).
    """
    from pathlib import Path
    from bicycle_sim.dynamics import parameters as params
    from bicycle_sim.dynamics.tables import guess_parameterisation, NAMES
    from bicycle_sim.dynamics.yaml_files import read_yaml
    params.load_parameters(parameters)
    if isinstance(parameters, Mapping):
        content = parameters
    else:
        path = params.default_parameter_file() if parameters is None else parameters
        content = read_yaml(Path(path))[0]
    if 'parameters' in content or 'parameterisation' in content:
        form, values = content['parameterisation'], content['parameters']
    else:
        form, values = guess_parameterisation(content), content
    return form, {name: float(values[name]) for name in NAMES[form]}


def _point(values, form, speeds):
    """critical() of one bicycle, or a dict with its problem instead."""
    from bicycle_sim.dynamics.simulator import Simulator
    try:
        model = linear_form(Simulator({'parameterisation': form, 'parameters': values}))
    except ParameterError as exc:
        return {'problem': '; '.join(exc.problems)}
    except BuildError:   # not the bicycle's fault: no point can be computed
        raise
    except (IntegrationError, ValueError, RuntimeError) as exc:   # no linearisation
        return {'problem': str(exc)}
    return critical(model, speeds)


def _checked_vary(vary, form):
    """[(name, values array)] of ``vary`` (a mapping or pairs); ValueError naming a problem."""
    from bicycle_sim.dynamics.tables import NAMES
    pairs = list(vary.items()) if isinstance(vary, Mapping) else list(vary)
    allowed = NAMES[form]
    if not 1 <= len(pairs) <= 2:
        raise ValueError(f'vary one or two parameters, not {len(pairs)}')
    out = []
    for name, values in pairs:
        if name not in allowed:
            raise ValueError(f'{name!r} is not a parameter of this bicycle ({form} form); '
                             f'allowed: {", ".join(allowed)}')
        if any(name == other for other, _ in out):
            raise ValueError(f'{name!r} is varied twice; vary two different parameters')
        values = np.atleast_1d(np.asarray(values, dtype=float))
        if values.ndim != 1 or not np.all(np.isfinite(values)):
            raise ValueError(f'the values of {name!r} must be finite numbers')
        out.append((name, values))
    points = math.prod(len(values) for _, values in out)
    if points > MAX_POINTS:
        raise ValueError(f'the map has {points} points, more than {MAX_POINTS}')
    return out


def stability_map(vary, parameters=None, speeds=(0.0, 10.0, 201)):
    """Weave and capsize speeds and the self-stable band against one or two parameters.

    ``vary``: a mapping (or pairs) of one or two parameter names of the bicycle's form to
    their values; ``parameters``: the bicycle (None: the benchmark), as
    :func:`bicycle_sim.dynamics.parameters.load_parameters` takes it; ``speeds``: (START,
    STOP, COUNT) of the speed grid [m/s].  Returns a JSON-ready dict (NumPy arrays shaped
    like the parameter grid, NaN where a point is not valid):

    ``parameters`` the file (None for the benchmark bicycle, ``'mapping'`` for a mapping);
    ``parameterisation``; ``vary`` [{name, values}]; ``speeds`` {start, stop, count};
    ``weave_speed``, ``capsize_speed`` [m/s]; ``stable_from``, ``stable_to`` [m/s] the first
    self-stable interval; ``stable_width`` [m/s] the total width of the self-stable speeds;
    ``stable_intervals`` nested lists of [from, to]; ``problems`` nested lists of None or the
    reason a point is not valid; ``bicycle`` the same numbers for the bicycle itself.
    """
    form, own = bicycle_values(parameters)
    pairs = _checked_vary(vary, form)
    grid = speed_grid(*speeds)
    mine = _point(own, form, grid)   # first: a build failure shows at once
    shape = tuple(len(values) for _, values in pairs)
    keys = ('weave_speed', 'capsize_speed', 'stable_from', 'stable_to', 'stable_width')
    arrays = {key: np.full(shape, np.nan) for key in keys}
    intervals = np.empty(shape, dtype=object)
    problems = np.empty(shape, dtype=object)
    for index in np.ndindex(*shape):
        values = dict(own)
        values.update({name: float(v[i]) for (name, v), i in zip(pairs, index)})
        point = _point(values, form, grid)
        problems[index] = point.get('problem')
        intervals[index] = point.get('stable_intervals', [])
        for key, value in _numbers(point).items():
            arrays[key][index] = value
    if all(problem is not None for problem in problems.flat):
        raise ValueError(f'no point of the map is a valid bicycle: {problems.flat[0]}')
    if parameters is None or isinstance(parameters, (str, os.PathLike)):
        source = None if parameters is None else str(parameters)
    else:
        source = 'mapping'
    return {
        'parameters': source, 'parameterisation': form,
        'vary': [{'name': name, 'values': values} for name, values in pairs],
        'speeds': {'start': float(grid[0]), 'stop': float(grid[-1]), 'count': len(grid)},
        **arrays,
        'stable_intervals': intervals.tolist(), 'problems': problems.tolist(),
        'bicycle': {'values': {name: own[name] for name, _ in pairs}, **_numbers(mine),
                    'stable_intervals': mine.get('stable_intervals', [])},
    }


def _numbers(point):
    """The numbers of a :func:`critical` result (NaN where missing)."""
    intervals = point.get('stable_intervals') or []
    out = {key: math.nan if point.get(key) is None else point[key]
           for key in ('weave_speed', 'capsize_speed')}
    if 'problem' in point:
        return dict(out, stable_from=math.nan, stable_to=math.nan, stable_width=math.nan)
    first = intervals[0] if intervals else (math.nan, math.nan)
    return dict(out, stable_from=first[0], stable_to=first[1],
                stable_width=float(sum(b - a for a, b in intervals)))


def _speed(value):
    return 'none' if value is None or not math.isfinite(value) else f'{value:.4f} m/s'


def format_text(result):
    """A human-readable summary of a :func:`stability_map` result."""
    names = [entry['name'] for entry in result['vary']]
    speeds = result['speeds']
    bike = result['bicycle']
    own = ', '.join(f'{name} = {bike["values"][name]:g}' for name in names)
    lines = [f'{result["parameters"] or "the benchmark bicycle"}: stability against '
             f'{" and ".join(names)} at {speeds["count"]} speeds {speeds["start"]:g} to '
             f'{speeds["stop"]:g} m/s',
             f'the bicycle itself ({own}): weave {_speed(bike["weave_speed"])}, capsize '
             f'{_speed(bike["capsize_speed"])}, self-stable band '
             f'{_band(bike["stable_intervals"])}']
    problems = [p for p in np.asarray(result['problems'], dtype=object).flat if p is not None]
    if len(names) == 1:
        values = result['vary'][0]['values']
        for i, value in enumerate(values):
            problem = result['problems'][i]
            text = f'not a valid bicycle: {problem}' if problem else (
                f'weave {_speed(result["weave_speed"][i])}, capsize '
                f'{_speed(result["capsize_speed"][i])}, self-stable '
                f'{_band(result["stable_intervals"][i])}')
            lines.append(f'  {names[0]} = {value:<10.6g} {text}')
    else:
        width = np.asarray(result['stable_width'], dtype=float)
        shape = 'x'.join(str(n) for n in width.shape)
        lines.append(f'{shape} points; self-stable band width {np.nanmin(width):.4f} to '
                     f'{np.nanmax(width):.4f} m/s; stable at some speed at '
                     f'{int(np.sum(width > 0))} points (--json for every point)')
    if problems:
        lines.append(f'{len(problems)} point(s) not a valid bicycle, e.g.: {problems[0]}')
    return '\n'.join(lines)


def _band(intervals):
    if not intervals:
        return 'none'
    return ', '.join(f'{a:.4f} to {b:.4f} m/s' for a, b in intervals)


def _axis_label(result, name):
    from bicycle_sim.dynamics.tables import DESCRIPTIONS
    unit = re.search(r'\[([^\]]*)\]\s*$', DESCRIPTIONS[result['parameterisation']][name])
    return f'{name} [{unit.group(1)}]' if unit else name


def plot(result, path):
    """Write the map to a PNG file ``path``: for one parameter the weave and capsize speeds
    and the shaded self-stable band against it; for two, the band's width as colour with the
    weave speed's contours.  ValueError naming the file when it cannot be written."""
    import matplotlib
    matplotlib.use('Agg')
    from matplotlib.figure import Figure
    fig = Figure(figsize=(7.0, 4.8), dpi=120)
    ax = fig.add_subplot()
    (_plot_one if len(result['vary']) == 1 else _plot_two)(fig, ax, result)
    source = result['parameters']
    ax.set_title('Self-stability of the upright bicycle'
                 + (f' ({os.path.basename(source)})' if source not in (None, 'mapping')
                    else ''))
    fig.tight_layout()
    try:
        fig.savefig(path, format='png')
    except OSError as exc:
        raise ValueError(f'cannot write {path}: {exc.strerror or exc}') from None


def _plot_one(fig, ax, result):
    name = result['vary'][0]['name']
    x = np.asarray(result['vary'][0]['values'], dtype=float)
    count = max((len(band) for band in result['stable_intervals']), default=0)
    for k in range(count):
        lo, hi = (np.array([band[k][end] if len(band) > k else np.nan
                            for band in result['stable_intervals']]) for end in (0, 1))
        ax.fill_between(x, lo, hi, where=np.isfinite(lo), color='0.85', lw=0,
                        label='self-stable' if k == 0 else None)
    ax.plot(x, np.asarray(result['weave_speed'], dtype=float), color='tab:blue', lw=1.6,
            label='weave speed')
    ax.plot(x, np.asarray(result['capsize_speed'], dtype=float), color='tab:red', lw=1.6,
            label='capsize speed')
    ax.axvline(result['bicycle']['values'][name], color='0.3', lw=0.8, ls=':',
               label=f'the bicycle ({name} = {result["bicycle"]["values"][name]:g})')
    ax.set_xlim(x.min(), x.max())
    ax.set_ylim(result['speeds']['start'], result['speeds']['stop'])
    ax.set_xlabel(_axis_label(result, name))
    ax.set_ylabel('speed v [m/s]')
    ax.legend(loc='upper left', fontsize=8)
    ax.grid(True, lw=0.3)


def _plot_two(fig, ax, result):
    (a, b) = result['vary']
    x, y = (np.asarray(entry['values'], dtype=float) for entry in (a, b))
    width = np.asarray(result['stable_width'], dtype=float)
    mesh = ax.pcolormesh(x, y, width.T, shading='nearest', cmap='viridis')
    fig.colorbar(mesh, ax=ax, label='width of the self-stable band [m/s]')
    weave = np.asarray(result['weave_speed'], dtype=float)
    if len(x) > 1 and len(y) > 1 and np.sum(np.isfinite(weave)) > 3:
        lines = ax.contour(x, y, weave.T, colors='white', linewidths=0.7)
        ax.clabel(lines, fontsize=7, fmt='%.1f')
    own = result['bicycle']['values']
    ax.plot(own[a['name']], own[b['name']], marker='+', color='red', ms=10, mew=1.5, ls='',
            label='the bicycle (white: weave speed [m/s])')
    ax.set_xlabel(_axis_label(result, a['name']))
    ax.set_ylabel(_axis_label(result, b['name']))
    ax.legend(loc='upper right', fontsize=8)
