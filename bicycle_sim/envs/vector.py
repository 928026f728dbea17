"""The vector version of ``bicycle_sim/BicycleBalance-v0`` on the batch engine.

:class:`BicycleBalanceVectorEnv` steps ``num_envs`` bicycles in one
:class:`bicycle_sim.BatchSimulator` call per control period (``threads`` > 1 splits it over
threads).  Member i is the single :class:`~bicycle_sim.envs.balance.BicycleBalanceEnv` with
the same options reset with the i-th seed: the same draws from its own generator, the same
steps, observations and rewards (to rounding: the batch engine's vector code may fuse a
product and a sum differently from the Simulator's, a last-bit difference once in thousands of
steps; tested to 1e-12).

Autoreset: Gymnasium's default, next step (``metadata['autoreset_mode']`` is
``AutoresetMode.NEXT_STEP``): the ``step()`` after the one in which a member terminated or was
truncated resets that member (its action is ignored) and returns its first observation with
reward 0 and neither flag set; the reset draws from the member's generator, as the single
environment's ``reset()`` without a seed does.  ``reset(seed=s)`` seeds member i with s + i
(a list gives each member its seed), as Gymnasium's vector environments do.
"""

import numpy as np

from bicycle_sim.dynamics.batch import BatchSimulator
from bicycle_sim.envs.config import INITIAL_NAMES, task_config
from bicycle_sim.errors import missing_dependency

try:
    import gymnasium
    from gymnasium.vector import AutoresetMode
    from gymnasium.vector.utils import batch_space
except ImportError as exc:
    raise missing_dependency('bicycle_sim.envs (the Gymnasium environments)', 'gym',
                             exc) from None

__all__ = ['BicycleBalanceVectorEnv']


class BicycleBalanceVectorEnv(gymnasium.vector.VectorEnv):
    """``num_envs`` balance tasks on the batch engine (see the module docstring).

    ``parameters`` and every option are those of
    :class:`~bicycle_sim.envs.balance.BicycleBalanceEnv`; ``threads`` is the batch engine's
    (1).  ``max_episode_steps``, which ``gymnasium.make_vec`` passes when a spec has it, sets
    ``time_limit`` to that many control periods.
    """

    metadata = {'render_modes': [], 'render_fps': 100,
                'autoreset_mode': AutoresetMode.NEXT_STEP}

    def __init__(self, num_envs=1, parameters=None, render_mode=None, threads=1,
                 max_episode_steps=None, **options):
        if render_mode is not None:
            raise ValueError(f'render_mode must be None (no rendering), got {render_mode!r}')
        if isinstance(num_envs, bool) or not isinstance(num_envs, (int, np.integer)) \
                or not 1 <= num_envs <= 100000:
            raise ValueError(f'num_envs must be an integer in [1, 100000], got {num_envs!r}')
        if max_episode_steps is not None:
            options['time_limit'] = max_episode_steps * options.get('control_period', 0.01)
        self.config = task_config(options)
        self.num_envs = int(num_envs)
        self.render_mode = None
        self.metadata = dict(self.metadata, render_fps=1.0 / self.config.control_period)
        self.single_observation_space, self.single_action_space = self.config.spaces()
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self.batch = BatchSimulator(self.num_envs, parameters, self.config.dt,
                                    self.config.fall_angle, self.config.steer_limit, threads)
        n = self.num_envs
        self._rngs = [None] * n
        self._history = np.zeros((n, self.config.observation_delay + 1, 5))
        self._periods = np.zeros(n, dtype=np.int64)
        self._autoreset = np.zeros(n, dtype=bool)
        self._started = False

    def reset(self, *, seed=None, options=None):
        """Reset every member (see the module docstring); ``options`` as the single
        environment's (a value or an array of num_envs values per key)."""
        from gymnasium.utils import seeding
        n = self.num_envs
        if seed is None or isinstance(seed, (int, np.integer)):
            seeds = [None if seed is None else int(seed) + i for i in range(n)]
        else:
            seeds = list(seed)
            if len(seeds) != n:
                raise ValueError(f'seed must be None, an integer or {n} seeds, got '
                                 f'{len(seeds)} seeds')
        for i, value in enumerate(seeds):
            if value is not None or self._rngs[i] is None:
                self._rngs[i], _ = seeding.np_random(value)
        if options is not None and not isinstance(options, dict):
            raise ValueError(f'options must be a dict or None, got {options!r}')
        self._reset_members(np.ones(n, dtype=bool), options or {})
        self._started = True
        return self._history[:, 0].copy(), self._info()

    def _reset_members(self, mask, options):
        """Draw and set the initial state of the members in ``mask``."""
        members = np.flatnonzero(mask)
        per_member = {}
        for key, value in options.items():
            array = np.broadcast_to(np.asarray(value, dtype=float), (self.num_envs,)) \
                if np.ndim(value) == 0 or np.shape(value) == (self.num_envs,) else None
            if array is None:
                raise ValueError(f'reset option {key!r} must be a number or '
                                 f'{self.num_envs} numbers, got shape {np.shape(value)}')
            per_member[key] = array
        columns = {name: np.zeros(self.num_envs) for name in INITIAL_NAMES}
        for i in members:
            values = self.config.initial_state(
                self._rngs[i], {key: float(array[i]) for key, array in per_member.items()})
            for name in INITIAL_NAMES:
                columns[name][i] = values[name]
        self.batch.reset(where=mask, **columns)
        self._periods[mask] = 0
        self._autoreset[mask] = False
        measured = self.config.noisy(self._generators(members), self._measure()[members])
        self._history[members] = measured[:, None, :]

    def _generators(self, members):
        """The generators of ``members`` for the noise (none without noise)."""
        return [self._rngs[i] for i in members] if self.config.noisy_observations else []

    def _measure(self):
        return self.config.measure(self.batch.q, self.batch.u)

    def _info(self):
        n = self.num_envs
        everyone = np.ones(n, dtype=bool)
        return {'time': self.batch.time, '_time': everyone, 'fallen': self.batch.fallen,
                '_fallen': everyone, 'diverged': self.batch.diverged, '_diverged': everyone}

    def step(self, actions):
        """One control period for every member (members ending the previous step reset)."""
        if not self._started:
            raise ValueError('call reset() before step()')
        steer, rear = self.config.actions(actions, self.num_envs)
        stepping = ~self._autoreset
        # Members to reset take no steps: their torques do not matter, they are reset after.
        self.batch.step(self.config.steps_per_period, steer_torque=steer,
                        rear_wheel_torque=rear)
        ended = self.batch.fallen | self.batch.diverged
        self._periods[stepping] += 1
        true = self._measure()
        rewards = self.config.reward(true[:, 4], steer, rear, np.where(ended, 0.0, 1.0))
        terminated = ended & stepping
        truncated = stepping & ~ended & (self._periods >= self.config.max_periods)
        members = np.flatnonzero(stepping)
        measured = self.config.noisy(self._generators(members), true[members])
        self._history[members] = np.concatenate(
            [self._history[members, 1:], measured[:, None, :]], axis=1)
        if np.any(self._autoreset):
            self._reset_members(self._autoreset.copy(), {})
        rewards[~stepping] = 0.0
        self._autoreset = terminated | truncated
        return (self._history[:, 0].copy(), rewards, terminated, truncated, self._info())
