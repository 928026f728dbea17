"""Re-simulate a recorded run from its parameters, initial state and torque commands.

``bicycle_sim replay RUN.mcap`` uses this: the bicycle parameters, step, settings (torque
limits, command timeout) and initial state come from the run's metadata
(:mod:`bicycle_sim.runs`); the torque commands are applied as the node applied them
(:class:`bicycle_sim.commands.TorqueCommands`, stamped with the simulation clock at which they
were received).  The result is compared with the recorded states at their stamps.

A run with a reset (service or ``on_fall=reset``) is reproduced up to the reset only: the
deviation after it is reported as it is.
"""

import numpy as np

from bicycle_sim import Simulator, ros_conventions as rc, runs
from bicycle_sim.commands import NAMES, TorqueCommands


def replay(run):
    """Re-simulate run; return a dict with max_state_deviation and the compared samples.

    max_state_deviation is the largest absolute difference over all recorded samples and all
    sixteen coordinates and speeds (m, rad, m/s, rad/s).
    """
    missing = [what for what, ok in (('bicycle parameters', run.bicycle),
                                     ('initial state', run.initial_q is not None),
                                     ('settings', run.settings)) if not ok]
    if missing:
        raise runs.RunError(f'{run.path}: cannot replay, the file has no '
                            f'{", ".join(missing)} (not recorded by bicycle_sim?)')
    rate_hz = int(run.settings['rate_hz'])
    sim = Simulator(run.bicycle, dt=1.0 / rate_hz)
    sim.set_state(run.initial_q, run.initial_u)
    offset = run.initial_clock_ns
    commands = TorqueCommands({n: run.settings[f'max_{n}'] for n in NAMES},
                              int(round(float(run.settings['command_timeout']) * 1e9)))
    events = sorted(((int(round(t * 1e9)), name, v)
                     for name, series in run.commands.items()
                     for t, v in zip(series.time, series.values)), key=lambda e: e[0])
    next_event = 0

    def clock(steps):
        return offset + steps * 1_000_000_000 // rate_hz

    def steps_until(t_ns):
        """Smallest step count whose clock is >= t_ns."""
        return -(-(t_ns - offset) * rate_hz // 1_000_000_000)

    deviation = 0.0
    compared = 0
    for t, q_rec, u_rec in zip(run.time, run.q, run.u):
        target = steps_until(int(round(t * 1e9)))
        while sim.steps < target:
            now = clock(sim.steps)
            while next_event < len(events) and events[next_event][0] <= now:
                _, name, value = events[next_event]
                commands.receive(name, value, events[next_event][0])
                next_event += 1
            values, change = commands.active(now)
            stop = target
            if change is not None:
                stop = min(stop, max(sim.steps + 1, steps_until(change)))
            if next_event < len(events):
                stop = min(stop, max(sim.steps + 1, steps_until(events[next_event][0])))
            t4, t6, t7 = rc.torques_from_commands(*values)
            sim.step(stop - sim.steps, roll_torque=t4, rear_wheel_torque=t6, steer_torque=t7)
        if sim.steps != target:
            continue
        deviation = max(deviation, float(np.max(np.abs(sim.q - q_rec))),
                        float(np.max(np.abs(sim.u - u_rec))))
        compared += 1
    return {'max_state_deviation': deviation, 'samples_compared': compared,
            'commands_applied': next_event, 'duration_s': sim.time}
