"""The ROS-free Carvallo-Whipple bicycle simulator (the core every other part builds on)."""

import math

import numpy as np

from bicycle_sim.dynamics import adaptive as _adaptive
from bicycle_sim.dynamics import backend as _backend
from bicycle_sim.dynamics import linearisation
from bicycle_sim.dynamics import parameters as _parameters
from bicycle_sim.dynamics import tables
from bicycle_sim.dynamics.arguments import finite as _finite, state_pair, step_count
from bicycle_sim.dynamics.arguments import torques as _torque_values
from bicycle_sim.dynamics.names import (
    COORDINATE_NAMES, INDEPENDENT_SPEEDS, INPUT_NAMES, INTEGRATED_INDEX, INTEGRATED_STATE, PITCH,
    PITCH_RATE, REAR_WHEEL_RATE, SPEED_NAMES, X_RATE, Y_COORDINATES, Y_RATE)
from bicycle_sim.errors import IntegrationError, ParameterError

_IND = list(INDEPENDENT_SPEEDS)
_YQ = list(Y_COORDINATES)
_NY, _NQ = len(INTEGRATED_STATE), len(COORDINATE_NAMES)
#: Points reported by :meth:`Simulator.points`, in the generated order.
POINT_NAMES = ('rear_contact', 'rear_wheel_centre', 'rear_frame_mass_centre',
               'steer_axis_point', 'front_wheel_centre', 'front_frame_mass_centre',
               'front_contact')
#: Bodies reported by :meth:`Simulator.body_poses`: (mass centre point, frame).
BODY_NAMES = ('rear_frame', 'rear_wheel', 'front_frame', 'front_wheel')
_BODY_POINT = {body: POINT_NAMES.index(point) for body, point in (
    ('rear_frame', 'rear_frame_mass_centre'), ('rear_wheel', 'rear_wheel_centre'),
    ('front_frame', 'front_frame_mass_centre'), ('front_wheel', 'front_wheel_centre'))}
# The generated frames are C, D, E, F (bicycle_sim.dynamics.model.FRAMES), one per body.
_BODY_FRAME = {body: i for i, body in enumerate(BODY_NAMES)}
#: Largest n of a step() call (a C int); the largest |speed| [m/s] (and |rear_wheel_rate| rr),
#: |roll_rate| and |steer_rate| [rad/s], and |x|, |y| [m] and |yaw| [rad] of reset().
MAX_STEPS, MAX_SPEED, MAX_RATE, MAX_POSITION = 2**31 - 1, 1e3, 1e3, 1e9
# Steps per backend call (about 5 ms compiled, a NumPy step takes milliseconds): signals such
# as Ctrl-C are handled between calls.
_CHUNK = {'compiled': 500, 'numpy': 1}


def points_of(P):
    """{point name: position} of the points array of :meth:`Simulator.geometry`."""
    return dict(zip(POINT_NAMES, P))


def body_poses_of(P, R):
    """{body: (mass centre, rotation)} of the arrays of :meth:`Simulator.geometry`."""
    return {b: (P[_BODY_POINT[b]], R[_BODY_FRAME[b]]) for b in BODY_NAMES}


class Simulator:
    """Fixed-step simulation of the Carvallo-Whipple bicycle with exact constraints.

    Parameters
    ----------
    parameters : None, str, path or mapping
        None for the Meijaard et al. (2007) benchmark bicycle; otherwise a parameter file or
        mapping accepted by :func:`bicycle_sim.dynamics.parameters.load_parameters`.
    dt : float
        Integration step [s], 0 < dt <= 0.1.
    backend : {'auto', 'compiled', 'numpy'}
        'auto' uses the compiled model, or the (slower) NumPy model if there is no C compiler.

    The state is Moore's q1..q8 and u1..u8 (:mod:`bicycle_sim.dynamics.names` documents every
    entry).
    Integration is classic fourth-order Runge-Kutta on the independent states
    x, y, yaw, roll, rear_wheel, steer, front_wheel, roll_rate, rear_wheel_rate, steer_rate;
    at every stage the pitch is solved from the holonomic constraint by Newton's method and
    the dependent speeds from the velocity constraints, so all constraints hold to rounding
    error at every step.
    """

    def __init__(self, parameters=None, dt=0.001, backend='auto'):
        dt = _finite('dt', dt)
        if not 0.0 < dt <= 0.1:
            raise ValueError(f'dt must be in (0, 0.1] s, got {dt!r}')
        self._dt = dt
        self._parameters = _parameters.load_parameters(parameters)
        self._p = np.array([self._parameters[k] for k in _parameters.MOORE_PARAMETERS])
        self._backend = _backend.load_backend(self._p, backend)
        # The state lives in these arrays, which are never reallocated: the backend is bound
        # to them and steps them in place.
        self._y = np.zeros(_NY)
        self._q5 = np.zeros(1)
        self._T = np.zeros(len(INPUT_NAMES))
        self._q = np.zeros(_NQ)
        self._u = np.zeros(len(SPEED_NAMES))
        self._backend.bind(self._y, self._q5, self._T, self._q, self._u)
        self._time = 0.0
        self._steps = 0
        self._chunk = _CHUNK.get(self._backend.name, 1)
        # Pitch of the upright bicycle steered straight ahead, the Newton start for reset():
        # Newton from the closed form (from 0 it can converge on another branch, e.g. with the
        # front wheel behind the rear one for a steep steer axis), then the branch is checked.
        q = np.zeros(_NQ)
        q[PITCH] = tables.upright_pitch(self._parameters)
        problem = ('the pitch that puts the front wheel on the ground was not found'
                   if self._backend.solve_pitch(q) else self._configuration_problem(q))
        if problem:
            shown = ', '.join(f'{name} = {self._parameters[name]!r}'
                              for name in tables.UPRIGHT_GEOMETRY['moore'])
            raise ParameterError([f'{shown}: the bicycle has no valid upright configuration: '
                                  f'{problem}'])
        self._nominal_pitch = float(q[PITCH])
        self.reset()

    def _configuration_problem(self, q):
        """Return why coordinates q are not a bicycle standing on the ground, or None."""
        P = self._backend.geometry(q)[0].reshape(len(POINT_NAMES), 3)
        return tables.configuration_problem(dict(zip(POINT_NAMES, P.tolist())), q[PITCH],
                                            q[COORDINATE_NAMES.index('yaw')])

    # ----------------------------------------------------------------------------------
    # properties

    @property
    def dt(self):
        """Integration step [s]."""
        return self._dt

    @property
    def parameters(self):
        """Moore parameters of the bicycle (a copy), name -> value in SI units."""
        return dict(self._parameters)

    @property
    def backend(self):
        """Name of the numerical backend in use: 'compiled' or 'numpy'."""
        return self._backend.name

    @property
    def time(self):
        """Simulation time [s] since the last reset: the end of the last :meth:`integrate` or
        :meth:`trajectory` (0 if none) plus the steps since then times dt."""
        return self._time

    @property
    def steps(self):
        """Number of fixed steps of dt (:meth:`step`) since the last reset (the adaptive
        methods do not count here: their steps are in what they return)."""
        return self._steps

    @property
    def q(self):
        """Coordinates q1..q8 (a copy), consistent with the constraints."""
        return self._q.copy()

    @property
    def u(self):
        """Speeds u1..u8 (a copy), consistent with the constraints."""
        return self._u.copy()

    @property
    def state(self):
        """All coordinates and speeds by name (see :mod:`bicycle_sim.dynamics.names`)."""
        return dict(zip(COORDINATE_NAMES + SPEED_NAMES,
                        map(float, np.concatenate([self._q, self._u]))))

    @property
    def torques(self):
        """The torques applied during the last step, by name [N m]."""
        return dict(zip(INPUT_NAMES, map(float, self._T)))

    @property
    def speed(self):
        """Speed of the rear contact point over the ground [m/s]."""
        return math.hypot(self._u[X_RATE], self._u[Y_RATE])

    # ----------------------------------------------------------------------------------
    # state

    def reset(self, speed=None, rear_wheel_rate=None, roll=0.0, steer=0.0, roll_rate=0.0,
              steer_rate=0.0, yaw=0.0, x=0.0, y=0.0):
        """Set the state and time 0; pitch and the dependent speeds are solved.

        speed [m/s] is the forward speed of the rear contact point along the heading (may be
        negative), rear_wheel_rate [rad/s] is u6; give at most one (neither: the wheels do not
        turn).  Angles in rad, rates in rad/s, positions in m.  Raises ValueError for
        non-finite arguments, both speed and rear_wheel_rate, |speed| or |rear_wheel_rate| rr
        above :data:`MAX_SPEED`, |roll_rate| or |steer_rate| above :data:`MAX_RATE`, |x|, |y|
        or |yaw| above :data:`MAX_POSITION`, |roll| >= pi/2, or a configuration in which the
        front wheel cannot touch the ground or a wheel or mass centre would be below it; the
        previous state is then kept.
        """
        yv, q5, q, u = self._initial_state(speed, rear_wheel_rate, roll=roll, steer=steer,
                                           roll_rate=roll_rate, steer_rate=steer_rate, yaw=yaw,
                                           x=x, y=y)
        self._y[:] = yv
        self._q5[:] = q5
        self._q[:], self._u[:] = q, u
        self._T[:] = 0.0
        self._time = self._time_base = 0.0
        self._steps = self._steps_base = 0

    def _initial_state(self, speed=None, rear_wheel_rate=None, roll=0.0, steer=0.0,
                       roll_rate=0.0, steer_rate=0.0, yaw=0.0, x=0.0, y=0.0):
        """Return (y, q5, q, u) for :meth:`reset` (same arguments); the state is not changed."""
        if speed is not None and rear_wheel_rate is not None:
            raise ValueError('give speed or rear_wheel_rate, not both '
                             f'(got speed={speed!r}, rear_wheel_rate={rear_wheel_rate!r})')
        values = {name: _finite(name, value, bound, unit) for name, value, bound, unit in (
            ('roll', roll, None, ''), ('steer', steer, None, ''),
            ('roll_rate', roll_rate, MAX_RATE, ' rad/s'),
            ('steer_rate', steer_rate, MAX_RATE, ' rad/s'), ('yaw', yaw, MAX_POSITION, ' rad'),
            ('x', x, MAX_POSITION, ' m'), ('y', y, MAX_POSITION, ' m'))}
        if not abs(values['roll']) < math.pi / 2.0:
            raise ValueError(f'roll must be in (-pi/2, pi/2) rad, got {roll!r}')
        speed = None if speed is None else _finite('speed', speed, MAX_SPEED, ' m/s')
        wheel = 0.0 if rear_wheel_rate is None else _finite(
            'rear_wheel_rate', rear_wheel_rate, MAX_SPEED / self._parameters['rr'],
            f' rad/s ({MAX_SPEED:g} m/s at the rear wheel radius)')
        yv = np.zeros(_NY)   # the wheel angles are 0
        for name, value in values.items():
            yv[INTEGRATED_INDEX[name]] = value
        wheel_rate = INTEGRATED_INDEX['rear_wheel_rate']
        yv[wheel_rate] = wheel
        q5 = np.array([self._nominal_pitch])
        err, q, u = self._consistent(yv, q5)
        if err:
            raise ValueError(f'no consistent configuration for roll={roll!r}, '
                             f'steer={steer!r}: {_backend.error_message(err)}')
        problem = self._configuration_problem(q)
        if problem:
            raise ValueError(f'roll={roll!r}, steer={steer!r}: {problem}; roll must be in '
                             '(-pi/2, pi/2) rad with every wheel and mass centre above the '
                             'ground')
        if speed is not None:
            # The contact speed -rr (u5 + u6) is linear in u6 (u5 depends linearly on u4, u6,
            # u7): evaluate it at u6 = 0 and u6 = 1 and solve.
            rr = self._parameters['rr']
            yv[wheel_rate] = 0.0
            _, _, u0 = self._consistent(yv, q5)
            yv[wheel_rate] = 1.0
            _, _, u1 = self._consistent(yv, q5)
            s0 = -rr * (u0[PITCH_RATE] + u0[REAR_WHEEL_RATE])
            s1 = -rr * (u1[PITCH_RATE] + u1[REAR_WHEEL_RATE])
            if s1 == s0:
                raise ValueError('speed cannot be set in this configuration')
            yv[wheel_rate] = (speed - s0) / (s1 - s0)
            err, q, u = self._consistent(yv, q5)
        return yv, q5, q, u

    def _consistent(self, yv, q5):
        """Return (error, q, u) for the integrated state yv; q5 in/out (warm start)."""
        q = np.zeros(_NQ)
        q[PITCH] = q5[0]
        err, q, u, _ = self._backend.evaluate(yv, q, self._T, accelerations=False)
        if not err:
            q5[0] = q[PITCH]
        return err, q, u

    def set_state(self, q, u):
        """Set the state from full q1..q8 and the independent speeds of u1..u8.

        The dependent entries (q5 and u1, u2, u3, u5, u8) are recomputed from the constraints,
        q5 starting from the given value.  Time is not changed.
        """
        q, u = state_pair(q, u, _NQ)
        if not (np.all(np.isfinite(q)) and np.all(np.isfinite(u))):
            raise ValueError('q and u must be finite')
        yv = np.concatenate([q[_YQ], u[_IND]])
        q5 = np.array([q[PITCH]])
        err, qc, uc = self._consistent(yv, q5)
        if err:
            raise ValueError(f'inconsistent state: {_backend.error_message(err)}')
        self._y[:] = yv
        self._q5[:] = q5
        self._q[:], self._u[:] = qc, uc

    # ----------------------------------------------------------------------------------
    # stepping

    _torques = staticmethod(_torque_values)

    def step(self, n=1, roll_torque=0.0, rear_wheel_torque=0.0, steer_torque=0.0):
        """Advance n steps of dt with constant torques [N m].

        Signs as in :mod:`bicycle_sim.dynamics.names`.  Raises ValueError for n outside
        [1, :data:`MAX_STEPS`] or non-finite torques (nothing is changed) and
        :class:`bicycle_sim.errors.IntegrationError` if the model cannot be evaluated (the
        bicycle has fallen flat or the state diverged); the state is then the last good one.
        Long calls run in chunks of a few milliseconds, between which signals are handled: a
        KeyboardInterrupt (Ctrl-C) leaves the consistent state of the last whole step, with
        steps and time counting the steps done.
        """
        n = step_count(n, MAX_STEPS)
        self._T[:] = self._torques(roll_torque, rear_wheel_torque, steer_torque)
        err = self._advance(n)
        if err:
            # q and u were not updated: make them those of the last good state.
            _, q, u = self._consistent(self._y, self._q5)
            self._q[:], self._u[:] = q, u
            raise IntegrationError(err, _backend.error_message(err), self._time)

    def _advance(self, n):
        """Take n steps in backend calls of at most ``self._chunk`` steps; return the error.

        An exception raised between or inside the calls (a signal handler's, e.g.
        KeyboardInterrupt) is re-raised with steps, time, q and u those of the last whole step:
        the compiled backend's count of its last call (``_done``) is -1 until the call ran and
        is reset to -1 in the statement that counts it; a NumPy call is one step.
        """
        last = getattr(self._backend, '_done', None)
        last = np.zeros(1, dtype=np.int64) if last is None else last
        last[0], before = -1, None
        try:
            while n > 0:
                last[0], before = -1, (None if self._chunk > 1 else self._y.copy())
                err, done = self._backend.step(self._dt, min(n, self._chunk))
                self._steps, n, before, last[0] = self._steps + done, n - done, None, -1
                self._time = self._time_base + (self._steps - self._steps_base) * self._dt
                if err:
                    return err
            return 0
        except BaseException:
            self._steps += int(max(last[0], 0)) + (
                before is not None and not np.array_equal(before, self._y))
            self._time = self._time_base + (self._steps - self._steps_base) * self._dt
            err, q, u = self._consistent(self._y, self._q5.copy())
            if not err:
                self._q[:], self._u[:] = q, u
            raise

    def integrate(self, duration, rtol=1e-10, atol=1e-12, roll_torque=0.0,
                  rear_wheel_torque=0.0, steer_torque=0.0):
        """Advance by ``duration`` [s] with constant torques [N m], adaptively: Dormand-Prince
        8(5,3) on the independent states, the constraints solved at every stage as in
        :meth:`step`, each step's local error estimate within ``atol + rtol |y|``.  Returns an
        :class:`~bicycle_sim.dynamics.adaptive.Result` (steps, rejections, evaluations).
        ValueError for bad arguments (nothing changed); IntegrationError with the state and
        time of the last accepted step.  See :mod:`bicycle_sim.dynamics.adaptive`."""
        torques = self._torques(roll_torque, rear_wheel_torque, steer_torque)
        return _adaptive.advance(self, span=duration, rtol=rtol, atol=atol, torques=torques)

    def trajectory(self, times, rtol=1e-10, atol=1e-12, roll_torque=0.0,
                   rear_wheel_torque=0.0, steer_torque=0.0):
        """Return (q, u), arrays (len(times), 8), at the given absolute simulation times [s]
        (non-decreasing, from :attr:`time`), from :meth:`integrate`'s dense output made
        consistent with the constraints; the simulator ends at ``times[-1]``.  Errors as
        integrate."""
        torques = self._torques(roll_torque, rear_wheel_torque, steer_torque)
        result = _adaptive.advance(self, times=times, rtol=rtol, atol=atol, torques=torques)
        return result.q, result.u

    def _moved(self, time):
        """After an adaptive run: the time [s]; q, u from y; fixed steps counted from here."""
        self._time, self._time_base, self._steps_base = time, time, self._steps
        err, q, u = self._consistent(self._y, self._q5.copy())
        if not err:
            self._q[:], self._u[:] = q, u

    # ----------------------------------------------------------------------------------
    # evaluation

    def accelerations(self, roll_torque=0.0, rear_wheel_torque=0.0, steer_torque=0.0):
        """Return u1'..u8' at the current state with these torques [N m]."""
        T = np.array(self._torques(roll_torque, rear_wheel_torque, steer_torque))
        return self._accelerations_at(self._y, self._q, T)

    def _accelerations_at(self, y, q, T):
        """Return u1'..u8' at the integrated state y (q: coordinates, q5 the warm start)."""
        err, _, _, ud = self._backend.evaluate(y, q.copy(), T)
        if err:
            raise IntegrationError(err, _backend.error_message(err), self._time)
        return ud

    def _given_state(self, q, u):
        if q is None and u is None:
            return self._q, self._u
        return state_pair(q, u, _NQ)

    def energy(self, q=None, u=None):
        """Total mechanical energy [J]: kinetic energy plus gravitational potential energy.

        The potential is zero with all mass centres at ground level.  Evaluated at the
        current state, or at the given q1..q8, u1..u8 (taken as they are, not made
        consistent).
        """
        q, u = self._given_state(q, u)
        return float(self._backend.energy(q, u))

    def constraint_residuals(self, q=None, u=None):
        """Return (|holonomic| [m], max |nonholonomic| [m/s]) at the current or given state.

        The holonomic residual is the height of the front contact point above the ground; the
        nonholonomic ones are the velocities of the wheels' material contact points (n1, n2
        components for both wheels, and the vertical velocity of the front one).  Given q, u
        are taken as they are (e.g. to check a recorded state).
        """
        q, u = self._given_state(q, u)
        res = self._backend.residuals(q, u)
        return abs(float(res[0])), float(np.max(np.abs(res[1:])))

    def points(self):
        """Positions [m] in N (z down) of the named points (:data:`POINT_NAMES`)."""
        return points_of(self.geometry()[0])

    def body_poses(self):
        """Return {body: (mass centre [m] in N, rotation matrix N <- body frame)}.

        The rotation matrix's columns are the body frame's unit vectors in N components
        (C for the rear frame, D rear wheel, E front frame, F front wheel).
        """
        return body_poses_of(*self.geometry())

    def geometry(self):
        """(points (7, 3), rotations (4, 3, 3)): :meth:`points` and :meth:`body_poses` as
        arrays (rows in :data:`POINT_NAMES`, :data:`BODY_NAMES` order) from one evaluation."""
        P, R = self._backend.geometry(self._q)
        return P.reshape(len(POINT_NAMES), 3), R.reshape(len(BODY_NAMES), 3, 3)

    def eigenvalues(self, speed):
        """Eigenvalues of the upright roll-steer dynamics at the given speed [m/s].

        The eigenvalues of the state matrix A of :meth:`linear_model` (not computing B), at any
        |speed| <= :data:`MAX_SPEED` (negative: ridden backwards), sorted by real, imaginary part.
        """
        speed = _finite('speed', speed, MAX_SPEED, ' m/s')
        return linearisation.sorted_eigenvalues(self._state_matrix(speed))

    def linear_model(self, speed):
        """Return (A 4x4, B 4x2) of the upright roll-steer dynamics at forward ``speed`` [m/s].

        State (roll, steer, roll_rate, steer_rate), inputs (roll_torque T4, steer_torque T7), in
        Moore signs (the order and signs of Meijaard et al. 2007).  A is the Jacobian of (roll',
        steer', roll_rate', steer_rate') at the upright, straight-ahead state, computed by
        complex-step differentiation of the nonlinear model; B the response of the
        accelerations to unit torques (they are affine in the torques).  Both are exact to
        rounding error (:mod:`bicycle_sim.dynamics.linearisation`).  The simulator's state is
        not changed.  |speed| <= :data:`MAX_SPEED` (ValueError otherwise).
        """
        speed = _finite('speed', speed, MAX_SPEED, ' m/s')
        A = self._state_matrix(speed)
        y, _, q, _ = self._initial_state(speed)   # upright, straight ahead
        B = linearisation.input_matrix(lambda T: self._accelerations_at(y, q, T))
        return A, B

    def _state_matrix(self, speed):
        """The state matrix A of :meth:`linear_model` at ``speed`` (a float)."""
        return linearisation.jacobian(self._complex_backend(), self._parameters['rr'], speed,
                                      self._nominal_pitch)

    def _complex_backend(self):
        """The NumPy backend with complex arithmetic (for complex-step derivatives), cached."""
        if getattr(self, '_cbackend', None) is None:
            from bicycle_sim.dynamics import codegen
            self._cbackend = _backend.NumpyBackend(codegen.ensure_expressions(), self._p,
                                                   complex_step=True)
        return self._cbackend
