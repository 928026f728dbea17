"""Common names of bicycle parameters and the names bicycle_sim uses for them (ROS-free).

A researcher varies "trail" or "head_angle"; the parameter files, ``stability-map --vary``
and the sweep specs use the benchmark names of Meijaard et al. (2007) Table 1 (``c``,
``lam``, ...) or Moore's.  :func:`alias_hint` turns such a name into a pointer to the right
one, for the error messages of both.
"""

from bicycle_sim.dynamics.tables import NAMES

__all__ = ['ALIASES', 'alias_hint']

#: Common name -> (benchmark name, what it is).
ALIASES = {
    'trail': ('c', 'the trail [m]'),
    'wheelbase': ('w', 'the wheelbase [m]'),
    'steer_axis_tilt': ('lam', 'the steer axis tilt from the vertical [rad]'),
    'tilt': ('lam', 'the steer axis tilt from the vertical [rad]'),
    'head_angle': ('lam', 'the steer axis tilt, pi/2 minus the head angle [rad]'),
    'head_tube_angle': ('lam', 'the steer axis tilt, pi/2 minus the head angle [rad]'),
    'gravity': ('g', 'the gravitational acceleration [m/s^2]'),
    'rear_wheel_radius': ('rR', 'the rear wheel radius [m]'),
    'front_wheel_radius': ('rF', 'the front wheel radius [m]'),
    'rider_mass': ('mB', 'the rear body (frame and rider) mass [kg]'),
    'frame_mass': ('mB', 'the rear body (frame and rider) mass [kg]'),
}


def alias_hint(name, form):
    """A sentence pointing from a common parameter name to bicycle_sim's, or None.

    ``form``: the bicycle file's parameterisation ('benchmark' or 'moore').
    """
    key = str(name).strip().lower().replace('-', '_').replace(' ', '_')
    if key not in ALIASES:
        return None
    target, meaning = ALIASES[key]
    if form == 'benchmark' or target in NAMES.get(form, ()):
        return f'{name!r} is called {target!r} here ({meaning}, Meijaard et al. 2007 names)'
    return (f'{name!r} is the benchmark parameter {target!r} ({meaning}); this bicycle is in '
            f'{form} form, so use a benchmark-form bicycle file to vary {target!r}')
