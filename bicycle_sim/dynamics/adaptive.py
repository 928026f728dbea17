"""Adaptive headless integration: DOP853 with dense output on the independent states.

:meth:`Simulator.integrate <bicycle_sim.dynamics.simulator.Simulator.integrate>` and
:meth:`Simulator.trajectory <bicycle_sim.dynamics.simulator.Simulator.trajectory>` delegate to
:func:`advance`.  The compiled backend runs ``bs_adaptive`` (``adaptive.c``: Dormand and
Prince's 8(5,3) pair with its 7th-order dense output, error control and step-size control as
scipy's ``DOP853``); the NumPy backend runs scipy's own :class:`scipy.integrate.DOP853` (same
coefficients, error norm and step control) over the backend's derivative.  Either way the
integrated state is ``y`` = q1, q2, q3, q4, q6, q7, q8, u4, u6, u7 and every evaluation solves
the pitch and the dependent speeds from the constraints, as ``Simulator.step`` does.

The one difference between the two: ``bs_adaptive`` retries a trial step at which the model
cannot be evaluated with a step five times smaller (the error is raised only when the step
falls below 10 ulp of the time), scipy's solver stops at the first failing evaluation.
"""

import ctypes
from typing import NamedTuple

import numpy as np

from bicycle_sim.dynamics import backend as _backend
from bicycle_sim.dynamics.names import DEPENDENT_SPEEDS, INDEPENDENT_SPEEDS, PITCH, Y_COORDINATES
from bicycle_sim.errors import IntegrationError

#: Allowed relative tolerances (scipy raises any below 100 machine epsilons to that floor).
MIN_RTOL, MAX_RTOL = 1e-13, 1e-2
#: Largest absolute tolerance; it must be positive (a zero one divides by zero at a zero state).
MAX_ATOL = 1.0
#: Longest span of one call [s].
MAX_DURATION = 1e9
#: Error code of a step size that fell below 10 ulp of the time (adaptive.c DP_TOO_SMALL).
STEP_TOO_SMALL = 6
_MORE = -1            # adaptive.c DP_MORE: max_steps taken, call again
_CHUNK_STEPS = 500    # accepted steps per C call (a few ms): Ctrl-C is handled between calls
_YQ, _IND = list(Y_COORDINATES), list(INDEPENDENT_SPEEDS)


class Result(NamedTuple):
    """What one adaptive run did (the state itself is updated in place)."""

    error: int          # 0, or the backend error code (the state is the last good one)
    reached: float      # span integrated [s] (the whole span unless error)
    steps: int          # accepted steps
    rejected: int       # rejected trial steps
    evaluations: int    # state derivative evaluations
    q: np.ndarray       # (len(times), 8) coordinates at the output times
    u: np.ndarray       # (len(times), 8) speeds at the output times


def error_message(code):
    """What an adaptive integration error code means, in words."""
    if code == STEP_TOO_SMALL:
        return ('the adaptive step size fell below 10 ulp of the time (the state changes '
                'too fast to follow at the requested tolerance)')
    return _backend.error_message(code)


def _real(name, value):
    try:
        value = float(value)
    except (TypeError, ValueError):
        raise ValueError(f'{name} must be a real number, got {value!r}') from None
    return value


def tolerances(rtol, atol):
    """Return (rtol, atol) as floats; ValueError unless MIN_RTOL <= rtol <= MAX_RTOL and
    0 < atol <= MAX_ATOL."""
    rtol, atol = _real('rtol', rtol), _real('atol', atol)
    if not MIN_RTOL <= rtol <= MAX_RTOL:
        raise ValueError(f'rtol must be in [{MIN_RTOL:g}, {MAX_RTOL:g}], got {rtol!r}')
    if not 0.0 < atol <= MAX_ATOL:
        raise ValueError(f'atol must be in (0, {MAX_ATOL:g}], got {atol!r}')
    return rtol, atol


def duration_of(duration):
    """Return duration [s] as a float; ValueError unless 0 < duration <= MAX_DURATION."""
    duration = _real('duration', duration)
    if not 0.0 < duration <= MAX_DURATION:
        raise ValueError(f'duration must be in (0, {MAX_DURATION:g}] s, got {duration!r}')
    return duration


def times_of(times, start):
    """Return the output times as a float array; ValueError unless they are a non-empty 1-D
    sequence of finite, non-decreasing times from ``start`` to ``start + MAX_DURATION``."""
    try:
        t = np.array(times, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f'times must be a sequence of real numbers, got {times!r}') from None
    if t.ndim != 1 or t.size == 0:
        raise ValueError(f'times must be a non-empty 1-D sequence, got shape {t.shape}')
    if not np.all(np.isfinite(t)):
        raise ValueError('times must be finite')
    if np.any(np.diff(t) < 0.0):
        raise ValueError('times must be non-decreasing')
    if not (t[0] >= start and t[-1] - start <= MAX_DURATION):
        raise ValueError(f'times must lie in [{start!r}, {start!r} + {MAX_DURATION:g}] s (from '
                         f'the current time), got {t[0]!r} .. {t[-1]!r}')
    return t


def _bind(lib):
    func = lib.bs_adaptive
    if func.argtypes is None:
        vp, d, lg = ctypes.c_void_p, ctypes.c_double, ctypes.c_long
        func.argtypes = [vp, vp, vp, vp, d, d, d, d, lg, vp, lg, vp, vp, vp]
        func.restype = ctypes.c_int
    return func


def _run_compiled(backend, y, q5, T, span, start, rtol, atol, t_out, q_out, u_out, st):
    """bs_adaptive in calls of _CHUNK_STEPS steps; st[0] is the span reached so far."""
    func = _bind(backend._lib)
    pointers = [a.ctypes.data for a in (backend._p, y, q5, T)]
    out = (t_out.ctypes.data, len(t_out), q_out.ctypes.data, u_out.ctypes.data, st.ctypes.data)
    err = _MORE
    while err == _MORE:
        err = func(*pointers, span, start, rtol, atol, _CHUNK_STEPS, *out)
    return Result(err, span if err == 0 else float(st[0]), int(st[2]), int(st[3]), int(st[4]),
                  q_out, u_out)


def _side(backend, q):
    """adaptive.c dp_side: the sign of det A[:, dependent speeds] at q (NumPy backend; 0 for
    a backend without the generated Python expressions)."""
    ex = getattr(backend, '_ex', None)
    if ex is None:
        return 0
    A = np.array(ex.constraints(backend._p, q)[0], dtype=float).reshape(-1, 8)
    return int(np.sign(np.linalg.det(A[:, list(DEPENDENT_SPEEDS)])))


class _ModelError(Exception):
    def __init__(self, code):
        super().__init__(code)
        self.code = code


def _run_scipy(backend, y, q5, T, span, rtol, atol, t_out, q_out, u_out, st):
    """scipy's DOP853 over the backend's derivative (the NumPy backend's path); st[0] is the
    span reached so far, st[5] the outputs written."""
    from scipy.integrate import DOP853
    q = np.zeros(8)
    q[PITCH] = q5[0]

    def fun(_t, ys):
        err, _, u, ud = backend.evaluate(np.ascontiguousarray(ys), q, T)
        if err:
            raise _ModelError(err)
        return np.concatenate([u[_YQ], ud[_IND]])

    def output(k, ys, pitch):
        qk = np.zeros(8)
        qk[PITCH] = pitch
        err, qk, uk, _ = backend.evaluate(np.ascontiguousarray(ys), qk, T, accelerations=False)
        if err:
            raise _ModelError(err)
        q_out[k], u_out[k] = qk, uk
        st[5] = k + 1

    k, steps, dense, err, reached, solver = 0, 0, 0, 0, 0.0, None
    try:
        while k < len(t_out) and t_out[k] <= 0.0:
            output(k, y, q5[0])
            k += 1
        q0 = np.zeros(8)
        q0[PITCH] = q5[0]
        side = _side(backend, backend.evaluate(y, q0, T, accelerations=False)[1])
        solver = DOP853(fun, 0.0, y.copy(), span, rtol=rtol, atol=atol)
        while solver.status == 'running':
            solver.step()
            if solver.status == 'failed':
                err = STEP_TOO_SMALL
                break
            if _side(backend, q) != side:   # a step across the steer singularity
                err = _backend.ACCURACY_LOST
                break
            steps, pitch, sol = steps + 1, q[PITCH], None
            while k < len(t_out) and t_out[k] <= solver.t:
                if t_out[k] == solver.t:
                    output(k, solver.y, pitch)
                else:
                    if sol is None:
                        sol, dense = solver.dense_output(), dense + 1
                    output(k, sol(t_out[k]), q5[0])
                k += 1
            y[:], q5[0], reached = solver.y, pitch, solver.t
            st[0] = reached
    except _ModelError as exc:
        err = exc.code
    nfev = 0 if solver is None else solver.nfev
    # nfev: f(y0), one for the initial step, 12 per trial step, 3 per dense output.
    rejected = max(0, (nfev - 2 - 3 * dense) // 12 - steps)
    return Result(err, span if err == 0 else reached, steps, rejected, nfev, q_out, u_out)


def advance(sim, span=None, times=None, rtol=1e-10, atol=1e-12, torques=(0.0, 0.0, 0.0)):
    """Advance the Simulator ``sim`` adaptively (its integrate and trajectory methods).

    Either ``span`` [s] (integrate) or the absolute output ``times`` [s] (trajectory: the
    simulator ends at ``times[-1]``), with constant ``torques`` (T4, T6, T7 [N m], checked by
    the caller).  Updates the state, the torques and the time (``steps``, the count of fixed
    steps, is unchanged); returns the :class:`Result`.  Raises ValueError for bad arguments
    (nothing changed) and IntegrationError with the state and time of the last accepted step;
    its attribute ``partial`` holds (q, u) at the output times passed before the failure.
    """
    rtol, atol = tolerances(rtol, atol)
    start = sim._time
    if times is None:
        span, t_out = duration_of(span), np.zeros(0)
        end = start + span
    else:
        t_abs = times_of(times, start)
        span, t_out, end = float(t_abs[-1] - start), t_abs - start, float(t_abs[-1])
    q_out, u_out = np.zeros((len(t_out), 8)), np.zeros((len(t_out), 8))
    sim._T[:] = torques
    if span == 0.0:   # trajectory at the current time only
        q_out[:], u_out[:] = sim._q, sim._u
        return Result(0, 0.0, 0, 0, 0, q_out, u_out)
    st = np.zeros(7)   # [0] the span reached (adaptive.c bs_adaptive)
    run = _run_compiled if sim._backend.name == 'compiled' else _run_scipy
    args = (sim._backend, sim._y, sim._q5, sim._T, span) + (
        (start,) if run is _run_compiled else ()) + (rtol, atol, t_out, q_out, u_out, st)
    try:
        result = run(*args)
    finally:   # also after an exception between C calls (KeyboardInterrupt)
        sim._moved(end if st[0] == span else start + float(st[0]))
    if result.error:
        exc = IntegrationError(result.error, error_message(result.error), sim._time)
        n = int(st[5])
        exc.partial = (q_out[:n], u_out[:n])   # the outputs before the failure
        raise exc
    return result
