"""Balance and speed control of the Carvallo-Whipple bicycle (ROS-free).

This module designs the gains; the control law that uses them is
:mod:`bicycle_sim.control.law` and the closed-loop simulation
:mod:`bicycle_sim.control.closed_loop`.  Everything here is in the model's (Moore's) signs
(:mod:`bicycle_sim.dynamics.names`): roll positive leaning right, steer positive to the right,
``steer_torque`` T7 positive steering right, ``rear_wheel_torque`` T6 positive *braking*.  The
ROS node (:mod:`bicycle_sim.ros.controller_node`) converts with
:mod:`bicycle_sim.interface.conventions`.

Steer: gain-scheduled LQR
    At each scheduled forward speed v the upright roll-steer dynamics are the model's own
    exact linearisation (:func:`linear_model`): ``x' = A(v) x + B u`` with the state
    ``x = (roll [rad], steer [rad], roll_rate [rad/s], steer_rate [rad/s])`` and the inputs
    ``u = (roll_torque, steer_torque)`` [N m].  A comes from the complex-step Jacobian of the
    nonlinear model (:func:`bicycle_sim.dynamics.linearisation.jacobian`); B from two
    evaluations of the accelerations, which are affine in the torques, so the difference with a
    unit torque is exact to rounding.  The steer column of B gives the continuous-time LQR gain
    ``K(v)`` (1x4) minimising ``integral(x' Q x + R T7^2)`` with Bryson's weights
    (:class:`BrysonWeights`: Q = diag(1/roll_max^2, ...), R = 1/steer_torque_max^2).  Between
    scheduled speeds the four gains are interpolated linearly in the *measured* forward speed
    (clipped to the schedule's range), and the law is ``T7 = -K(v) x``, clamped to
    +/- ``max_steer_torque``.

Speed: PI on the rear wheel torque
    Upright, ``speed' = b T6`` with ``b = d(speed')/d(T6)`` from the model (negative: a
    positive T6 brakes).  ``drive = kp e + ki integral(e)`` with ``e = target - speed`` [m/s]
    and ``T6 = -drive``; ``kp = 2 zeta w / |b|``, ``ki = w^2 / |b|`` place both closed-loop
    poles at ``-w`` (``w`` = ``speed_bandwidth`` [rad/s], zeta = 1).  The integral stops
    growing while the torque is saturated in the direction of the error (anti-windup).

The state read by the controller (a ``state`` dict or the node's message) must carry roll,
steer, their rates and the contact velocity; :func:`bicycle_sim.control.law.forward_speed`
projects the rear contact velocity on the heading.
"""

import math
from typing import NamedTuple

import numpy as np

from bicycle_sim.dynamics.names import PITCH_RATE, REAR_WHEEL_RATE

__all__ = [
    'BrysonWeights', 'DEFAULT_SCHEDULE_SPEEDS', 'DEFAULT_WEIGHTS', 'GainSchedule',
    'SpeedLoopGains', 'closed_loop_matrix', 'design_schedule', 'design_speed_loop',
    'linear_model', 'lqr', 'speed_input_gain',
]

#: Scheduled design speeds [m/s]: 0.5 to 12 in steps of 0.25.
DEFAULT_SCHEDULE_SPEEDS = tuple(0.5 + 0.25 * i for i in range(47))


class BrysonWeights(NamedTuple):
    """Acceptable excursions defining the LQR weights (Bryson's rule), all > 0.

    Q = diag(1/roll^2, 1/steer^2, 1/roll_rate^2, 1/steer_rate^2), R = 1/steer_torque^2.
    """

    roll: float = 0.05          # [rad]
    steer: float = 0.1          # [rad]
    roll_rate: float = 0.5      # [rad/s]
    steer_rate: float = 1.0     # [rad/s]
    steer_torque: float = 1.0   # [N m]

    def matrices(self):
        """Return (Q 4x4, R 1x1); ValueError naming any weight that is not finite and > 0."""
        bad = [f'{name}={value!r}' for name, value in self._asdict().items()
               if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0)]
        if bad:
            raise ValueError('Bryson weights must be finite and > 0, got ' + ', '.join(bad))
        Q = np.diag([1.0 / self.roll ** 2, 1.0 / self.steer ** 2, 1.0 / self.roll_rate ** 2,
                     1.0 / self.steer_rate ** 2])
        return Q, np.array([[1.0 / self.steer_torque ** 2]])


DEFAULT_WEIGHTS = BrysonWeights()


def _check_speed(speed):
    speed = float(speed)
    if not math.isfinite(speed):
        raise ValueError(f'speed must be finite, got {speed!r}')
    return speed


def linear_model(sim, speed):
    """Return (A 4x4, B 4x2) of the upright bicycle at forward ``speed`` [m/s].

    State (roll, steer, roll_rate, steer_rate), inputs (roll_torque T4, steer_torque T7), Moore
    signs (the order and signs of Meijaard et al. 2007).  ``sim`` is a
    :class:`bicycle_sim.Simulator` (:meth:`~bicycle_sim.Simulator.linear_model` computes the
    matrices); its state is reset (upright at ``speed``).
    """
    speed = _check_speed(speed)
    A, B = sim.linear_model(speed)
    sim.reset(speed=speed)
    return A, B


def speed_input_gain(sim, speed=5.0):
    """Return ``b = d(speed')/d(rear_wheel_torque)`` [(m/s^2)/(N m)] upright at ``speed``.

    speed = -rr (pitch_rate + rear_wheel_rate); negative for the usual bicycle (positive T6
    brakes).  ``sim`` is reset.
    """
    sim.reset(speed=_check_speed(speed))
    rr = sim.parameters['rr']
    a0 = sim.accelerations()
    a1 = sim.accelerations(rear_wheel_torque=1.0)
    return float(-rr * ((a1[PITCH_RATE] + a1[REAR_WHEEL_RATE])
                        - (a0[PITCH_RATE] + a0[REAR_WHEEL_RATE])))


def lqr(A, B, Q, R):
    """Continuous-time LQR gain K (u = -K x) from the algebraic Riccati equation."""
    from scipy.linalg import solve_continuous_are
    P = solve_continuous_are(A, B, Q, R)
    return np.linalg.solve(R, B.T @ P)


def closed_loop_matrix(A, B, K):
    """Return A - B K with B the steer column (4,) or (4, 1) and K (4,) or (1, 4)."""
    B = np.asarray(B, dtype=float).reshape(4, 1)
    return np.asarray(A, dtype=float) - B @ np.asarray(K, dtype=float).reshape(1, 4)


class GainSchedule:
    """LQR steer gains at design speeds, interpolated linearly in speed.

    Attributes: ``speeds`` (n,) [m/s], increasing; ``gains`` (n, 4) in N m per (rad, rad,
    rad/s, rad/s); ``A`` (n, 4, 4) and ``B`` (n, 4, 2) of the linear models used.
    """

    def __init__(self, speeds, gains, A=None, B=None):
        self.speeds = np.asarray(speeds, dtype=float)
        self.gains = np.asarray(gains, dtype=float)
        if self.speeds.ndim != 1 or len(self.speeds) < 1 or self.gains.shape != (
                len(self.speeds), 4):
            raise ValueError(f'need speeds (n,) and gains (n, 4), got {self.speeds.shape} '
                             f'and {self.gains.shape}')
        if np.any(np.diff(self.speeds) <= 0):
            raise ValueError('schedule speeds must be strictly increasing')
        if not np.all(np.isfinite(self.gains)):
            raise ValueError('schedule gains must be finite')
        self.A = None if A is None else np.asarray(A, dtype=float)
        self.B = None if B is None else np.asarray(B, dtype=float)

    def gain(self, speed):
        """Gains (4,) at ``speed`` [m/s]: linear interpolation, clamped to the end speeds."""
        s, g = self.speeds, self.gains
        if speed <= s[0]:
            return g[0].copy()
        if speed >= s[-1]:
            return g[-1].copy()
        i = int(np.searchsorted(s, speed)) - 1
        f = (speed - s[i]) / (s[i + 1] - s[i])
        return (1.0 - f) * g[i] + f * g[i + 1]

    def closed_loop_eigenvalues(self):
        """Eigenvalues (n, 4) of A - B_steer K at each design speed."""
        if self.A is None:
            raise ValueError('this schedule has no linear models')
        return np.array([np.linalg.eigvals(closed_loop_matrix(A, B[:, 1], K))
                         for A, B, K in zip(self.A, self.B, self.gains)])


def design_schedule(parameters=None, speeds=DEFAULT_SCHEDULE_SPEEDS, weights=DEFAULT_WEIGHTS,
                    sim=None):
    """Design the LQR steer gains at each speed of ``speeds`` [m/s] (see the module docstring).

    ``parameters`` is anything :class:`bicycle_sim.Simulator` accepts (None: the benchmark
    bicycle); or pass a ``sim`` to use (its state is reset).  Raises ValueError for bad
    speeds or weights.
    """
    from bicycle_sim.dynamics.simulator import Simulator
    speeds = np.asarray(speeds, dtype=float)
    if speeds.ndim != 1 or len(speeds) < 1 or not np.all(np.isfinite(speeds)):
        raise ValueError(f'schedule speeds must be a non-empty list of finite numbers, got '
                         f'{speeds!r}')
    if np.any(np.diff(speeds) <= 0) or speeds[0] <= 0:
        raise ValueError(f'schedule speeds must be > 0 and strictly increasing, got {speeds!r}')
    Q, R = weights.matrices()
    if sim is None:
        sim = Simulator(parameters)
    As, Bs, Ks = [], [], []
    for v in speeds:
        A, B = linear_model(sim, v)
        Ks.append(lqr(A, B[:, 1:], Q, R).ravel())
        As.append(A)
        Bs.append(B)
    sim.reset()
    return GainSchedule(speeds, Ks, As, Bs)


class SpeedLoopGains(NamedTuple):
    """PI gains of the speed loop (drive torque = kp e + ki integral e, e in m/s)."""

    kp: float   # [N m / (m/s)]
    ki: float   # [N m / m]


def design_speed_loop(input_gain, bandwidth=1.0):
    """PI gains placing both speed-loop poles at ``-bandwidth`` [rad/s].

    ``input_gain`` is :func:`speed_input_gain` (its sign is handled by the controller: the
    drive torque is ``-T6``).
    """
    b = abs(float(input_gain))
    bandwidth = float(bandwidth)
    if not (math.isfinite(b) and b > 0):
        raise ValueError(f'speed input gain must be finite and non-zero, got {input_gain!r}')
    if not (math.isfinite(bandwidth) and bandwidth > 0):
        raise ValueError(f'speed bandwidth must be finite and > 0, got {bandwidth!r}')
    return SpeedLoopGains(kp=2.0 * bandwidth / b, ki=bandwidth ** 2 / b)
