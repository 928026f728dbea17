"""Sweep specifications: parsing, complete validation, and the expansion into runs.

A spec is a YAML mapping (``config/sweeps/*.yaml`` are examples)::

    bicycle: benchmark        # a shipped bicycle name or a parameter file (relative to the spec)
    duration: 10.0            # simulated time of every run [s] (required)
    dt: 0.001                 # integration step [s]
    sample_period: 0.01       # controller period and the metrics' sampling [s]
    fall_angle: 0.785398      # a run ends as a fall at |roll| beyond it [rad] (pi/4)
    steer_limit: 1.4          # ... or at |steer| beyond it [rad]
    settle: {roll: 0.01, speed: 0.05}   # settle bands [rad, m/s] of controller runs
    fixed: {controller: balance, initial_roll_rate: 0.5}   # inputs fixed for every run
    disturbances:             # torque pulses (REP-103 signs, as the command topics)
      - {topic: roll_torque, start: 2.0, duration: 0.1, magnitude: 20.0}
    grid:                     # lists: the Cartesian product
      c: [0.02, 0.08]
      speed: [3.0, 5.0]
    random:                   # count draws from numpy.random.default_rng(seed)
      seed: 1
      count: 10
      draw:
        initial_roll_rate: {uniform: [-1.0, 1.0]}
        mB: {normal: [85.0, 5.0]}
        controller: {choice: [none, balance]}

Input names are those of :mod:`bicycle_sim.sweep.inputs`.  The runs are the grid points (the
product of the lists, the last name varying fastest) each combined with every random draw (the
same ``count`` draws for every grid point, drawn once: variables in the order written, each
``count`` values at a time); with only one of ``grid`` and ``random``, its points alone.  Each
run has a stable id, its index and a hash of all its inputs, so a resumed sweep knows which
runs are missing.  Every problem of a spec is found and reported in one ValueError.
"""

import copy
import hashlib
import itertools
import json
import math
from pathlib import Path

import numpy as np
import yaml

from bicycle_sim.dynamics import parameters as _parameters
from bicycle_sim.sweep import inputs as _inputs

#: Top-level keys of a spec.
KEYS = ('bicycle', 'duration', 'dt', 'sample_period', 'fall_angle', 'steer_limit', 'settle',
        'fixed', 'disturbances', 'grid', 'random')
#: Settings (scalars) with their defaults and the range allowed (low, high, low included).
SETTINGS = {
    'duration': (None, 0.0, 3600.0, False),
    'dt': (0.001, 0.0, 0.1, False),
    'sample_period': (0.01, 0.0, 1.0, False),
    'fall_angle': (math.pi / 4, 0.0, math.pi / 2, False),
    'steer_limit': (1.4, 0.0, math.pi, False),
}
#: Settle bands: |roll| [rad] and |speed - target_speed| [m/s].
SETTLE = {'roll': 0.01, 'speed': 0.05}
#: Random distributions: name -> number of arguments (choice: a list of any length >= 1).
DISTRIBUTIONS = {'uniform': 2, 'normal': 2, 'choice': None}
#: Most runs of one sweep.
MAX_RUNS = 1_000_000
#: Most bytes of a spec file.
MAX_SPEC_BYTES = 1 << 20


class Spec:
    """A validated sweep spec.  Build with :func:`load_spec`; :func:`expand` lists the runs.

    Attributes: ``text`` (the YAML text), ``settings`` (duration, dt, sample_period,
    fall_angle, steer_limit, settle_roll, settle_speed), ``bicycle`` (the base bicycle file),
    ``form`` and ``base`` (its parameterisation and values), ``fixed``, ``pulses`` (topics),
    ``grid``, ``random`` (seed, count, draws), ``varied`` (the names of the varied inputs, the
    grid's then the random ones) and ``digest`` (sha256 of everything that defines the runs).
    """

    def __init__(self, **fields):
        self.__dict__.update(fields)


def load_spec(source, base_dir=None):
    """Read and validate a spec from a YAML file path or a mapping; return a :class:`Spec`.

    A relative ``bicycle`` path is relative to the spec file's directory (or ``base_dir``,
    default the working directory, for a mapping).  Raises ValueError listing every problem.
    """
    if isinstance(source, dict):
        content, label = copy.deepcopy(source), None
        text = yaml.safe_dump(content, sort_keys=False)
        base_dir = Path(base_dir or '.')
    else:
        path = Path(source)
        label = str(path)
        try:
            with open(path, 'rb') as stream:
                data = stream.read(MAX_SPEC_BYTES + 1)
        except OSError as exc:
            raise ValueError(f'{label}: cannot read the sweep spec: {exc.strerror or exc}') \
                from None
        if len(data) > MAX_SPEC_BYTES:
            raise ValueError(f'{label}: larger than {MAX_SPEC_BYTES} bytes')
        try:
            text = data.decode('utf-8')
            content = yaml.safe_load(text)
        except (UnicodeDecodeError, yaml.YAMLError) as exc:
            raise ValueError(f'{label}: not a YAML sweep spec: {str(exc)[:200]}') from None
        base_dir = path.parent
    problems = []
    spec = _parse(content, base_dir, problems)
    if problems:
        count = len(problems)
        where = f' {label}' if label else ''
        raise ValueError('\n'.join([f'invalid sweep spec{where}: {count} '
                                    f'problem{"s" * (count != 1)}']
                                   + ['  ' + p for p in problems]))
    spec.text = text
    return spec


def _parse(content, base_dir, problems):
    if not isinstance(content, dict):
        problems.append(f'a sweep spec is a mapping with the keys {", ".join(KEYS)}, got '
                        f'{type(content).__name__}')
        return None
    problems += [f'unknown key {str(k)[:60]!r}; allowed: {", ".join(KEYS)}'
                 for k in content if k not in KEYS]
    settings = _settings(content, problems)
    bicycle, form, base = _bicycle(content.get('bicycle', 'benchmark'), base_dir, problems)
    pulses, pulse_defaults = _pulses(content.get('disturbances', []), problems)
    known = _inputs.names(base, len(pulses))
    described = dict(_inputs.INITIAL, **_inputs.CONTROLLER)
    defaults = {name: value for name, (value, _) in described.items()}
    defaults.update(base, controller='none', **pulse_defaults)
    fixed = _mapping(content, 'fixed', problems)
    for name, value in fixed.items():
        _check_input(f'fixed.{name}', name, value, known, problems, form)
    grid = _mapping(content, 'grid', problems)
    for name, values in grid.items():
        if not isinstance(values, list) or not values:
            problems.append(f'grid.{name}: must be a non-empty list, got {values!r}'[:160])
            continue
        for i, value in enumerate(values):
            _check_input(f'grid.{name}[{i}]', name, value, known, problems, form)
    random = _random(content.get('random'), known, problems, form)
    varied = list(grid) + list(random['draws'] if random else ())
    drawn = content['random'].get('draw') if random else None
    drawn = list(drawn) if isinstance(drawn, dict) else []
    for name in sorted(set(fixed) & (set(grid) | set(drawn)), key=str):
        problems.append(f'{name}: both fixed and varied')
    for name in sorted(set(grid) & set(drawn), key=str):
        problems.append(f'{name}: both in the grid and drawn at random')
    if not grid and not random:
        problems.append('no runs: give a grid, random draws or both')
    count = math.prod(len(v) for v in grid.values() if isinstance(v, list))
    count *= random['count'] if random else 1
    if count > MAX_RUNS:
        problems.append(f'{count} runs, more than {MAX_RUNS}')
    spec = Spec(settings=settings, bicycle=bicycle, form=form, base=base, pulses=pulses,
                defaults=defaults, fixed=fixed, grid=grid, random=random, varied=varied)
    if not problems:
        spec.digest = _digest(spec)
        _check_runs(spec, problems)
    return spec


def _number(where, value, low, high, low_included, problems):
    if isinstance(value, bool) or not isinstance(value, (int, float)) \
            or not math.isfinite(value):
        problems.append(f'{where}: must be a finite number, got {value!r}'[:160])
        return None
    if not (low <= value if low_included else low < value) or value > high:
        problems.append(f'{where}: must be in {"[" if low_included else "("}{low:g}, {high:g}]'
                        f', got {value!r}')
        return None
    return float(value)


def _settings(content, problems):
    settings = {}
    for name, (default, low, high, closed) in SETTINGS.items():
        if name not in content and default is None:
            problems.append(f'{name}: missing (the simulated time of each run [s])')
        value = content.get(name, default)
        settings[name] = _number(name, value, low, high, closed, problems) \
            if value is not None else None
    dt, period, duration = settings['dt'], settings['sample_period'], settings['duration']
    for name, value in (('sample_period', period), ('duration', duration)):
        if dt and value and abs(round(value / dt) * dt - value) > 1e-9 * value:
            problems.append(f'{name}: {value!r} s is not a whole number of steps dt = {dt!r} s')
    settle = content.get('settle', {})
    if not isinstance(settle, dict):
        problems.append(f'settle: must be a mapping with roll, speed, got {settle!r}'[:160])
        settle = {}
    problems += [f'settle.{str(k)[:60]}: unknown key; allowed: roll, speed'
                 for k in settle if k not in SETTLE]
    for name, default in SETTLE.items():
        settings['settle_' + name] = _number(f'settle.{name}', settle.get(name, default),
                                             0.0, _inputs.MAX_MAGNITUDE, False, problems)
    return settings


def _bicycle(value, base_dir, problems):
    """(file, form, {name: value}) of the base bicycle; ({} on problems)."""
    if not isinstance(value, str) or not value:
        problems.append(f'bicycle: must be a shipped bicycle name or a file, got {value!r}')
        return None, None, {}
    try:
        if '/' in value or Path(value).suffix in ('.yaml', '.yml'):
            path = Path(value) if Path(value).is_absolute() else Path(base_dir) / value
        else:
            path = _parameters.bicycle_file(value)
        _parameters.load_parameters(path)
        with open(path, encoding='utf-8') as stream:
            content = yaml.safe_load(stream)
    except (ValueError, OSError) as exc:
        problems.append(f'bicycle: {value!r}: ' + str(exc).replace('\n', '; ')[:300])
        return None, None, {}
    return str(path), content['parameterisation'], {k: float(v) for k, v in
                                                    content['parameters'].items()}


def _pulses(value, problems):
    """(topics, {pulseK_field: default}) of the disturbances list."""
    if not isinstance(value, list):
        problems.append(f'disturbances: must be a list of pulses, got {value!r}'[:160])
        return [], {}
    topics, defaults = [], {}
    fields = ('topic',) + _inputs.PULSE_FIELDS
    for i, pulse in enumerate(value):
        where = f'disturbances[{i}]'
        if not isinstance(pulse, dict) or set(pulse) != set(fields):
            problems.append(f'{where}: must be a mapping with exactly {", ".join(fields)}, got '
                            f'{pulse!r}'[:200])
            pulse = {}
        topic = pulse.get('topic')
        if pulse and topic not in _inputs.TOPICS:
            problems.append(f'{where}.topic: must be one of {", ".join(_inputs.TOPICS)}, got '
                            f'{topic!r}'[:160])
        topics.append(topic)
        for field in _inputs.PULSE_FIELDS:
            name = _inputs.pulse_name(i, field)
            if field in pulse:
                problem = _inputs.value_problem(name, pulse[field])
                if problem:
                    problems.append(f'{where}.{field}: {problem}')
            defaults[name] = pulse.get(field, 0.0)
    return topics, defaults


def _mapping(content, key, problems):
    value = content.get(key, {})
    if value is None or not isinstance(value, dict):
        problems.append(f'{key}: must be a mapping of input names, got {value!r}'[:160])
        return {}
    return value


def _check_input(where, name, value, known, problems, form=None):
    if name not in known:
        if where.endswith(']') and not where.endswith('[0]'):
            return   # reported once, for the first value
        problems.append(_inputs.unknown_name_problem(where, name, known, form))
        return
    problem = _inputs.value_problem(name, value)
    if problem:
        problems.append(f'{where}: {problem}')


def _random(value, known, problems, form=None):
    """{'seed', 'count', 'draws': {name: (distribution, args)}} or None."""
    if value is None:
        return None
    if not isinstance(value, dict) or set(value) - {'seed', 'count', 'draw'}:
        problems.append(f'random: must be a mapping with seed, count and draw, got '
                        f'{value!r}'[:160])
        return None
    out = {'draws': {}}
    for key in ('seed', 'count'):
        number = value.get(key)
        if isinstance(number, bool) or not isinstance(number, int) or number < (key == 'count'):
            problems.append(f'random.{key}: must be an integer >= {int(key == "count")}, got '
                            f'{number!r}'[:160])
            number = 1
        out[key] = number
    draws = value.get('draw')
    if not isinstance(draws, dict) or not draws:
        problems.append(f'random.draw: must be a non-empty mapping of input names to '
                        f'distributions, got {draws!r}'[:160])
        draws = {}
    for name, dist in draws.items():
        where = f'random.draw.{name}'
        if name not in known:
            problems.append(_inputs.unknown_name_problem(where, name, known, form))
            continue
        if not isinstance(dist, dict) or len(dist) != 1 or next(iter(dist)) not in \
                DISTRIBUTIONS:
            problems.append(f'{where}: must be one of {{uniform: [low, high]}}, {{normal: '
                            f'[mean, std]}}, {{choice: [values]}}, got {dist!r}'[:200])
            continue
        kind, args = next(iter(dist.items()))
        if _distribution_problem(where, name, kind, args, problems):
            out['draws'][name] = (kind, list(args))
    return out


def _distribution_problem(where, name, kind, args, problems):
    """Check a distribution's arguments; return True when they are usable."""
    size = DISTRIBUTIONS[kind]
    if not isinstance(args, list) or not args or (size and len(args) != size):
        problems.append(f'{where}.{kind}: must be a list of '
                        f'{size or "one or more"} values, got {args!r}'[:160])
        return False
    before = len(problems)
    if kind == 'choice':
        for i, value in enumerate(args):
            _check_input(f'{where}.choice[{i}]', name, value, [name], problems)
        return len(problems) == before
    if name == 'controller':
        problems.append(f'{where}: controller takes choice, not {kind}')
        return False
    for i, value in enumerate(args):
        _number(f'{where}.{kind}[{i}]', value, -_inputs.MAX_MAGNITUDE, _inputs.MAX_MAGNITUDE,
                True, problems)
    if len(problems) == before:
        if kind == 'uniform' and not args[0] < args[1]:
            problems.append(f'{where}.uniform: low {args[0]!r} must be below high {args[1]!r}')
        if kind == 'normal' and not args[1] > 0:
            problems.append(f'{where}.normal: std {args[1]!r} must be > 0')
    return len(problems) == before


def _digest(spec):
    """sha256 of everything that defines the runs (not the file's comments or layout)."""
    content = {'settings': spec.settings, 'form': spec.form, 'base': spec.base,
               'pulses': spec.pulses, 'fixed': spec.fixed, 'grid': spec.grid,
               'random': spec.random}
    return hashlib.sha256(json.dumps(content, sort_keys=True).encode()).hexdigest()


def draws(spec):
    """{name: list of count values} of the spec's random draws (empty without ``random``)."""
    if not spec.random:
        return {}
    rng = np.random.default_rng(spec.random['seed'])
    count, out = spec.random['count'], {}
    for name, (kind, args) in spec.random['draws'].items():
        if kind == 'uniform':
            out[name] = rng.uniform(args[0], args[1], count).tolist()
        elif kind == 'normal':
            out[name] = rng.normal(args[0], args[1], count).tolist()
        else:
            out[name] = [args[i] for i in rng.integers(0, len(args), count)]
    return out


def varied_values(spec):
    """The varied inputs of every run, in run order: a list of {name: value}."""
    grid = [dict(zip(spec.grid, point)) for point in itertools.product(*spec.grid.values())]
    drawn = draws(spec)
    count = spec.random['count'] if spec.random else 1
    randoms = [{name: values[i] for name, values in drawn.items()} for i in range(count)]
    return [dict(g, **r) for g in grid for r in randoms]


def expand(spec):
    """The runs of a spec, in order: a list of dicts with ``run_id``, ``run_index``,
    ``varied`` (the varied inputs), ``inputs`` (all of them), ``settings``, ``form``,
    ``pulses`` (topics).  A run is everything :func:`bicycle_sim.sweep.run.simulate_run`
    needs, so it is a pure function of this dict."""
    runs = []
    for index, varied in enumerate(varied_values(spec)):
        varied = {k: _as_float(v) for k, v in varied.items()}
        values = dict(spec.defaults, **spec.fixed)
        values.update(varied)
        values = {k: _as_float(v) for k, v in values.items()}
        if values['target_speed'] is None:
            values['target_speed'] = abs(values['speed'])
        text = json.dumps({'inputs': values, 'settings': spec.settings, 'form': spec.form,
                           'pulses': spec.pulses}, sort_keys=True)
        run_id = f'{index:06d}-{hashlib.sha256(text.encode()).hexdigest()[:12]}'
        runs.append({'run_id': run_id, 'run_index': index, 'varied': varied,
                     'inputs': values, 'settings': dict(spec.settings), 'form': spec.form,
                     'parameter_names': list(spec.base), 'pulses': list(spec.pulses)})
    return runs


def _as_float(value):
    return float(value) if isinstance(value, (int, float)) and not isinstance(value, bool) \
        else value


def _check_runs(spec, problems, shown=10):
    """Check every run's bicycle and initial conditions; report the first ``shown`` bad runs."""
    bad = []
    checked = {}
    for run in expand(spec):
        values = run['inputs']
        found = _inputs.run_problems(values, spec.settings)
        key = tuple(values[name] for name in spec.base)
        if key not in checked:
            checked[key] = _parameters.validate_parameters(dict(zip(spec.base, key)),
                                                           spec.form)
        found += checked[key]
        if found:
            bad.append(f'run {run["run_index"]} ({_shown(run["varied"])}): '
                       + '; '.join(found))
    problems += bad[:shown]
    if len(bad) > shown:
        problems.append(f'... and {len(bad) - shown} more runs with problems')


def _shown(varied):
    return ', '.join(f'{k}={v!r}' for k, v in varied.items())[:200]
