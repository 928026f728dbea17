"""Closed-loop simulation of a controller on the bicycle simulator (ROS-free)."""

import math

import numpy as np

from bicycle_sim.control.law import forward_speed
from bicycle_sim.dynamics.names import ROLL, ROLL_RATE, STEER, STEER_RATE, X_RATE, Y_RATE, YAW

__all__ = ['simulate_closed_loop', 'steps_per_period']


def steps_per_period(sim, control_period):
    """The number of ``sim`` steps in ``control_period`` [s]; ValueError unless it is a whole
    number >= 1 of them."""
    n = int(round(control_period / sim.dt))
    if n < 1 or abs(n * sim.dt - control_period) > 1e-9 * control_period:
        raise ValueError(f'control_period must be a multiple of dt = {sim.dt}, got '
                         f'{control_period!r}')
    return n


def simulate_closed_loop(sim, controller, duration, control_period=0.01, delay=0,
                         fall_angle=math.pi / 4):
    """Run ``controller`` on ``sim`` from its current state for ``duration`` [s].

    The controller samples the state every ``control_period`` [s] (a multiple of ``sim.dt``)
    and its torques are held (zero-order hold) and applied ``delay`` >= 0 simulator steps
    after the sample (before that the previous torques act), as a transport delay over DDS
    would.  Stops early at |roll| > ``fall_angle`` [rad] or an
    :class:`bicycle_sim.IntegrationError`.

    Returns a dict of arrays sampled at the control instants: ``time`` [s], ``roll``,
    ``steer`` [rad], ``speed`` [m/s], ``steer_torque``, ``rear_wheel_torque`` [N m] (as
    computed, before the delay); and ``fell`` (bool), ``fall_time`` (s or None).
    """
    from bicycle_sim.errors import IntegrationError
    n = steps_per_period(sim, control_period)
    if isinstance(delay, bool) or int(delay) != delay or delay < 0:
        raise ValueError(f'delay must be an integer number of steps >= 0, got {delay!r}')
    # A command computed at sample k acts from step k n + delay: in period k, steps [0, r)
    # still hold command k - m - 1 and steps [r, n) command k - m.
    m, r = divmod(int(delay), n)
    periods = int(round(duration / control_period))
    log = {key: [] for key in ('time', 'roll', 'steer', 'speed', 'steer_torque',
                               'rear_wheel_torque')}
    commands = []

    def command(index):
        return commands[index] if index >= 0 else (0.0, 0.0)

    fall_time = None
    for k in range(periods):
        q, u = sim.q, sim.u
        speed = forward_speed(u[X_RATE], u[Y_RATE], q[YAW])
        t7, t6 = controller.update(q[ROLL], q[STEER], u[ROLL_RATE], u[STEER_RATE], speed,
                                   control_period if k else 0.0)
        commands.append((t7, t6))
        for key, value in zip(log, (sim.time, q[ROLL], q[STEER], speed, t7, t6)):
            log[key].append(value)
        try:
            for steps, (s7, s6) in ((r, command(k - m - 1)), (n - r, command(k - m))):
                if steps:
                    sim.step(steps, steer_torque=s7, rear_wheel_torque=s6)
        except IntegrationError:
            fall_time = sim.time
            break
        if abs(sim.q[ROLL]) > fall_angle:
            fall_time = sim.time
            break
    result = {key: np.array(values) for key, values in log.items()}
    result['fell'] = fall_time is not None
    result['fall_time'] = fall_time
    return result
