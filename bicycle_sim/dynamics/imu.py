"""The exact values of an IMU fixed to the rear frame (ROS-free): angular velocity and
specific force at the sensor's point, from the model's generated expressions.

The sensor frame has ``base_link``'s axes (:mod:`bicycle_sim.interface.robot`): the rear frame
C turned back about c2 by the nominal pitch p0 and converted to REP-103 (x forward, y left,
z up when the bicycle is upright and steered straight), so a vector with rear frame (C)
components v has sensor components ``S Ry(p0) v`` (``S = diag(1, -1, -1)``).  The sensor's
position is given in those axes from the rear wheel centre (base_link's origin), as the
``imu_link`` joint of the URDF.

The values (REP-145): the rear frame's angular velocity in N and the specific force
``a_P - g`` of the sensor point P (its acceleration in N minus gravity, so a bicycle at rest
reads +g up), both in sensor components.  The acceleration is the symbolic time derivative of
P's velocity (``bicycle_sim.dynamics.codegen``, expression set ``imu``) evaluated with the
accelerations u' the integrator computes (the constrained ones, at the current state and the
torques of the last step); nothing is differenced numerically.
"""

import ctypes

import numpy as np

from bicycle_sim.dynamics import backend as _backend
from bicycle_sim.dynamics.names import INDEPENDENT_SPEEDS, Y_COORDINATES
from bicycle_sim.errors import IntegrationError

__all__ = ['ImuModel', 'DEFAULT_POSITION', 'sensor_rotation']

#: Default sensor position [m] from the rear wheel centre in base_link axes (x forward, z up):
#: for the benchmark bicycle on the top tube straight below the rear frame's mass centre
#: (which, with the rider, is 0.9 m up at x_B = 0.3 m): 0.8 m above the ground.
DEFAULT_POSITION = (0.3, 0.0, 0.5)
_S = np.diag([1.0, -1.0, -1.0])


def sensor_rotation(nominal_pitch):
    """Sensor components of a vector with rear frame (C) components: ``S Ry(p0)``."""
    c, s = np.cos(nominal_pitch), np.sin(nominal_pitch)
    return _S @ np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def _finite_vector(name, value):
    try:
        v = np.array(value, dtype=float).reshape(3)
    except (TypeError, ValueError):
        raise ValueError(f'{name} must be 3 numbers [m], got {value!r}') from None
    if not np.all(np.isfinite(v)) or np.max(np.abs(v)) > 10.0:
        raise ValueError(f'{name} must be 3 finite numbers within +/- 10 m, got {value!r}')
    return v


class ImuModel:
    """The exact IMU values of a :class:`~bicycle_sim.Simulator` (either backend).

    ``position`` [m]: the sensor point from the rear wheel centre in base_link axes (x
    forward, y left, z up at the nominal pitch); default :data:`DEFAULT_POSITION`.
    """

    def __init__(self, sim, position=DEFAULT_POSITION):
        self.sim = sim
        self.position = _finite_vector('position', position)
        self.nominal_pitch = float(sim._nominal_pitch)
        #: Sensor components of a rear frame (C) vector.
        self.rotation = sensor_rotation(self.nominal_pitch)
        #: The point's offset from the rear wheel centre in rear frame (C) components.
        self.offset = np.ascontiguousarray(self.rotation.T @ self.position)
        backend = sim._backend
        self._p = np.ascontiguousarray(sim._p, dtype=float)
        self._lib = getattr(backend, '_lib', None)
        if self._lib is not None:
            vp = ctypes.c_void_p
            self._lib.bs_imu.argtypes = [vp] * 7
            self._lib.bs_imu.restype = ctypes.c_int
            self._out = np.empty(6)
            self._ud = np.empty(8)
            # The simulator's state arrays are never reallocated: their addresses are fixed.
            self._state_args = (self._p.ctypes.data, sim._q.ctypes.data, sim._u.ctypes.data,
                                sim._T.ctypes.data, self.offset.ctypes.data,
                                self._ud.ctypes.data, self._out.ctypes.data)
        else:
            self._numpy = backend
            self._plist = [float(v) for v in self._p]
        self._T = np.zeros(3)

    def rear_frame_values(self, q, u, torques):
        """(angular velocity [rad/s], specific force [m/s^2], u' (8)) in rear frame (C)
        components at the consistent state q, u (Moore) with Moore torques (T4, T6, T7)."""
        q = np.ascontiguousarray(q, dtype=float)
        u = np.ascontiguousarray(u, dtype=float)
        T = self._T
        T[:] = torques
        if self._lib is not None:
            err = self._lib.bs_imu(self._p.ctypes.data, q.ctypes.data, u.ctypes.data,
                                   T.ctypes.data, self.offset.ctypes.data,
                                   self._ud.ctypes.data, self._out.ctypes.data)
            if err:
                raise IntegrationError(err, _backend.error_message(err), self.sim.time)
            return self._out[:3].copy(), self._out[3:].copy(), self._ud.copy()
        backend = self._numpy
        y = np.concatenate([q[list(Y_COORDINATES)], u[list(INDEPENDENT_SPEEDS)]])
        err, qc, uc, ud = backend.evaluate(y, q.copy(), T)
        if err:
            raise IntegrationError(err, _backend.error_message(err), self.sim.time)
        omega, force = backend._ex.imu(self._plist, qc, uc, ud, self.offset)
        return np.array(omega, dtype=float), np.array(force, dtype=float), ud

    def measure(self, q=None, u=None, torques=None):
        """(angular velocity [rad/s], specific force [m/s^2]) in sensor components, exact.

        At the simulator's current state and the torques of its last step unless given (q, u
        Moore and consistent; torques Moore (T4, T6, T7) [N m]).
        """
        sim = self.sim
        if q is None and torques is None and self._lib is not None:   # the fast path
            err = self._lib.bs_imu(*self._state_args)
            if err:
                raise IntegrationError(err, _backend.error_message(err), sim.time)
            omega, force = self._out[:3], self._out[3:]
        else:
            if q is None:
                q, u = sim._q, sim._u
            omega, force, _ = self.rear_frame_values(q, u, sim._T if torques is None
                                                     else torques)
        return self.rotation @ omega, self.rotation @ force
