"""Balance and speed control of the bicycle (ROS-free): design, the control law, closed loop.

The names below are the public API; see :mod:`bicycle_sim.control.design` for the method,
:mod:`bicycle_sim.control.law` for the control law and :mod:`bicycle_sim.control.closed_loop`
for the closed-loop simulation.
"""

from bicycle_sim.control.closed_loop import simulate_closed_loop  # noqa: F401
from bicycle_sim.control.design import (  # noqa: F401
    BrysonWeights, closed_loop_matrix, DEFAULT_SCHEDULE_SPEEDS, DEFAULT_WEIGHTS, design_schedule,
    design_speed_loop, GainSchedule, linear_model, lqr, speed_input_gain, SpeedLoopGains)
from bicycle_sim.control.law import (  # noqa: F401
    BalanceController, controller_for, forward_speed)
