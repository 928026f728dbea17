"""Summaries and plots of recorded runs (``bicycle_sim analyze``); ROS-free."""

import math
import pathlib

import numpy as np

from bicycle_sim.dynamics.names import COORDINATES, SPEEDS
from bicycle_sim.loop.clock import s_from_ns
from bicycle_sim.recording import runs


def summarize(run):
    """Summary of a run (a :class:`bicycle_sim.recording.runs.Run`) as a JSON-ready dict.

    Keys: duration_s, distance_m, min_speed_m_s, max_speed_m_s, max_abs_roll_rad,
    max_abs_steer_rad, fell, fall_time_s, max_holonomic_residual_m,
    max_nonholonomic_residual_m_s, torque_free, energy_relative_change (only when no torque
    acted), samples, complete, note.  Residuals and energy are evaluated at the recorded
    states with the recorded bicycle parameters (None where the file has no parameters).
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
    }
    if run.bicycle:
        from bicycle_sim.dynamics.simulator import Simulator
        sim = Simulator(run.bicycle, dt=float(run.info.get('dt', 0.001)))
        res = np.array([sim.constraint_residuals(q, u) for q, u in zip(run.q, run.u)])
        summary['max_holonomic_residual_m'] = float(res[:, 0].max())
        summary['max_nonholonomic_residual_m_s'] = float(res[:, 1].max())
        if summary['torque_free']:
            e0 = sim.energy(run.q[0], run.u[0])
            e1 = sim.energy(run.q[-1], run.u[-1])
            summary['energy_relative_change'] = (e1 - e0) / abs(e0)
    return summary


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
         '(relative)') if s['torque_free'] else 'torques acted (energy not conserved)',
    ]
    if not s['complete']:
        lines.append(f"warning: {s['note']}")
    return '\n'.join(lines)


def write_csv(run, path):
    """Write the state series (and applied torques) to a CSV file."""
    run.dataframe().to_csv(path)


def plot(run, directory):
    """Write states.png, torques.png and track.png into directory; return their paths."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    directory = pathlib.Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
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
    paths.append(directory / 'states.png')
    fig.savefig(paths[-1], dpi=80)
    plt.close(fig)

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
    paths.append(directory / 'torques.png')
    fig.savefig(paths[-1], dpi=80)
    plt.close(fig)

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
    paths.append(directory / 'track.png')
    fig.savefig(paths[-1], dpi=80)
    plt.close(fig)
    return paths
