"""``bicycle_sim/BicycleBalance-v0``: keep the Carvallo-Whipple bicycle upright (Gymnasium).

:class:`BicycleBalanceEnv` runs one :class:`bicycle_sim.Simulator`; the vector version on the
batch engine is :class:`bicycle_sim.envs.vector.BicycleBalanceVectorEnv`.  The task (the
README's "Gymnasium environments" has the table of the spaces):

* action: the steer torque T7 [N m] (with ``rear_wheel_torque=True`` also the rear wheel
  torque T6 [N m], positive brakes), in Moore signs, held over a control period
  (``control_period``, default 10 ms = 10 simulation steps of ``dt`` 1 ms); an action beyond
  the bounds (``max_steer_torque``, ``max_rear_wheel_torque``) is clipped to them;
* observation: roll, steer [rad], roll rate, steer rate [rad/s], forward speed [m/s] at the end
  of the period, optionally with Gaussian noise (``observation_noise``: a standard deviation
  or 5 of them, drawn from the environment's seeded generator) and a delay of
  ``observation_delay`` control periods (the observation is the measurement of that many
  periods earlier; before the episode had as many periods, the first one);
* reward per period: 1 if the bicycle is still up at its end, else 0, minus
  ``speed_weight`` (v - ``target_speed``)^2 minus ``effort_weight`` ((T7 / max T7)^2 +
  (T6 / max T6)^2, the second term only with the rear wheel torque), v the true speed;
* termination: a fall, checked after every simulation step as the batch engine does
  (|roll| > ``fall_angle`` or |steer| > ``steer_limit``; the state is that of the step
  at which it fell), or an integration failure (``info['diverged']``); truncation after
  ``time_limit`` seconds;
* ``reset(seed=..., options=...)``: speed ~ U(``initial_speed``), roll, steer, roll rate,
  steer rate ~ U(-``initial_spread``, ``initial_spread``), drawn from ``self.np_random`` in
  that order; ``options`` may set any of ``speed``, ``roll``, ``steer``, ``roll_rate``,
  ``steer_rate`` instead (the draws are made all the same, so the noise that follows does not
  depend on them).

Each control period takes ``control_period / dt`` calls of ``Simulator.step(1)`` with the
fall check after each: the same steps and the same numbers as a member of the batch engine.
"""

import numpy as np

from bicycle_sim.dynamics.names import ROLL, STEER
from bicycle_sim.dynamics.simulator import Simulator
from bicycle_sim.envs.config import task_config
from bicycle_sim.errors import IntegrationError, missing_dependency

try:
    import gymnasium
except ImportError as exc:
    raise missing_dependency('bicycle_sim.envs (the Gymnasium environments)', 'gym',
                             exc) from None

__all__ = ['BicycleBalanceEnv']


class BicycleBalanceEnv(gymnasium.Env):
    """The balance task on one :class:`~bicycle_sim.Simulator` (see the module docstring).

    Parameters
    ----------
    parameters : None, path or mapping
        The bicycle (None: the benchmark bicycle), as :class:`~bicycle_sim.Simulator` takes it.
    render_mode : None
        No rendering (the recordings and the Foxglove view are the project's visualisation).
    target_speed : float
        [m/s], 3.0 (below the benchmark bicycle's weave speed: it must be balanced).
    initial_speed : float or (low, high)
        [m/s], (2.5, 3.5).
    initial_spread : 4 floats
        Half-widths of the initial roll, steer [rad], roll rate, steer rate [rad/s]:
        (0.05, 0.05, 0.5, 0.5).
    control_period, dt : float
        [s], 0.01 and 0.001; ``control_period`` a whole number of steps.
    time_limit : float
        [s], 10.0: truncation after ``round(time_limit / control_period)`` periods.
    rear_wheel_torque : bool
        False: the action is the steer torque alone (the rear wheel torque 0).
    max_steer_torque, max_rear_wheel_torque : float
        The action bounds [N m], 10 and 20.
    observation_noise : float or 5 floats
        Standard deviations of the noise on the observation (0).
    observation_delay : int
        Delay of the observation in control periods (0).
    fall_angle, steer_limit : float
        [rad], pi/4 and 1.4.
    speed_weight, effort_weight : float
        The reward's weights, 0.1 [1/(m/s)^2] and 0.01.

    Bad options raise ValueError naming the option and what is allowed.
    """

    metadata = {'render_modes': [], 'render_fps': 100}

    def __init__(self, parameters=None, render_mode=None, **options):
        if render_mode is not None:
            raise ValueError(f'render_mode must be None (no rendering), got {render_mode!r}')
        self.render_mode = None
        self.config = task_config(options)
        self.observation_space, self.action_space = self.config.spaces()
        self.metadata = dict(self.metadata, render_fps=1.0 / self.config.control_period)
        self._sim = Simulator(parameters, self.config.dt)
        self._history = None
        self._period = 0
        self._ended = True

    @property
    def simulator(self):
        """The :class:`~bicycle_sim.Simulator` (its state is the environment's)."""
        return self._sim

    def reset(self, *, seed=None, options=None):
        """Start an episode: draw the initial state (see the module docstring)."""
        super().reset(seed=seed)
        if options is not None and not isinstance(options, dict):
            raise ValueError(f'options must be a dict or None, got {options!r}')
        values = self.config.initial_state(self.np_random, options)
        self._check_initial(values)
        self._sim.reset(**values)
        self._period, self._ended = 0, False
        measured = self.config.noisy([self.np_random], self._measure())
        self._history = [measured[0]] * (self.config.observation_delay + 1)
        return self._history[0].copy(), self._info(False, False)

    def _check_initial(self, values):
        for name, limit in (('roll', 'fall_angle'), ('steer', 'steer_limit')):
            bound = getattr(self.config, limit)
            if not abs(values[name]) < bound:
                raise ValueError(f'the initial {name} {values[name]!r} must be below '
                                 f'{limit} = {bound:g} rad in magnitude')

    def _measure(self):
        return self.config.measure(self._sim.q[None], self._sim.u[None])

    def _info(self, fallen, diverged):
        return {'time': self._sim.time, 'fallen': fallen, 'diverged': diverged}

    def step(self, action):
        """One control period with the action held; returns (obs, reward, terminated,
        truncated, info)."""
        if self._ended:
            raise ValueError('the episode has ended (or was not started): call reset()')
        steer, rear = self.config.actions(action, 1)
        fallen, diverged = self._advance(float(steer[0]), float(rear[0]))
        self._period += 1
        true = self._measure()
        terminated = fallen or diverged
        reward = self.config.reward(true[:, 4], steer, rear,
                                    np.zeros(1) if terminated else np.ones(1))
        truncated = not terminated and self._period >= self.config.max_periods
        self._ended = terminated or truncated
        measured = self.config.noisy([self.np_random], true)[0]
        self._history = self._history[1:] + [measured]
        return (self._history[0].copy(), float(reward[0]), terminated, truncated,
                self._info(fallen, diverged))

    def _advance(self, steer, rear):
        """The period's steps, one at a time with the fall check; (fallen, diverged)."""
        sim, fall, limit = self._sim, self.config.fall_angle, self.config.steer_limit
        try:
            for _ in range(self.config.steps_per_period):
                sim.step(1, steer_torque=steer, rear_wheel_torque=rear)
                q = sim.q
                if abs(q[ROLL]) > fall or abs(q[STEER]) > limit:
                    return True, False
        except IntegrationError:
            return False, True
        return False, False
