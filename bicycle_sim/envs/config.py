"""The balance task's settings and maths, shared by the single and the vector environment.

One :class:`TaskConfig` validates every option (ValueError naming the option and what is
allowed); the spaces, the initial-state draw, the observation and the reward are functions of
it that both environments call on (n, ...) arrays, so a vector environment's member and a
single environment compute the same numbers with the same operations.

Signs are the model's (Moore's, as :meth:`bicycle_sim.Simulator.step` takes them): roll
positive leans right, steer positive steers right, a positive steer torque steers right, a
positive rear wheel torque brakes forward motion.
"""

import math

import numpy as np

from bicycle_sim.dynamics.names import ROLL, ROLL_RATE, STEER, STEER_RATE, X_RATE, Y_RATE, YAW

__all__ = ['INITIAL_NAMES', 'OBSERVATION_BOUNDS', 'OBSERVATION_NAMES', 'TaskConfig',
           'task_config']

#: Entries of an observation, in order.
OBSERVATION_NAMES = ('roll', 'steer', 'roll_rate', 'steer_rate', 'speed')
#: Bounds of the observation space (+/-): rad, rad, rad/s, rad/s, m/s.  Observations are
#: clipped to them (only noise or a diverging state can reach them before a fall).
OBSERVATION_BOUNDS = (math.pi, math.pi, 100.0, 100.0, 100.0)
#: The initial-state entries drawn at reset (and the keys of reset's ``options``), in the
#: order of the draws.
INITIAL_NAMES = ('speed', 'roll', 'steer', 'roll_rate', 'steer_rate')
#: Ranges of the fall limits [rad] (those of the batch engine and the node's settings).
FALL_ANGLE_RANGE, STEER_LIMIT_RANGE = (0.01, 1.55), (0.01, math.pi)


def _number(name, value, low=-math.inf, high=math.inf, low_open=False, unit=''):
    try:
        value = float(value)
    except (TypeError, ValueError):
        raise ValueError(f'{name} must be a real number, got {value!r}') from None
    ok = math.isfinite(value) and (low < value if low_open else low <= value) and value <= high
    if not ok:
        bracket = '(' if low_open else '['
        raise ValueError(f'{name} must be finite and in {bracket}{low:g}, {high:g}]{unit}, '
                         f'got {value!r}')
    return value


class TaskConfig:
    """The validated options of the balance task (see :class:`~bicycle_sim.envs.balance.
    BicycleBalanceEnv` for their meaning)."""

    def __init__(self, target_speed=3.0, initial_speed=(2.5, 3.5),
                 initial_spread=(0.05, 0.05, 0.5, 0.5), control_period=0.01, dt=0.001,
                 time_limit=10.0, rear_wheel_torque=False, max_steer_torque=10.0,
                 max_rear_wheel_torque=20.0, observation_noise=0.0, observation_delay=0,
                 fall_angle=math.pi / 4, steer_limit=1.4, speed_weight=0.1,
                 effort_weight=0.01):
        self.target_speed = _number('target_speed', target_speed, -50.0, 50.0, unit=' m/s')
        self.initial_speed = self._interval('initial_speed', initial_speed, 50.0, ' m/s')
        spread = list(initial_spread) if np.ndim(initial_spread) == 1 else []
        if len(spread) != 4:
            raise ValueError('initial_spread must be 4 half-widths (roll, steer [rad], '
                             f'roll_rate, steer_rate [rad/s]), got {initial_spread!r}')
        self.initial_spread = tuple(
            _number(f'initial_spread[{k}] ({name})', value, 0.0, bound)
            for k, (name, value, bound) in enumerate(zip(INITIAL_NAMES[1:], spread,
                                                         (0.5, 0.5, 10.0, 10.0))))
        self.dt = _number('dt', dt, 0.0, 0.1, low_open=True, unit=' s')
        self.control_period = _number('control_period', control_period, 0.0, 1.0,
                                      low_open=True, unit=' s')
        steps = round(self.control_period / self.dt)
        if steps < 1 or abs(steps * self.dt - self.control_period) > 1e-9 * self.control_period:
            raise ValueError(f'control_period must be a whole number of steps of dt = '
                             f'{self.dt:g} s, got {control_period!r}')
        self.steps_per_period = int(steps)
        self.time_limit = _number('time_limit', time_limit, 0.0, 1e6, low_open=True, unit=' s')
        self.max_periods = max(1, round(self.time_limit / self.control_period))
        if not isinstance(rear_wheel_torque, (bool, np.bool_)):
            raise ValueError(f'rear_wheel_torque must be True or False, got '
                             f'{rear_wheel_torque!r}')
        self.rear_wheel_torque = bool(rear_wheel_torque)
        self.max_steer_torque = _number('max_steer_torque', max_steer_torque, 0.0, 1000.0,
                                        low_open=True, unit=' N m')
        self.max_rear_wheel_torque = _number('max_rear_wheel_torque', max_rear_wheel_torque,
                                             0.0, 1000.0, low_open=True, unit=' N m')
        noise = np.asarray(observation_noise, dtype=float) if np.ndim(observation_noise) \
            else np.full(5, _number('observation_noise', observation_noise, 0.0, 100.0))
        if noise.shape != (5,) or not np.all(np.isfinite(noise)) or np.any(noise < 0):
            raise ValueError('observation_noise must be a standard deviation >= 0 or 5 of '
                             f'them ({", ".join(OBSERVATION_NAMES)}), got '
                             f'{observation_noise!r}')
        self.observation_noise = noise
        if isinstance(observation_delay, bool) or not isinstance(
                observation_delay, (int, np.integer)) or not 0 <= observation_delay <= 100:
            raise ValueError('observation_delay must be an integer number of control periods '
                             f'in [0, 100], got {observation_delay!r}')
        self.observation_delay = int(observation_delay)
        self.fall_angle = _number('fall_angle', fall_angle, *FALL_ANGLE_RANGE, unit=' rad')
        self.steer_limit = _number('steer_limit', steer_limit, *STEER_LIMIT_RANGE, unit=' rad')
        if self.initial_spread[0] >= self.fall_angle or self.initial_spread[1] >= self.steer_limit:
            raise ValueError('initial_spread: the roll and steer half-widths must be below '
                             'fall_angle and steer_limit')
        self.speed_weight = _number('speed_weight', speed_weight, 0.0, 1e3)
        self.effort_weight = _number('effort_weight', effort_weight, 0.0, 1e3)
        self._high = np.array(OBSERVATION_BOUNDS)
        self._low = -self._high
        self._noise = bool(np.any(self.observation_noise > 0))
        bounds = [self.max_steer_torque] + [self.max_rear_wheel_torque] * self.rear_wheel_torque
        self._bound = np.array(bounds)

    @staticmethod
    def _interval(name, value, bound, unit):
        values = [value, value] if np.ndim(value) == 0 else list(value)
        if len(values) != 2:
            raise ValueError(f'{name} must be a number or (low, high), got {value!r}')
        low, high = (_number(name, v, -bound, bound, unit=unit) for v in values)
        if low > high:
            raise ValueError(f'{name} must be (low, high) with low <= high, got {value!r}')
        return low, high

    # ------------------------------------------------------------------------------------
    # spaces

    @property
    def action_bounds(self):
        """The action's bounds [N m]: steer torque (and rear wheel torque)."""
        return self._bound.copy()

    def spaces(self):
        """(observation space, action space) of one environment (float64 Boxes)."""
        from gymnasium import spaces
        high = np.array(OBSERVATION_BOUNDS)
        bound = self.action_bounds
        return (spaces.Box(-high, high, dtype=np.float64),
                spaces.Box(-bound, bound, dtype=np.float64))

    # ------------------------------------------------------------------------------------
    # the maths

    def actions(self, action, n):
        """(steer torque, rear wheel torque) arrays (n,) of actions (n, k), clipped to the
        bounds; ValueError for a wrong shape or non-finite entries."""
        bound = self._bound
        try:
            array = np.asarray(action, dtype=np.float64).reshape(n, len(bound))
        except (TypeError, ValueError):
            raise ValueError(f'the action must be {len(bound)} number(s) per environment '
                             f'(steer torque{", rear wheel torque" * self.rear_wheel_torque} '
                             f'[N m]), got {action!r}') from None
        if not np.all(np.isfinite(array)):
            raise ValueError(f'the action must be finite, got {action!r}')
        array = np.clip(array, -bound, bound)
        rear = array[:, 1] if self.rear_wheel_torque else np.zeros(n)
        return array[:, 0], rear

    def initial_state(self, rng, options=None):
        """The reset arguments drawn from ``rng`` (a NumPy Generator), then ``options``.

        Draws, in order: speed ~ U(initial_speed), roll, steer, roll_rate, steer_rate ~
        U(-spread, spread); each entry of ``options`` (keys :data:`INITIAL_NAMES`) replaces a
        draw.  ValueError for other keys.
        """
        low, high = self.initial_speed
        values = {'speed': float(rng.uniform(low, high))}
        for name, spread in zip(INITIAL_NAMES[1:], self.initial_spread):
            values[name] = float(rng.uniform(-spread, spread))
        for key, value in dict(options or {}).items():
            if key not in INITIAL_NAMES:
                raise ValueError(f'reset option {key!r} is not one of '
                                 f'{", ".join(INITIAL_NAMES)}')
            values[key] = _number(f'reset option {key}', value)
        return values

    @staticmethod
    def measure(q, u):
        """True observations (n, 5) of coordinates q (n, 8) and speeds u (n, 8)."""
        yaw = q[:, YAW]
        speed = u[:, X_RATE] * np.cos(yaw) + u[:, Y_RATE] * np.sin(yaw)
        return np.stack([q[:, ROLL], q[:, STEER], u[:, ROLL_RATE], u[:, STEER_RATE], speed],
                        axis=1)

    @property
    def noisy_observations(self):
        """Whether the observations have noise."""
        return self._noise

    def noisy(self, rngs, true):
        """``true`` (n, 5) plus Gaussian noise, one draw of 5 from each generator of ``rngs``
        (none without noise), clipped to the observation bounds."""
        if self._noise:
            true = true.copy()
            for i, rng in enumerate(rngs):
                true[i] += rng.normal(0.0, 1.0, 5) * self.observation_noise
        return np.clip(true, self._low, self._high)

    def reward(self, speed, steer_torque, rear_torque, upright):
        """Rewards (n,) of a control period: upright - speed_weight (speed - target)^2 -
        effort_weight ((T7 / max T7)^2 + (T6 / max T6)^2); ``upright`` 1 or 0."""
        error = speed - self.target_speed
        effort = (steer_torque / self.max_steer_torque) ** 2
        if self.rear_wheel_torque:
            effort = effort + (rear_torque / self.max_rear_wheel_torque) ** 2
        return upright - self.speed_weight * error * error - self.effort_weight * effort


def task_config(options):
    """A :class:`TaskConfig` of the keyword options ``options``; ValueError naming an unknown
    option with the allowed ones."""
    import inspect
    allowed = tuple(inspect.signature(TaskConfig).parameters)
    unknown = [key for key in options if key not in allowed]
    if unknown:
        raise ValueError(f'unknown option {unknown[0]!r}; the options are parameters, '
                         f'{", ".join(allowed)}')
    return TaskConfig(**options)
