"""Validation of the Simulator's arguments: one clear ValueError each, naming what is allowed."""

import math

import numpy as np


def finite(name, value, bound=None, unit=''):
    """Return value as a float; ValueError unless it is a finite real within +/- bound."""
    try:
        value = float(value)
    except (TypeError, ValueError):
        raise ValueError(f'{name} must be a real number, got {value!r}') from None
    if not math.isfinite(value):
        raise ValueError(f'{name} must be finite, got {value!r}')
    if bound is not None and not abs(value) <= bound:
        raise ValueError(f'{name} must be in [-{bound:.6g}, {bound:.6g}]{unit}, got {value!r}')
    return value


def torques(roll_torque, rear_wheel_torque, steer_torque):
    """Return the three torques [N m] as floats; ValueError for a non-finite one."""
    try:   # fast path for the usual case (step() is called at up to tens of kHz)
        values = (float(roll_torque), float(rear_wheel_torque), float(steer_torque))
        if math.isfinite(values[0] + values[1] + values[2]):
            return values
    except (TypeError, ValueError):
        pass
    return (finite('roll_torque', roll_torque),
            finite('rear_wheel_torque', rear_wheel_torque),
            finite('steer_torque', steer_torque))


def integer(name, value, low, high):
    """Return value as an int; ValueError unless it is an integer in [low, high]."""
    if value.__class__ is not int and (isinstance(value, bool)
                                       or not isinstance(value, (int, np.integer))):
        raise ValueError(f'{name} must be an integer in [{low}, {high}], got {value!r}')
    if not low <= value <= high:
        raise ValueError(f'{name} must be an integer in [{low}, {high}], got {value!r}')
    return int(value)


def step_count(n, largest):
    """Return n as an int; ValueError unless it is an integer in [1, largest]."""
    return integer('n', n, 1, largest)


def state_pair(q, u, count):
    """Return q, u as contiguous float arrays; ValueError unless each has count entries."""
    q = np.ascontiguousarray(q, dtype=float)
    u = np.ascontiguousarray(u, dtype=float)
    if q.shape != (count,) or u.shape != (count,):
        raise ValueError(f'q and u must have {count} entries, got {q.shape} and {u.shape}')
    return q, u
