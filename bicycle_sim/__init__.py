"""Carvallo-Whipple bicycle simulation (ROS-free core; the ROS 2 node is bicycle_sim.node)."""

from bicycle_sim.backend import IntegrationError
from bicycle_sim.parameters import ParameterError, load_parameters
from bicycle_sim.simulator import Simulator

__all__ = ['IntegrationError', 'ParameterError', 'Simulator', 'load_parameters']
