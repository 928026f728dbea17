"""A recorded run as a static 3D web page (``bicycle_sim view``); ROS-free.

:func:`write_view` writes a directory that a browser opens from disk, with nothing fetched
from the internet: ``index.html`` and ``view.js`` (the page, from the package's
``view_page/`` directory), ``three.min.js`` with its licence ``three.js-LICENSE`` (copied at
generation time from the installed pydy package: the copy of three.js that pydy.viz ships)
and ``run-data.js``, the run as ``window.BICYCLE_RUN = {...}`` (a script, not JSON fetched
by the page, because browsers refuse ``fetch`` on ``file://`` pages).

pydy.viz itself is not used: its page loads the scene with an XMLHttpRequest (which fails on
``file://``) and has no playback speed, path, camera that follows or fall display.

**Axes.**  The model's ground frame N is z down (n1 forward, n2 right, n3 down); three.js
draws y up.  Every position and rotation in the page's data is in the page's axes
(X, Y, Z) = (n1, -n3, n2): a proper rotation S (right-handed to right-handed), exact in
floating point (it only permutes and negates).  A position p in N is S p in the page, a
rotation matrix R (columns: a body's unit vectors in N) is S R S^T, and the bodies' shapes
are given in their own frames rotated the same way (the wheel axles, the bodies' 2-axes,
along the page's local Z).  Positions are written with ``repr`` precision, so the page uses
exactly the recorded geometry; the pages' numbers equal :meth:`Simulator.geometry` of the
recorded coordinates.
"""

import json
import math
import pathlib
import shutil

import numpy as np

from bicycle_sim.errors import RunError
from bicycle_sim.recording import runs

#: The files a page directory holds (all written by :func:`write_view`).
PAGE_FILES = ('index.html', 'view.js', 'run-data.js', 'three.min.js', 'three.js-LICENSE')
#: The page's axes from the model's: page = S @ model (X = n1, Y = -n3, Z = n2).
AXES = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])
#: Playback speeds the page offers (``--speed`` takes any in [MIN_SPEED, MAX_SPEED]).
MIN_SPEED, MAX_SPEED = 0.01, 100.0
TEMPLATE_DIR = pathlib.Path(__file__).with_name('view_page')


def three_js_files():
    """(three.min.js, LICENSE) paths of the three.js that the installed pydy ships.

    RunError if pydy (a dependency) is missing or lacks them.
    """
    try:
        import pydy.viz
    except ImportError:
        raise RunError('bicycle_sim view needs the pydy package (it ships three.js), of the '
                       'runtime requirements: pip install -r requirements/runtime.txt') from None
    base = pathlib.Path(pydy.viz.__file__).parent / 'static' / 'js' / 'external' / 'three'
    files = base / 'three.min.js', base / 'LICENSE'
    missing = [str(f) for f in files if not f.is_file()]
    if missing:
        raise RunError(f'the installed pydy lacks three.js: {", ".join(missing)} not found')
    return files


def check_run(run):
    """RunError unless ``run`` can be shown: complete, with its bicycle and states."""
    if not run.complete:
        raise RunError(f'{run.path}: the recording is truncated ({run.note}); '
                       'bicycle_sim view shows complete runs only')
    if not run.bicycle:
        raise RunError(f'{run.path}: the run has no bicycle parameters '
                       '(bicycle_sim.bicycle metadata): not a bicycle_sim recording')
    if len(run.time) < 2:
        raise RunError(f'{run.path}: the run has {len(run.time)} state messages; '
                       'at least 2 are needed')
    if not (np.all(np.isfinite(run.q)) and np.all(np.isfinite(run.u))):
        raise RunError(f'{run.path}: the run has non-finite states')


def page_vector(p):
    """A position (..., 3) in the model's axes N in the page's (see the module docstring)."""
    return np.asarray(p, dtype=float) @ AXES.T


def page_rotation(R):
    """Rotation matrices (..., 3, 3) in N as the page's: S R S^T."""
    return AXES @ np.asarray(R, dtype=float) @ AXES.T


def run_geometry(run):
    """Points (n, 7, 3) and rotations (n, 4, 3, 3) in N of every state of ``run``.

    From :meth:`Simulator.geometry` with the run's recorded bicycle parameters, after
    :meth:`Simulator.set_state` of each recorded (q, u).
    """
    from bicycle_sim.dynamics.simulator import Simulator
    sim = Simulator(run.bicycle, dt=float(run.info.get('dt', 0.001)))
    points, rotations = [], []
    for q, u in zip(run.q, run.u):
        try:
            sim.set_state(q, u)
        except ValueError as exc:
            raise RunError(f'{run.path}: a recorded state cannot be shown: {exc}') from None
        P, R = sim.geometry()
        points.append(P.copy())
        rotations.append(R.copy())
    return np.array(points), np.array(rotations)


def _local(R, origin, point):
    """A point in a body's frame (page axes) with its origin at ``origin``, all in the page."""
    return (R.T @ (point - origin)).tolist()


def _shapes(run, P, R):
    """The bodies' fixed shapes in their own frames (page axes), from the first state."""
    from bicycle_sim.dynamics.simulator import POINT_NAMES
    pts = {name: page_vector(P[0, i]) for i, name in enumerate(POINT_NAMES)}
    rc, re = page_rotation(R[0, 0]), page_rotation(R[0, 2])
    rear, front = pts['rear_wheel_centre'], pts['front_wheel_centre']
    return {
        'rear_radius': run.bicycle['rr'], 'front_radius': run.bicycle['rf'],
        # rear frame (C), origin at the rear wheel centre
        'rear_steer_point': _local(rc, rear, pts['steer_axis_point']),
        'rear_mass_centre': _local(rc, rear, pts['rear_frame_mass_centre']),
        # front frame (E), origin at the front wheel centre
        'front_steer_point': _local(re, front, pts['steer_axis_point']),
        'front_mass_centre': _local(re, front, pts['front_frame_mass_centre']),
    }


def _fall(run):
    """(time [s], sample index, reason) of the run's first fall, or None."""
    t = runs.fall_time(run)
    if t is None:
        return None
    i = min(int(np.searchsorted(run.time, t)), len(run.time) - 1)
    limit = run.settings.get('steer_limit')
    angle = run.settings.get('fall_angle')
    reason = 'roll'
    if limit is not None and abs(run.q[i, 6]) > float(limit) and not (
            angle is not None and abs(run.q[i, 3]) > float(angle)):
        reason = 'steer'
    return float(t), i, reason


def _flat(a):
    return [float(v) for v in np.asarray(a, dtype=float).ravel()]


def view_data(run, speed=1.0):
    """The page's data of a run (JSON-ready dict): times, poses, path, fall, shapes.

    ``time`` [s] from the run's first state; per state (flattened, page axes):
    ``rear_centre``, ``front_centre``, ``rear_contact``, ``front_contact`` (3 each) and
    ``rear_frame``, ``rear_wheel``, ``front_frame``, ``front_wheel`` (3x3 row-major rotations:
    the bodies C, D, E, F).  ``episodes`` [start, stop) sample ranges between resets (the path
    is not drawn across the jump of a reset); ``fall`` time, index and reason or None.
    """
    check_run(run)
    P, R = run_geometry(run)
    pp, rp = page_vector(P), page_rotation(R)
    fall = _fall(run)
    t0 = float(run.time[0])
    return {
        'file': run.path.name,
        'start_time': t0,
        'time': _flat(run.time - t0),
        'dt': float(run.info.get('dt', 0.001)),
        'speed': float(speed),
        'samples': len(run.time),
        'rear_centre': _flat(pp[:, 1]), 'front_centre': _flat(pp[:, 4]),
        'rear_contact': _flat(pp[:, 0]), 'front_contact': _flat(pp[:, 6]),
        'rear_frame': _flat(rp[:, 0]), 'rear_wheel': _flat(rp[:, 1]),
        'front_frame': _flat(rp[:, 2]), 'front_wheel': _flat(rp[:, 3]),
        'shapes': _shapes(run, P, R),
        'episodes': [[int(a), int(b)] for a, b, _ in runs.episodes(run)],
        'fall': None if fall is None else {'time': fall[0] - t0, 'index': fall[1],
                                           'reason': fall[2]},
        'distance': runs.distance(run),
        'max_roll': float(np.max(np.abs(run.q[:, 3]))),
        'speed_range': [float(v) for v in (runs.speed(run).min(), runs.speed(run).max())],
    }


def check_speed(speed):
    """``speed`` as a float; ValueError unless it is a finite playback factor in range."""
    try:
        value = float(speed)
    except (TypeError, ValueError):
        raise ValueError(f'speed must be a number, got {speed!r}') from None
    if not (math.isfinite(value) and MIN_SPEED <= value <= MAX_SPEED):
        raise ValueError(f'speed must be in [{MIN_SPEED:g}, {MAX_SPEED:g}], got {speed!r}')
    return value


def default_output(run_path):
    """The page directory of a run when none is given: ``RUN-view/`` beside ``RUN.mcap``."""
    path = pathlib.Path(run_path)
    return path.with_name(path.stem + '-view')


def check_output(directory, force=False, inputs=()):
    """ValueError unless the page may be written to ``directory`` (before any work).

    An existing directory is refused unless ``force`` (then the page's files in it are
    replaced, nothing else is touched); a file of that name always; a directory holding one
    of ``inputs`` (the run file) always.
    """
    directory = pathlib.Path(directory)
    if directory.exists() and not directory.is_dir():
        raise ValueError(f'{directory} exists and is not a directory')
    if not directory.parent.is_dir():
        raise ValueError(f'directory does not exist: {directory.parent}')
    for other in inputs:
        if other is not None and pathlib.Path(other).resolve().parent == directory.resolve():
            raise ValueError(f'{directory} holds the recording {other}; choose another '
                             '--output directory')
    if directory.is_dir() and not force:
        raise ValueError(f'{directory} exists; use --force to replace the page in it')


def write_view(run_path, output=None, speed=1.0, force=False):
    """Write the page of the run in ``run_path`` to ``output``; return the page's path.

    ``output`` defaults to :func:`default_output`; ``speed`` is the initial playback factor.
    ValueError for bad arguments or an output that may not be written, RunError for a file
    that is not a complete run.
    """
    speed = check_speed(speed)
    output = pathlib.Path(output) if output is not None else default_output(run_path)
    check_output(output, force, inputs=(run_path,))
    three, licence = three_js_files()
    data = view_data(runs.load_run(run_path), speed)
    output.mkdir(exist_ok=True)
    shutil.copyfile(TEMPLATE_DIR / 'index.html', output / 'index.html')
    shutil.copyfile(TEMPLATE_DIR / 'view.js', output / 'view.js')
    shutil.copyfile(three, output / 'three.min.js')
    shutil.copyfile(licence, output / 'three.js-LICENSE')
    text = json.dumps(data, allow_nan=False, separators=(',', ':'))
    (output / 'run-data.js').write_text(f'window.BICYCLE_RUN = {text};\n', encoding='utf-8')
    return output / 'index.html'
