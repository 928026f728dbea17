"""Carvallo-Whipple bicycle simulation: a ROS-free core under a thin ROS 2 layer.

The public API: :class:`Simulator`, :class:`BatchSimulator`, :func:`load_parameters`,
:func:`self_stability` (weave and capsize speeds, the self-stable band), :func:`load_run` and
the exceptions (:mod:`bicycle_sim.errors`).  The layers, lowest first (a
module imports only from its own layer or lower ones; see the README's "Layout"):
``dynamics``, ``control``, ``interface``, ``loop``, ``recording``, ``ros`` (the only one that
imports rclpy), ``cli``.
"""

from bicycle_sim.dynamics.batch import BatchSimulator
from bicycle_sim.dynamics.parameters import load_parameters
from bicycle_sim.dynamics.simulator import Simulator
from bicycle_sim.dynamics.stability import self_stability, SelfStability
from bicycle_sim.errors import (BicycleSimError, BuildError, IntegrationError, ParameterError,
                                RecordingError, RunError)

__all__ = ['BatchSimulator', 'BicycleSimError', 'BuildError', 'IntegrationError',
           'ParameterError', 'RecordingError', 'RunError', 'SelfStability', 'Simulator',
           'load_parameters', 'load_run', 'self_stability']


def load_run(path):
    """Load a recorded run (see :func:`bicycle_sim.recording.runs.load_run`)."""
    from bicycle_sim.recording.runs import load_run as _load_run
    return _load_run(path)
