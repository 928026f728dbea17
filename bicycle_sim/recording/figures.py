"""The figures of a recorded run (``bicycle_sim analyze --plots``); ROS-free.

:func:`figure_data` gives the numbers the figures draw, in one sign convention (REP-103 by
default: y, yaw and steer positive to the left, roll to the right, torques in the command
topics' signs; or the model's, Moore 2012), and :func:`plot` draws them in the package's
style (:mod:`bicycle_sim.dynamics.plotting`):

``states``  roll and steer [deg], their rates [deg/s], yaw [deg] and speed [m/s] against
            time, and the rear contact point's track seen from above; the fall (if any) and
            its reason marked;
``torques`` the roll, rear wheel and steer torques, each on its own axes: applied (during
            each step, from the state topic's efforts; solid) and commanded (as received,
            held until the next command; dashed);
``track``   the track alone, larger.
"""

import pathlib

import numpy as np

from bicycle_sim.dynamics import plotting
from bicycle_sim.dynamics.backend import FALL_REASONS
from bicycle_sim.interface import conventions as rc
from bicycle_sim.interface.topics import COMMAND_TOPICS
from bicycle_sim.loop.clock import s_from_ns
from bicycle_sim.recording import runs

__all__ = ['PLOT_NAMES', 'figure_data', 'plot', 'plot_files']

#: The figures :func:`plot` writes (file names without the suffix), in order.
PLOT_NAMES = ('states', 'torques', 'track')
#: What each sign convention's positive directions are, for titles.
_POSITIVE = {'rep103': 'REP-103 signs: y, yaw, steer positive to the left, roll to the right',
             'model': 'model signs (Moore 2012): y, yaw, steer and roll positive to the right'}
_SIGN_OF_COMMAND = {'rep103': (1.0, 1.0, 1.0), 'model': (1.0, -1.0, -1.0)}


def plot_files(fmt='png'):
    """The file names :func:`plot` writes for the format ``fmt``."""
    return tuple(f'{name}.{fmt}' for name in PLOT_NAMES)


def fall_of(run):
    """(time [s] from the start, reason, index of the sample) of the run's first fall, or None.

    The reason is the one recorded (a ``fall`` event: ``simulate --output`` writes it), else
    read from the state at the fall: ``roll`` or ``steer`` beyond the run's limits, else the
    run stopped without either (``diverged``: the integration failed).
    """
    fall = runs.fall_time(run)
    if fall is None:
        return None
    index = min(int(np.searchsorted(run.time, fall - 1e-12)), len(run.time) - 1)
    recorded = [e.info.get('reason') for e in run.events if e.kind == 'fall']
    if recorded and recorded[0] in FALL_REASONS:
        return fall - run.time[0], recorded[0], index
    clock_ns = int(run.time_ns[index])
    angle = runs.setting_at(run, 'fall_angle', clock_ns)
    limit = runs.setting_at(run, 'steer_limit', clock_ns)
    if angle is not None and abs(run.q[index, 3]) > float(angle):
        reason = 'roll'
    elif limit is not None and abs(run.q[index, 6]) > float(limit):
        reason = 'steer'
    else:
        reason = 'diverged'
    return fall - run.time[0], reason, index


def _torques(run, signs, t):
    """{torque name in ``signs``: {'applied': (n,) or None, 'command': (times, values) or
    None}}: applied from the state topic's efforts, commands as received."""
    names = rc.TORQUE_NAMES[signs]
    applied = run.applied
    if applied is None and len(run.efforts) == len(t):
        applied = np.column_stack([np.full(len(t), np.nan), run.efforts])
    values = rc.signed_torques(applied, signs) if applied is not None else {}
    out = {}
    for k, (name, topic) in enumerate(zip(names, COMMAND_TOPICS)):
        series = run.commands.get(topic)
        command = None
        if series is not None and len(series.time):
            command = (s_from_ns(series.time_ns - run.time_ns[0]),
                       _SIGN_OF_COMMAND[signs][k] * np.asarray(series.values, dtype=float))
        out[name] = {'applied': values.get(name), 'command': command, 'topic': topic}
    return out


def figure_data(run, signs='rep103'):
    """The series the figures draw, in ``signs`` ('rep103' or 'model'), as a dict.

    ``time_s`` (from the first sample), ``roll_deg``, ``steer_deg``, ``roll_rate_deg_s``,
    ``steer_rate_deg_s``, ``yaw_deg``, ``speed_m_s`` (forward), ``x_m``, ``y_m`` (the rear
    contact point), ``torques`` (see :func:`_torques`), ``fall`` (None or {time_s, reason,
    text, x_m, y_m}), ``signs``, ``title``.
    """
    rc.check_signs(signs)
    if len(run.time) == 0:
        raise runs.RunError(f'{run.path}: the run has no state messages')
    t = s_from_ns(run.time_ns - run.time_ns[0])
    state = rc.signed_state(run.q, run.u, signs)
    names = rc.state_names(signs)
    data = {'signs': signs, 'title': f'{run.path.name} ({_POSITIVE[signs]})', 'time_s': t,
            'roll_deg': np.degrees(state[names[3]]), 'steer_deg': np.degrees(state[names[6]]),
            'roll_rate_deg_s': np.degrees(state[names[11]]),
            'steer_rate_deg_s': np.degrees(state[names[14]]),
            'yaw_deg': np.degrees(state[names[2]]), 'speed_m_s': runs.forward_speed(run),
            'x_m': state[names[0]], 'y_m': state[names[1]], 'torques': _torques(run, signs, t),
            'fall': None}
    fall = fall_of(run)
    if fall is not None:
        time, reason, i = fall
        data['fall'] = {'time_s': time, 'reason': reason, 'x_m': data['x_m'][i],
                        'y_m': data['y_m'][i], 'limit_deg': None,
                        'text': f'fell at t = {time:.3f} s: {reason}, {FALL_REASONS[reason]}'}
        setting, key = {'roll': ('fall_angle', 'roll_deg'),
                        'steer': ('steer_limit', 'steer_deg')}.get(reason, (None, None))
        limit = setting and runs.setting_at(run, setting, int(run.time_ns[i]))
        if limit is not None:
            data['fall']['limit_deg'] = (key, float(np.copysign(np.degrees(float(limit)),
                                                                data[key][i])), setting)
    return data


def _track(ax, data):
    signs = data['signs']
    c = plotting.COLORS
    ax.plot(data['x_m'], data['y_m'], color=c['blue'], label='rear contact point')
    ax.plot(data['x_m'][0], data['y_m'][0], 'o', color=c['green'], label='start')
    end = data['fall'] or {'x_m': data['x_m'][-1], 'y_m': data['y_m'][-1]}
    ax.plot(end['x_m'], end['y_m'], 'X' if data['fall'] else 's', color=c['vermillion'],
            mec='white', ms=7, label='fall' if data['fall'] else 'end')
    ax.set_aspect('equal', adjustable='datalim')
    if signs == 'model':   # seen from above: Moore's n2 (right) points down the page
        ax.set_xlabel(r'$q_1$ (x) [m]')
        ax.set_ylabel(r'$q_2$ (y, positive to the right) [m]')
        ax.invert_yaxis()
    else:
        ax.set_xlabel('x [m] (odom)')
        ax.set_ylabel('y [m] (odom, positive to the left)')
    ax.set_title('track, seen from above')
    ax.legend(loc='best')


def _states(data, fig):
    c = plotting.COLORS
    grid = fig.add_gridspec(4, 2, width_ratios=(1.55, 1.0))
    axes = [fig.add_subplot(grid[0, 0])]
    axes += [fig.add_subplot(grid[i, 0], sharex=axes[0]) for i in (1, 2, 3)]
    t, left = data['time_s'], 'right' if data['signs'] == 'model' else 'left'
    rows = (((data['roll_deg'], r'roll $\phi$ (positive right)', c['blue']),
             (data['steer_deg'], rf'steer $\delta$ (positive {left})', c['vermillion'])),
            ((data['roll_rate_deg_s'], r'roll rate $\dot\phi$', c['blue']),
             (data['steer_rate_deg_s'], r'steer rate $\dot\delta$', c['vermillion'])),
            ((data['yaw_deg'], rf'yaw $\psi$ (positive {left})', c['green']),),
            ((data['speed_m_s'], r'forward speed $v$', c['black']),))
    units = ('angle [deg]', 'rate [deg/s]', r'yaw $\psi$ [deg]', r'speed $v$ [m/s]')
    fall = data['fall']
    for ax, series, unit in zip(axes, rows, units):
        for values, label, color in series:
            ax.plot(t, values, color=color, label=label)
        ax.set_ylabel(unit)
        if fall:
            plotting.mark_time(ax, fall['time_s'])
    if fall and fall['limit_deg']:
        key, value, setting = fall['limit_deg']
        axes[0].axhline(value, color=c['grey'], lw=0.9, ls='--',
                        label=f'{setting} ({abs(value):.1f} deg)')
    for ax in axes[:2]:
        ax.legend(loc='lower left', bbox_to_anchor=(0.0, 1.0), ncols=3, frameon=False,
                  borderaxespad=0.2)
    for ax in axes[:-1]:
        ax.tick_params(labelbottom=False)
    axes[-1].set_xlabel('time t [s]')
    _track(fig.add_subplot(grid[:, 1]), data)
    fig.suptitle(data['title'] + (f'\n{fall["text"]}' if fall else ''))


def _torque_axes(data, fig):
    c = plotting.COLORS
    torques = data['torques']
    axes = fig.subplots(len(torques), 1, sharex=True)
    t, end = data['time_s'], data['time_s'][-1]
    symbols = (r'roll $T_\phi$', r'rear wheel $T_{\theta_R}$', r'steer $T_\delta$')
    for ax, (name, series), symbol in zip(axes, torques.items(), symbols):
        if series['applied'] is not None and np.any(np.isfinite(series['applied'])):
            ax.step(t, series['applied'], where='pre', color=c['blue'],
                    label='applied' if series['command'] is not None
                    else f'applied (no {series["topic"]} command received)')
        if series['command'] is not None:
            times, values = series['command']
            keep = np.isfinite(values)   # non-finite commands are dropped
            times, values = np.append(times[keep], end), np.append(values[keep], np.nan)
            if len(values) > 1:
                values[-1] = values[-2]
            ax.step(times, values, where='post', color=c['vermillion'], ls='--',
                    label=f'commanded ({series["topic"]}, as received)')
        ax.axhline(0.0, color='0.5', lw=0.6, zorder=0)
        ax.set_ylabel(f'{symbol} [N m]')
        if ax.get_legend_handles_labels()[0]:
            ax.legend(loc='upper right')
        else:
            ax.text(0.5, 0.5, 'none applied or commanded', transform=ax.transAxes,
                    ha='center', va='center', color='0.4')
        if data['fall']:
            plotting.mark_time(ax, data['fall']['time_s'])
    axes[-1].set_xlabel('time t [s]')
    fig.suptitle(f'torques: {data["title"]}')


def plot(run, directory, fmt='png', signs='rep103'):
    """Write the figures (:func:`plot_files`, and the IMU figure when the run recorded IMU
    readings) into ``directory`` (created if missing) as ``fmt`` (png, pdf or svg) in
    ``signs``; return their paths."""
    directory = pathlib.Path(directory)
    try:
        directory.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise runs.RecordingError(f'cannot create the directory {directory}: '
                                  f'{exc.strerror or exc}') from None
    data = figure_data(run, signs)
    paths = [directory / name for name in plot_files(fmt)]
    with plotting.style():
        for path, draw, size in zip(paths, (_states, _torque_axes, None),
                                    ((10.0, 6.8), (8.0, 6.0), (6.0, 6.0))):
            fig = plotting.figure(*size)
            if draw is None:
                _track(fig.add_subplot(), data)
                fig.suptitle(data['title'].replace(' (', '\n(', 1))
            else:
                draw(data, fig)
            plotting.save(fig, path, error=runs.RecordingError)
    from bicycle_sim.recording.imu_analysis import plot_imu   # imu.png, with IMU readings
    return paths + [p for p in (plot_imu(run, directory, fmt),) if p is not None]
