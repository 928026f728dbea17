"""The inputs of one sweep run: their names, defaults, meaning, and the checks on their values.

Every run of a sweep is described by one flat set of named inputs (the columns of the results
that a sweep varies).  The names:

* the base bicycle's parameters, in the form of its file: the Meijaard et al. (2007)
  benchmark names (``w``, ``c`` trail, ``lam`` steer axis tilt, ``mB``, ``IBxx``, ...,
  :data:`bicycle_sim.dynamics.tables.BENCHMARK_PARAMETERS`) for a benchmark-form file, the
  Moore names for a Moore-form one; default: the file's value;
* the initial conditions (REP-103 signs, as the node's ``initial_*`` settings):
  :data:`INITIAL`;
* the controller, ``controller`` (``none`` or ``balance``), and the balance controller's
  settings :data:`CONTROLLER` (``target_speed``, the Bryson weights of the LQR, the speed loop
  bandwidth and the torque limits; :mod:`bicycle_sim.control.design`);
* the torque pulses of the spec's ``disturbances`` list: ``pulseK_start``,
  ``pulseK_duration``, ``pulseK_magnitude`` for the K-th pulse (from 1), default the value in
  the list.  A pulse acts from the step nearest ``start`` for ``duration`` rounded to whole
  steps, added to the controller's torques on its axis.
"""

import difflib
import math

from bicycle_sim.control.design import DEFAULT_WEIGHTS
from bicycle_sim.dynamics.aliases import alias_hint
from bicycle_sim.dynamics.tables import NAMES

#: Initial conditions: name -> (default, meaning).  REP-103 signs (the command topics' and the
#: node's ``initial_*`` settings'), converted with
#: :func:`bicycle_sim.interface.conventions.initial_conditions_to_moore`.
INITIAL = {
    'speed': (4.6, 'initial forward speed of the rear contact point [m/s]'),
    'initial_roll': (0.0, 'initial roll [rad]'),
    'initial_roll_rate': (0.0, 'initial roll rate [rad/s]'),
    'initial_steer': (0.0, 'initial steer [rad], positive to the left'),
    'initial_steer_rate': (0.0, 'initial steer rate [rad/s]'),
}
#: The controllers a run may have.
CONTROLLERS = ('none', 'balance')
#: The balance controller's settings: name -> (default, meaning).  ``target_speed`` None means
#: the run's initial ``speed``.
CONTROLLER = {
    'target_speed': (None, 'speed the controller holds [m/s] (default: the initial speed)'),
    'speed_bandwidth': (1.0, 'speed loop bandwidth [rad/s] (both PI poles there)'),
    'max_steer_torque': (15.0, 'steer torque limit [N m]'),
    'max_rear_wheel_torque': (30.0, 'rear wheel torque limit [N m]'),
    'weight_roll': (DEFAULT_WEIGHTS.roll, 'Bryson weight: acceptable roll [rad]'),
    'weight_steer': (DEFAULT_WEIGHTS.steer, 'Bryson weight: acceptable steer [rad]'),
    'weight_roll_rate': (DEFAULT_WEIGHTS.roll_rate, 'Bryson weight: acceptable roll rate '
                         '[rad/s]'),
    'weight_steer_rate': (DEFAULT_WEIGHTS.steer_rate, 'Bryson weight: acceptable steer rate '
                          '[rad/s]'),
    'weight_steer_torque': (DEFAULT_WEIGHTS.steer_torque, 'Bryson weight: acceptable steer '
                            'torque [N m]'),
}
#: Torque topics a pulse may act on (the node's command topics, REP-103 signs).
TOPICS = ('roll_torque', 'rear_wheel_torque', 'steer_torque')
#: Fields of a pulse.
PULSE_FIELDS = ('start', 'duration', 'magnitude')
#: Largest |value| of any numeric input (the parameters' own limit is in their validation).
MAX_MAGNITUDE = 1.0e6
#: Largest |initial rate| [rad/s] and |speed| [m/s] (the Simulator's limits).
MAX_RATE = MAX_SPEED = 1.0e3


def pulse_name(index, field):
    """The input name of a field of the pulse at ``index`` (0-based): ``pulse1_start``, ..."""
    return f'pulse{index + 1}_{field}'


def names(parameter_names, pulses):
    """All input names of a sweep with this base bicycle and this many pulses, in order."""
    out = list(parameter_names) + list(INITIAL) + ['controller'] + list(CONTROLLER)
    out += [pulse_name(i, f) for i in range(pulses) for f in PULSE_FIELDS]
    return out


def unknown_name_problem(where, name, known, form=None):
    """The problem text for an input name that is not one of ``known`` (``form``: the base
    bicycle's parameterisation, to name a parameter of the other one as such)."""
    for other, names_of_other in NAMES.items():
        if form and other != form and name in names_of_other:
            return (f'{where}: {name!r} is a {other} parameter, but the bicycle file is in '
                    f'{form} form: vary its {form} names ({", ".join(NAMES[form])})')
    alias = alias_hint(name, form or 'benchmark')
    close = difflib.get_close_matches(str(name), known, n=1)
    hint = f' ({alias})' if alias else f' (did you mean {close[0]!r}?)' if close else ''
    return (f'{where}: unknown input {str(name)[:60]!r}{hint}; allowed: the bicycle '
            f'parameters, {", ".join(INITIAL)}, controller, {", ".join(CONTROLLER)}, '
            'pulseK_start/duration/magnitude for the K-th disturbance')


def value_problem(name, value):
    """Why ``value`` cannot be the input ``name`` (any name of :func:`names`), or None."""
    if name == 'controller':
        if value not in CONTROLLERS:
            return f'must be one of {", ".join(CONTROLLERS)}, got {value!r}'[:120]
        return None
    if name == 'target_speed' and value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return f'must be a number, got {value!r}'[:120]
    value = float(value)
    if not math.isfinite(value):
        return f'must be finite, got {value!r}'
    if abs(value) > MAX_MAGNITUDE:
        return f'must be at most {MAX_MAGNITUDE:g} in magnitude, got {value!r}'
    if name == 'speed' and abs(value) > MAX_SPEED:
        return f'must be in [-{MAX_SPEED:g}, {MAX_SPEED:g}] m/s, got {value!r}'
    if name in ('initial_roll_rate', 'initial_steer_rate') and abs(value) > MAX_RATE:
        return f'must be in [-{MAX_RATE:g}, {MAX_RATE:g}] rad/s, got {value!r}'
    if name == 'target_speed' and value < 0:
        return f'must be >= 0 m/s, got {value!r}'
    if name in CONTROLLER and name != 'target_speed' and not value > 0:
        return f'must be > 0, got {value!r}'
    if name.startswith('pulse') and name.endswith(('_start', '_duration')) and value < 0:
        return f'must be >= 0 s, got {value!r}'
    return None


def run_problems(values, settings):
    """Problems of one run's complete inputs against the sweep's settings (limits, duration)."""
    problems = []
    if not abs(values['initial_roll']) < settings['fall_angle']:
        problems.append(f'|initial_roll| = {abs(values["initial_roll"])!r} is not below '
                        f'fall_angle {settings["fall_angle"]!r} rad')
    if not abs(values['initial_steer']) < settings['steer_limit']:
        problems.append(f'|initial_steer| = {abs(values["initial_steer"])!r} is not below '
                        f'steer_limit {settings["steer_limit"]!r} rad')
    k = 0
    while pulse_name(k, 'start') in values:
        start, duration = (values[pulse_name(k, f)] for f in ('start', 'duration'))
        if start + duration > settings['duration'] + 1e-9:
            problems.append(f'pulse {k + 1} ends at {start + duration!r} s, after the end of '
                            f'the run ({settings["duration"]!r} s)')
        k += 1
    return problems
