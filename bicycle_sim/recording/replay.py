"""Re-simulate a recorded run from its bicycle parameters, initial state and torque commands.

``bicycle_sim replay RUN.mcap`` uses this: the bicycle parameters, step, settings (torque
limits, command timeout) and initial state come from the run's metadata
(:mod:`bicycle_sim.recording.runs`); the torque commands are applied as the node applied
them (:class:`bicycle_sim.loop.commands.TorqueCommands`, stamped with the simulation clock
[ns] at which they were received, exactly as recorded).  The result is compared with the
recorded states at their stamps [ns].

A run with a reset (service or ``on_fall=reset``) is reproduced up to the reset only: the
deviation after it is reported as it is.
"""

import numpy as np

from bicycle_sim.dynamics.simulator import Simulator
from bicycle_sim.interface import settings as st
from bicycle_sim.loop.simulation import SimulationLoop
from bicycle_sim.recording import runs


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
    settings = dict(st.defaults(), **run.settings)
    sim = Simulator(run.bicycle, dt=1.0 / int(settings['rate_hz']))
    sim.set_state(run.initial_q, run.initial_u)
    events = [(int(t_ns), name, v) for name, series in run.commands.items()
              for t_ns, v in zip(series.time_ns, series.values)]
    loop = SimulationLoop(sim, settings, clock_ns=run.initial_clock_ns, events=events,
                          reset=False)
    deviation = 0.0
    compared = 0
    for t_ns, q_rec, u_rec in zip(run.time_ns, run.q, run.u):
        target = loop.clock.steps_at(int(t_ns))
        if loop.advance_to(target) != target:
            continue
        deviation = max(deviation, float(np.max(np.abs(sim.q - q_rec))),
                        float(np.max(np.abs(sim.u - u_rec))))
        compared += 1
    return {'max_state_deviation': deviation, 'samples_compared': compared,
            'commands_applied': loop.commands_taken, 'duration_s': sim.time}
