"""Self-stability of the upright bicycle: eigenvalues, weave and capsize speeds (ROS-free).

:func:`self_stability` is the one function that finds the weave speed, the capsize speed and
the self-stable band of a bicycle, or of each value of one of its parameters::

    from bicycle_sim import self_stability
    self_stability()                          # the benchmark: weave 4.2924, capsize 6.0243 m/s
    self_stability('bike.yaml', speeds=np.arange(-5, 10.001, 0.01))
    self_stability(vary=('c', np.linspace(0.0, 0.2, 41)))    # a list, one per trail

``bicycle_sim eig`` (:func:`analyze`) and ``bicycle_sim stability-map``
(:mod:`bicycle_sim.dynamics.stability_map`) both use it; both take their speeds as
``--speeds START:STOP:STEP`` (:func:`speed_range`; negative speeds are a bicycle ridden
backwards, as :meth:`Simulator.eigenvalues` allows them).

How: the bicycle's upright, straight-ahead state matrix A(v) of (roll, steer, roll_rate,
steer_rate) is the model's exact (complex-step) linearisation
(:meth:`bicycle_sim.dynamics.simulator.Simulator.linear_model`), taken at v = 0 and 1 m/s only:
the linearised Carvallo-Whipple bicycle is M q'' + v C1 q' + (g K0 + v^2 K2) q = 0 (Meijaard
et al. 2007, eq. 2), so A(v) = [[0, I], [S0 + v^2 S2, v D1]] exactly (:class:`LinearForm`,
checked against a third linearisation at :data:`CHECK_SPEED`).  On the speed grid, the weave
speed (the oscillatory pair's real part crosses zero to negative) and the capsize speed
(det A crosses zero to negative above it) are found by Brent's method
(:func:`bicycle_sim.dynamics.linearisation.critical_speeds`), and the self-stable band (every
real part negative) from the sign changes of the largest real part, each end refined by
Brent's method; every speed to :data:`XTOL`.  On the benchmark bicycle this gives Meijaard et
al. (2007)'s 4.292382536341 and 6.024262015388 m/s to 1e-13.

The eigenvalue plot (:func:`plot`) follows Meijaard et al. (2007) Fig. 3: real parts (solid)
and imaginary parts (dashed) against speed, the self-stable band shaded.
"""

from collections.abc import Mapping
import math
import os
from typing import NamedTuple, Optional

import numpy as np

from bicycle_sim.dynamics import linearisation as linear

__all__ = ['CHECK_SPEED', 'CHECK_TOLERANCE', 'DEFAULT_SPEEDS', 'LinearForm', 'MAX_SPEED',
           'MAX_SPEEDS', 'SelfStability', 'XTOL', 'analyze', 'checked_speeds', 'critical',
           'format_text',
           'linear_form', 'plot', 'self_stability', 'speed_range']

#: Speed [m/s] of the third linearisation that checks the quadratic form of A(v).
CHECK_SPEED = 5.0
#: Largest allowed |A(CHECK_SPEED) - form| relative to 1 + max |A(CHECK_SPEED)|.
CHECK_TOLERANCE = 1e-9
#: Tolerance [m/s] of every speed found by root finding.
XTOL = 1e-13
#: Largest |speed| [m/s] of a speed range: the simulator's (``Simulator.eigenvalues``).
MAX_SPEED = 1000.0
#: Most speeds of one range.
MAX_SPEEDS = 100001
#: The bracketing grid of :func:`self_stability` when none is given: 0 to 10 m/s by 0.05.
DEFAULT_SPEEDS = '0:10:0.05'


def speed_range(text):
    """The speeds of ``START:STOP:STEP`` [m/s] (``--speeds`` of every verb): START,
    START + STEP, ... up to STOP (included when on the grid, to 1e-9 of a step).

    START < STOP, both within +/- :data:`MAX_SPEED` (negative: ridden backwards), STEP > 0,
    2 to :data:`MAX_SPEEDS` speeds.  ValueError naming what is wrong and what is allowed.
    """
    parts = str(text).split(':')
    if len(parts) != 3:
        raise ValueError(f'{text!r} is not START:STOP:STEP (speeds in m/s, e.g. 0:10:0.05)')
    values = []
    for name, part in zip(('START', 'STOP', 'STEP'), parts):
        try:
            value = float(part)
        except ValueError:
            raise ValueError(f'{name} {part!r} in {text!r} is not a number') from None
        if not math.isfinite(value):
            raise ValueError(f'{name} {part!r} in {text!r} is not finite')
        values.append(value)
    start, stop, step = values
    for name, part, value in (('START', parts[0], start), ('STOP', parts[1], stop)):
        if abs(value) > MAX_SPEED:
            raise ValueError(f'{name} {part!r} in {text!r} is beyond +/- {MAX_SPEED:g} m/s')
    if not stop > start:
        raise ValueError(f'STOP {parts[1]!r} in {text!r} is not > START')
    if not step > 0:
        raise ValueError(f'STEP {parts[2]!r} in {text!r} is not > 0')
    count = math.floor((stop - start) / step + 1e-9) + 1
    if count > MAX_SPEEDS:
        raise ValueError(f'{text!r} gives {count} speeds, more than {MAX_SPEEDS}')
    if count < 2:
        raise ValueError(f'{text!r} gives fewer than 2 speeds: STEP {parts[2]} is more than '
                         f'STOP - START = {stop - start:g} (--speeds is START:STOP:STEP)')
    return start + step * np.arange(count)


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
    ``capsize_speed`` [m/s] (None if not found in the range; both are forward speeds, searched
    on the grid's speeds >= 0) and ``stable_intervals``, a list of [from, to] [m/s] where
    every eigenvalue's real part is negative (cut at the range's ends).  Ridden backwards the
    eigenvalues are those of the forward speed negated (the linear equations are unchanged
    by v -> -v with t -> -t), so a bicycle self-stable forwards is unstable backwards.
    """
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

    forward = [v for v in grid if v >= 0.0]   # weave and capsize are forward speeds
    result = (linear.critical_speeds(eig, forward, xtol=XTOL) if len(forward) > 1
              else {'weave_speed': None, 'capsize_speed': None})
    result['stable_intervals'] = stable_intervals(margin, grid)
    return result


def stable_intervals(margin, grid):
    """The [from, to] speeds [m/s] of ``grid`` (increasing) where ``margin(v)``, the largest
    real part of the eigenvalues, is negative: edges found by root finding between grid
    points, cut at the grid's ends."""
    from scipy.optimize import brentq
    stable = [margin(v) < 0.0 for v in grid]
    intervals, start = [], float(grid[0]) if stable[0] else None
    for i in range(len(grid) - 1):
        if stable[i] != stable[i + 1]:
            edge = brentq(margin, grid[i], grid[i + 1], xtol=XTOL, rtol=1e-15)
            if stable[i + 1]:
                start = edge
            else:
                intervals.append([start, edge])
    if start is not None and stable[-1]:
        intervals.append([start, float(grid[-1])])
    return intervals


class SelfStability(NamedTuple):
    """What :func:`self_stability` finds for one bicycle (speeds in m/s, None: not found in
    the speed range)."""

    weave_speed: Optional[float]
    capsize_speed: Optional[float]
    #: ((from, to), ...): the speed intervals where every eigenvalue's real part is negative
    stable_intervals: tuple
    #: In a sweep (``vary``): the parameter's value, and why this value makes no valid
    #: bicycle (then every speed is None), or None.
    value: Optional[float] = None
    problem: Optional[str] = None

    @property
    def stable_band(self):
        """The first self-stable interval (from, to) [m/s], or None."""
        return self.stable_intervals[0] if self.stable_intervals else None


def checked_speeds(speeds):
    """``speeds`` as a float array (None: :data:`DEFAULT_SPEEDS`); ValueError unless they are
    at least 2 finite, strictly increasing speeds within +/- :data:`MAX_SPEED`."""
    grid = speed_range(DEFAULT_SPEEDS) if speeds is None else np.asarray(speeds, dtype=float)
    if grid.ndim != 1 or len(grid) < 2 or not np.all(np.isfinite(grid)) or np.any(
            np.diff(grid) <= 0) or np.any(np.abs(grid) > MAX_SPEED):
        raise ValueError(f'speeds must be at least 2 finite, strictly increasing numbers '
                         f'within +/- {MAX_SPEED:g} m/s')
    return grid


def self_stability(bicycle=None, speeds=None, vary=None):
    """The weave speed, capsize speed and self-stable band of a bicycle (ROS-free).

    ``bicycle``: None (the benchmark bicycle), a parameter file, a mapping (as
    :func:`bicycle_sim.load_parameters` takes them) or a :class:`bicycle_sim.Simulator`.
    ``speeds`` [m/s]: the increasing grid that brackets the roots (default
    :data:`DEFAULT_SPEEDS`, 0 to 10 by 0.05; negative speeds allowed, |speed| <= 1000); the
    speeds are searched within its range.  ``vary``: None, or ``(name, values)``: one
    parameter of the bicycle in the form of its file (benchmark names such as ``c``, ``lam``,
    ``mB`` for the default bicycle) and its values.

    Returns a :class:`SelfStability` (``weave_speed``, ``capsize_speed``,
    ``stable_intervals``, ``stable_band``), or with ``vary`` a list of them, one per value
    (``value`` set; a value that makes no valid bicycle has ``problem`` set and no speeds).
    Raises ValueError (ParameterError for an invalid bicycle) naming what is wrong.
    """
    grid = checked_speeds(speeds)
    if vary is not None:
        from bicycle_sim.dynamics import simulator, stability_map
        if isinstance(bicycle, simulator.Simulator):
            bicycle = {'parameterisation': 'moore', 'parameters': bicycle.parameters}
        name, values = vary
        result = stability_map.stability_map([(name, values)], bicycle, grid)
        return [SelfStability(*(float(w) if math.isfinite(w) else None for w in (weave, cap)),
                              tuple(tuple(map(float, band)) for band in bands), float(v),
                              problem)
                for v, weave, cap, bands, problem in zip(
                    result['vary'][0]['values'], result['weave_speed'],
                    result['capsize_speed'], result['stable_intervals'], result['problems'])]
    from bicycle_sim.dynamics import simulator
    sim = bicycle
    if bicycle is None or isinstance(bicycle, (str, os.PathLike, Mapping)):
        sim = simulator.Simulator(bicycle)
    found = critical(linear_form(sim), grid)
    return SelfStability(found['weave_speed'], found['capsize_speed'],
                         tuple(tuple(band) for band in found['stable_intervals']))


def analyze(parameters=None, speeds=None):
    """Eigenvalues against speed and the weave and capsize speeds (``bicycle_sim eig``).

    ``parameters``: a parameter file path (None: the benchmark bicycle) or a mapping accepted
    by :func:`bicycle_sim.dynamics.parameters.load_parameters`; ``speeds`` [m/s], increasing,
    within +/- 1000 m/s (default 0 to 10 in steps of 0.01): the speeds listed and the grid
    :func:`self_stability` brackets its roots on.  Returns a JSON-ready dict:

    ``parameters``  the file (or None for the benchmark bicycle, ``'mapping'`` for a dict);
    ``speeds``      list of n speeds [m/s];
    ``eigenvalues`` n lists of 4 ``[real, imag]`` pairs [1/s], each sorted by real then
                    imaginary part (:meth:`Simulator.eigenvalues`, the exact linearisation);
    ``weave_speed``, ``capsize_speed``  [m/s] found in [speeds[0], speeds[-1]], or None;
    ``stable_intervals``  [[from, to], ...] [m/s], the self-stable speeds in that range;
    ``stable``      n booleans: all real parts < 0.
    """
    from bicycle_sim.dynamics.simulator import Simulator
    speeds = checked_speeds(speed_range('0:10:0.01') if speeds is None else speeds)
    sim = Simulator(parameters)
    values = np.array([sim.eigenvalues(v) for v in speeds])
    found = self_stability(sim, speeds)
    if parameters is None or isinstance(parameters, (str, os.PathLike)):
        source = None if parameters is None else str(parameters)
    else:
        source = 'mapping'
    return {
        'parameters': source,
        'speeds': speeds.tolist(),
        'eigenvalues': [[[z.real, z.imag] for z in row] for row in values],
        'weave_speed': found.weave_speed,
        'capsize_speed': found.capsize_speed,
        'stable_intervals': [list(band) for band in found.stable_intervals],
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
    bands = result.get('stable_intervals') or []
    lines.append('self-stable ' + ', '.join(f'from {a:.4f} to {b:.4f} m/s' for a, b in bands)
                 if bands else 'self-stable at no speed of the range')
    values = _complex(result)
    grid = np.linspace(0, len(speeds) - 1, min(len(speeds), 6))
    marks = sorted({0, len(speeds) - 1} | {int(i) for i in grid})
    for i in marks:
        eig = ', '.join(f'{z.real:.4f}{z.imag:+.4f}j' if z.imag else f'{z.real:.4f}'
                        for z in values[i])
        lines.append(f'  v = {speeds[i]:7.3f} m/s: {eig}')
    return '\n'.join(lines)


def plot(result, path):
    """Write the eigenvalue plot (Meijaard et al. 2007 Fig. 3 style) to ``path`` (.png at
    200 dpi, .pdf or .svg; :mod:`bicycle_sim.dynamics.plotting`).

    ValueError naming the file when it cannot be written.
    """
    from bicycle_sim.dynamics import plotting
    c = plotting.COLORS
    speeds = np.array(result['speeds'])
    values = _complex(result)
    # Sorted values are continuous in speed: sorted real parts (solid) and the positive
    # imaginary parts, largest first (dashed, blank where the eigenvalues are real).
    real = np.sort(values.real, axis=1)
    imag = -np.sort(-np.abs(values.imag), axis=1)[:, ::2]
    imag[imag < 1e-9] = np.nan
    with plotting.style():
        fig = plotting.figure(7.0, 4.6)
        ax = fig.add_subplot()
        for k, band in enumerate(result.get('stable_intervals') or []):
            ax.axvspan(*band, color=c['band'], lw=0, zorder=0,
                       label='self-stable' if k == 0 else None)
        for k in range(real.shape[1]):
            ax.plot(speeds, real[:, k], color=c['blue'],
                    label=r'real part Re($\lambda$)' if k == 0 else None)
        for k in range(imag.shape[1]):
            ax.plot(speeds, imag[:, k], color=c['vermillion'], ls='--',
                    label=r'imaginary part |Im($\lambda$)|' if k == 0 else None)
        for key, symbol in (('weave_speed', r'v_\mathrm{w}'), ('capsize_speed', r'v_\mathrm{c}')):
            value = result[key]
            if value is not None:
                ax.axvline(value, color=c['grey'], lw=0.8, ls=':')
                ax.annotate(rf'${symbol}$ = {value:.4f} m/s', (value, 1.0),
                            xycoords=('data', 'axes fraction'), xytext=(3, -4),
                            textcoords='offset points', ha='left', va='top', rotation=90,
                            fontsize=8, color='0.25',
                            bbox={'boxstyle': 'square,pad=0.1', 'fc': 'white', 'ec': 'none',
                                  'alpha': 0.85})
        ax.axhline(0.0, color='k', lw=0.8)
        low = np.nanpercentile(real, 5)
        high = float(np.nanmax(imag)) if np.any(np.isfinite(imag)) else 10.0
        ax.set_ylim(max(-10.0, low - 1.0), max(10.0, high))
        ax.set_xlim(speeds[0], speeds[-1])
        ax.set_xlabel(r'forward speed $v$ [m/s]')
        ax.set_ylabel(r'eigenvalue $\lambda$ [1/s]')
        source = result['parameters']
        ax.set_title('Eigenvalues of the upright bicycle against speed'
                     + (f' ({os.path.basename(source)})' if source not in (None, 'mapping')
                        else ' (benchmark bicycle)'))
        ax.legend(loc='lower left')
        plotting.save(fig, path)
