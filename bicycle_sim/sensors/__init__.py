"""Simulated sensors, ROS-free: noise models, the IMU and the encoders with their rates and
latencies (:mod:`bicycle_sim.sensors.noise`, :mod:`bicycle_sim.sensors.devices`,
:mod:`bicycle_sim.sensors.suite`).  The exact values come from
:mod:`bicycle_sim.dynamics.imu` and the simulator's state.
"""
