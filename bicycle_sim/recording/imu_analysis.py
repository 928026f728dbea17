"""The recorded IMU against the truth (``bicycle_sim analyze --plots``: imu.png); ROS-free.

The truth is the exact IMU (:class:`bicycle_sim.dynamics.imu.ImuModel`, at the recorded
settings' ``imu_x/y/z``) evaluated at every recorded state sample (q, u of the ``state``
topic, the torques applied during the step before it from its efforts) whose stamp an IMU
reading shares; the reading is the one taken at that step (its stamp is when it was taken).
"""

import pathlib

import numpy as np

from bicycle_sim.loop.clock import s_from_ns

__all__ = ['IMU_PLOT', 'imu_against_truth', 'plot_imu']

#: The file :func:`plot_imu` writes in the plots directory.
IMU_PLOT = 'imu.png'
_AXES = ('x', 'y', 'z')


def imu_against_truth(run):
    """{'time_ns', 'angular_velocity', 'linear_acceleration' (the readings), and the same
    with ``exact_`` (the truth)} at the state samples that have a reading, or None when the
    run has no IMU readings or no bicycle parameters."""
    if run.imu is None or not run.bicycle or run.applied is None:
        return None
    from bicycle_sim.dynamics.imu import DEFAULT_POSITION, ImuModel
    from bicycle_sim.dynamics.simulator import Simulator
    sim = Simulator(run.bicycle, dt=float(run.info.get('dt', 0.001)))
    position = [run.settings.get(f'imu_{a}', d) for a, d in zip(_AXES, DEFAULT_POSITION)]
    model = ImuModel(sim, position)
    index = {int(t): i for i, t in enumerate(run.imu['time_ns'])}
    samples = [(i, index[int(t)]) for i, t in enumerate(run.time_ns) if int(t) in index]
    out = {'time_ns': np.array([run.time_ns[i] for i, _ in samples], dtype=np.int64)}
    for field in ('angular_velocity', 'linear_acceleration'):
        out[field] = np.array([run.imu[field][j] for _, j in samples]).reshape(-1, 3)
    exact = [model.measure(run.q[i], run.u[i], run.applied[i]) for i, _ in samples]
    out['exact_angular_velocity'] = np.array([w for w, _ in exact]).reshape(-1, 3)
    out['exact_linear_acceleration'] = np.array([f for _, f in exact]).reshape(-1, 3)
    return out


def plot_imu(run, directory, fmt='png'):
    """Write :data:`IMU_PLOT` (as ``fmt``: png, pdf or svg; the readings and the truth, the
    angular velocity's and the specific force's three axes) into ``directory``; return its
    path, or None when the run has no IMU readings."""
    from bicycle_sim.dynamics import plotting
    from bicycle_sim.errors import RecordingError

    compared = imu_against_truth(run)
    if compared is None:
        return None
    t0 = run.time_ns[0]
    c = plotting.COLORS
    with plotting.style():
        fig = plotting.figure(10.0, 6.5)
        axes = fig.subplots(3, 2, sharex=True)
        columns = (('angular_velocity', r'angular velocity $\omega_{%s}$ [rad/s]'),
                   ('linear_acceleration', r'specific force $f_{%s}$ [m/s$^2$]'))
        for j, (field, label) in enumerate(columns):
            for k, axis in enumerate(_AXES):
                ax = axes[k, j]
                ax.plot(s_from_ns(run.imu['time_ns'] - t0), run.imu[field][:, k], '.',
                        color=c['sky'], ms=1.5, label='IMU reading (noise, bias)')
                ax.plot(s_from_ns(compared['time_ns'] - t0), compared['exact_' + field][:, k],
                        color=c['vermillion'], lw=1.0, label='truth (the model)')
                ax.set_ylabel(label % axis)
            axes[-1, j].set_xlabel('time t [s]')
        axes[0, 0].legend(loc='upper right', markerscale=4)
        fig.suptitle(f'IMU (imu_link, REP-103 axes: x forward, y left, z up) against the '
                     f'truth: {pathlib.Path(run.path).name}')
        path = pathlib.Path(directory) / IMU_PLOT.replace('.png', f'.{fmt}')
        plotting.save(fig, path, error=RecordingError)
    return path
