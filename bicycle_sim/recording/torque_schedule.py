"""Torque schedules: the torques of a headless run as times and values (ROS-free).

A schedule is a CSV file with the header ``time`` and some of ``roll_torque``,
``rear_wheel_torque``, ``steer_torque`` (time [s] from the start of the run, torques [N m] in
the command topics' REP-103 signs: a positive ``steer_torque`` steers left, a positive
``rear_wheel_torque`` drives forward, a positive ``roll_torque`` leans the bicycle right), or
in Python the same rows: mappings ``{'time': 1.0, 'steer_torque': 0.25}`` or sequences
``(time, roll_torque, rear_wheel_torque, steer_torque)``.

**Each value holds** from its time until the next value in its column, or to the end of the
run; an empty cell (``None`` in Python) leaves that column as it is.  So the two rows
``1.0,,,0.25`` and ``4.0,,,0.0`` apply a steer torque of 0.25 N m from 1 s to 4 s exactly (the
steps from the clock 1 s to the clock 4 s).  A value is taken at the first step boundary at
or after its time.  Each value is recorded as a command received on its topic at that time,
as the node records commands; ``nan`` is recorded as such and, like a NaN command, dropped
(the previous value holds).  The node's ``command_timeout`` (after which a silent command
topic counts as zero) is for live commands: a schedule runs with it at 0 (never) unless a
timeout is given explicitly (``simulate --command-timeout``, the ``command_timeout``
setting of :func:`bicycle_sim.ros.headless.simulate_to_mcap`).
"""

from collections.abc import Mapping
import csv
import math
import os

from bicycle_sim.interface.topics import COMMAND_TOPICS
from bicycle_sim.loop.clock import ns_from_s

__all__ = ['COLUMNS', 'MAX_TORQUE_TIME', 'SCHEDULE_TIMEOUT', 'read_torques',
           'schedule_settings']

#: The columns of a schedule: time, then the command topics.
COLUMNS = ('time',) + tuple(COMMAND_TOPICS)
#: Latest time [s] of a schedule read without a run duration.
MAX_TORQUE_TIME = 9.0e9
#: The command timeout [s] of a run with a schedule unless one is given: 0, values hold.
SCHEDULE_TIMEOUT = 0.0


def schedule_settings(overrides, torques):
    """``overrides`` (run settings) with ``command_timeout`` :data:`SCHEDULE_TIMEOUT` when a
    schedule ``torques`` is given and the overrides do not set a timeout themselves."""
    out = dict(overrides or {})
    if torques is not None and 'command_timeout' not in out:
        out['command_timeout'] = SCHEDULE_TIMEOUT
    return out


def read_torques(source, duration=None):
    """The commands of a schedule: a sorted list of (time_ns, topic name, value).

    ``source``: a CSV path or rows (see the module docstring).  Times must be finite, >= 0
    and at most ``duration`` [s] (the run's; :data:`MAX_TORQUE_TIME` if None).  ValueError
    naming ``file:line`` (or ``row N``) when a row is wrong or the file is not readable CSV.
    """
    limit = MAX_TORQUE_TIME if duration is None else float(duration)
    if not isinstance(source, (str, bytes, os.PathLike)):
        events = _row_events(source, limit)
    else:
        events = _file_events(source, limit)
    events.sort(key=lambda e: e[0])
    return events


def _file_events(path, limit):
    try:
        with open(path, newline='') as f:
            reader = csv.DictReader(f)
            try:
                return _csv_events(path, reader, limit)
            except csv.Error as exc:
                raise ValueError(f'{path}:{reader.line_num}: not readable as CSV: '
                                 f'{exc}') from None
    except OSError as exc:
        raise ValueError(f'cannot read torques file {path}: {exc.strerror}') from None
    except UnicodeDecodeError as exc:
        raise ValueError(f'cannot read torques file {path}: not UTF-8 text ({exc.reason} '
                         f'at byte {exc.start})') from None


def _csv_events(path, reader, limit):
    """The (time_ns, name, value) rows of a torques csv.DictReader; times in [0, limit] s."""
    header = reader.fieldnames or []
    unknown = [c for c in header if c not in COLUMNS]
    if 'time' not in header or unknown:
        raise ValueError(f'{path}: the header must be time and some of '
                         f'{", ".join(COMMAND_TOPICS)}; got {", ".join(header) or "nothing"}')
    events = []
    for line, row in enumerate(reader, start=2):
        cells = {name: (row.get(name) or '').strip() for name in COMMAND_TOPICS}
        events += _events(f'{path}:{line}', row['time'], cells, limit)
    return events


def _row_events(rows, limit):
    """The events of Python rows (mappings or sequences of :data:`COLUMNS`)."""
    events = []
    try:
        rows = list(rows)
    except TypeError:
        raise ValueError(f'torques must be a CSV file or rows of {", ".join(COLUMNS)}, got '
                         f'{type(rows).__name__}') from None
    for n, row in enumerate(rows, start=1):
        if isinstance(row, Mapping):
            unknown = sorted(set(map(str, row)) - set(COLUMNS))
            if unknown or 'time' not in row:
                raise ValueError(f'torques row {n}: the keys must be time and some of '
                                 f'{", ".join(COMMAND_TOPICS)}; got {", ".join(map(str, row))}')
            values = dict(row)
        else:
            values = list(row)
            if not 2 <= len(values) <= len(COLUMNS):
                raise ValueError(f'torques row {n}: expected ({", ".join(COLUMNS)}), got '
                                 f'{len(values)} values')
            values = dict(zip(COLUMNS, values))
        cells = {name: '' if values.get(name) is None else values[name]
                 for name in COMMAND_TOPICS}
        events += _events(f'torques row {n}', values['time'], cells, limit)
    return events


def _events(where, time, cells, limit):
    """[(time_ns, name, value)] of one row: ``time`` and the non-empty ``cells``."""
    try:
        t = float(time)
        if not (math.isfinite(t) and 0 <= t <= limit):
            raise ValueError
    except (TypeError, ValueError):
        raise ValueError(f'{where}: time must be a finite number in [0, {limit:g}] s (the '
                         f'run), got {time!r}') from None
    out = []
    for name in COMMAND_TOPICS:
        cell = cells[name]
        if isinstance(cell, str) and not cell:
            continue
        try:
            value = float(cell)
        except (TypeError, ValueError):
            raise ValueError(f'{where}: {name} must be a number [N m], got {cell!r}') from None
        out.append((ns_from_s(t), name, value))
    return out
