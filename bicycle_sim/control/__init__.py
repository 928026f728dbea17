"""Balance and speed control of the bicycle (ROS-free): design, the control law, closed loop.

The names below are the public API; see :mod:`bicycle_sim.control.design` for the method.
"""

from bicycle_sim.control.design import (  # noqa: F401
    BalanceController, BrysonWeights, DEFAULT_SCHEDULE_SPEEDS, DEFAULT_WEIGHTS, GainSchedule,
    SpeedLoopGains, closed_loop_matrix, controller_for, design_schedule, design_speed_loop,
    forward_speed, linear_model, lqr, simulate_closed_loop, speed_input_gain)
