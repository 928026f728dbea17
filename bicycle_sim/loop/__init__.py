"""What a run is, ROS-free: torque commands, the step clock, real-time scheduling, and the one
:class:`~bicycle_sim.loop.simulation.SimulationLoop` that the node, headless runs and replay
drive.
"""
