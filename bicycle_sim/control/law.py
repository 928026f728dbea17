"""The balance and speed control law of the bicycle (ROS-free), in the model's (Moore's) signs.

:class:`BalanceController` applies the gains designed by :mod:`bicycle_sim.control.design`
(whose docstring describes the method): the scheduled LQR on the steer torque and the PI loop
on the rear wheel torque.  :func:`controller_for` designs and returns one for a bicycle.
"""

import math

import numpy as np

from bicycle_sim.control.design import (
    DEFAULT_SCHEDULE_SPEEDS, DEFAULT_WEIGHTS, design_schedule, design_speed_loop,
    speed_input_gain)

__all__ = ['BalanceController', 'controller_for', 'forward_speed']


def forward_speed(x_rate, y_rate, yaw):
    """Forward speed [m/s] of the rear contact point: its velocity along the heading.

    The same formula holds in Moore's and in ROS signs (y and yaw both change sign).
    """
    return x_rate * math.cos(yaw) + y_rate * math.sin(yaw)


def _positive(name, value, allow_zero=False):
    try:
        value = float(value)
    except (TypeError, ValueError):
        raise ValueError(f'{name} must be a number, got {value!r}') from None
    if not math.isfinite(value) or value < 0 or (value == 0 and not allow_zero):
        raise ValueError(f'{name} must be finite and {">=" if allow_zero else ">"} 0, '
                         f'got {value!r}')
    return value


class BalanceController:
    """The control law: scheduled LQR on the steer torque, PI on the rear wheel torque.

    Parameters
    ----------
    schedule : GainSchedule
    speed_gains : SpeedLoopGains
    target_speed : float
        [m/s], forward.
    max_steer_torque, max_rear_wheel_torque : float
        Limits [N m] (> 0) on the magnitude of the outputs.

    :meth:`update` takes the measured state in Moore signs and returns Moore torques.
    Attributes ``target_speed``, ``max_steer_torque`` and ``max_rear_wheel_torque`` may be
    changed between updates (through :meth:`configure`, which validates them).
    """

    def __init__(self, schedule, speed_gains, target_speed, max_steer_torque=15.0,
                 max_rear_wheel_torque=30.0):
        self.schedule = schedule
        self.speed_gains = speed_gains
        self.target_speed = 0.0
        self.max_steer_torque = self.max_rear_wheel_torque = 1.0
        self.configure(target_speed=target_speed, max_steer_torque=max_steer_torque,
                       max_rear_wheel_torque=max_rear_wheel_torque)
        self.reset()

    def configure(self, target_speed=None, max_steer_torque=None, max_rear_wheel_torque=None):
        """Change settings (None keeps one); ValueError naming a bad value changes nothing."""
        values = {}
        if target_speed is not None:
            values['target_speed'] = _positive('target_speed', target_speed, allow_zero=True)
        if max_steer_torque is not None:
            values['max_steer_torque'] = _positive('max_steer_torque', max_steer_torque)
        if max_rear_wheel_torque is not None:
            values['max_rear_wheel_torque'] = _positive('max_rear_wheel_torque',
                                                        max_rear_wheel_torque)
        for name, value in values.items():
            setattr(self, name, value)

    def reset(self):
        """Clear the speed loop's integral."""
        self.speed_integral = 0.0      # [m]
        self.saturated = (False, False)   # (steer, rear wheel) at the last update

    def update(self, roll, steer, roll_rate, steer_rate, speed, dt):
        """Return (steer_torque T7, rear_wheel_torque T6) [N m, Moore signs].

        Angles [rad] and rates [rad/s] in Moore signs, ``speed`` the forward speed [m/s],
        ``dt`` [s] the time since the previous update (the speed integral advances by
        ``dt * error``; 0 or less: no advance).
        """
        x = np.array([roll, steer, roll_rate, steer_rate], dtype=float)
        steer_torque = -float(self.schedule.gain(speed) @ x)
        limit = self.max_steer_torque
        steer_saturated = abs(steer_torque) > limit
        if steer_saturated:
            steer_torque = math.copysign(limit, steer_torque)

        kp, ki = self.speed_gains
        error = self.target_speed - speed
        limit = self.max_rear_wheel_torque
        drive = kp * error + ki * self.speed_integral
        # Anti-windup: integrate unless that pushes a saturated output further out.
        if dt > 0 and not (abs(drive) >= limit and error * drive > 0):
            self.speed_integral += error * dt
            # ...and never beyond what the torque limit can use.
            bound = limit / ki if ki > 0 else math.inf
            self.speed_integral = min(max(self.speed_integral, -bound), bound)
            drive = kp * error + ki * self.speed_integral
        drive_saturated = abs(drive) > limit
        if drive_saturated:
            drive = math.copysign(limit, drive)
        self.saturated = (steer_saturated, drive_saturated)
        return steer_torque, -drive


def controller_for(parameters=None, target_speed=5.0, weights=DEFAULT_WEIGHTS,
                   speeds=DEFAULT_SCHEDULE_SPEEDS, speed_bandwidth=1.0, max_steer_torque=15.0,
                   max_rear_wheel_torque=30.0, sim=None):
    """Design and return a :class:`BalanceController` for a bicycle (None: the benchmark)."""
    from bicycle_sim.dynamics.simulator import Simulator
    if sim is None:
        sim = Simulator(parameters)
    schedule = design_schedule(speeds=speeds, weights=weights, sim=sim)
    gains = design_speed_loop(speed_input_gain(sim, speed=float(np.median(schedule.speeds))),
                              speed_bandwidth)
    sim.reset()
    return BalanceController(schedule, gains, target_speed, max_steer_torque,
                             max_rear_wheel_torque)
