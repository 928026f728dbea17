"""Exact linearisation of the upright bicycle and its stability speeds.

The linear roll-steer dynamics at forward speed v about the upright, straight-ahead state are
the Jacobian of (roll', steer', roll_rate', steer_rate') with respect to (roll, steer,
roll_rate, steer_rate).  It is computed from the *nonlinear* model by complex-step
differentiation, f'(x) = Im f(x + i h) / h, which has no subtractive cancellation and is exact
to rounding error for h far below the square root of the machine epsilon.  The input matrix
is exact as well: the accelerations are affine in the torques.

:meth:`bicycle_sim.dynamics.simulator.Simulator.linear_model` and
:meth:`~bicycle_sim.dynamics.simulator.Simulator.eigenvalues` are the public entry points.
"""

import numpy as np

from bicycle_sim.dynamics.names import (
    COORDINATE_NAMES, INPUT_INDEX, INTEGRATED_INDEX, INTEGRATED_STATE, ROLL_RATE, STEER_RATE)

#: Complex step; any h << 1e-8 gives the same derivative to rounding error.
COMPLEX_STEP = 1e-30
#: The linear model's state, in the order of Meijaard et al. (2007).
LINEAR_STATE = ('roll', 'steer', 'roll_rate', 'steer_rate')
#: The linear model's inputs (Moore signs).
LINEAR_INPUTS = ('roll_torque', 'steer_torque')
# Positions of the linear state in the integrated state y.
_Z_IN_Y = tuple(INTEGRATED_INDEX[name] for name in LINEAR_STATE)
# Positions in u (and u') of roll_rate and steer_rate: the linear state's derivatives are
# u[_RATES] (roll', steer') and u'[_RATES] (roll_rate', steer_rate').
_RATES = [ROLL_RATE, STEER_RATE]


def jacobian(complex_backend, rear_wheel_radius, speed, pitch=0.0):
    """Return the 4x4 state matrix of (roll, steer, roll_rate, steer_rate) at ``speed``.

    ``pitch`` is the Newton start of the pitch solve (the upright pitch: from 0 Newton can
    converge on another branch for a steep steer axis).
    """
    y0 = np.zeros(len(INTEGRATED_STATE), dtype=complex)
    # upright: speed = -rr u6 (pitch rate is zero)
    y0[INTEGRATED_INDEX['rear_wheel_rate']] = -speed / rear_wheel_radius
    T = np.zeros(len(INPUT_INDEX))
    jac = np.empty((len(LINEAR_STATE), len(LINEAR_STATE)))
    for j, k in enumerate(_Z_IN_Y):
        y = y0.copy()
        y[k] += 1j * COMPLEX_STEP
        q = np.zeros(len(COORDINATE_NAMES), dtype=complex)
        q[COORDINATE_NAMES.index('pitch')] = pitch
        err, q, u, ud = complex_backend.evaluate(y, q, T)
        if err:
            raise RuntimeError(f'linearisation failed at speed {speed} m/s (error {err})')
        jac[:, j] = np.concatenate([u[_RATES], ud[_RATES]]).imag / COMPLEX_STEP
    return jac


def input_matrix(accelerations):
    """Return the 4x2 input matrix of (roll_torque, steer_torque) on the linear state.

    ``accelerations(T)`` returns u' (u1'..u8') at the linearisation point for the torques T
    (T4, T6, T7); they are affine in T, so the difference of two evaluations, with and without
    a unit torque, is exact to rounding.
    """
    a0 = accelerations(np.zeros(len(INPUT_INDEX)))
    B = np.zeros((len(LINEAR_STATE), len(LINEAR_INPUTS)))
    for column, torque in enumerate(LINEAR_INPUTS):
        T = np.zeros(len(INPUT_INDEX))
        T[INPUT_INDEX[torque]] = 1.0
        a1 = accelerations(T)
        # Only the rates' rows: the torques do not act on roll' and steer' directly.
        B[2:, column] = [a1[rate] - a0[rate] for rate in _RATES]
    return B


def sorted_eigenvalues(A):
    """Eigenvalues of a state matrix, sorted by real then imaginary part."""
    return np.array(sorted(np.linalg.eigvals(A), key=lambda z: (z.real, z.imag)))


def weave_real_part(eig):
    """Largest real part among the complex (oscillatory) eigenvalues, or nan if none."""
    osc = [z.real for z in eig if abs(z.imag) > 1e-9]
    return max(osc) if osc else float('nan')


def critical_speeds(eigenvalue_function, grid, xtol=1e-13):
    """Find the weave and capsize speeds by root finding, bracketed on the speeds ``grid``.

    weave: the speed at which the largest real part of the oscillatory eigenvalues crosses from
    positive to negative (a bracket in which the weave pair turns into two real eigenvalues is
    no such crossing: the search goes on); capsize: the lowest speed above it (above the grid's
    start without one) at which det(J), the product of the eigenvalues, crosses zero to
    negative (a real eigenvalue crosses zero to positive).  Returns a dict with 'weave_speed'
    and 'capsize_speed' [m/s] (None where no crossing is found on the grid).
    """
    from scipy.optimize import brentq

    def weave(v):
        return weave_real_part(eigenvalue_function(v))

    def det(v):
        return float(np.prod(eigenvalue_function(v)).real)

    grid = [float(v) for v in grid]
    wv = [weave(v) for v in grid]
    dv = [det(v) for v in grid]
    result = {'weave_speed': None, 'capsize_speed': None}
    for i in range(len(grid) - 1):
        if wv[i] > 0 and wv[i + 1] <= 0:
            try:
                result['weave_speed'] = brentq(weave, grid[i], grid[i + 1], xtol=xtol,
                                               rtol=1e-15)
                break
            except ValueError:   # the pair is real somewhere inside: weave() is NaN there
                continue
    start = result['weave_speed'] if result['weave_speed'] is not None else grid[0]
    for i in range(len(grid) - 1):
        if grid[i + 1] > start and dv[i] > 0 and dv[i + 1] <= 0:
            low = max(grid[i], start)
            if det(low) <= 0:   # det crossed below the weave speed, in the same bracket
                continue
            result['capsize_speed'] = brentq(det, low, grid[i + 1], xtol=xtol, rtol=1e-15)
            break
    return result
