"""The parameter tables of the Carvallo-Whipple bicycle and the benchmark-to-Moore conversion.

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

:func:`bicycle_sim.dynamics.parameters.load_parameters` always returns the Moore set; a
benchmark set is converted with :func:`benchmark_to_moore` (Moore 2012; DynamicistToolKit
``dtk.bicycle.benchmark_to_moore``, with the front frame mass centre measured from the front
wheel centre).

Reading and validating parameter files is :mod:`bicycle_sim.dynamics.parameters`.  This
module imports only the standard library.
"""

from collections.abc import Mapping
import math
from typing import Any, NamedTuple

from bicycle_sim.errors import ParameterError

__all__ = [
    'ABOVE_GROUND',
    'BENCHMARK_DESCRIPTIONS',
    'BENCHMARK_PARAMETERS',
    'BODIES',
    'Body',
    'DESCRIPTIONS',
    'MOORE_DESCRIPTIONS',
    'MOORE_PARAMETERS',
    'NAMES',
    'PARAMETERISATIONS',
    'POSITIVE',
    'TRIANGLE_TOLERANCE',
    'UPRIGHT_GEOMETRY',
    'WHEEL_GEOMETRY',
    'benchmark_to_moore',
    'configuration_problem',
    'guess_parameterisation',
    'inertia_problem',
    'upright_heights',
    'upright_pitch',
    'upright_problems',
    'wheel_spacing',
]

#: Names of the parameterisations a parameter file may declare.
PARAMETERISATIONS = ('benchmark', 'moore')

#: Moore (2012) parameter names, in the order
#: :func:`bicycle_sim.dynamics.parameters.load_parameters` returns them.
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

#: Parameter names of each parameterisation.
NAMES = {'benchmark': BENCHMARK_PARAMETERS, 'moore': MOORE_PARAMETERS}
#: Parameter descriptions of each parameterisation.
DESCRIPTIONS = {'benchmark': BENCHMARK_DESCRIPTIONS, 'moore': MOORE_DESCRIPTIONS}

#: Parameters that must be strictly positive: masses, radii, wheelbase, gravity.
POSITIVE = {
    'benchmark': ('w', 'g', 'rR', 'mR', 'mB', 'mH', 'rF', 'mF'),
    'moore': ('rf', 'rr', 'mc', 'md', 'me', 'mf', 'g'),
}

#: The parameters that fix the wheel centre distance and the wheel radii in each form.
WHEEL_GEOMETRY = {
    'benchmark': ('w', 'rR', 'rF'),
    'moore': ('d1', 'd2', 'd3', 'rr', 'rf'),
}

#: The parameters that fix the upright configuration (pitch and mass centre heights).
UPRIGHT_GEOMETRY = {
    'benchmark': ('zB', 'zH'),
    'moore': ('rr', 'rf', 'd1', 'd2', 'd3', 'l1', 'l2', 'l3', 'l4'),
}


class Body(NamedTuple):
    """Keys of an inertia tensor [[xx, 0, xz], [0, yy, 0], [xz, 0, zz]]; xz None means 0."""

    name: str
    xx: str
    yy: str
    zz: str
    xz: str | None


#: The inertia tensors of the four bodies in each parameterisation.  The wheels are
#: symmetric: their moment about the third axis equals the first (zz = xx).
BODIES = {
    'benchmark': (
        Body('rear body B', 'IBxx', 'IByy', 'IBzz', 'IBxz'),
        Body('front handlebar and fork H', 'IHxx', 'IHyy', 'IHzz', 'IHxz'),
        Body('rear wheel R', 'IRxx', 'IRyy', 'IRxx', None),
        Body('front wheel F', 'IFxx', 'IFyy', 'IFxx', None),
    ),
    'moore': (
        Body('rear frame C', 'ic11', 'ic22', 'ic33', 'ic31'),
        Body('front frame E', 'ie11', 'ie22', 'ie33', 'ie31'),
        Body('rear wheel D', 'id11', 'id22', 'id11', None),
        Body('front wheel F', 'if11', 'if22', 'if11', None),
    ),
}

#: A principal moment may exceed the sum of the other two by this fraction of the trace (a flat
#: body meets the triangle inequality with equality; rounding must not make it fail).
TRIANGLE_TOLERANCE = 1e-12


def _along_c1(cos: float, sin: float, x: float, z: float) -> float:
    """Return the c1 component of the benchmark-axes vector (x, 0, z); cos, sin of lam."""
    return cos * x - sin * z


def _along_c3(cos: float, sin: float, x: float, z: float) -> float:
    """Return the c3 component of the benchmark-axes vector (x, 0, z); cos, sin of lam."""
    return sin * x + cos * z


def _rotated(cos: float, sin: float, ixx: float, izz: float, ixz: float
             ) -> tuple[float, float, float]:
    """Return the 11, 33, 31 components in C of a tensor with xx, zz, xz components."""
    return (cos * cos * ixx - 2.0 * sin * cos * ixz + sin * sin * izz,
            sin * sin * ixx + 2.0 * sin * cos * ixz + cos * cos * izz,
            sin * cos * (ixx - izz) + (cos * cos - sin * sin) * ixz)


#: Moore parameters that are benchmark parameters under another name (Moore: benchmark).
_RENAMED = {'rf': 'rF', 'rr': 'rR', 'mc': 'mB', 'md': 'mR', 'me': 'mH', 'mf': 'mF',
            'ic22': 'IByy', 'id11': 'IRxx', 'id22': 'IRyy', 'ie22': 'IHyy', 'if11': 'IFxx',
            'if22': 'IFyy', 'g': 'g'}


def benchmark_to_moore(bench: Mapping[str, float]) -> dict[str, float]:
    """Convert Meijaard et al. (2007) benchmark parameters to Moore (2012) parameters.

    Parameters
    ----------
    bench : mapping
        Every name of :data:`BENCHMARK_PARAMETERS` with its value in SI units; other keys are
        ignored.  The values are not validated here (use
        :func:`bicycle_sim.dynamics.parameters.load_parameters`).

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
    ic11, ic33, ic31 = _rotated(cos, sin, b['IBxx'], b['IBzz'], b['IBxz'])
    ie11, ie33, ie31 = _rotated(cos, sin, b['IHxx'], b['IHzz'], b['IHxz'])
    moore = {name: b[bench_name] for name, bench_name in _RENAMED.items()}
    moore.update(
        # rear wheel centre -> steer axis ground point, and steer axis -> front wheel centre
        d1=_along_c1(cos, sin, b['w'] + b['c'], b['rR']),
        d2=_along_c3(cos, sin, b['w'], b['rR'] - b['rF']),
        d3=_along_c1(cos, sin, -b['c'], -b['rF']),
        # rear wheel centre -> rear body mass centre
        l1=_along_c1(cos, sin, b['xB'], b['zB'] + b['rR']),
        l2=_along_c3(cos, sin, b['xB'], b['zB'] + b['rR']),
        # front wheel centre -> front assembly mass centre
        l3=_along_c1(cos, sin, b['xH'] - b['w'], b['zH'] + b['rF']),
        l4=_along_c3(cos, sin, b['xH'] - b['w'], b['zH'] + b['rF']),
        ic11=ic11, ic33=ic33, ic31=ic31, ie11=ie11, ie33=ie33, ie31=ie31)
    return {name: moore[name] for name in MOORE_PARAMETERS}


def guess_parameterisation(values: Mapping[str, Any]) -> str | None:
    """Return the parameterisation whose names most keys belong to, None if neither or tied."""
    shared = set(BENCHMARK_PARAMETERS) & set(MOORE_PARAMETERS)
    scores = {name: sum(key in NAMES[name] and key not in shared for key in values)
              for name in PARAMETERISATIONS}
    best = max(PARAMETERISATIONS, key=scores.get)
    if scores[best] == 0 or list(scores.values()).count(scores[best]) > 1:
        return None
    return best


def wheel_spacing(number: Mapping[str, float],
                  parameterisation: str) -> tuple[float, float] | None:
    """Return (distance between the wheel centres, sum of the wheel radii), None if unknown."""
    if not all(name in number for name in WHEEL_GEOMETRY[parameterisation]):
        return None
    if parameterisation == 'benchmark':
        return (math.hypot(number['w'], number['rR'] - number['rF']),
                number['rR'] + number['rF'])
    # The front wheel centre is d1 + d3 along c1 and d2 along c3 from the rear wheel centre.
    return (math.hypot(number['d1'] + number['d3'], number['d2']),
            number['rr'] + number['rf'])


def inertia_problem(body: Body, number: Mapping[str, float], key_prefix: str) -> str | None:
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
    if excess > TRIANGLE_TOLERANCE * sum(moments):
        return (f'{shown}: the {body.name} inertia tensor violates the triangle inequality '
                f'(principal moments {principal} [kg m^2]): the largest exceeds the sum of the '
                f'other two by {excess:.3g}; each must be at most the sum of the other two')
    return None


def upright_pitch(moore: Mapping[str, float]) -> float:
    """Return the pitch q5 [rad] of the upright bicycle steered straight ahead (closed form).

    Upright and unsteered, the front wheel centre is D = d1 + d3 along c1 and d2 along c3 from
    the rear wheel centre, and the constraint (front wheel on the ground) reads
    d2 cos q5 - D sin q5 = rr - rf, i.e. L cos(q5 + phi) = rr - rf with L = hypot(D, d2) and
    phi = atan2(D, d2).  Of its two solutions the one with the front wheel ahead of the rear
    one (D cos q5 + d2 sin q5 = L sin(q5 + phi) > 0) is returned, in (-pi, pi].  For a
    converted benchmark set it is the steer axis tilt lam.  The wheels must not overlap
    (L > rr + rf, which :func:`wheel_spacing` checks), so a solution exists.
    """
    along, across = moore['d1'] + moore['d3'], moore['d2']
    length = math.hypot(along, across)
    ratio = max(-1.0, min(1.0, (moore['rr'] - moore['rf']) / length))
    pitch = math.acos(ratio) - math.atan2(along, across)
    return math.remainder(pitch, 2.0 * math.pi)


def upright_heights(moore: Mapping[str, float], pitch: float) -> dict[str, float]:
    """Heights above the ground [m] of the mass centres of the upright bicycle at ``pitch``.

    Keys 'rear_frame_mass_centre' and 'front_frame_mass_centre' (the wheel centres are at
    rr and rf).  A vector a c1 + b c3 rises by a sin(pitch) - b cos(pitch) (z is down).
    """
    sin, cos = math.sin(pitch), math.cos(pitch)
    return {'rear_frame_mass_centre': moore['rr'] + moore['l1'] * sin - moore['l2'] * cos,
            'front_frame_mass_centre': moore['rf'] + moore['l3'] * sin - moore['l4'] * cos}


def upright_problems(number: Mapping[str, float], parameterisation: str,
                     key_prefix: str = '') -> list[str]:
    """Return why the upright bicycle has no valid configuration (empty if it has one).

    Valid: the pitch of :func:`upright_pitch` (front wheel on the ground, ahead of the rear
    one) in (-pi/2, pi/2) and both frame mass centres above the ground (the wheel centres are
    at their radii).  In the benchmark form the pitch is lam and the mass centres are above
    the ground if zB < 0 and zH < 0.  Checked only if every name of
    :data:`UPRIGHT_GEOMETRY` (and the wheel radii) is in ``number``.
    """
    needed = UPRIGHT_GEOMETRY[parameterisation] + WHEEL_GEOMETRY[parameterisation]
    if not all(name in number for name in needed):
        return []
    if parameterisation == 'benchmark':
        return [f'{key_prefix}{name} = {number[name]!r}: the {body} mass centre must be above '
                f'the ground in the upright configuration ({name} < 0; z points down)'
                for name, body in (('zB', 'rear body'), ('zH', 'front handlebar and fork'))
                if not number[name] < 0.0]
    pitch = upright_pitch(number)

    def shown(names):
        return ', '.join(f'{key_prefix}{name} = {number[name]!r}' for name in names)

    if not abs(pitch) < math.pi / 2.0:
        return [f'{shown(("d1", "d2", "d3", "rr", "rf"))}: the bicycle has no valid upright '
                f'configuration: the pitch that puts the front wheel on the ground ahead of '
                f'the rear wheel is {pitch:.6g} rad, outside (-pi/2, pi/2)']
    problems = []
    for body, names in (('rear_frame_mass_centre', ('l1', 'l2', 'rr')),
                        ('front_frame_mass_centre', ('l3', 'l4', 'rf'))):
        height = upright_heights(number, pitch)[body]
        if not height > 0.0:
            problems.append(
                f'{shown(names)}: the {body.replace("_", " ")} is {-height:.6g} m below the '
                f'ground in the upright configuration (pitch {pitch:.6g} rad); it must be above '
                'the ground')
    return problems


#: Points that must be above the ground in every configuration of a bicycle standing on it.
ABOVE_GROUND = ('rear_wheel_centre', 'rear_frame_mass_centre', 'front_wheel_centre',
                'front_frame_mass_centre')


def configuration_problem(points: Mapping[str, Any], pitch: float, yaw: float) -> str | None:
    """Return why a configuration is not a bicycle standing on the ground, or None.

    ``points``: name -> (x, y, z) in the ground frame N (z down), with at least
    :data:`ABOVE_GROUND`, 'rear_contact' and 'front_contact'.  Valid: the points of
    :data:`ABOVE_GROUND` above the ground, the front contact point ahead of the rear one along
    the heading ``yaw``, and ``pitch`` in (-pi/2, pi/2).
    """
    below = [name.replace('_', ' ') for name in ABOVE_GROUND if not points[name][2] < 0.0]
    if below:
        return f'the {", ".join(below)} would be below the ground'
    front, rear = points['front_contact'], points['rear_contact']
    if not (front[0] - rear[0]) * math.cos(yaw) + (front[1] - rear[1]) * math.sin(yaw) > 0.0:
        return 'the front contact point would not be ahead of the rear one'
    if not abs(pitch) < math.pi / 2.0:
        return f'the pitch would be {pitch:.6g} rad, outside (-pi/2, pi/2)'
    return None
