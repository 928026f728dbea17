"""Measured bicycles and riders: a rider added to the rear body, the shipped files' text and
headers, and a bicycle's headline geometry (ROS-free).

The shipped measured bicycles (``config/bicycles/<bicycle>.yaml`` and
``<bicycle>_<rider>.yaml``) are benchmark parameter files written by ``tools/make_bicycles.py``
from the BicycleParameters data set: the bicycle's benchmark parameters as
``bicycleparameters`` computes them from the raw measurements, and a rider (a rigid body from
the Yeadon human model, seated as measured) added to the rear body B by
:func:`combine_rider`.  Each file starts with its provenance in ``# key: value`` comment
lines (:func:`file_header` reads them) and gives each value's uncertainty in its line's
comment (:func:`bicycle_file_text` writes them).

:func:`combine_rider` is the parallel axis theorem in the benchmark axes (origin at the rear
contact point, x forward, y right, z down): the combined mass is the sum, the mass centre the
mass-weighted mean, and the inertia about the combined mass centre the sum of each body's
inertia about its own mass centre and its mass times (|d|^2 E - d d^T), d its offset.  The
benchmark model's rear body is symmetric about the x-z plane; what of the combination is not
(a mass centre off that plane, products of inertia with y) is returned separately.

This module imports only the standard library, NumPy and :mod:`bicycle_sim.dynamics.tables`.
"""

import math
from pathlib import Path
import textwrap

import numpy as np

from bicycle_sim.dynamics.tables import BENCHMARK_DESCRIPTIONS, BENCHMARK_PARAMETERS
from bicycle_sim.dynamics.tables import upright_pitch

__all__ = ['HEADER_KEYS', 'REAR_BODY', 'bicycle_file_text', 'combine_rider', 'file_header',
           'geometry', 'inertia_tensor']

#: The benchmark parameters of the rear body B, which a rider changes.
REAR_BODY = ('mB', 'xB', 'zB', 'IBxx', 'IByy', 'IBzz', 'IBxz')
#: The provenance keys of a shipped file's header, in the order they are written.
HEADER_KEYS = ('bicycle', 'rider', 'source', 'files', 'method', 'uncertainties', 'generated')
#: Longest header line written [characters].
HEADER_WIDTH = 99


def inertia_tensor(values, body):
    """The 3x3 inertia tensor [kg m^2] of benchmark body ``body`` ('B' or 'H') from
    ``values`` (tensor components, the x-z product ``I<body>xz``)."""
    xx, yy, zz, xz = (float(values[f'I{body}{axes}']) for axes in ('xx', 'yy', 'zz', 'xz'))
    return np.array([[xx, 0.0, xz], [0.0, yy, 0.0], [xz, 0.0, zz]])


def _shifted(inertia, mass, offset):
    """Inertia about a point ``offset`` from the mass centre: I + m (|d|^2 E - d d^T)."""
    d = np.asarray(offset, dtype=float)
    return inertia + mass * (float(d @ d) * np.eye(3) - np.outer(d, d))


def combine_rider(bicycle, rider_mass, rider_centre, rider_inertia):
    """Add a rigid rider to the rear body B of a benchmark parameter set.

    Parameters
    ----------
    bicycle : mapping
        Benchmark parameters of the bicycle without the rider (at least :data:`REAR_BODY`).
    rider_mass : float
        [kg], > 0.
    rider_centre : sequence of 3 floats
        The rider's mass centre [m] in the benchmark axes (x forward, y right, z down, from
        the rear contact point).
    rider_inertia : 3x3 array
        The rider's inertia tensor [kg m^2] about its mass centre, in the benchmark axes.

    Returns
    -------
    (dict, dict)
        The benchmark parameters with B the bicycle's rear frame and the rider together (a
        copy; the other parameters unchanged), and what the benchmark form cannot hold: the
        combined mass centre's ``yB`` [m] and the products of inertia ``IBxy``, ``IByz``
        [kg m^2] about it (zero for a rider symmetric about the bicycle's plane).

    """
    mass_b, mass_r = float(bicycle['mB']), float(rider_mass)
    centre_r = np.asarray(rider_centre, dtype=float).reshape(3)
    inertia_r = np.asarray(rider_inertia, dtype=float).reshape(3, 3)
    if not (math.isfinite(mass_r) and mass_r > 0.0):
        raise ValueError(f'rider_mass must be finite and > 0, got {rider_mass!r}')
    if not (np.all(np.isfinite(centre_r)) and np.all(np.isfinite(inertia_r))):
        raise ValueError('rider_centre and rider_inertia must be finite')
    centre_b = np.array([float(bicycle['xB']), 0.0, float(bicycle['zB'])])
    mass = mass_b + mass_r
    centre = (mass_b * centre_b + mass_r * centre_r) / mass
    inertia = (_shifted(inertia_tensor(bicycle, 'B'), mass_b, centre_b - centre)
               + _shifted(inertia_r, mass_r, centre_r - centre))
    combined = dict(bicycle)
    combined.update(mB=mass, xB=float(centre[0]), zB=float(centre[2]),
                    IBxx=float(inertia[0, 0]), IByy=float(inertia[1, 1]),
                    IBzz=float(inertia[2, 2]), IBxz=float(0.5 * (inertia[0, 2] + inertia[2, 0])))
    out_of_plane = {'yB': float(centre[1]), 'IBxy': float(0.5 * (inertia[0, 1] + inertia[1, 0])),
                    'IByz': float(0.5 * (inertia[1, 2] + inertia[2, 1]))}
    return combined, out_of_plane


def geometry(moore):
    """Headline numbers of a bicycle from its Moore parameters (``Simulator.parameters``).

    Returns a dict: ``mass`` [kg] (all four bodies), ``wheelbase`` w and ``trail`` c [m],
    ``steer_axis_tilt`` lam [rad], ``head_angle`` [deg] (90 minus lam in degrees), and the
    wheel radii ``rear_wheel_radius``, ``front_wheel_radius`` [m].  For a benchmark set
    converted to Moore's these are its w, c, lam, rR and rF (to rounding).
    """
    p = {name: float(value) for name, value in moore.items()}
    lam = upright_pitch(p)
    cos, sin = math.cos(lam), math.sin(lam)
    # The front wheel centre is d1 + d3 along c1 and d2 along c3 from the rear wheel centre,
    # with c1 = (cos, 0, -sin), c3 = (sin, 0, cos) in the benchmark axes.
    wheelbase = (p['d1'] + p['d3']) * cos + p['d2'] * sin
    # d3 = -c cos(lam) + rF sin(lam): the front wheel centre from where the steer axis
    # meets the ground, along c1.
    trail = (p['rf'] * sin - p['d3']) / cos
    return {'mass': p['mc'] + p['md'] + p['me'] + p['mf'], 'wheelbase': wheelbase,
            'trail': trail, 'steer_axis_tilt': lam, 'head_angle': 90.0 - math.degrees(lam),
            'rear_wheel_radius': p['rr'], 'front_wheel_radius': p['rf']}


def _uncertainty(value):
    """``+/- u`` with two significant digits (``+/- 0`` for an exact value)."""
    return '+/- 0' if value == 0.0 else f'+/- {float(value):.2g}'


def bicycle_file_text(values, header, uncertainties=None, title=None):
    """The text of a benchmark parameter file with its provenance.

    Parameters
    ----------
    values : mapping
        Every :data:`BENCHMARK_PARAMETERS` name [SI units]; written with ``repr`` (the
        shortest text that reads back as the same float).
    header : mapping
        Provenance, key -> text (keys of :data:`HEADER_KEYS` first, in that order, then any
        others); each line of a text is wrapped at :data:`HEADER_WIDTH`, continued on
        comment lines indented by three spaces.
    uncertainties : mapping, optional
        Name -> one standard deviation [SI units], written in each value's comment.
    title : str, optional
        The file's first comment line.

    """
    lines = [f'# {title}'] if title else []
    keys = [key for key in HEADER_KEYS if key in header]
    keys += [key for key in header if key not in HEADER_KEYS]
    for key in keys:
        for i, text in enumerate(str(header[key]).splitlines() or ['']):
            lines += textwrap.wrap(f'{key}: {text}' if i == 0 else text, width=HEADER_WIDTH,
                                   initial_indent='# ' if i == 0 else '#   ',
                                   subsequent_indent='#   ', break_long_words=False,
                                   break_on_hyphens=False)
    lines += ['parameterisation: benchmark', 'parameters:']
    width = max(len(repr(float(values[name]))) + len(name) for name in BENCHMARK_PARAMETERS)
    for name in BENCHMARK_PARAMETERS:
        text = f'{name}: {float(values[name])!r}'
        comment = BENCHMARK_DESCRIPTIONS[name]
        if uncertainties is not None and name in uncertainties:
            comment = f'{_uncertainty(uncertainties[name])}; {comment}'
        lines.append(f'  {text.ljust(width + 2)}  # {comment}')
    return '\n'.join(lines) + '\n'


def file_header(path):
    """The provenance of a parameter file: its leading ``# key: value`` comment lines.

    Returns {key: value} for the keys of :data:`HEADER_KEYS` found before the first line
    that is not a comment (continuation lines joined with a space); {} for a file without
    them (the hand-written ``benchmark.yaml`` has ``bicycle`` and ``rider`` lines only).
    """
    header, key = {}, None
    with open(Path(path), encoding='utf-8') as stream:
        for line in stream:
            if not line.startswith('#'):
                break
            text = line[1:].strip()
            name, colon, rest = text.partition(':')
            if colon and name in HEADER_KEYS and not line.startswith('#   '):
                key = name
                header[key] = rest.strip()
            elif key is not None and line.startswith('#   '):
                header[key] = f'{header[key]} {text}'.strip()
            else:
                key = None
    return header
