"""A baseline policy for ``bicycle_sim/BicycleBalance-v0``: the balance controller's LQR.

:class:`LQRPolicy` is :class:`bicycle_sim.control.BalanceController` (the scheduled LQR on the
steer torque, designed on the model's exact linearisation, and the PI speed loop on the rear
wheel torque, used when the environment has that action) fed with the observation, its torque
limits those of the environment's action space.  :func:`evaluate` gives the returns of a
policy over seeded episodes; the README quotes the mean of
``evaluate(LQRPolicy(env), env, seeds=range(20))``.
"""

import numpy as np

__all__ = ['LQRPolicy', 'evaluate']


class LQRPolicy:
    """The balance controller as a policy of a :class:`~bicycle_sim.envs.balance.
    BicycleBalanceEnv` (``env``; its bicycle, target speed, control period and bounds).

    ``policy(observation)`` returns the action; call :meth:`reset` at the start of an episode
    (it clears the speed loop's integral).
    """

    def __init__(self, env):
        from bicycle_sim.control import controller_for
        env = env.unwrapped
        config = env.config
        self.config = config
        self.controller = controller_for(
            env.simulator.parameters, target_speed=max(config.target_speed, 0.0),
            max_steer_torque=config.max_steer_torque,
            max_rear_wheel_torque=config.max_rear_wheel_torque)
        self._first = True

    def reset(self):
        """Start an episode."""
        self.controller.reset()
        self._first = True

    def __call__(self, observation):
        roll, steer, roll_rate, steer_rate, speed = (float(x) for x in observation)
        dt = 0.0 if self._first else self.config.control_period
        self._first = False
        t7, t6 = self.controller.update(roll, steer, roll_rate, steer_rate, speed, dt)
        if self.config.rear_wheel_torque:
            return np.array([t7, t6])
        return np.array([t7])


def evaluate(policy, env, seeds=range(20)):
    """Returns (one a seed) of ``policy`` on ``env``: ``env.reset(seed=s)``, then the
    policy's actions until the episode terminates or is truncated.  ``policy`` is a callable
    observation -> action, with an optional ``reset()`` called at each episode's start."""
    returns = []
    for seed in seeds:
        observation, _ = env.reset(seed=int(seed))
        if hasattr(policy, 'reset'):
            policy.reset()
        total, done = 0.0, False
        while not done:
            observation, reward, terminated, truncated, _ = env.step(policy(observation))
            total += reward
            done = terminated or truncated
        returns.append(total)
    return np.array(returns)
