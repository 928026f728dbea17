"""Stability maps: weave and capsize speeds against one or two bicycle parameters (ROS-free).

``bicycle_sim stability-map --vary NAME=START:STOP:COUNT [--vary ...] --speeds
START:STOP:STEP [--bicycle FILE] [--plot FILE] [--json]``
(:mod:`bicycle_sim.cli.stability_map`) shows these results; :func:`stability_map` computes
them.

For every parameter value (every pair, for two) the bicycle is the given one with that
parameter changed, in the form its file uses (benchmark names, Meijaard et al. 2007 Table 1,
for the default bicycle; Moore names for a Moore file), and its weave and capsize speeds and
self-stable band are those of :func:`bicycle_sim.dynamics.stability.self_stability` (the
exact linearisation's quadratic form in the speed, checked at every point; Brent's method
bracketed on the speed grid), as ``bicycle_sim eig`` finds them.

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

from bicycle_sim.dynamics.stability import (  # noqa: F401 (the names of this module before)
    CHECK_SPEED, CHECK_TOLERANCE, checked_speeds, critical, DEFAULT_SPEEDS, linear_form,
    LinearForm, MAX_SPEED, speed_range, XTOL)
from bicycle_sim.errors import BuildError, IntegrationError, ParameterError

__all__ = ['DEFAULT_SPEEDS', 'MAX_POINTS', 'MAX_SPEEDS', 'bicycle_values', 'format_text',
           'parameter_range', 'plot', 'stability_map']

#: Most parameter points of one map (a point costs about 15 ms) and speeds per point.
MAX_POINTS = 10201
MAX_SPEEDS = 10001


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
    from bicycle_sim.dynamics import parameters as params
    from bicycle_sim.dynamics.tables import guess_parameterisation, NAMES
    from bicycle_sim.dynamics.yaml_files import read_yaml
    params.load_parameters(parameters)
    if isinstance(parameters, Mapping):
        content = parameters
    else:
        path = (params.default_parameter_file() if parameters is None
                else params.bicycle_path(parameters))   # a path, or a shipped name
        content = read_yaml(path)[0]
    if 'parameters' in content or 'parameterisation' in content:
        form, values = content['parameterisation'], content['parameters']
    else:
        form, values = guess_parameterisation(content), content
    return form, {name: float(values[name]) for name in NAMES[form]}


def _point(values, form, speeds):
    """:func:`~bicycle_sim.dynamics.stability.self_stability` of one bicycle as a dict, or a
    dict with its problem instead."""
    from bicycle_sim.dynamics.stability import self_stability
    try:
        found = self_stability({'parameterisation': form, 'parameters': values}, speeds)
    except ParameterError as exc:
        return {'problem': '; '.join(exc.problems)}
    except BuildError:   # not the bicycle's fault: no point can be computed
        raise
    except (IntegrationError, ValueError, RuntimeError) as exc:   # no linearisation
        return {'problem': str(exc)}
    return {'weave_speed': found.weave_speed, 'capsize_speed': found.capsize_speed,
            'stable_intervals': [list(band) for band in found.stable_intervals]}


def _checked_vary(vary, form):
    """[(name, values array)] of ``vary`` (a mapping or pairs); ValueError naming a problem."""
    from bicycle_sim.dynamics.aliases import alias_hint
    from bicycle_sim.dynamics.tables import NAMES
    pairs = list(vary.items()) if isinstance(vary, Mapping) else list(vary)
    allowed = NAMES[form]
    if not 1 <= len(pairs) <= 2:
        raise ValueError(f'vary one or two parameters, not {len(pairs)}')
    out = []
    for name, values in pairs:
        if name not in allowed:
            hint = alias_hint(name, form)
            raise ValueError(f'{name!r} is not a parameter of this bicycle ({form} form)'
                             f'{": " + hint if hint else ""}; allowed: {", ".join(allowed)}')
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


def stability_map(vary, parameters=None, speeds=None):
    """Weave and capsize speeds and the self-stable band against one or two parameters.

    ``vary``: a mapping (or pairs) of one or two parameter names of the bicycle's form to
    their values; ``parameters``: the bicycle (None: the benchmark), as
    :func:`bicycle_sim.dynamics.parameters.load_parameters` takes it; ``speeds``: the
    increasing speed grid [m/s] (None: 0 to 10 by 0.05, ``speed_range(DEFAULT_SPEEDS)``;
    at most :data:`MAX_SPEEDS`).  Returns a JSON-ready dict (NumPy arrays shaped
    like the parameter grid, NaN where a point is not valid):

    ``parameters`` the file (None for the benchmark bicycle, ``'mapping'`` for a mapping);
    ``parameterisation``; ``vary`` [{name, values}]; ``speeds`` {start, stop, step, count};
    ``weave_speed``, ``capsize_speed`` [m/s]; ``stable_from``, ``stable_to`` [m/s] the first
    self-stable interval; ``stable_width`` [m/s] the total width of the self-stable speeds;
    ``stable_intervals`` nested lists of [from, to]; ``problems`` nested lists of None or the
    reason a point is not valid; ``bicycle`` the same numbers for the bicycle itself.
    """
    form, own = bicycle_values(parameters)
    pairs = _checked_vary(vary, form)
    grid = checked_speeds(speeds)
    if len(grid) > MAX_SPEEDS:
        raise ValueError(f'a map takes 2 to {MAX_SPEEDS} speeds, got {len(grid)}')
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
        'speeds': {'start': float(grid[0]), 'stop': float(grid[-1]),
                   'step': float(grid[1] - grid[0]), 'count': len(grid)},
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
    """'trail $c$ [m]': the parameter's meaning (its description's first words), symbol and
    unit."""
    from bicycle_sim.dynamics.tables import DESCRIPTIONS
    text = DESCRIPTIONS[result['parameterisation']][name]
    unit = re.search(r'\[([^\]]*)\]\s*$', text)
    meaning = re.split(r'[,(\[]', text)[0].strip()
    if len(meaning) > 40:
        meaning = ''
    symbol = r'\lambda' if name == 'lam' else (
        f'{name[0]}_{{{name[1:]}}}' if len(name) > 1 else name)
    label = f'{meaning} ${symbol}$'.strip()
    return f'{label} [{unit.group(1)}]' if unit else label


def _degrees(ax, result, name, axis):
    """A secondary axis in degrees for a parameter in radians."""
    from bicycle_sim.dynamics.tables import DESCRIPTIONS
    if DESCRIPTIONS[result['parameterisation']][name].rstrip().endswith('[rad]'):
        make = ax.secondary_xaxis if axis == 'x' else ax.secondary_yaxis
        extra = make('top' if axis == 'x' else 'right', functions=(np.degrees, np.radians))
        label = _axis_label(result, name).replace('[rad]', '[deg]')
        (extra.set_xlabel if axis == 'x' else extra.set_ylabel)(label)


def plot(result, path):
    """Write the map to ``path`` (.png at 200 dpi, .pdf or .svg): for one parameter the weave
    and capsize speeds and the shaded self-stable band against it; for two, the band's width
    as colour with the weave speed's contours.  ValueError naming the file when it cannot be
    written."""
    from bicycle_sim.dynamics import plotting
    with plotting.style():
        fig = plotting.figure(7.0, 4.8)
        ax = fig.add_subplot()
        (_plot_one if len(result['vary']) == 1 else _plot_two)(fig, ax, result)
        source = result['parameters']
        ax.set_title('Self-stability of the upright bicycle'
                     + (f' ({os.path.basename(source)})' if source not in (None, 'mapping')
                        else ' (benchmark bicycle)'))
        plotting.save(fig, path)


def _plot_one(fig, ax, result):
    from bicycle_sim.dynamics.plotting import COLORS as c
    name = result['vary'][0]['name']
    x = np.asarray(result['vary'][0]['values'], dtype=float)
    count = max((len(band) for band in result['stable_intervals']), default=0)
    for k in range(count):
        lo, hi = (np.array([band[k][end] if len(band) > k else np.nan
                            for band in result['stable_intervals']]) for end in (0, 1))
        ax.fill_between(x, lo, hi, where=np.isfinite(lo), color=c['band'], lw=0,
                        label='self-stable' if k == 0 else None)
    ax.plot(x, np.asarray(result['weave_speed'], dtype=float), color=c['blue'],
            label=r'weave speed $v_\mathrm{w}$')
    ax.plot(x, np.asarray(result['capsize_speed'], dtype=float), color=c['vermillion'],
            label=r'capsize speed $v_\mathrm{c}$')
    own = result['bicycle']['values'][name]
    ax.axvline(own, color=c['grey'], lw=0.8, ls=':', label=f'the bicycle ({name} = {own:g})')
    ax.set_xlim(x.min(), x.max())
    ax.set_ylim(result['speeds']['start'], result['speeds']['stop'])
    ax.set_xlabel(_axis_label(result, name))
    ax.set_ylabel(r'forward speed $v$ [m/s]')
    _degrees(ax, result, name, 'x')
    ax.legend(loc='upper left')


def _plot_two(fig, ax, result):
    from matplotlib.lines import Line2D
    from bicycle_sim.dynamics.plotting import COLORS as c
    (a, b) = result['vary']
    x, y = (np.asarray(entry['values'], dtype=float) for entry in (a, b))
    width = np.asarray(result['stable_width'], dtype=float)
    mesh = ax.pcolormesh(x, y, width.T, shading='nearest', cmap='viridis')
    fig.colorbar(mesh, ax=ax, label='width of the self-stable speeds [m/s]')
    weave = np.asarray(result['weave_speed'], dtype=float)
    handles = []
    if len(x) > 1 and len(y) > 1 and np.sum(np.isfinite(weave)) > 3:
        lines = ax.contour(x, y, weave.T, colors='white', linewidths=0.8)
        ax.clabel(lines, fontsize=7, fmt='%.1f')
        handles.append(Line2D([], [], color='white', lw=0.8,
                              label=r'weave speed $v_\mathrm{w}$ [m/s] (contours)'))
    own = result['bicycle']['values']
    handles += ax.plot(own[a['name']], own[b['name']], marker='P', color=c['vermillion'],
                       mec='white', ms=9, ls='', label='the bicycle')
    ax.set_xlabel(_axis_label(result, a['name']))
    ax.set_ylabel(_axis_label(result, b['name']))
    _degrees(ax, result, b['name'], 'y')
    ax.legend(handles=handles, loc='lower left', facecolor='0.3', labelcolor='white',
              edgecolor='0.3')
