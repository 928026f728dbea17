"""Validated loading of the physical parameters of the Carvallo-Whipple bicycle.

The two parameterisations (``benchmark``, Meijaard et al. 2007, and ``moore``, Moore 2012, the
set the equations of motion consume), their names, descriptions and the conversion
:func:`benchmark_to_moore` are in :mod:`bicycle_sim.dynamics.tables`; they are importable from
here as well.  :func:`load_parameters` always returns the Moore set.


Parameter file format (YAML)::

    # Where the numbers come from (free-form comments).
    parameterisation: benchmark   # or: moore
    parameters:
      w: 1.02                     # wheelbase [m]
      c: 0.08                     # trail [m]
      lam: 0.3141592653589793     # steer axis tilt [rad] (pi/10)
      # ... every name of BENCHMARK_PARAMETERS (or MOORE_PARAMETERS), no others

Exactly two top-level keys, ``parameterisation`` and ``parameters``; ``parameters`` holds every
name of the chosen parameterisation exactly once, each a YAML number in SI units (angles in
radians).  There are no defaults: a missing parameter is an error.  Note that PyYAML reads
``1e-3`` as a string; write ``1.0e-3``.

:func:`load_parameters` also accepts a mapping: either the parsed content of such a file (a
mapping with a ``parameterisation`` or ``parameters`` key), or a flat mapping of parameter name
to value whose names are those of one parameterisation (which one is inferred from the names).

Every input is validated before use and all problems are reported together in one
:class:`ParameterError`: unreadable files, YAML syntax errors, unknown or duplicate keys,
missing parameters, non-numeric or non-finite values, non-positive masses, radii, wheelbase and
gravity, a steer axis tilt outside (-pi/2, pi/2), overlapping wheels, inertia tensors that
are not positive definite or violate the triangle inequality, and a geometry without a valid
upright configuration (:func:`~bicycle_sim.dynamics.tables.upright_problems`: the pitch that
puts the front wheel on the ground ahead of the rear one outside (-pi/2, pi/2), or a mass
centre below the ground).

Files larger than :data:`MAX_FILE_BYTES`, YAML anchors and aliases, and nesting deeper than
:data:`MAX_YAML_DEPTH` are refused before anything is expanded; values quoted in problem
descriptions are cut to :data:`MAX_QUOTED` characters.

This module imports only the standard library, :mod:`bicycle_sim.dynamics.tables` and
:mod:`bicycle_sim.dynamics.yaml_files` (PyYAML), so it is cheap to import.
"""

from collections.abc import Mapping
import difflib
import math
import numbers
import os
from pathlib import Path
import sys
from typing import Any, Union

from bicycle_sim.dynamics.tables import (
    BENCHMARK_DESCRIPTIONS, BENCHMARK_PARAMETERS, benchmark_to_moore, BODIES, DESCRIPTIONS,
    guess_parameterisation, inertia_problem, MOORE_DESCRIPTIONS, MOORE_PARAMETERS, NAMES,
    PARAMETERISATIONS, POSITIVE, upright_problems, WHEEL_GEOMETRY, wheel_spacing)
from bicycle_sim.dynamics.yaml_files import (
    clipped as _clipped, MAX_FILE_BYTES, MAX_QUOTED, MAX_YAML_DEPTH, quoted as _quoted,
    read_yaml as _read_yaml, where as _where)
from bicycle_sim.errors import ParameterError

__all__ = [
    'BENCHMARK_DESCRIPTIONS',
    'BENCHMARK_PARAMETERS',
    'MAX_FILE_BYTES',
    'MAX_QUOTED',
    'MAX_YAML_DEPTH',
    'MOORE_DESCRIPTIONS',
    'MOORE_PARAMETERS',
    'PARAMETERISATIONS',
    'ParameterError',
    'benchmark_to_moore',
    'bicycle_file',
    'bicycle_path',
    'default_parameter_file',
    'load_parameters',
    'shipped_bicycles',
    'validate_parameters',
]

_TOP_LEVEL_KEYS = ('parameterisation', 'parameters')
_CONFIG_SUBDIR = Path('config') / 'bicycles'
_SHARE_SUBDIR = Path('share') / 'bicycle_sim' / _CONFIG_SUBDIR

ParameterSource = Union[None, str, os.PathLike, Mapping[str, Any]]


def validate_parameters(values: Mapping[str, Any], parameterisation: str = 'moore') -> list[str]:
    """Return every problem of a flat parameter mapping; an empty list means it is valid.

    Parameters
    ----------
    values : mapping
        Parameter name to value, in the named parameterisation.
    parameterisation : str
        One of :data:`PARAMETERISATIONS`.

    Returns
    -------
    list of str
        One sentence per problem (see :class:`ParameterError`).  A valid benchmark set is also
        converted and the result checked.

    """
    if parameterisation not in PARAMETERISATIONS:
        raise ValueError(f'parameterisation {parameterisation!r} is not one of '
                         f'{", ".join(PARAMETERISATIONS)}')
    return _checked_moore(values, parameterisation, '', {}, None)[1]


def load_parameters(source: ParameterSource = None) -> dict[str, float]:
    """Load, validate and return the Moore parameters of a bicycle.

    Parameters
    ----------
    source : None, path or mapping
        ``None`` for the built-in benchmark bicycle (:func:`default_parameter_file`); a path
        (``str`` or ``os.PathLike``) to a YAML parameter file (format in the module
        docstring), or the name of a shipped bicycle (``'browser_jason'``,
        :func:`bicycle_path`, :func:`shipped_bicycles`); or a mapping, either structured like
        a parameter file (it has a ``parameterisation`` or ``parameters`` key) or flat,
        parameter name to value, with the parameterisation inferred from the names.

    Returns
    -------
    dict
        The 26 :data:`MOORE_PARAMETERS` in that order, as Python floats in SI units.

    Raises
    ------
    ParameterError
        Listing every problem found in the source.
    FileNotFoundError
        If ``source`` is None and the built-in file cannot be found.
    TypeError
        If ``source`` is of another type.

    """
    if source is None:
        source = default_parameter_file()
    if isinstance(source, (str, os.PathLike)):
        label: str | None = os.fspath(source)
        try:
            path = bicycle_path(source)
        except (FileNotFoundError, ValueError):
            raise ParameterError([f'{label}: no such file, and no shipped bicycle of that name '
                                  f'(the shipped bicycles: {", ".join(shipped_bicycles())})'],
                                 label) from None
        content, lines, problems = _read_yaml(path)
        flat = False
    elif isinstance(source, Mapping):
        label, content, lines, problems = None, source, {}, []
        flat = not any(key in source for key in _TOP_LEVEL_KEYS)
    else:
        raise TypeError('source must be None, a path or a mapping, not '
                        f'{type(source).__name__}')

    if flat:
        parameterisation, values = guess_parameterisation(content), content
        if parameterisation is None:
            problems.append(
                'the parameter names match neither parameterisation; expected the names of '
                f'MOORE_PARAMETERS ({", ".join(MOORE_PARAMETERS)}) or of BENCHMARK_PARAMETERS '
                f'({", ".join(BENCHMARK_PARAMETERS)}), got '
                f'{_listed(content) or "no parameters"}')
    else:
        parameterisation, values, structure_problems = _unpack(content, lines, label)
        problems += structure_problems
    moore = None
    if values is not None and parameterisation is not None:
        moore, value_problems = _checked_moore(values, parameterisation,
                                               '' if flat else 'parameters.', lines, label)
        problems += value_problems
    if problems or moore is None:
        raise ParameterError(problems, label)
    return moore


def default_parameter_file() -> Path:
    """Return the path of the built-in benchmark bicycle, ``benchmark.yaml``.

    The directories searched, in order, are those of :func:`bicycle_file`.

    Raises
    ------
    FileNotFoundError
        Listing every place tried.

    """
    return bicycle_file('benchmark')


def bicycle_file(name: str) -> Path:
    """Return the path of a parameter file shipped with the package, e.g. ``'benchmark_moore'``.

    ``name`` is a file name in ``config/bicycles``, with or without the ``.yaml`` suffix.  The
    directories searched, in order: the source tree (``config/bicycles`` next to the package
    directory), ``<sys.prefix>/share/bicycle_sim/config/bicycles``, then
    ``<prefix>/share/bicycle_sim/config/bicycles`` for each prefix of ``AMENT_PREFIX_PATH``.

    Raises
    ------
    ValueError
        If ``name`` contains a directory part.
    FileNotFoundError
        Listing every place tried.

    """
    filename = name if name.endswith(('.yaml', '.yml')) else f'{name}.yaml'
    if not filename or Path(filename).name != filename:
        raise ValueError(f'bicycle file name {name!r} must be a plain file name, not a path')
    tried = [directory / filename for directory in _bicycle_directories()]
    for candidate in tried:
        if candidate.is_file():
            return candidate
    raise FileNotFoundError(f'bicycle parameter file {filename!r} not found (the shipped '
                            f'bicycles: {", ".join(shipped_bicycles())}); tried:\n'
                            + '\n'.join(f'  {candidate}' for candidate in tried))


def _bicycle_directories() -> list[Path]:
    """The directories :func:`bicycle_file` searches, in order."""
    directories = [Path(__file__).resolve().parents[2] / _CONFIG_SUBDIR,
                   Path(sys.prefix) / _SHARE_SUBDIR]
    return directories + [Path(prefix) / _SHARE_SUBDIR for prefix in
                          os.environ.get('AMENT_PREFIX_PATH', '').split(os.pathsep) if prefix]


def shipped_bicycles() -> list[str]:
    """The names of the shipped bicycles (``*.yaml`` in :func:`bicycle_file`'s directories)."""
    return sorted({path.stem for directory in _bicycle_directories() if directory.is_dir()
                   for path in directory.glob('*.yaml')})


def bicycle_path(value: Union[str, os.PathLike]) -> Path:
    """The parameter file a ``bicycle`` value names: a path, or a shipped bicycle's name.

    A value with a directory separator, or naming an existing file, is that file; any other
    is the shipped bicycle of that name (:func:`bicycle_file`, e.g. ``'browser_jason'``).
    Raises FileNotFoundError (listing the shipped bicycles) when there is neither.
    """
    text = os.fspath(value)
    if os.sep in text or (os.altsep and os.altsep in text) or os.path.exists(text):
        return Path(text)
    return bicycle_file(text)


def _unpack(content: Any, lines: Mapping[str, int], source: str | None
            ) -> tuple[str | None, Mapping[str, Any] | None, list[str]]:
    """Check the structure of a parameter file's content.

    Returns the parameterisation the parameters are to be checked against (None if unknown),
    the parameter mapping (None if absent), and the structural problems.
    """
    if not isinstance(content, Mapping):
        found = 'an empty document' if content is None else f'a {type(content).__name__}'
        return None, None, [
            f'{_where(source)}the top level must be a mapping with the keys '
            f'{" and ".join(_TOP_LEVEL_KEYS)}, found {found}']
    guess = guess_parameterisation(content)
    if guess is not None and not any(key in content for key in _TOP_LEVEL_KEYS):
        return None, None, [
            f'{_where(source)}the top level holds parameter names; nest them under a '
            f"'parameters' key, beside 'parameterisation: {guess}'"]
    problems = []
    for key in content:
        if key not in _TOP_LEVEL_KEYS:
            problems.append(f'{_where(source, lines.get(str(key)))}unknown top-level key '
                            f'{_quoted(key)}{_suggestion(key, _TOP_LEVEL_KEYS)}; allowed: '
                            f'{", ".join(_TOP_LEVEL_KEYS)}')

    values = content.get('parameters')
    if 'parameters' not in content:
        problems.append(f"{_where(source)}missing top-level key 'parameters' (a mapping of "
                        'parameter name to value)')
        values = None
    elif not isinstance(values, Mapping):
        problems.append(f'{_where(source, lines.get("parameters"))}parameters = '
                        f'{_quoted(values)}: must be a mapping of parameter name to value')
        values = None

    parameterisation = content.get('parameterisation')
    where = _where(source, lines.get('parameterisation'))
    allowed = ', '.join(PARAMETERISATIONS)
    if 'parameterisation' not in content or parameterisation not in PARAMETERISATIONS:
        if 'parameterisation' not in content:
            problem = f"{where}missing top-level key 'parameterisation'; allowed: {allowed}"
        else:
            problem = f'{where}parameterisation = {_quoted(parameterisation)}: allowed: {allowed}'
        parameterisation = None if values is None else guess_parameterisation(values)
        if parameterisation is not None:
            problem += (f' (the parameters are checked as {parameterisation!r}, whose names '
                        'they match best)')
        problems.append(problem)
    return parameterisation, values, problems


def _listed(keys, count: int = 10) -> str:
    """Return the first ``count`` keys, quoted, and how many more there are."""
    keys = list(keys)
    shown = ', '.join(_quoted(key) for key in keys[:count])
    return shown + (f' and {len(keys) - count} more' if len(keys) > count else '')


def _suggestion(key: Any, names) -> str:
    """Return ``' (did you mean ...?)'`` for close names, or an empty string."""
    if not isinstance(key, str) or len(key) > 2 * MAX_QUOTED:
        return ''
    close = difflib.get_close_matches(key, names, n=3, cutoff=0.6)
    if not close:
        close = [name for name in names if name.lower() == str(key).lower()]
    return f' (did you mean {" or ".join(repr(name) for name in close)}?)' if close else ''


def _as_number(value: Any) -> tuple[float | None, str | None]:
    """Return (the value as a finite float, None) or (None, what is wrong with it)."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        hint = f'got a {type(value).__name__}'
        if isinstance(value, str):
            try:
                float(value)
            except ValueError:
                pass
            else:
                hint += ('; write it without quotes, and an exponent with a decimal point '
                         '(1.0e-3, not 1e-3) or YAML reads a string')
        return None, f'must be a number ({hint})'
    try:
        number = float(value)
    except OverflowError:
        number = math.inf
    if not math.isfinite(number):
        return None, 'must be a finite number'
    return number, None


#: Largest magnitude of any parameter in SI units (a bicycle is not kilometres long).
MAX_MAGNITUDE = 1.0e6


def _value_problems(values: Mapping[str, Any], parameterisation: str, key_prefix: str,
                    lines: Mapping[str, int], source: str | None) -> list[str]:
    """Check the names, types and physical plausibility of a flat parameter mapping."""
    names = NAMES[parameterisation]
    descriptions = DESCRIPTIONS[parameterisation]
    problems = []

    def report(key, message, show_value=True):
        where = _where(source, lines.get(f'{key_prefix}{key}'))
        shown = f' = {_quoted(values[key])}' if show_value else ''
        problems.append(f'{where}{_clipped(f"{key_prefix}{key}")}{shown}: {message}')

    for key in values:
        if key not in names:
            report(key, f'unknown {parameterisation} parameter{_suggestion(key, names)}',
                   show_value=False)
    missing = [name for name in names if name not in values]
    if missing:
        other = guess_parameterisation(values)
        hint = ''
        if other not in (None, parameterisation):
            hint = f'; the names given look like the {other!r} parameterisation'
        problems.append(f'{_where(source)}missing {parameterisation} parameters: '
                        f'{", ".join(key_prefix + name for name in missing)}{hint}')

    number = {}  # the parameters that are valid numbers so far
    for name in names:
        if name not in values:
            continue
        value, error = _as_number(values[name])
        if error:
            report(name, f'{error} ({descriptions[name]})')
        elif abs(value) > MAX_MAGNITUDE:   # the model's arithmetic would overflow
            report(name, f'must be at most {MAX_MAGNITUDE:g} in magnitude, in SI units '
                         f'({descriptions[name]})')
        else:
            number[name] = value

    for name in POSITIVE[parameterisation]:
        if name in number and number[name] <= 0.0:
            report(name, f'must be > 0 ({descriptions[name]})')
            del number[name]
    if 'lam' in number and not abs(number['lam']) < math.pi / 2.0:
        hint = ' (degrees given? use radians)' if abs(number['lam']) < 90.0 else ''
        report('lam', f'must be in (-pi/2, pi/2), i.e. |lam| < {math.pi / 2.0!r}{hint} '
                      f'({descriptions["lam"]})')
        del number['lam']

    # Checks that combine parameters run only on those that passed their own checks.
    for body in BODIES[parameterisation]:
        keys = [key for key in (body.xx, body.yy, body.zz, body.xz) if key]
        if all(key in number for key in keys):
            problem = inertia_problem(body, number, key_prefix)
            if problem:
                where = _where(source, lines.get(f'{key_prefix}{body.xx}'))
                problems.append(f'{where}{problem}')

    spacing = wheel_spacing(number, parameterisation)
    if spacing is not None and not spacing[0] > spacing[1]:
        shown = ', '.join(f'{key_prefix}{name} = {_quoted(values[name])}'
                          for name in WHEEL_GEOMETRY[parameterisation])
        problems.append(
            f'{_where(source)}{shown}: the wheels overlap: the distance between the wheel '
            f'centres, {spacing[0]:.6g} m, must exceed the sum of the wheel radii, '
            f'{spacing[1]:.6g} m')
    elif spacing is not None:
        problems += [f'{_where(source)}{problem}'
                     for problem in upright_problems(number, parameterisation, key_prefix)]
    return problems


def _checked_moore(values: Mapping[str, Any], parameterisation: str, key_prefix: str,
                   lines: Mapping[str, int], source: str | None
                   ) -> tuple[dict[str, float] | None, list[str]]:
    """Validate a flat parameter mapping and return (its Moore set or None, the problems).

    A valid benchmark set is converted and the converted set checked as well.
    """
    problems = _value_problems(values, parameterisation, key_prefix, lines, source)
    if problems:
        return None, problems
    numeric = {name: float(values[name]) for name in NAMES[parameterisation]}
    if parameterisation == 'moore':
        return {name: numeric[name] for name in MOORE_PARAMETERS}, []
    moore = benchmark_to_moore(numeric)
    problems = [f'{_where(source)}after conversion to the moore parameterisation: {problem}'
                for problem in _value_problems(moore, 'moore', '', {}, None)]
    return (None if problems else moore), problems
