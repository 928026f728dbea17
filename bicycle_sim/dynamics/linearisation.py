"""Exact linearisation of the upright bicycle and its stability speeds.

The linear roll-steer dynamics at forward speed v about the upright, straight-ahead state are
the Jacobian of (roll', steer', roll_rate', steer_rate') with respect to (roll, steer,
roll_rate, steer_rate).  It is computed from the *nonlinear* model by complex-step
differentiation, f'(x) = Im f(x + i h) / h, which has no subtractive cancellation and is exact
to rounding error for h far below the square root of the machine epsilon.
"""

import numpy as np

#: Complex step; any h << 1e-8 gives the same derivative to rounding error.
COMPLEX_STEP = 1e-30
# Positions of roll, steer in the integrated state y and of roll_rate, steer_rate.
_Z_IN_Y = (3, 5, 7, 9)


def jacobian(complex_backend, rear_wheel_radius, speed):
    """Return the 4x4 state matrix of (roll, steer, roll_rate, steer_rate) at ``speed``."""
    y0 = np.zeros(10, dtype=complex)
    y0[8] = -speed / rear_wheel_radius   # upright: speed = -rr u6 (pitch rate is zero)
    T = np.zeros(3)
    jac = np.empty((4, 4))
    for j, k in enumerate(_Z_IN_Y):
        y = y0.copy()
        y[k] += 1j * COMPLEX_STEP
        q = np.zeros(8, dtype=complex)
        err, q, u, ud = complex_backend.evaluate(y, q, T)
        if err:
            raise RuntimeError(f'linearisation failed at speed {speed} m/s (error {err})')
        jac[:, j] = np.array([u[3], u[6], ud[3], ud[6]]).imag / COMPLEX_STEP
    return jac


def _sorted(values):
    return np.array(sorted(values, key=lambda z: (z.real, z.imag)))


def eigenvalues(complex_backend, parameters, speed):
    """Eigenvalues of the upright roll-steer dynamics, sorted by real then imaginary part."""
    return _sorted(np.linalg.eigvals(jacobian(complex_backend, parameters['rr'], speed)))


def weave_real_part(eig):
    """Largest real part among the complex (oscillatory) eigenvalues, or nan if none."""
    osc = [z.real for z in eig if abs(z.imag) > 1e-9]
    return max(osc) if osc else float('nan')


def critical_speeds(eigenvalue_function, lo=0.0, hi=10.0, n=201, xtol=1e-13):
    """Find the weave and capsize speeds by root finding.

    weave: the speed at which the real part of the weave (oscillatory) pair crosses from
    positive to negative; capsize: the lowest speed above it at which a real eigenvalue crosses
    zero to positive (a root of det(J), the product of the eigenvalues).  Returns a dict with
    'weave_speed' and 'capsize_speed' (None where no crossing is found in [lo, hi]).
    """
    from scipy.optimize import brentq

    def weave(v):
        return weave_real_part(eigenvalue_function(v))

    def det(v):
        return float(np.prod(eigenvalue_function(v)).real)

    speeds = np.linspace(lo, hi, n)
    wv = [weave(v) for v in speeds]
    dv = [det(v) for v in speeds]
    result = {'weave_speed': None, 'capsize_speed': None}
    for i in range(n - 1):
        if wv[i] > 0 and wv[i + 1] <= 0:
            result['weave_speed'] = brentq(weave, speeds[i], speeds[i + 1], xtol=xtol,
                                           rtol=1e-15)
            break
    start = result['weave_speed'] if result['weave_speed'] is not None else lo
    for i in range(n - 1):
        if speeds[i + 1] > start and dv[i] > 0 and dv[i + 1] <= 0:
            result['capsize_speed'] = brentq(det, max(speeds[i], start), speeds[i + 1],
                                             xtol=xtol, rtol=1e-15)
            break
    return result
