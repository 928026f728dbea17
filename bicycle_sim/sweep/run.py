"""One headless sweep run: the bicycle, its controller and torque pulses, and the run's metrics.

:func:`simulate_run` is a pure function of a run (a dict of :func:`bicycle_sim.sweep.spec.
expand`): a fresh :class:`~bicycle_sim.Simulator` (the compiled RK4 engine) from the run's
bicycle and initial conditions, stepped between sample instants (every ``sample_period``) and
pulse edges.  With the balance controller (:class:`bicycle_sim.control.law.BalanceController`,
designed by :func:`~bicycle_sim.control.law.controller_for`) the state is sampled and the
torques updated and held exactly as :func:`bicycle_sim.control.closed_loop.
simulate_closed_loop` does without delay (tested bit for bit); the pulses add their torques.
A run ends at ``duration`` or at a fall, detected as the node's loop does
(:class:`bicycle_sim.loop.simulation.SimulationLoop`): |roll| beyond ``fall_angle`` or |steer|
beyond ``steer_limit``, one step at a time near the steer limit and also near the fall
angle, so that a run ends at the first step past either.

The metrics (:data:`OUTPUTS`):

``fell``, ``fall_time_s``, ``fall_reason``
    Whether the run ended early, when [s] (NaN if not), and why: ``roll`` (|roll| beyond
    fall_angle), ``steer`` (|steer| beyond steer_limit: the rolling constraints are singular at
    pi/2), ``singularity`` (the simulator's accuracy check stopped the run near the steer
    singularity before |steer| reached steer_limit, as it does when the bicycle is rolled far:
    a fall) or ``diverged`` (the integration failed otherwise, a numerical failure,
    :class:`bicycle_sim.IntegrationError`); None if it did not fall.
``max_abs_roll_rad``, ``max_abs_steer_rad``
    Over the states at the start, at every sample instant, at every pulse edge and at the end
    (the first step past the limit after a fall).
``distance_m``
    Distance rolled by the rear wheel, ``-rr (delta pitch + delta rear_wheel)``: the path
    length of the rear contact point while the bicycle rolls forward (the contact point moves
    at ``-rr (pitch_rate + rear_wheel_rate)``); negative rolling backwards.
``final_speed_mps``
    Forward speed of the rear contact point at the end.
``settle_time_s``
    Controller runs: the earliest sample instant from which every later sample, up to and
    including the end, has |roll| <= ``settle.roll`` and |speed - target_speed| <=
    ``settle.speed`` (0 if all do); NaN when the run fell, did not settle by the end, or had no
    controller.
``energy_change_rel``
    ``(E_end - E_0) / |E_0|``, E the total mechanical energy (:meth:`Simulator.energy`:
    kinetic plus gravitational, zero with every mass centre on the ground).  Torque-free it is
    the integration error (about 1e-13); with a controller or pulses it includes the work the
    torques did.
"""

import functools
import math

from bicycle_sim.control.design import BrysonWeights
from bicycle_sim.control.law import BalanceController, controller_for, forward_speed
from bicycle_sim.dynamics.backend import stop_reason
from bicycle_sim.dynamics.names import (
    PITCH, REAR_WHEEL, ROLL, ROLL_RATE, STEER, STEER_RATE, X_RATE, Y_RATE, YAW)
from bicycle_sim.dynamics.parameters import load_parameters
from bicycle_sim.dynamics.simulator import Simulator
from bicycle_sim.errors import IntegrationError
from bicycle_sim.interface.conventions import initial_conditions_to_moore, torques_from_commands
from bicycle_sim.loop.simulation import STEER_ZONE
from bicycle_sim.sweep import inputs as _inputs

#: The result columns of a run, in order, with their Arrow types.
OUTPUTS = (('fell', 'bool_'), ('fall_time_s', 'float64'), ('fall_reason', 'string'),
           ('max_abs_roll_rad', 'float64'), ('max_abs_steer_rad', 'float64'),
           ('distance_m', 'float64'), ('final_speed_mps', 'float64'),
           ('settle_time_s', 'float64'), ('energy_change_rel', 'float64'))
#: Within this much [rad] of fall_angle (or of reaching it at three times the roll rate) a run
#: steps one step at a time.
ROLL_ZONE = 0.02


@functools.lru_cache(maxsize=16)
def _design(moore_items, weights, bandwidth):
    """(schedule, speed gains) of the balance controller of a bicycle (cached per process:
    the design takes about a second and is deterministic)."""
    controller = controller_for(dict(moore_items), weights=BrysonWeights(*weights),
                                speed_bandwidth=bandwidth)
    return controller.schedule, controller.speed_gains


def make_controller(moore, inputs):
    """The run's :class:`BalanceController` (None for ``controller: none``)."""
    if inputs['controller'] == 'none':
        return None
    weights = tuple(inputs['weight_' + name] for name in BrysonWeights._fields)
    schedule, gains = _design(tuple(moore.items()), weights, inputs['speed_bandwidth'])
    return BalanceController(schedule, gains, inputs['target_speed'],
                             inputs['max_steer_torque'], inputs['max_rear_wheel_torque'])


def pulse_steps(run):
    """[(first step, end step, (T4, T6, T7))] of the run's pulses (Moore torques [N m])."""
    dt, values, out = run['settings']['dt'], run['inputs'], []
    for k, topic in enumerate(run['pulses']):
        start, duration, magnitude = (values[_inputs.pulse_name(k, f)]
                                      for f in _inputs.PULSE_FIELDS)
        command = {name: 0.0 for name in _inputs.TOPICS}
        command[topic] = magnitude
        first = int(round(start / dt))
        out.append((first, first + int(round(duration / dt)), torques_from_commands(**command)))
    return out


def start(run):
    """(sim, controller, pulses) of a run at its initial state."""
    values, settings = run['inputs'], run['settings']
    moore = load_parameters({'parameterisation': run['form'],
                             'parameters': {n: values[n] for n in run['parameter_names']}})
    sim = Simulator(moore, dt=settings['dt'])
    sim.reset(**initial_conditions_to_moore(
        speed=values['speed'], roll=values['initial_roll'], steer=values['initial_steer'],
        roll_rate=values['initial_roll_rate'], steer_rate=values['initial_steer_rate'],
        yaw=0.0, x=0.0, y=0.0))
    return sim, make_controller(moore, values), pulse_steps(run)


def _chunk(sim, steps, n, total, pulses, settings):
    """Steps to take now: to the next sample instant, pulse edge or the end; 1 near the steer
    limit (the rule of :class:`bicycle_sim.loop.simulation.SimulationLoop`) and, by the same
    rule with :data:`ROLL_ZONE`, near the fall angle, so a fall ends at the first step past."""
    end = min((steps // n + 1) * n, total)
    for first, last, _ in pulses:
        for edge in (first, last):
            if steps < edge < end:
                end = edge
    m = end - steps
    q, u, span = sim.q, sim.u, 3.0 * m * sim.dt
    if abs(q[STEER]) + STEER_ZONE + span * abs(u[STEER_RATE]) >= settings['steer_limit'] or \
            abs(q[ROLL]) + ROLL_ZONE + span * abs(u[ROLL_RATE]) >= settings['fall_angle']:
        return 1
    return m


def _torques(steps, pulses, command):
    t4, t6, t7 = 0.0, command[1], command[0]
    for first, last, (p4, p6, p7) in pulses:
        if first <= steps < last:
            t4, t6, t7 = t4 + p4, t6 + p6, t7 + p7
    return t4, t6, t7


def _speed(sim):
    q, u = sim.q, sim.u
    return forward_speed(u[X_RATE], u[Y_RATE], q[YAW])


def integrate(run):
    """Run the simulation of ``run``; return (sim, samples, extremes, fall, energy0, wheel0).

    samples: (time, roll, steer, speed, steer_torque, rear_wheel_torque) at every sample
    instant (torques as computed there, Moore signs) and, without a fall, at the end; fall:
    None or (reason, time).
    """
    settings = run['settings']
    sim, controller, pulses = start(run)
    dt, period = sim.dt, settings['sample_period']
    n, total = int(round(period / dt)), int(round(settings['duration'] / dt))
    q0 = sim.q
    energy0, wheel0 = sim.energy(), q0[PITCH] + q0[REAR_WHEEL]
    extremes = [abs(q0[ROLL]), abs(q0[STEER])]
    samples, command, fall = [], (0.0, 0.0), None
    while sim.steps < total:
        steps = sim.steps
        if steps % n == 0:
            q, u, speed = sim.q, sim.u, _speed(sim)
            if controller is not None:
                command = controller.update(q[ROLL], q[STEER], u[ROLL_RATE], u[STEER_RATE],
                                            speed, period if steps else 0.0)
            samples.append((sim.time, q[ROLL], q[STEER], speed) + tuple(command))
        m = _chunk(sim, steps, n, total, pulses, settings)
        t4, t6, t7 = _torques(steps, pulses, command)
        try:
            sim.step(m, roll_torque=t4, rear_wheel_torque=t6, steer_torque=t7)
        except IntegrationError as exc:   # the steer singularity (a fall) or a failure
            fall = (stop_reason(exc), sim.time)
            break
        q = sim.q
        extremes = [max(extremes[0], abs(q[ROLL])), max(extremes[1], abs(q[STEER]))]
        if abs(q[ROLL]) > settings['fall_angle']:
            fall = ('roll', sim.time)
        elif abs(q[STEER]) > settings['steer_limit']:
            fall = ('steer', sim.time)
        if fall:
            break
    if fall is None:
        q = sim.q
        samples.append((sim.time, q[ROLL], q[STEER], _speed(sim)) + tuple(command))
    return sim, samples, extremes, fall, energy0, wheel0


def settle_time(samples, target_speed, roll_band, speed_band):
    """The settle time of ``samples`` (see the module docstring); NaN if the last is out."""
    settled = math.nan
    for time, roll, _, speed, _, _ in reversed(samples):
        if abs(roll) > roll_band or abs(speed - target_speed) > speed_band:
            break
        settled = time
    return settled


def simulate_run(run):
    """Simulate one run; return {name: value} of :data:`OUTPUTS` (plus ``run_id`` and the
    ``model_key`` of the process that ran it, :func:`bicycle_sim.dynamics.codegen.model_key`,
    which the driver checks against its own)."""
    from bicycle_sim.dynamics import codegen
    sim, samples, extremes, fall, energy0, wheel0 = integrate(run)
    settings, values = run['settings'], run['inputs']
    q = sim.q
    settle = math.nan
    if fall is None and values['controller'] != 'none':
        settle = settle_time(samples, values['target_speed'], settings['settle_roll'],
                             settings['settle_speed'])
    return {
        'run_id': run['run_id'],
        'model_key': codegen.model_key(),
        'fell': fall is not None,
        'fall_time_s': fall[1] if fall else math.nan,
        'fall_reason': fall[0] if fall else None,
        'max_abs_roll_rad': float(extremes[0]),
        'max_abs_steer_rad': float(extremes[1]),
        'distance_m': float(-sim.parameters['rr'] * (q[PITCH] + q[REAR_WHEEL] - wheel0)),
        'final_speed_mps': float(_speed(sim)),
        'settle_time_s': settle,
        'energy_change_rel': float((sim.energy() - energy0) / abs(energy0)),
    }
