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

from bicycle_sim.dynamics.simulator import Simulator
from bicycle_sim.recording import runs
from bicycle_sim.loop.commands import NAMES, StepClock, step_with_commands, TorqueCommands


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
    commands = TorqueCommands({n: run.settings[f'max_{n}'] for n in NAMES},
                              int(round(float(run.settings['command_timeout']) * 1e9)))
    events = sorted(((int(round(t * 1e9)), name, v)
                     for name, series in run.commands.items()
                     for t, v in zip(series.time, series.values)), key=lambda e: e[0])
    clock = StepClock(rate_hz, run.initial_clock_ns)
    next_event = 0
    deviation = 0.0
    compared = 0
    for t, q_rec, u_rec in zip(run.time, run.q, run.u):
        target = clock.steps_at(int(round(t * 1e9)))
        next_event = step_with_commands(sim, clock, commands, events, next_event, target)
        if sim.steps != target:
            continue
        deviation = max(deviation, float(np.max(np.abs(sim.q - q_rec))),
                        float(np.max(np.abs(sim.u - u_rec))))
        compared += 1
    return {'max_state_deviation': deviation, 'samples_compared': compared,
            'commands_applied': next_event, 'duration_s': sim.time}
