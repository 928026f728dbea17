"""Balance and speed control of the Carvallo-Whipple bicycle (ROS-free).

Everything here is in the model's (Moore's) signs (:mod:`bicycle_sim.names`): roll positive
leaning right, steer positive to the right, ``steer_torque`` T7 positive steering right,
``rear_wheel_torque`` T6 positive *braking*.  The ROS node
(:mod:`bicycle_sim.controller_node`) converts with :mod:`bicycle_sim.ros_conventions`.

Steer: gain-scheduled LQR
    At each scheduled forward speed v the upright roll-steer dynamics are the model's own
    exact linearisation (:func:`linear_model`): ``x' = A(v) x + B u`` with the state
    ``x = (roll [rad], steer [rad], roll_rate [rad/s], steer_rate [rad/s])`` and the inputs
    ``u = (roll_torque, steer_torque)`` [N m].  A comes from the complex-step Jacobian of the
    nonlinear model (:func:`bicycle_sim.linear.jacobian`); B from two evaluations of the
    accelerations, which are affine in the torques, so the difference with a unit torque is
    exact to rounding.  The steer column of B gives the continuous-time LQR gain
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
steer, their rates and the contact velocity; :func:`forward_speed` projects the rear contact
velocity on the heading.
"""

import math
from typing import NamedTuple

import numpy as np

__all__ = [
    'BalanceController', 'BrysonWeights', 'DEFAULT_SCHEDULE_SPEEDS', 'DEFAULT_WEIGHTS',
    'GainSchedule', 'SpeedLoopGains', 'closed_loop_matrix', 'controller_for', 'design_schedule',
    'design_speed_loop', 'forward_speed', 'linear_model', 'lqr', 'simulate_closed_loop',
    'speed_input_gain',
]

#: Scheduled design speeds [m/s]: 0.5 to 12 in steps of 0.25.
DEFAULT_SCHEDULE_SPEEDS = tuple(0.5 + 0.25 * i for i in range(47))
#: Index of (roll, steer, roll_rate, steer_rate) in Moore's q (roll, steer) and u (rates).
_ROLL, _STEER = 3, 6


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
    :class:`bicycle_sim.Simulator`; its state is reset (upright at ``speed``).
    """
    from bicycle_sim.dynamics import linearisation as linear
    speed = _check_speed(speed)
    A = linear.jacobian(sim._complex_backend(), sim.parameters['rr'], speed)
    sim.reset(speed=speed)
    a0 = sim.accelerations()
    B = np.zeros((4, 2))
    for column, torque in enumerate(('roll_torque', 'steer_torque')):
        a1 = sim.accelerations(**{torque: 1.0})
        B[2, column] = a1[_ROLL] - a0[_ROLL]
        B[3, column] = a1[_STEER] - a0[_STEER]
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
    return float(-rr * ((a1[4] + a1[5]) - (a0[4] + a0[5])))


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


def forward_speed(x_rate, y_rate, yaw):
    """Forward speed [m/s] of the rear contact point: its velocity along the heading.

    The same formula holds in Moore's and in ROS signs (y and yaw both change sign).
    """
    return x_rate * math.cos(yaw) + y_rate * math.sin(yaw)


def _positive(name, value, allow_zero=False):
    try:
        value = float(value)
    except (TypeError, ValueError):
        raise ValueError(f'{name} must be a number, got {value!r}') from None
    if not math.isfinite(value) or value < 0 or (value == 0 and not allow_zero):
        raise ValueError(f'{name} must be finite and {">=" if allow_zero else ">"} 0, '
                         f'got {value!r}')
    return value


class BalanceController:
    """The control law: scheduled LQR on the steer torque, PI on the rear wheel torque.

    Parameters
    ----------
    schedule : GainSchedule
    speed_gains : SpeedLoopGains
    target_speed : float
        [m/s], forward.
    max_steer_torque, max_rear_wheel_torque : float
        Limits [N m] (> 0) on the magnitude of the outputs.

    :meth:`update` takes the measured state in Moore signs and returns Moore torques.
    Attributes ``target_speed``, ``max_steer_torque`` and ``max_rear_wheel_torque`` may be
    changed between updates (through :meth:`configure`, which validates them).
    """

    def __init__(self, schedule, speed_gains, target_speed, max_steer_torque=15.0,
                 max_rear_wheel_torque=30.0):
        self.schedule = schedule
        self.speed_gains = speed_gains
        self.target_speed = 0.0
        self.max_steer_torque = self.max_rear_wheel_torque = 1.0
        self.configure(target_speed=target_speed, max_steer_torque=max_steer_torque,
                       max_rear_wheel_torque=max_rear_wheel_torque)
        self.reset()

    def configure(self, target_speed=None, max_steer_torque=None, max_rear_wheel_torque=None):
        """Change settings (None keeps one); ValueError naming a bad value changes nothing."""
        values = {}
        if target_speed is not None:
            values['target_speed'] = _positive('target_speed', target_speed, allow_zero=True)
        if max_steer_torque is not None:
            values['max_steer_torque'] = _positive('max_steer_torque', max_steer_torque)
        if max_rear_wheel_torque is not None:
            values['max_rear_wheel_torque'] = _positive('max_rear_wheel_torque',
                                                        max_rear_wheel_torque)
        for name, value in values.items():
            setattr(self, name, value)

    def reset(self):
        """Clear the speed loop's integral."""
        self.speed_integral = 0.0      # [m]
        self.saturated = (False, False)   # (steer, rear wheel) at the last update

    def update(self, roll, steer, roll_rate, steer_rate, speed, dt):
        """Return (steer_torque T7, rear_wheel_torque T6) [N m, Moore signs].

        Angles [rad] and rates [rad/s] in Moore signs, ``speed`` the forward speed [m/s],
        ``dt`` [s] the time since the previous update (the speed integral advances by
        ``dt * error``; 0 or less: no advance).
        """
        x = np.array([roll, steer, roll_rate, steer_rate], dtype=float)
        steer_torque = -float(self.schedule.gain(speed) @ x)
        limit = self.max_steer_torque
        steer_saturated = abs(steer_torque) > limit
        if steer_saturated:
            steer_torque = math.copysign(limit, steer_torque)

        kp, ki = self.speed_gains
        error = self.target_speed - speed
        limit = self.max_rear_wheel_torque
        drive = kp * error + ki * self.speed_integral
        # Anti-windup: integrate unless that pushes a saturated output further out.
        if dt > 0 and not (abs(drive) >= limit and error * drive > 0):
            self.speed_integral += error * dt
            # ...and never beyond what the torque limit can use.
            bound = limit / ki if ki > 0 else math.inf
            self.speed_integral = min(max(self.speed_integral, -bound), bound)
            drive = kp * error + ki * self.speed_integral
        drive_saturated = abs(drive) > limit
        if drive_saturated:
            drive = math.copysign(limit, drive)
        self.saturated = (steer_saturated, drive_saturated)
        return steer_torque, -drive


def controller_for(parameters=None, target_speed=5.0, weights=DEFAULT_WEIGHTS,
                   speeds=DEFAULT_SCHEDULE_SPEEDS, speed_bandwidth=1.0, max_steer_torque=15.0,
                   max_rear_wheel_torque=30.0, sim=None):
    """Design and return a :class:`BalanceController` for a bicycle (None: the benchmark)."""
    from bicycle_sim.dynamics.simulator import Simulator
    if sim is None:
        sim = Simulator(parameters)
    schedule = design_schedule(speeds=speeds, weights=weights, sim=sim)
    gains = design_speed_loop(speed_input_gain(sim, speed=float(np.median(schedule.speeds))),
                              speed_bandwidth)
    sim.reset()
    return BalanceController(schedule, gains, target_speed, max_steer_torque,
                             max_rear_wheel_torque)


def simulate_closed_loop(sim, controller, duration, control_period=0.01, delay=0,
                         fall_angle=math.pi / 4):
    """Run ``controller`` on ``sim`` from its current state for ``duration`` [s].

    The controller samples the state every ``control_period`` [s] (a multiple of ``sim.dt``)
    and its torques are held (zero-order hold) and applied ``delay`` >= 0 simulator steps
    after the sample (before that the previous torques act), as a transport delay over DDS
    would.  Stops early at |roll| > ``fall_angle`` [rad] or an
    :class:`bicycle_sim.IntegrationError`.

    Returns a dict of arrays sampled at the control instants: ``time`` [s], ``roll``,
    ``steer`` [rad], ``speed`` [m/s], ``steer_torque``, ``rear_wheel_torque`` [N m] (as
    computed, before the delay); and ``fell`` (bool), ``fall_time`` (s or None).
    """
    from bicycle_sim.errors import IntegrationError
    n = int(round(control_period / sim.dt))
    if n < 1 or abs(n * sim.dt - control_period) > 1e-9 * control_period:
        raise ValueError(f'control_period must be a multiple of dt = {sim.dt}, got '
                         f'{control_period!r}')
    if isinstance(delay, bool) or int(delay) != delay or delay < 0:
        raise ValueError(f'delay must be an integer number of steps >= 0, got {delay!r}')
    # A command computed at sample k acts from step k n + delay: in period k, steps [0, r)
    # still hold command k - m - 1 and steps [r, n) command k - m.
    m, r = divmod(int(delay), n)
    periods = int(round(duration / control_period))
    log = {key: [] for key in ('time', 'roll', 'steer', 'speed', 'steer_torque',
                               'rear_wheel_torque')}
    commands = []

    def command(index):
        return commands[index] if index >= 0 else (0.0, 0.0)

    fall_time = None
    for k in range(periods):
        q, u = sim.q, sim.u
        speed = forward_speed(u[0], u[1], q[2])
        t7, t6 = controller.update(q[_ROLL], q[_STEER], u[_ROLL], u[_STEER], speed,
                                   control_period if k else 0.0)
        commands.append((t7, t6))
        for key, value in zip(log, (sim.time, q[_ROLL], q[_STEER], speed, t7, t6)):
            log[key].append(value)
        try:
            for steps, (s7, s6) in ((r, command(k - m - 1)), (n - r, command(k - m))):
                if steps:
                    sim.step(steps, steer_torque=s7, rear_wheel_torque=s6)
        except IntegrationError:
            fall_time = sim.time
            break
        if abs(sim.q[_ROLL]) > fall_angle:
            fall_time = sim.time
            break
    result = {key: np.array(values) for key, values in log.items()}
    result['fell'] = fall_time is not None
    result['fall_time'] = fall_time
    return result
