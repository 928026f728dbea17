"""Numerical backends that evaluate and integrate the generated bicycle model.

Two backends implement one algorithm (documented in ``runtime.c``):

* :class:`CompiledBackend` calls the generated C library (fast; the default).
* :class:`NumpyBackend` runs the generated Python expressions; it is the fallback when no C
  compiler is available, and, with complex numbers, the complex-step linearisation.

Both work on the integrated state ``y`` = q1, q2, q3, q4, q6, q7, q8, u4, u6, u7 (see
:mod:`bicycle_sim.dynamics.names`) and a pitch ``q5`` kept as the Newton warm start.
"""

import cmath
import ctypes
import math
import types
import warnings

import numpy as np

from bicycle_sim.dynamics import codegen
# Index in q/u (0-based) of each entry of the integrated state y, and of the pitch.
from bicycle_sim.dynamics.names import DEPENDENT_SPEEDS, INDEPENDENT_SPEEDS, PITCH, Y_COORDINATES

#: y[:_NYQ] are the coordinates Y_COORDINATES of q, y[_NYQ:] the speeds INDEPENDENT_SPEEDS of u.
_NYQ = len(Y_COORDINATES)
NEWTON_MAX_ITER = 50
NEWTON_STEP_TOL = 1e-10
#: The accuracy check near the steer singularity (runtime.c: SINGULAR_GATE, ACCURACY_TOL):
#: beyond max |ud / ui| > SINGULAR_GATE a step whose embedded third-order error estimate of the
#: independent speeds exceeds ACCURACY_TOL * (1 + their magnitude) is refused with code 5.
SINGULAR_GATE = 3.0
ACCURACY_TOL = 5e-7
#: Backend error code of a step refused by the accuracy check.
ACCURACY_LOST = 5

_ERRORS = {
    1: 'the pitch angle that keeps the front wheel on the ground could not be found '
       '(Newton iteration did not converge; the bicycle may have fallen over)',
    2: 'the velocity constraints are singular in this configuration',
    3: 'the reduced mass matrix is singular in this configuration',
    4: 'the state became non-finite',
    ACCURACY_LOST: 'the constraints are near-singular (steer near 90 degrees): accuracy lost',
}


def error_message(code):
    """What a backend error code means, in words."""
    return _ERRORS.get(code, f'error code {code}')


#: Error codes that mean the bicycle reached the steer singularity: a fall, not a failure.
SINGULARITY_CODES = (2, ACCURACY_LOST)
#: What each end of a run is called (``fall_reason``) and means, in words.
FALL_REASONS = {
    'roll': '|roll| beyond the fall angle (fall_angle)',
    'steer': '|steer| beyond the steer limit (steer_limit; the rolling constraints are '
             'singular at pi/2)',
    'singularity': 'the rolling constraints became near-singular (steer near 90 degrees, '
                   'lower when rolled) before |steer| reached the steer limit',
    'diverged': 'the integration failed (a numerical failure, not a fall)',
}


def stop_reason(error):
    """``fall_reason`` of a run stopped by ``error`` (an IntegrationError, or its code):
    ``'singularity'`` for :data:`SINGULARITY_CODES` (the bicycle fell at the steer
    singularity), else ``'diverged'``."""
    code = getattr(error, 'code', error)
    return 'singularity' if code in SINGULARITY_CODES else 'diverged'


class CompiledBackend:
    """The generated C library, loaded with ctypes."""

    name = 'compiled'

    def __init__(self, library_path, parameters):
        lib = ctypes.CDLL(str(library_path))
        vp, d, lg = ctypes.c_void_p, ctypes.c_double, ctypes.c_long
        for fname, args, res in (
                ('bs_solve_pitch', [vp, vp], ctypes.c_int),
                ('bs_evaluate', [vp, vp, vp, vp, vp, vp], ctypes.c_int),
                ('bs_step', [vp, vp, vp, vp, d, lg, vp, vp, vp], ctypes.c_int),
                ('bs_energy', [vp, vp, vp], d),
                ('bs_constraints', [vp, vp, vp, vp], None),
                ('bs_geometry', [vp, vp, vp, vp], None),
                ('bs_repeat', [ctypes.c_int, vp, vp, vp, lg], ctypes.c_int)):
            func = getattr(lib, fname)
            func.argtypes, func.restype = args, res
        self._lib = lib
        self._p = np.ascontiguousarray(parameters, dtype=float)
        self._done = np.zeros(1, dtype=np.int64)
        self._done_ptr = self._done.ctypes.data
        self._p_ptr = self._p.ctypes.data
        self.library_path = library_path

    def solve_pitch(self, q):
        """Solve q[4] in place (q[4] on entry is the initial guess); return an error code."""
        return self._lib.bs_solve_pitch(self._p.ctypes.data, q.ctypes.data)

    def evaluate(self, y, q, T, accelerations=True):
        """Return (error code, q, u, u') at y; q[4] on entry is the pitch warm start."""
        u = np.empty(8)
        ud = np.empty(8) if accelerations else None
        err = self._lib.bs_evaluate(self._p.ctypes.data, y.ctypes.data, T.ctypes.data,
                                    q.ctypes.data, u.ctypes.data,
                                    None if ud is None else ud.ctypes.data)
        return err, q, u, ud

    def bind(self, y, q5, T, q, u):
        """Bind the state arrays that :meth:`step` advances in place (see NumpyBackend)."""
        self._bound = (y, q5, T, q, u)   # keeps them alive while their addresses are used
        self._step_args = tuple(a.ctypes.data for a in (y, q5, T))
        self._step_out = (self._done_ptr, q.ctypes.data, u.ctypes.data)

    def step(self, dt, n):
        """Advance the bound y, q5 by n steps; return (error code, steps done).

        On success the bound q and u receive the consistent coordinates and speeds.
        """
        err = self._lib.bs_step(self._p_ptr, *self._step_args, dt, n, *self._step_out)
        return err, int(self._done[0])

    def energy(self, q, u):
        return self._lib.bs_energy(self._p.ctypes.data, q.ctypes.data, u.ctypes.data)

    def residuals(self, q, u):
        res = np.empty(6)
        self._lib.bs_constraints(self._p.ctypes.data, q.ctypes.data, u.ctypes.data,
                                 res.ctypes.data)
        return res

    def geometry(self, q):
        out = np.empty(57)   # the points (21) and the rotations (36), one buffer
        address = out.ctypes.data
        self._lib.bs_geometry(self._p_ptr, q.ctypes.data, address, address + 21 * 8)
        return out[:21], out[21:]

    def repeat(self, what, y, T, n):
        """Benchmark helper: evaluate n times the expressions (0) or the derivative (1)."""
        return self._lib.bs_repeat(what, self._p.ctypes.data, y.ctypes.data, T.ctypes.data, n)


def load_expressions(directory, complex_step=False):
    """Load the generated Python expressions with real (math) or complex (cmath) functions.

    The source is checked against the cache's manifest and the checked bytes are executed
    (never a ``__pycache__`` file).
    """
    path = directory / 'model_expr.py'
    source = codegen.read_verified(directory, 'model_expr.py')
    module = types.ModuleType(f'bicycle_sim_model_expr_{"complex" if complex_step else "real"}')
    module.__file__ = str(path)
    lib = cmath if complex_step else math
    module.sin, module.cos, module.sqrt = lib.sin, lib.cos, lib.sqrt
    exec(compile(source, str(path), 'exec'), module.__dict__)   # noqa: S102 (verified bytes)
    return module


class NumpyBackend:
    """The generated Python expressions; same algorithm and interface as the C runtime.

    With ``complex_step=True`` every function accepts complex states, which gives exact
    derivatives by complex-step differentiation.
    """

    name = 'numpy'

    def __init__(self, directory, parameters, complex_step=False):
        self._ex = load_expressions(directory, complex_step)
        self._p = [float(v) for v in parameters]
        self._dtype = complex if complex_step else float

    def solve_pitch(self, q):
        h = self._ex.holonomic
        for _ in range(NEWTON_MAX_ITER):
            f, df = h(self._p, q)[0]
            if not (np.isfinite(f) and np.isfinite(df)) or df == 0:
                return 1
            step = f / df
            q[PITCH] -= step
            if abs(step) < NEWTON_STEP_TOL:
                return 0 if np.isfinite(q[PITCH]) else 1
        return 1

    def _full_state(self, y, q):
        q[list(Y_COORDINATES)] = y[:_NYQ]
        err = self.solve_pitch(q)
        if err:
            return err, None, None, None
        A = np.array(self._ex.constraints(self._p, q)[0], dtype=self._dtype).reshape(5, 8)
        Ad = A[:, DEPENDENT_SPEEDS]
        try:
            Bm = -np.linalg.solve(Ad, A[:, INDEPENDENT_SPEEDS])
        except np.linalg.LinAlgError:
            return 2, None, None, None
        u = np.empty(8, dtype=self._dtype)
        u[list(INDEPENDENT_SPEEDS)] = y[_NYQ:]
        u[list(DEPENDENT_SPEEDS)] = Bm @ y[_NYQ:]
        return 0, u, Ad, Bm

    def _accelerations(self, q, u, T, Ad, Bm):
        M, F, b = self._ex.dynamics(self._p, q, u, T)
        M = np.array(M, dtype=self._dtype).reshape(8, 8)
        M = np.triu(M) + np.triu(M, 1).T
        F = np.array(F, dtype=self._dtype)
        b = np.array(b, dtype=self._dtype)
        c = np.zeros(8, dtype=self._dtype)
        c[list(DEPENDENT_SPEEDS)] = -np.linalg.solve(Ad, b)
        Cm = np.zeros((8, 3), dtype=self._dtype)
        Cm[list(INDEPENDENT_SPEEDS), :] = np.eye(3)
        Cm[list(DEPENDENT_SPEEDS), :] = Bm
        try:
            x = np.linalg.solve(Cm.T @ M @ Cm, Cm.T @ (F - M @ c))
        except np.linalg.LinAlgError:
            return 3, None
        return 0, Cm @ x + c

    def evaluate(self, y, q, T, accelerations=True):
        """Return (error code, q, u, u') at y; q[4] on entry is the pitch warm start."""
        err, u, Ad, Bm = self._full_state(y, q)
        if err or not accelerations:
            return err, q, u, None
        err, ud = self._accelerations(q, u, T, Ad, Bm)
        return err, q, u, ud

    def _derivative(self, y, q, T, amplification=False):
        """(error, dy) at y; with amplification, (error, dy, max |Bm|)."""
        err, u, Ad, Bm = self._full_state(y, q)
        if not err:
            err, ud = self._accelerations(q, u, T, Ad, Bm)
        dy = None if err else np.concatenate([u[list(Y_COORDINATES)],
                                              ud[list(INDEPENDENT_SPEEDS)]])
        if amplification:
            return err, dy, None if err else float(np.max(np.abs(Bm)))
        return err, dy

    @staticmethod
    def _accuracy_lost(k4, k5, yn, dt, amp):
        """runtime.c accuracy_lost: the embedded third-order estimate near the singularity."""
        if not amp > SINGULAR_GATE:
            return False
        e = dt / 6.0 * np.max(np.abs(k4[_NYQ:] - k5[_NYQ:]))
        return not e <= ACCURACY_TOL * (1.0 + np.max(np.abs(yn[_NYQ:])))

    def bind(self, y, q5, T, q, u):
        """Bind the state arrays that :meth:`step` advances in place.

        y: integrated state (10), q5: pitch (1), T: torques (3); q, u (8 each) receive the
        consistent coordinates and speeds after a successful step.
        """
        self._bound = (y, q5, T, q, u)

    def step(self, dt, n):
        """Advance the bound y, q5 by n RK4 steps; return (error code, steps done)."""
        y, q5, T, q_out, u_out = self._bound
        q = np.zeros(8, dtype=self._dtype)
        q[PITCH] = q5[0]
        err, k1 = self._derivative(y, q, T)
        if err:
            return err, 0
        for s in range(n):
            err, k2 = self._derivative(y + 0.5 * dt * k1, q, T)
            if not err:
                err, k3 = self._derivative(y + 0.5 * dt * k2, q, T)
            if not err:
                err, k4 = self._derivative(y + dt * k3, q, T)
            if err:
                return err, s
            yn = y + dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
            q[list(Y_COORDINATES)] = yn[:_NYQ]
            err = self.solve_pitch(q)
            if err:
                return err, s
            if not np.all(np.isfinite(yn)):
                return 4, s
            q5_new = q[PITCH]
            err, k5, amp = self._derivative(yn, q, T, amplification=True)
            if not err and self._accuracy_lost(k4, k5, yn, dt, amp):
                return ACCURACY_LOST, s
            y[:] = yn
            q5[0] = q5_new
            if err:   # as if it were the next step's k1
                return err, s + 1
            k1 = k5
        err, q, u, _ = self.evaluate(y, q, T, accelerations=False)
        if not err:
            q_out[:], u_out[:] = q, u
        return err, n

    def energy(self, q, u):
        return self._ex.energy(self._p, q, u)[0][0]

    def residuals(self, q, u):
        A = np.array(self._ex.constraints(self._p, q)[0]).reshape(5, 8)
        return np.concatenate([[self._ex.holonomic(self._p, q)[0][0]], A @ u])

    def geometry(self, q):
        P, R = self._ex.geometry(self._p, q)
        return np.array(P, dtype=float), np.array(R, dtype=float)


_warned_no_compiler = False


def load_backend(parameters, backend='auto', verbose=False):
    """Return a backend for the Moore parameter vector; build the code cache if needed.

    ``backend`` is 'auto' (compiled if a C compiler is available, else NumPy with one
    warning), 'compiled' or 'numpy'.
    """
    global _warned_no_compiler
    if backend not in ('auto', 'compiled', 'numpy'):
        raise ValueError(f"backend must be 'auto', 'compiled' or 'numpy', not {backend!r}")
    if backend == 'numpy':
        return NumpyBackend(codegen.ensure_expressions(verbose), parameters)
    compiler = codegen.find_compiler()
    if compiler is None:
        if backend == 'compiled':
            raise RuntimeError('no C compiler found (tried $CC, cc, gcc, clang)')
        if not _warned_no_compiler:
            warnings.warn('bicycle_sim: no C compiler found (tried $CC, cc, gcc, clang); '
                          'using the pure-NumPy model, which is much slower. Install gcc '
                          'or set CC for the compiled model.', RuntimeWarning, stacklevel=3)
            _warned_no_compiler = True
        return NumpyBackend(codegen.ensure_expressions(verbose), parameters)
    return CompiledBackend(codegen.ensure_library(compiler, verbose), parameters)
