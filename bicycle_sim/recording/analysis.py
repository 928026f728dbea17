"""Summaries and plots of recorded runs (``bicycle_sim analyze``); ROS-free."""

import math
import pathlib

import numpy as np

from bicycle_sim.dynamics.names import COORDINATES, SPEEDS
from bicycle_sim.interface.topics import EVENTS_TOPIC
from bicycle_sim.loop.clock import s_from_ns
from bicycle_sim.recording import runs


def summarize(run):
    """Summary of a run (a :class:`bicycle_sim.recording.runs.Run`) as a JSON-ready dict.

    Keys: duration_s, distance_m, min_speed_m_s, max_speed_m_s, max_abs_roll_rad,
    max_abs_steer_rad, fell, fall_time_s, max_holonomic_residual_m,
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
    fall = runs.fall_time(run)
    summary = {
        'duration_s': s_from_ns(int(run.time_ns[-1] - run.time_ns[0])),
        'distance_m': runs.distance(run),
        'min_speed_m_s': float(sp.min()),
        'max_speed_m_s': float(sp.max()),
        'max_abs_roll_rad': float(np.max(np.abs(run.q[:, 3]))),
        'max_abs_steer_rad': float(np.max(np.abs(run.q[:, 6]))),
        'fell': fall is not None,
        'fall_time_s': None if fall is None else float(fall - run.time[0]),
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
        f"fell at {s['fall_time_s']:.3f} s" if s['fell'] else 'did not fall',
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


def write_csv(run, path):
    """Write the state series (and applied torques) to a CSV file.

    RecordingError naming the file when it cannot be written.
    """
    try:
        run.dataframe().to_csv(path)
    except OSError as exc:
        raise runs.RecordingError(f'cannot write {path}: {exc.strerror or exc}') from None


#: The files :func:`plot` writes, in order.
PLOT_FILES = ('states.png', 'torques.png', 'track.png')


def _save(plt, fig, path):
    """Write a figure to a PNG file and close it; RecordingError when it cannot be written."""
    try:
        fig.savefig(path, dpi=80)
    except OSError as exc:
        raise runs.RecordingError(f'cannot write {path}: {exc.strerror or exc}') from None
    finally:
        plt.close(fig)


def plot(run, directory):
    """Write :data:`PLOT_FILES` into directory (created if missing); return their paths."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    directory = pathlib.Path(directory)
    try:
        directory.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise runs.RecordingError(f'cannot create the directory {directory}: '
                                  f'{exc.strerror or exc}') from None
    t = s_from_ns(run.time_ns - run.time_ns[0])
    paths = []

    rows = [(run.q[:, i], f'{e.name} [{e.unit}]') for i, e in enumerate(COORDINATES)]
    rows += [(run.u[:, i], f'{e.name} [{e.unit}]') for i, e in enumerate(SPEEDS)]
    fig, axes = plt.subplots(len(rows), 1, sharex=True, figsize=(8, 20))
    for ax, (values, label) in zip(axes, rows):
        ax.plot(t, values)
        ax.set_ylabel(label, rotation=0, ha='right', fontsize=8)
        ax.grid(True, alpha=0.3)
    axes[-1].set_xlabel('time [s]')
    fig.suptitle(f'states (model signs): {run.path.name}')
    fig.tight_layout()
    paths.append(directory / PLOT_FILES[0])
    _save(plt, fig, paths[-1])

    fig, ax = plt.subplots(figsize=(8, 4))
    if len(run.efforts) == len(t):
        ax.plot(t, -run.efforts[:, 0], label='rear_wheel_torque applied (ROS sign)')
        ax.plot(t, -run.efforts[:, 1], label='steer_torque applied (ROS sign)')
    for name, series in run.commands.items():
        if len(series.time):
            ax.step(s_from_ns(series.time_ns - run.time_ns[0]), series.values, where='post',
                    linestyle='--', label=f'{name} command')
    ax.set_xlabel('time [s]')
    ax.set_ylabel('torque [N m]')
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title('torques')
    fig.tight_layout()
    paths.append(directory / PLOT_FILES[1])
    _save(plt, fig, paths[-1])

    fig, ax = plt.subplots(figsize=(6, 6))
    # seen from above in the ROS odom frame (x forward, y left)
    ax.plot(run.q[:, 0], -run.q[:, 1])
    ax.plot(run.q[0, 0], -run.q[0, 1], 'go', label='start')
    ax.plot(run.q[-1, 0], -run.q[-1, 1], 'rs', label='end')
    ax.set_xlabel('x [m] (odom)')
    ax.set_ylabel('y [m] (odom, left)')
    ax.set_aspect('equal', adjustable='datalim')
    ax.grid(True, alpha=0.3)
    ax.legend()
    ax.set_title('rear contact track')
    fig.tight_layout()
    paths.append(directory / PLOT_FILES[2])
    _save(plt, fig, paths[-1])
    from bicycle_sim.recording.imu_analysis import plot_imu   # imu.png, with IMU readings
    return paths + [p for p in (plot_imu(run, directory),) if p is not None]
