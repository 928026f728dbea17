"""Physical parameters of the Carvallo-Whipple bicycle: names, conversion, validated loading.

Two parameterisations of the same model are supported:

``benchmark``
    The 26 parameters of Meijaard, Papadopoulos, Ruina and Schwab (2007), "Linearized dynamics
    equations for the balance and steer of a bicycle: a benchmark and review", Proc. R. Soc. A
    463:1955-1982, Table 1 (:data:`BENCHMARK_PARAMETERS`).  Axes: origin at the rear wheel
    contact point in the upright reference configuration, x forward, y to the right, z down;
    mass centre heights are therefore negative.  Inertias are tensor components about each
    body's mass centre (the wheels about their centres) in those axes.
``moore``
    The 26 parameters of Moore (2012), "Human Control of a Bicycle", PhD dissertation, UC Davis,
    as used by the PyDy Carvallo-Whipple example (:data:`MOORE_PARAMETERS`).  This is the set the
    equations of motion consume.  Rear frame axes C: c2 along the rear wheel axle (to the
    right), c3 parallel to the steer axis pointing down, c1 = c2 x c3 perpendicular to the steer
    axis pointing forward; in the upright configuration C is pitched from the ground axes by the
    steer axis tilt.  Front frame axes E: C rotated by the steer angle about c3, so e3 lies along
    the steer axis (down) and e2 along the front wheel axle.  z is down throughout.

:func:`load_parameters` always returns the Moore set; a benchmark set is converted with
:func:`benchmark_to_moore` (Moore 2012; DynamicistToolKit ``dtk.bicycle.benchmark_to_moore``,
with the front frame mass centre measured from the front wheel centre).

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
gravity, a steer axis tilt outside (-pi/2, pi/2), overlapping wheels, and inertia tensors that
are not positive definite or violate the triangle inequality.

This module imports only the standard library and PyYAML, so it is cheap to import.
"""

from collections.abc import Mapping
import difflib
import math
import numbers
import os
from pathlib import Path
import sys
from typing import Any, NamedTuple, Union

import yaml
from bicycle_sim.errors import ParameterError

__all__ = [
    'BENCHMARK_DESCRIPTIONS',
    'BENCHMARK_PARAMETERS',
    'MOORE_DESCRIPTIONS',
    'MOORE_PARAMETERS',
    'PARAMETERISATIONS',
    'ParameterError',
    'benchmark_to_moore',
    'bicycle_file',
    'default_parameter_file',
    'load_parameters',
    'validate_parameters',
]

#: Names of the parameterisations a parameter file may declare.
PARAMETERISATIONS = ('benchmark', 'moore')

#: Moore (2012) parameter names, in the order :func:`load_parameters` returns them.
MOORE_PARAMETERS = (
    'rf', 'rr', 'd1', 'd2', 'd3', 'l1', 'l2', 'l3', 'l4', 'mc', 'md', 'me', 'mf',
    'ic11', 'ic22', 'ic33', 'ic31', 'id11', 'id22', 'ie11', 'ie22', 'ie33', 'ie31',
    'if11', 'if22', 'g',
)

#: One-line meaning and SI unit of every Moore parameter.
MOORE_DESCRIPTIONS = {
    'rf': 'front wheel radius [m]',
    'rr': 'rear wheel radius [m]',
    'd1': 'perpendicular distance from the steer axis to the rear wheel centre (rear offset) [m]',
    'd2': 'distance along the steer axis between the feet of the perpendiculars from the rear '
          'and front wheel centres (wheel separation along the steer axis) [m]',
    'd3': 'perpendicular distance from the steer axis to the front wheel centre '
          '(fork offset) [m]',
    'l1': 'distance in the c1 direction from the rear wheel centre to the rear frame mass '
          'centre [m]',
    'l2': 'distance in the c3 direction from the rear wheel centre to the rear frame mass '
          'centre [m]',
    'l3': 'distance in the e1 direction from the front wheel centre to the front frame mass '
          'centre [m]',
    'l4': 'distance in the e3 direction from the front wheel centre to the front frame mass '
          'centre [m]',
    'mc': 'rear frame mass (frame and rider, body C) [kg]',
    'md': 'rear wheel mass (body D) [kg]',
    'me': 'front frame mass (fork and handlebar, body E) [kg]',
    'mf': 'front wheel mass (body F) [kg]',
    'ic11': 'rear frame moment of inertia about its mass centre, c1 axis [kg m^2]',
    'ic22': 'rear frame moment of inertia about its mass centre, c2 axis [kg m^2]',
    'ic33': 'rear frame moment of inertia about its mass centre, c3 axis [kg m^2]',
    'ic31': 'rear frame product of inertia c3-c1 about its mass centre [kg m^2]',
    'id11': 'rear wheel moment of inertia about its centre, about a diameter (c1 and c3 axes) '
            '[kg m^2]',
    'id22': 'rear wheel moment of inertia about its axle (c2 axis) [kg m^2]',
    'ie11': 'front frame moment of inertia about its mass centre, e1 axis [kg m^2]',
    'ie22': 'front frame moment of inertia about its mass centre, e2 axis [kg m^2]',
    'ie33': 'front frame moment of inertia about its mass centre, e3 axis [kg m^2]',
    'ie31': 'front frame product of inertia e3-e1 about its mass centre [kg m^2]',
    'if11': 'front wheel moment of inertia about its centre, about a diameter (e1 and e3 axes) '
            '[kg m^2]',
    'if22': 'front wheel moment of inertia about its axle (e2 axis) [kg m^2]',
    'g': 'gravitational acceleration [m/s^2]',
}

#: Meijaard et al. (2007) Table 1 parameter names, in the order of that table.
BENCHMARK_PARAMETERS = (
    'w', 'c', 'lam', 'g', 'rR', 'mR', 'IRxx', 'IRyy', 'xB', 'zB', 'mB', 'IBxx', 'IByy', 'IBzz',
    'IBxz', 'xH', 'zH', 'mH', 'IHxx', 'IHyy', 'IHzz', 'IHxz', 'rF', 'mF', 'IFxx', 'IFyy',
)

#: One-line meaning and SI unit of every benchmark parameter (axes x forward, y right, z down).
BENCHMARK_DESCRIPTIONS = {
    'w': 'wheelbase, horizontal distance between the wheel contact points [m]',
    'c': 'trail, horizontal distance from the front contact point back to where the steer '
         'axis meets the ground (positive when the contact point is behind it) [m]',
    'lam': 'steer axis tilt, angle of the steer axis from the vertical (pi/2 minus the head '
           'angle), in (-pi/2, pi/2) [rad]',
    'g': 'gravitational acceleration [m/s^2]',
    'rR': 'rear wheel radius [m]',
    'mR': 'rear wheel mass [kg]',
    'IRxx': 'rear wheel moment of inertia about its centre, about a diameter (x and z axes) '
            '[kg m^2]',
    'IRyy': 'rear wheel moment of inertia about its axle (y axis) [kg m^2]',
    'xB': 'rear body (frame and rider) mass centre, x coordinate from the rear contact '
          'point [m]',
    'zB': 'rear body (frame and rider) mass centre, z coordinate from the rear contact point '
          '(negative: above the ground) [m]',
    'mB': 'rear body (frame and rider) mass [kg]',
    'IBxx': 'rear body moment of inertia about its mass centre, x axis [kg m^2]',
    'IByy': 'rear body moment of inertia about its mass centre, y axis [kg m^2]',
    'IBzz': 'rear body moment of inertia about its mass centre, z axis [kg m^2]',
    'IBxz': 'rear body product of inertia x-z (tensor component) about its mass centre '
            '[kg m^2]',
    'xH': 'front handlebar and fork assembly mass centre, x coordinate from the rear contact '
          'point [m]',
    'zH': 'front handlebar and fork assembly mass centre, z coordinate from the rear contact '
          'point (negative: above the ground) [m]',
    'mH': 'front handlebar and fork assembly mass [kg]',
    'IHxx': 'front handlebar and fork moment of inertia about its mass centre, x axis '
            '[kg m^2]',
    'IHyy': 'front handlebar and fork moment of inertia about its mass centre, y axis '
            '[kg m^2]',
    'IHzz': 'front handlebar and fork moment of inertia about its mass centre, z axis '
            '[kg m^2]',
    'IHxz': 'front handlebar and fork product of inertia x-z (tensor component) about its '
            'mass centre [kg m^2]',
    'rF': 'front wheel radius [m]',
    'mF': 'front wheel mass [kg]',
    'IFxx': 'front wheel moment of inertia about its centre, about a diameter (x and z axes) '
            '[kg m^2]',
    'IFyy': 'front wheel moment of inertia about its axle (y axis) [kg m^2]',
}

_NAMES = {'benchmark': BENCHMARK_PARAMETERS, 'moore': MOORE_PARAMETERS}
_DESCRIPTIONS = {'benchmark': BENCHMARK_DESCRIPTIONS, 'moore': MOORE_DESCRIPTIONS}
_TOP_LEVEL_KEYS = ('parameterisation', 'parameters')

# Parameters that must be strictly positive: masses, radii, wheelbase, gravity.
_POSITIVE = {
    'benchmark': ('w', 'g', 'rR', 'mR', 'mB', 'mH', 'rF', 'mF'),
    'moore': ('rf', 'rr', 'mc', 'md', 'me', 'mf', 'g'),
}

# The parameters that fix the wheel centre distance and the wheel radii in each form.
_WHEEL_GEOMETRY = {
    'benchmark': ('w', 'rR', 'rF'),
    'moore': ('d1', 'd2', 'd3', 'rr', 'rf'),
}


class _Body(NamedTuple):
    """Keys of an inertia tensor [[xx, 0, xz], [0, yy, 0], [xz, 0, zz]]; xz None means 0."""

    name: str
    xx: str
    yy: str
    zz: str
    xz: str | None


# The wheels are symmetric: their moment about the third axis equals the first (zz = xx).
_BODIES = {
    'benchmark': (
        _Body('rear body B', 'IBxx', 'IByy', 'IBzz', 'IBxz'),
        _Body('front handlebar and fork H', 'IHxx', 'IHyy', 'IHzz', 'IHxz'),
        _Body('rear wheel R', 'IRxx', 'IRyy', 'IRxx', None),
        _Body('front wheel F', 'IFxx', 'IFyy', 'IFxx', None),
    ),
    'moore': (
        _Body('rear frame C', 'ic11', 'ic22', 'ic33', 'ic31'),
        _Body('front frame E', 'ie11', 'ie22', 'ie33', 'ie31'),
        _Body('rear wheel D', 'id11', 'id22', 'id11', None),
        _Body('front wheel F', 'if11', 'if22', 'if11', None),
    ),
}

# A principal moment may exceed the sum of the other two by this fraction of the trace (a flat
# body meets the triangle inequality with equality; rounding must not make it fail).
_TRIANGLE_TOLERANCE = 1e-12

_CONFIG_SUBDIR = Path('config') / 'bicycles'
_SHARE_SUBDIR = Path('share') / 'bicycle_sim' / _CONFIG_SUBDIR

ParameterSource = Union[None, str, os.PathLike, Mapping[str, Any]]


def benchmark_to_moore(bench: Mapping[str, float]) -> dict[str, float]:
    """Convert Meijaard et al. (2007) benchmark parameters to Moore (2012) parameters.

    Parameters
    ----------
    bench : mapping
        Every name of :data:`BENCHMARK_PARAMETERS` with its value in SI units; other keys are
        ignored.  The values are not validated here (use :func:`load_parameters`).

    Returns
    -------
    dict
        The 26 :data:`MOORE_PARAMETERS`, in that order, as floats.  l3 and l4 locate the front
        frame mass centre from the front wheel centre (the "new mass centre" form of
        ``dtk.bicycle.benchmark_to_moore``).

    Raises
    ------
    ParameterError
        If any benchmark parameter is missing.

    Notes
    -----
    In the upright configuration the rear frame axes C are the benchmark axes pitched by the
    steer axis tilt lam about y: c1 = (cos lam, 0, -sin lam), c3 = (sin lam, 0, cos lam).
    Moore's lengths are the projections on c1 and c3 of vectors between points whose
    benchmark coordinates are known: the rear wheel centre (0, 0, -rR), the front wheel centre
    (w, 0, -rF), the point (w + c, 0, 0) where the steer axis meets the ground, and the two
    mass centres.  The inertia tensors are rotated into C (equal to E at zero steer).

    """
    missing = [name for name in BENCHMARK_PARAMETERS if name not in bench]
    if missing:
        raise ParameterError([f'missing benchmark parameters: {", ".join(missing)}'])
    b = {name: float(bench[name]) for name in BENCHMARK_PARAMETERS}
    cos, sin = math.cos(b['lam']), math.sin(b['lam'])

    def along_c1(x, z):
        """Return the c1 component of the benchmark-axes vector (x, 0, z)."""
        return cos * x - sin * z

    def along_c3(x, z):
        """Return the c3 component of the benchmark-axes vector (x, 0, z)."""
        return sin * x + cos * z

    def rotated(ixx, izz, ixz):
        """Return the 11, 33, 31 components in C of a tensor with xx, zz, xz components."""
        return (cos * cos * ixx - 2.0 * sin * cos * ixz + sin * sin * izz,
                sin * sin * ixx + 2.0 * sin * cos * ixz + cos * cos * izz,
                sin * cos * (ixx - izz) + (cos * cos - sin * sin) * ixz)

    ic11, ic33, ic31 = rotated(b['IBxx'], b['IBzz'], b['IBxz'])
    ie11, ie33, ie31 = rotated(b['IHxx'], b['IHzz'], b['IHxz'])
    moore = {
        'rf': b['rF'],
        'rr': b['rR'],
        # rear wheel centre -> steer axis ground point, and steer axis -> front wheel centre
        'd1': along_c1(b['w'] + b['c'], b['rR']),
        'd2': along_c3(b['w'], b['rR'] - b['rF']),
        'd3': along_c1(-b['c'], -b['rF']),
        # rear wheel centre -> rear body mass centre
        'l1': along_c1(b['xB'], b['zB'] + b['rR']),
        'l2': along_c3(b['xB'], b['zB'] + b['rR']),
        # front wheel centre -> front assembly mass centre
        'l3': along_c1(b['xH'] - b['w'], b['zH'] + b['rF']),
        'l4': along_c3(b['xH'] - b['w'], b['zH'] + b['rF']),
        'mc': b['mB'],
        'md': b['mR'],
        'me': b['mH'],
        'mf': b['mF'],
        'ic11': ic11,
        'ic22': b['IByy'],
        'ic33': ic33,
        'ic31': ic31,
        'id11': b['IRxx'],
        'id22': b['IRyy'],
        'ie11': ie11,
        'ie22': b['IHyy'],
        'ie33': ie33,
        'ie31': ie31,
        'if11': b['IFxx'],
        'if22': b['IFyy'],
        'g': b['g'],
    }
    return {name: moore[name] for name in MOORE_PARAMETERS}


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
        docstring); or a mapping, either structured like a parameter file (it has a
        ``parameterisation`` or ``parameters`` key) or flat, parameter name to value, with the
        parameterisation inferred from the names.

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
        content, lines, problems = _read_yaml(Path(source))
        flat = False
    elif isinstance(source, Mapping):
        label, content, lines, problems = None, source, {}, []
        flat = not any(key in source for key in _TOP_LEVEL_KEYS)
    else:
        raise TypeError('source must be None, a path or a mapping, not '
                        f'{type(source).__name__}')

    if flat:
        parameterisation, values = _guess_parameterisation(content), content
        if parameterisation is None:
            problems.append(
                'the parameter names match neither parameterisation; expected the names of '
                f'MOORE_PARAMETERS ({", ".join(MOORE_PARAMETERS)}) or of BENCHMARK_PARAMETERS '
                f'({", ".join(BENCHMARK_PARAMETERS)}), got '
                f'{", ".join(repr(key) for key in content) or "no parameters"}')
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
    directories = [
        Path(__file__).resolve().parents[2] / _CONFIG_SUBDIR,
        Path(sys.prefix) / _SHARE_SUBDIR,
    ]
    directories += [Path(prefix) / _SHARE_SUBDIR
                    for prefix in os.environ.get('AMENT_PREFIX_PATH', '').split(os.pathsep)
                    if prefix]
    tried = [directory / filename for directory in directories]
    for candidate in tried:
        if candidate.is_file():
            return candidate
    raise FileNotFoundError(f'bicycle parameter file {filename!r} not found; tried:\n'
                            + '\n'.join(f'  {candidate}' for candidate in tried))


def _where(source: str | None, line: int | str | None = None) -> str:
    """Return the ``path:line: `` prefix of a problem (empty when the source is unknown)."""
    if source is None:
        return ''
    return f'{source}:{line}: ' if line else f'{source}: '


def _read_yaml(path: Path) -> tuple[Any, dict[str, int], list[str]]:
    """Parse a parameter file.

    Returns the parsed content, the line of each top-level and ``parameters`` key (keyed
    ``'parameterisation'``, ``'parameters.w'``, ...), and the duplicate keys found.  Raises
    :class:`ParameterError` if the file cannot be read or parsed.
    """
    label = str(path)
    try:
        text = path.read_text(encoding='utf-8')
    except FileNotFoundError:
        raise ParameterError([f'{label}: file not found'], label) from None
    except (OSError, UnicodeDecodeError) as error:
        raise ParameterError([f'{label}: cannot read the file: {error}'], label) from None
    loader = yaml.SafeLoader(text)
    try:
        node = loader.get_single_node()
        content = None if node is None else loader.construct_document(node)
    except yaml.MarkedYAMLError as error:
        mark = error.problem_mark or error.context_mark
        line = f'{mark.line + 1}:{mark.column + 1}' if mark else None
        reason = '; '.join(part for part in (error.context, error.problem) if part)
        raise ParameterError([f'{_where(label, line)}YAML syntax error: {reason}'],
                             label) from None
    except yaml.YAMLError as error:
        raise ParameterError([f'{label}: YAML error: {error}'], label) from None
    finally:
        loader.dispose()

    lines: dict[str, int] = {}
    problems: list[str] = []

    def record(mapping_node, prefix):
        for key_node, _ in mapping_node.value:
            if not isinstance(key_node, yaml.ScalarNode):
                continue
            key = prefix + key_node.value
            line = key_node.start_mark.line + 1
            if key in lines:
                problems.append(f'{_where(label, line)}{key}: duplicate key (first on line '
                                f'{lines[key]}); each key may appear only once')
            else:
                lines[key] = line

    if isinstance(node, yaml.MappingNode):
        record(node, '')
        # The parameters the constructor kept: those of the last 'parameters' key.
        kept = [value_node for key_node, value_node in node.value
                if isinstance(key_node, yaml.ScalarNode) and key_node.value == 'parameters']
        if kept and isinstance(kept[-1], yaml.MappingNode):
            record(kept[-1], 'parameters.')
    return content, lines, problems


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
    guess = _guess_parameterisation(content)
    if guess is not None and not any(key in content for key in _TOP_LEVEL_KEYS):
        return None, None, [
            f'{_where(source)}the top level holds parameter names; nest them under a '
            f"'parameters' key, beside 'parameterisation: {guess}'"]
    problems = []
    for key in content:
        if key not in _TOP_LEVEL_KEYS:
            problems.append(f'{_where(source, lines.get(str(key)))}unknown top-level key '
                            f'{key!r}{_suggestion(key, _TOP_LEVEL_KEYS)}; allowed: '
                            f'{", ".join(_TOP_LEVEL_KEYS)}')

    values = content.get('parameters')
    if 'parameters' not in content:
        problems.append(f"{_where(source)}missing top-level key 'parameters' (a mapping of "
                        'parameter name to value)')
        values = None
    elif not isinstance(values, Mapping):
        problems.append(f'{_where(source, lines.get("parameters"))}parameters = {values!r}: '
                        'must be a mapping of parameter name to value')
        values = None

    parameterisation = content.get('parameterisation')
    where = _where(source, lines.get('parameterisation'))
    allowed = ', '.join(PARAMETERISATIONS)
    if 'parameterisation' not in content or parameterisation not in PARAMETERISATIONS:
        if 'parameterisation' not in content:
            problem = f"{where}missing top-level key 'parameterisation'; allowed: {allowed}"
        else:
            problem = f'{where}parameterisation = {parameterisation!r}: allowed: {allowed}'
        parameterisation = None if values is None else _guess_parameterisation(values)
        if parameterisation is not None:
            problem += (f' (the parameters are checked as {parameterisation!r}, whose names '
                        'they match best)')
        problems.append(problem)
    return parameterisation, values, problems


def _guess_parameterisation(values: Mapping[str, Any]) -> str | None:
    """Return the parameterisation whose names most keys belong to, None if neither or tied."""
    shared = set(BENCHMARK_PARAMETERS) & set(MOORE_PARAMETERS)
    scores = {name: sum(key in _NAMES[name] and key not in shared for key in values)
              for name in PARAMETERISATIONS}
    best = max(PARAMETERISATIONS, key=scores.get)
    if scores[best] == 0 or list(scores.values()).count(scores[best]) > 1:
        return None
    return best


def _suggestion(key: Any, names) -> str:
    """Return ``' (did you mean ...?)'`` for close names, or an empty string."""
    close = difflib.get_close_matches(str(key), names, n=3, cutoff=0.6)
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


def _value_problems(values: Mapping[str, Any], parameterisation: str, key_prefix: str,
                    lines: Mapping[str, int], source: str | None) -> list[str]:
    """Check the names, types and physical plausibility of a flat parameter mapping."""
    names = _NAMES[parameterisation]
    descriptions = _DESCRIPTIONS[parameterisation]
    problems = []

    def report(key, message, show_value=True):
        where = _where(source, lines.get(f'{key_prefix}{key}'))
        shown = f' = {values[key]!r}' if show_value else ''
        problems.append(f'{where}{key_prefix}{key}{shown}: {message}')

    for key in values:
        if key not in names:
            report(key, f'unknown {parameterisation} parameter{_suggestion(key, names)}',
                   show_value=False)
    missing = [name for name in names if name not in values]
    if missing:
        other = _guess_parameterisation(values)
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
        else:
            number[name] = value

    for name in _POSITIVE[parameterisation]:
        if name in number and number[name] <= 0.0:
            report(name, f'must be > 0 ({descriptions[name]})')
            del number[name]
    if 'lam' in number and not abs(number['lam']) < math.pi / 2.0:
        hint = ' (degrees given? use radians)' if abs(number['lam']) < 90.0 else ''
        report('lam', f'must be in (-pi/2, pi/2), i.e. |lam| < {math.pi / 2.0!r}{hint} '
                      f'({descriptions["lam"]})')
        del number['lam']

    # Checks that combine parameters run only on those that passed their own checks.
    for body in _BODIES[parameterisation]:
        keys = [key for key in (body.xx, body.yy, body.zz, body.xz) if key]
        if all(key in number for key in keys):
            problem = _inertia_problem(body, number, key_prefix)
            if problem:
                where = _where(source, lines.get(f'{key_prefix}{body.xx}'))
                problems.append(f'{where}{problem}')

    spacing = _wheel_spacing(number, parameterisation)
    if spacing is not None and not spacing[0] > spacing[1]:
        shown = ', '.join(f'{key_prefix}{name} = {values[name]!r}'
                          for name in _WHEEL_GEOMETRY[parameterisation])
        problems.append(
            f'{_where(source)}{shown}: the wheels overlap: the distance between the wheel '
            f'centres, {spacing[0]:.6g} m, must exceed the sum of the wheel radii, '
            f'{spacing[1]:.6g} m')
    return problems


def _wheel_spacing(number: Mapping[str, float], parameterisation: str
                   ) -> tuple[float, float] | None:
    """Return (distance between the wheel centres, sum of the wheel radii), None if unknown."""
    if not all(name in number for name in _WHEEL_GEOMETRY[parameterisation]):
        return None
    if parameterisation == 'benchmark':
        return (math.hypot(number['w'], number['rR'] - number['rF']),
                number['rR'] + number['rF'])
    # The front wheel centre is d1 + d3 along c1 and d2 along c3 from the rear wheel centre.
    return (math.hypot(number['d1'] + number['d3'], number['d2']),
            number['rr'] + number['rf'])


def _inertia_problem(body: _Body, number: Mapping[str, float], key_prefix: str
                     ) -> str | None:
    """Return why a body's inertia tensor is not physical, or None if it is.

    The tensor [[xx, 0, xz], [0, yy, 0], [xz, 0, zz]] must be positive definite and its
    principal moments must satisfy the triangle inequality (each at most the sum of the other
    two), as the moments of any mass distribution do.
    """
    xx, yy, zz = number[body.xx], number[body.yy], number[body.zz]
    xz = number[body.xz] if body.xz else 0.0
    mean, radius = (xx + zz) / 2.0, math.hypot((xx - zz) / 2.0, xz)
    moments = sorted((mean - radius, yy, mean + radius))
    shown = ', '.join(f'{key_prefix}{key} = {number[key]!r}'
                      for key in dict.fromkeys((body.xx, body.yy, body.zz, body.xz)) if key)
    if body.zz == body.xx:
        third = body.xx[:-2] + ('zz' if body.xx.endswith('xx') else '33')
        shown += f' (symmetric wheel: {third} = {body.xx})'
    principal = ', '.join(f'{moment:.6g}' for moment in moments)
    if moments[0] <= 0.0:
        return (f'{shown}: the {body.name} inertia tensor is not positive definite (principal '
                f'moments {principal} [kg m^2]); all principal moments must be > 0')
    excess = moments[2] - (moments[0] + moments[1])
    if excess > _TRIANGLE_TOLERANCE * sum(moments):
        return (f'{shown}: the {body.name} inertia tensor violates the triangle inequality '
                f'(principal moments {principal} [kg m^2]): the largest exceeds the sum of the '
                f'other two by {excess:.3g}; each must be at most the sum of the other two')
    return None


def _checked_moore(values: Mapping[str, Any], parameterisation: str, key_prefix: str,
                   lines: Mapping[str, int], source: str | None
                   ) -> tuple[dict[str, float] | None, list[str]]:
    """Validate a flat parameter mapping and return (its Moore set or None, the problems).

    A valid benchmark set is converted and the converted set checked as well.
    """
    problems = _value_problems(values, parameterisation, key_prefix, lines, source)
    if problems:
        return None, problems
    numeric = {name: float(values[name]) for name in _NAMES[parameterisation]}
    if parameterisation == 'moore':
        return {name: numeric[name] for name in MOORE_PARAMETERS}, []
    moore = benchmark_to_moore(numeric)
    problems = [f'{_where(source)}after conversion to the moore parameterisation: {problem}'
                for problem in _value_problems(moore, 'moore', '', {}, None)]
    return (None if problems else moore), problems
