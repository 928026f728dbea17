"""Summaries and plots of recorded runs (``bicycle_sim analyze``); ROS-free."""

import math

import numpy as np

from bicycle_sim.dynamics.backend import FALL_REASONS
from bicycle_sim.interface import conventions as rc
from bicycle_sim.interface.topics import EVENTS_TOPIC
from bicycle_sim.loop.clock import s_from_ns
from bicycle_sim.recording import figures, runs


def summarize(run, signs='rep103'):
    """Summary of a run (a :class:`bicycle_sim.recording.runs.Run`) as a JSON-ready dict.

    Keys: signs (the convention of ``final``: 'rep103', the default, or 'model'), final (the
    last recorded state, keyed as :func:`bicycle_sim.interface.conventions.state_names`:
    x .. front_wheel_rate in REP-103 signs, q1 .. u8 in model signs), final_speed_m_s,
    duration_s, distance_m, min_speed_m_s, max_speed_m_s, max_abs_roll_rad,
    max_abs_steer_rad, fell, fall_time_s, fall_reason ('roll', 'steer', 'singularity',
    'diverged' or None: :func:`bicycle_sim.recording.figures.fall_of`), fall_reason_text,
    max_holonomic_residual_m,
    max_nonholonomic_residual_m_s, torque_free, energy_relative_change (only when no torque
    acted), samples, complete, note, damaged_messages (skipped as damaged: the numbers are
    from the intact messages only), resets, pauses, settings_changes, events_recorded.
    Residuals and energy are evaluated at the recorded states with the recorded bicycle
    parameters (None where the file has no parameters).  The recorded resets split the run
    into episodes: distance sums the segments within each, and the energy change is that of
    the episode with the largest one (from its first to its last state), never across a reset.
    """
    n = len(run.time)
    if n == 0:
        raise runs.RunError(f'{run.path}: the run has no state messages')
    sp = runs.speed(run)
    fall = figures.fall_of(run)
    final = rc.signed_state(run.q[-1], run.u[-1], signs)
    summary = {
        'signs': signs, 'final': {name: float(value) for name, value in final.items()},
        'final_speed_m_s': float(runs.forward_speed(run)[-1]),
        'duration_s': s_from_ns(int(run.time_ns[-1] - run.time_ns[0])),
        'distance_m': runs.distance(run),
        'min_speed_m_s': float(sp.min()),
        'max_speed_m_s': float(sp.max()),
        'max_abs_roll_rad': float(np.max(np.abs(run.q[:, 3]))),
        'max_abs_steer_rad': float(np.max(np.abs(run.q[:, 6]))),
        'fell': fall is not None,
        'fall_time_s': None if fall is None else float(fall[0]),
        'fall_reason': None if fall is None else fall[1],
        'fall_reason_text': None if fall is None else FALL_REASONS[fall[1]],
        'max_holonomic_residual_m': None,
        'max_nonholonomic_residual_m_s': None,
        'torque_free': runs.torque_free(run),
        'energy_relative_change': None,
        'samples': n,
        'complete': run.complete,
        'note': run.note,
        'damaged_messages': getattr(run, 'damaged', 0),   # skipped: not in these numbers
        'resets': sum(1 for e in run.events if e.kind == 'reset'),
        'pauses': sum(1 for e in run.events if e.kind == 'pause'),
        'settings_changes': sum(1 for e in run.events if e.kind == 'settings'),
        'events_recorded': any(t.endswith('/' + EVENTS_TOPIC) for t in run.topics),
    }
    if run.bicycle:
        from bicycle_sim.dynamics.simulator import Simulator
        sim = Simulator(run.bicycle, dt=float(run.info.get('dt', 0.001)))
        res = np.array([sim.constraint_residuals(q, u) for q, u in zip(run.q, run.u)])
        summary['max_holonomic_residual_m'] = float(res[:, 0].max())
        summary['max_nonholonomic_residual_m_s'] = float(res[:, 1].max())
        if summary['torque_free']:
            summary['energy_relative_change'] = _energy_change(sim, run)
    return summary


def _energy_change(sim, run):
    """The relative energy change of the episode in which it is largest (see summarize)."""
    changes = []
    for start, stop, state in runs.episodes(run):
        e0 = sim.energy(*(state or (run.q[start], run.u[start])))
        e1 = sim.energy(run.q[stop - 1], run.u[stop - 1])
        changes.append((e1 - e0) / abs(e0) if e0 != 0.0 else math.nan)
    return max(changes, key=lambda c: -1.0 if math.isnan(c) else abs(c))


def format_summary(s):
    """Human-readable text of :func:`summarize`'s result."""
    def num(x, fmt):
        return 'n/a' if x is None else format(x, fmt)
    lines = [
        f"duration {s['duration_s']:.3f} s ({s['samples']} samples); distance "
        f"{s['distance_m']:.3f} m; speed {s['min_speed_m_s']:.3f} .. "
        f"{s['max_speed_m_s']:.3f} m/s",
        f"max |roll| {s['max_abs_roll_rad']:.4f} rad "
        f"({math.degrees(s['max_abs_roll_rad']):.2f} deg), max |steer| "
        f"{s['max_abs_steer_rad']:.4f} rad",
        _final_line(s),
        (f"fell at {s['fall_time_s']:.3f} s ({s.get('fall_reason')}: "
         f"{s.get('fall_reason_text')})") if s['fell'] else 'did not fall',
        f"max constraint residuals: holonomic {num(s['max_holonomic_residual_m'], '.1e')} m, "
        f"nonholonomic {num(s['max_nonholonomic_residual_m_s'], '.1e')} m/s",
        (f"no torque acted: energy change {num(s['energy_relative_change'], '.2e')} "
         '(relative)') if s['torque_free'] else 'torques acted (energy not checked)',
    ]
    if s.get('resets') or s.get('pauses') or s.get('settings_changes'):
        lines.append(f"{s['resets']} resets (distance and energy per episode), "
                     f"{s['pauses']} pauses, {s['settings_changes']} live setting changes")
    elif not s.get('events_recorded', True):
        lines.append('no events recorded (an older recording): resets, pauses and setting '
                     'changes are not known')
    if not s['complete'] or s.get('damaged_messages') or s['note'] != 'complete':
        lines.append(f"warning: {s['note']}")   # e.g. 'N messages damaged, skipped (...)'
    return '\n'.join(lines)


def _final_line(s):
    """The last state of :func:`summarize`'s result, saying its signs."""
    signs = s.get('signs', 'rep103')
    names = rc.state_names(signs)
    f = s['final']
    x, y, yaw, roll, steer = (f[names[i]] for i in (0, 1, 2, 3, 6))
    where = {'model': 'model signs, Moore 2012: y, yaw, steer positive to the right',
             'rep103': 'REP-103 signs: y, yaw, steer positive to the left'}[signs]
    return (f'last state ({where}): x = {x:.4f} m, y = {y:.4f} m, yaw = {yaw:.5f} rad, '
            f'roll = {roll:.3e} rad, steer = {steer:.3e} rad, speed = '
            f"{s['final_speed_m_s']:.4f} m/s")


def write_csv(run, path, signs='rep103'):
    """Write the state series (and applied torques) to a CSV file: the columns of
    :meth:`bicycle_sim.recording.runs.Run.dataframe` in ``signs``.

    RecordingError naming the file when it cannot be written.
    """
    try:
        run.dataframe(signs).to_csv(path)
    except OSError as exc:
        raise runs.RecordingError(f'cannot write {path}: {exc.strerror or exc}') from None


#: The files :func:`plot` writes by default (PNG), in order.
PLOT_FILES = figures.plot_files('png')


def plot(run, directory, fmt='png', signs='rep103'):
    """Write the run's figures into directory (created if missing); return their paths
    (:func:`bicycle_sim.recording.figures.plot`)."""
    return figures.plot(run, directory, fmt, signs)
