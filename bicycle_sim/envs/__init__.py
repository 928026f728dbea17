"""Gymnasium environments of the bicycle (ROS-free): ``bicycle_sim/BicycleBalance-v0``.

Importing this package registers the environment (:func:`register_envs`) with its single
(:class:`~bicycle_sim.envs.balance.BicycleBalanceEnv`, on the :class:`~bicycle_sim.Simulator`)
and vector (:class:`~bicycle_sim.envs.vector.BicycleBalanceVectorEnv`, on the batch engine)
entry points::

    import gymnasium
    import bicycle_sim.envs  # noqa: F401 (registers)
    env = gymnasium.make('bicycle_sim/BicycleBalance-v0', target_speed=3.0)
    envs = gymnasium.make_vec('bicycle_sim/BicycleBalance-v0', num_envs=64,
                              vectorization_mode='vector_entry_point')

(or ``gymnasium.make('bicycle_sim.envs:bicycle_sim/BicycleBalance-v0')``, which imports the
package first).  The package also declares :func:`register_envs` under the ``gymnasium.envs``
entry point group (``setup.py``), which the plugin loaders of Gymnasium 0.26 to 0.29 call
within the namespace ``bicycle_sim``; Gymnasium 1.x has no plugin loader and needs the import.
The LQR baseline policy is :mod:`bicycle_sim.envs.baseline`.
"""

__all__ = ['ENV_ID', 'register_envs']

#: The environment's id.
ENV_ID = 'bicycle_sim/BicycleBalance-v0'


def register_envs():
    """Register :data:`ENV_ID` with Gymnasium (nothing if it is registered already).

    Without Gymnasium: :class:`~bicycle_sim.errors.MissingDependencyError` (an ImportError)
    naming the optional group gym.
    """
    try:
        import gymnasium
    except ImportError as exc:
        from bicycle_sim.errors import missing_dependency
        raise missing_dependency('bicycle_sim.envs (the Gymnasium environments)', 'gym',
                                 exc) from None
    if ENV_ID in gymnasium.registry:
        return
    gymnasium.register(
        id=ENV_ID, entry_point='bicycle_sim.envs.balance:BicycleBalanceEnv',
        vector_entry_point='bicycle_sim.envs.vector:BicycleBalanceVectorEnv')


register_envs()
