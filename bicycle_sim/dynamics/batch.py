"""The batch engine: many bicycles of one parameter set stepped together in C.

:class:`BatchSimulator` holds ``n`` members, each the state of one :class:`Simulator`, in
(n, ...) arrays. One C call (``bs_batch_step`` in ``batch.c``) advances every active member, eight
at a time on a CPU with AVX-512 (x86-64-v4), else four: each lane of a vector is one member,
stepped by ``bs_step``'s algorithm with the same operations, so a member equals a
:class:`Simulator` with the same initial conditions and torques to rounding (bit for bit but
for a rare last-bit difference where the compiler fused a product and a sum differently in the
vector code; tested to 1e-12), whichever members share its vector, and the fall rule of
:class:`bicycle_sim.loop.simulation.SimulationLoop` (``|roll| > fall_angle``, else ``|steer| >
steer_limit``) is checked after every step. ctypes releases the GIL during the call, so
``threads`` > 1 splits the members into contiguous slices stepped by that many Python threads
at once.

Without a C compiler (the NumPy backend) the members are stepped one step at a time in Python
by the NumPy backend: the same results as a NumPy :class:`Simulator`, about 200 times slower.
"""

from concurrent.futures import ThreadPoolExecutor, wait
import ctypes
import math

import numpy as np

from bicycle_sim.dynamics import backend as _backend
from bicycle_sim.dynamics.arguments import integer
from bicycle_sim.dynamics.names import (
    COORDINATE_NAMES, INPUT_NAMES, INTEGRATED_INDEX, INTEGRATED_STATE, PITCH, SPEED_NAMES)
from bicycle_sim.dynamics.simulator import MAX_STEPS, Simulator

_NY, _NQ, _NT = len(INTEGRATED_STATE), len(COORDINATE_NAMES), len(INPUT_NAMES)
_ROLL, _STEER = INTEGRATED_INDEX['roll'], INTEGRATED_INDEX['steer']
#: Largest number of members.
MAX_MEMBERS = 10**6
#: Largest number of threads.
MAX_THREADS = 64
#: Ranges of fall_angle and steer_limit [rad] (those of the node's settings).
FALL_ANGLE_RANGE, STEER_LIMIT_RANGE = (0.01, 1.55), (0.01, math.pi)
#: Steps per C call: at least _CHUNK_STEPS, or about _CHUNK member-steps (under 0.1 s at a few
#: microseconds a step; a call with many members takes longer); signals such as Ctrl-C are
#: handled between calls.  Each call evaluates one derivative more than a Simulator's
#: continuous steps would (k1, from the previous step otherwise: the same numbers).
_CHUNK, _CHUNK_STEPS = 20000, 100
_SCALARS = frozenset((float, int))
_RESET_ARGUMENTS = ('speed', 'rear_wheel_rate', 'roll', 'steer', 'roll_rate', 'steer_rate',
                    'yaw', 'x', 'y')


def _limit(name, value, bounds):
    try:
        value = float(value)
    except (TypeError, ValueError):
        raise ValueError(f'{name} must be a real number, got {value!r}') from None
    if not bounds[0] <= value <= bounds[1]:
        raise ValueError(f'{name} must be in [{bounds[0]:g}, {bounds[1]:.6g}] rad, '
                         f'got {value!r}')
    return value


class BatchSimulator:
    """``n`` Carvallo-Whipple bicycles with one parameter set, stepped together.

    Parameters
    ----------
    n : int
        Number of members, 1 <= n <= :data:`MAX_MEMBERS`.
    parameters, dt, backend
        As :class:`Simulator` (one parameter set and step for all members).
    fall_angle, steer_limit : float
        A member falls after the first step with ``|roll| > fall_angle`` or, else,
        ``|steer| > steer_limit`` [rad] (the rule of the node's settings of these names, in
        their ranges :data:`FALL_ANGLE_RANGE`, :data:`STEER_LIMIT_RANGE`); it is then frozen.
    threads : int
        The C loop runs on this many Python threads (1..:data:`MAX_THREADS`), each stepping a
        contiguous slice of the members without the GIL.

    A member whose integration fails (any backend error code, see
    :func:`bicycle_sim.dynamics.backend.error_message`) is marked :attr:`diverged` and frozen
    at its last good state; the other members go on.  Every member starts at rest, upright
    (``reset()``).
    """

    def __init__(self, n, parameters=None, dt=0.001, fall_angle=math.pi / 4,
                 steer_limit=1.4, threads=1, backend='auto'):
        self._n = integer('n', n, 1, MAX_MEMBERS)
        self._threads = integer('threads', threads, 1, MAX_THREADS)
        self._fall_angle = _limit('fall_angle', fall_angle, FALL_ANGLE_RANGE)
        self._steer_limit = _limit('steer_limit', steer_limit, STEER_LIMIT_RANGE)
        # Validation, the initial-state solution and the backend are the Simulator's.
        self._sim = Simulator(parameters, dt, backend)
        n = self._n
        self._y = np.zeros((n, _NY))
        self._q5 = np.zeros(n)
        self._T = np.zeros((n, _NT))
        self._q = np.zeros((n, _NQ))
        self._u = np.zeros((n, len(SPEED_NAMES)))
        self._steps = np.zeros(n, dtype=np.int64)
        self._error = np.zeros(n, dtype=np.intc)
        self._fallen = np.zeros(n, dtype=np.uint8)
        self._pool = None
        self._c_step = self._bind() if self._sim.backend == 'compiled' else None
        self.reset()

    def _bind(self):
        """The C function with its constant arguments: (function, args before and after)."""
        lib = ctypes.CDLL(str(self._sim._backend.library_path))   # our own function object
        func = lib.bs_batch_step
        vp, d, lg = ctypes.c_void_p, ctypes.c_double, ctypes.c_long
        func.argtypes = [vp, lg, lg, vp, vp, vp, d, lg, d, d, vp, vp, vp, vp, vp]
        func.restype = lg
        self._p = np.ascontiguousarray(self._sim._p, dtype=float)
        head = (self._p.ctypes.data,)
        state = tuple(a.ctypes.data for a in (self._y, self._q5, self._T))
        out = tuple(a.ctypes.data for a in (self._steps, self._error, self._fallen, self._q,
                                            self._u))
        return func, head, state, out

    # ----------------------------------------------------------------------------------
    # properties

    @property
    def n(self):
        """Number of members."""
        return self._n

    @property
    def dt(self):
        """Integration step [s]."""
        return self._sim.dt

    @property
    def parameters(self):
        """Moore parameters of the bicycles (a copy), name -> value in SI units."""
        return self._sim.parameters

    @property
    def backend(self):
        """Name of the numerical backend: 'compiled' or 'numpy'."""
        return self._sim.backend

    @property
    def threads(self):
        """Number of threads stepping the members."""
        return self._threads

    @property
    def fall_angle(self):
        """|roll| beyond this [rad] is a fall."""
        return self._fall_angle

    @property
    def steer_limit(self):
        """|steer| beyond this [rad] is a fall."""
        return self._steer_limit

    @property
    def time(self):
        """Simulation time of each member [s] since its last reset (steps times dt), (n,)."""
        return self._steps * self._sim.dt

    @property
    def steps(self):
        """Steps taken by each member since its last reset, (n,) int64 (a copy)."""
        return self._steps.copy()

    @property
    def q(self):
        """Coordinates q1..q8 of each member (n, 8) (a copy), consistent with the constraints."""
        return self._q.copy()

    @property
    def u(self):
        """Speeds u1..u8 of each member (n, 8) (a copy), consistent with the constraints."""
        return self._u.copy()

    @property
    def fallen(self):
        """Which members have fallen (n,) bool."""
        return self._fallen.astype(bool)

    @property
    def diverged(self):
        """Which members' integration failed (n,) bool."""
        return self._error != 0

    @property
    def error(self):
        """The backend error code of each member (n,) int: 0 ok, else why it diverged."""
        return self._error.astype(int)

    @property
    def active(self):
        """Which members are stepped (n,) bool: neither fallen nor diverged."""
        return (self._fallen == 0) & (self._error == 0)

    # ----------------------------------------------------------------------------------
    # state

    def reset(self, speed=None, rear_wheel_rate=None, roll=0.0, steer=0.0, roll_rate=0.0,
              steer_rate=0.0, yaw=0.0, x=0.0, y=0.0, where=None):
        """Set the state of the members (all, or those where ``where`` is True) and their time 0.

        Every argument is a scalar (all members) or an array of length n (one entry a member;
        the entries of unselected members are ignored), with the meaning and validation of
        :meth:`Simulator.reset`; besides, ``|roll|`` must be below :attr:`fall_angle` and
        ``|steer|`` below :attr:`steer_limit` (the bicycle would fall at once).  ``where``: None
        or a bool array of length n.  A bad entry raises ValueError naming the member, and no
        member is changed.  The reset members are no longer fallen or diverged.
        """
        n = self._n
        if where is None:
            members = np.arange(n)
        else:
            mask = np.asarray(where)
            if mask.dtype != bool or mask.shape != (n,):
                raise ValueError(f'where must be None or a bool array of length n = {n}, got '
                                 f'{mask.dtype} of shape {mask.shape}')
            members = np.flatnonzero(mask)
        if speed is not None and rear_wheel_rate is not None:
            raise ValueError('give speed or rear_wheel_rate, not both')
        given = dict(zip(_RESET_ARGUMENTS, (speed, rear_wheel_rate, roll, steer, roll_rate,
                                            steer_rate, yaw, x, y)))
        columns = {name: self._column(name, value) for name, value in given.items()
                   if value is not None}
        solved, rows = {}, []
        for i in members:
            kwargs = {name: column(i) for name, column in columns.items()}
            key = tuple(kwargs.items())   # members alike are solved once
            try:
                row = solved.get(key)
            except TypeError:   # an unhashable entry: _initial_state names it
                key = row = None
            if row is None:
                row = self._member_state(i, kwargs)
                if key is not None:
                    solved[key] = row
            rows.append(row)
        if not rows:
            return
        for target, k in ((self._y, 0), (self._q5, 1), (self._q, 2), (self._u, 3)):
            target[members] = [row[k] for row in rows]
        self._T[members] = 0.0
        self._steps[members] = 0
        self._error[members] = 0
        self._fallen[members] = 0

    def _shaped(self, name, value, dtype=None):
        """value as an array of length n (None for a scalar); ValueError for another shape."""
        try:
            array = np.asarray(value, dtype=dtype)
        except (TypeError, ValueError):
            raise ValueError(f'{name} must be a scalar or an array of length n = {self._n} '
                             f'of real numbers, got {value!r}') from None
        if array.ndim == 0:
            return None
        if array.shape != (self._n,):
            raise ValueError(f'{name} must be a scalar or an array of length n = {self._n}, '
                             f'got shape {array.shape}')
        return array

    def _column(self, name, value):
        """A function member index -> the argument's value for it; ValueError on bad shapes."""
        array = self._shaped(name, value)
        if array is None:
            return lambda i: value
        return lambda i: array[i].item() if isinstance(array[i], np.generic) else array[i]

    def _member_state(self, i, kwargs):
        """(y, q5, q, u) of member i (Simulator._initial_state); ValueError naming it."""
        try:
            y, q5, q, u = self._sim._initial_state(**kwargs)
        except ValueError as exc:
            raise ValueError(f'member {i}: {exc}') from None
        for name, index, limit in (('roll', _ROLL, 'fall_angle'),
                                   ('steer', _STEER, 'steer_limit')):
            bound = getattr(self, '_' + limit)
            if not abs(y[index]) < bound:
                raise ValueError(f'member {i}: |{name}| = {abs(y[index]):g} rad must be below '
                                 f'{limit} = {bound:g} rad (the bicycle would fall at once)')
        return y, q5[0], q, u

    # ----------------------------------------------------------------------------------
    # stepping

    def _torque(self, name, value):
        """The torque for every member, (n,) float; ValueError naming a bad entry."""
        array = self._shaped(name, value, float)
        if array is None:
            value = float(value)
            if not math.isfinite(value):
                raise ValueError(f'{name} must be finite, got {value!r}')
            return value
        bad = np.flatnonzero(~np.isfinite(array))
        if bad.size:
            first = int(bad[0])
            raise ValueError(f'{name} must be finite: member {first} has {float(array[first])!r}')
        return array

    def step(self, steps=1, roll_torque=0.0, rear_wheel_torque=0.0, steer_torque=0.0):
        """Advance every active member ``steps`` RK4 steps of dt with constant torques [N m].

        Torques are scalars (all members) or arrays of length n, signs as
        :meth:`Simulator.step`.  ValueError (nothing changed) for steps outside
        [1, :data:`MAX_STEPS`] or non-finite torques.  A member falls or diverges (see the
        class) at a step and is frozen there; the batch goes on.  Long calls run in C calls of
        at least 100 steps or about 20000 member-steps, between which signals are handled:
        after a KeyboardInterrupt every member is at a whole step, with :attr:`steps` counting
        its steps (members may then differ in steps).
        """
        steps = integer('steps', steps, 1, MAX_STEPS)
        torques = (roll_torque, rear_wheel_torque, steer_torque)
        if _SCALARS.issuperset(map(type, torques)) and math.isfinite(sum(torques)):
            self._T[:] = torques   # the usual case of constant torques, fast
        else:
            torques = [self._torque(name, value) for name, value in zip(INPUT_NAMES, torques)]
            for k, value in enumerate(torques):
                self._T[:, k] = value
        if self._c_step is None:
            self._step_python(steps)
            return
        chunk = max(_CHUNK_STEPS, _CHUNK // self._n)
        while steps > 0:
            m = min(steps, chunk)
            self._step_c(m)
            steps -= m

    def _step_c(self, m):
        """m steps of every active member, on the threads."""
        func, head, state, out = self._c_step
        dt, fall, steer = self._sim.dt, self._fall_angle, self._steer_limit

        def run(first, last):
            return func(*head, first, last, *state, dt, m, fall, steer, *out)

        if self._threads == 1 or self._n == 1:
            run(0, self._n)
            return
        # Slices with equal numbers of active members (fallen ones cost nothing).
        active = np.flatnonzero((self._fallen == 0) & (self._error == 0))
        if active.size == 0:
            return
        cuts = active[np.arange(1, self._threads) * active.size // self._threads]
        bounds = [0, *cuts.tolist(), self._n]
        if self._pool is None:
            self._pool = ThreadPoolExecutor(self._threads - 1,
                                            thread_name_prefix='bicycle_sim-batch')
        futures = [self._pool.submit(run, a, b)
                   for a, b in zip(bounds[1:-1], bounds[2:]) if b > a]
        try:
            run(0, bounds[1])
        finally:
            wait(futures)   # every member at a whole step, even after an exception here
        for future in futures:
            future.result()

    def _step_python(self, steps):
        """The NumPy backend: each member one step at a time, as a NumPy Simulator steps."""
        be, dt = self._sim._backend, self._sim.dt
        for i in np.flatnonzero(self.active):
            q5 = self._q5[i:i + 1]
            be.bind(self._y[i], q5, self._T[i], self._q[i], self._u[i])
            for _ in range(steps):
                err, done = be.step(dt, 1)
                self._steps[i] += done
                if err:
                    self._error[i] = err
                    q = np.zeros(_NQ)
                    q[PITCH] = q5[0]
                    err, q, u, _ = be.evaluate(self._y[i], q, self._T[i], accelerations=False)
                    if not err:
                        self._q[i], self._u[i] = q, u
                    break
                y = self._y[i]
                if abs(y[_ROLL]) > self._fall_angle or abs(y[_STEER]) > self._steer_limit:
                    self._fallen[i] = 1
                    break

    def __repr__(self):
        return (f'BatchSimulator(n={self._n}, dt={self.dt!r}, threads={self._threads}, '
                f'active={int(np.count_nonzero(self.active))})')


def error_message(code):
    """What a member's :attr:`BatchSimulator.error` code means, in words."""
    return _backend.error_message(code)
