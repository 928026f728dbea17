"""``bicycle_sim simulate``: a headless run, summarised, or recorded with ``--output``.

Without ``--output`` the run is summarised (:func:`simulate_summary`); with it the node's
topics are recorded to an MCAP file (:func:`bicycle_sim.ros.headless.simulate_to_mcap`, which
needs the ROS message packages).  Both step the bicycle through
:class:`bicycle_sim.loop.simulation.SimulationLoop`, as the node does.
"""

import argparse
import math
import os
import sys
import time

from bicycle_sim.cli.common import (add_bicycle_argument, add_force_argument, bounded_float,
                                    check_output, finite_float, positive_float)

#: Sampling period [s] of the summary's maxima and residuals.
SAMPLE_PERIOD = 0.01
#: Longest run [s] (--duration); about 11.6 days of simulated time.
MAX_DURATION = 1.0e6
#: Allowed steps [s] (--dt): the node's rate_hz range, 10 to 100000 Hz.
DT_RANGE = (1.0e-5, 0.1)
#: --integrator: fixed RK4 steps of --dt through the node's loop, or adaptive DOP853
#: (Simulator.trajectory at the samples; only without torque commands to honour at steps).
INTEGRATORS = ('fixed', 'adaptive')
#: Samples [s] per Simulator.trajectory call of an adaptive run (a fall ends the run within it).
ADAPTIVE_BATCH = 1.0


def _duration(text):
    """Argparse type of --duration: a number in (0, MAX_DURATION] [s]."""
    value = positive_float(text)
    if value > MAX_DURATION:
        raise argparse.ArgumentTypeError(f'{text!r} is more than {MAX_DURATION:g} s')
    return value


def simulate_summary(duration=10.0, dt=0.001, parameters=None, speed=4.6, roll_rate=0.5,
                     roll=0.0, steer=0.0, steer_rate=0.0, fall_angle=math.pi / 4,
                     steer_limit=1.4, integrator='fixed', rtol=1e-10, torques=None,
                     command_timeout=None, signs='rep103'):
    """Run a headless simulation (what ``simulate`` prints); return a dict summarising it.

    Initial conditions in REP-103 signs, as the command line and the node's settings take
    them (roll and roll_rate positive leaning right, steer and steer_rate positive to the
    left); ``signs`` ('rep103' or 'model', :data:`bicycle_sim.interface.conventions.SIGNS`)
    is the convention of the returned state, ``final``: keyed by the state topic's names in
    REP-103 signs, or by Moore's symbols q1..q8, u1..u8 in model signs.

    integrator 'fixed' steps RK4 at dt through the node's loop; 'adaptive' integrates with
    :meth:`Simulator.trajectory` (DOP853 at ``rtol``, atol 1e-12) to the samples (every
    SAMPLE_PERIOD and the end), where falls are then detected (steps: the adaptive steps).
    ``torques``: a torque schedule (a CSV path or rows,
    :mod:`bicycle_sim.recording.torque_schedule`: each value holds until the next in its
    column; fixed integrator only); ``command_timeout`` [s]: a value counts as zero this long
    after its time (None: 0, never).

    The run ends early when |roll| exceeds fall_angle [rad] or |steer| steer_limit [rad] (a
    fall: fall_reason 'roll' or 'steer'), at the steer singularity ('singularity': the
    simulator's accuracy check stopped it, a fall) or when the model cannot be evaluated any
    more ('diverged').  parameters: a bicycle file, a mapping or None (the benchmark).

    Keys: duration_s, steps, wall_s, real_time_factor, backend, signs, final (state by name),
    final_speed_m_s, max_abs_roll_rad, max_abs_steer_rad, distance_m, energy_relative_change,
    max_holonomic_residual_m, max_nonholonomic_residual_m_s, fell, fall_time_s, fall_reason
    ('roll', 'steer', 'singularity', 'diverged' or None), error (the integration error's
    message or None), max_abs_energy_relative_change (over the samples, every SAMPLE_PERIOD
    and the last state), torques (the number of scheduled values).
    """
    from bicycle_sim.dynamics.simulator import Simulator
    from bicycle_sim.interface import conventions as rc
    from bicycle_sim.recording.torque_schedule import read_torques

    if integrator not in INTEGRATORS:
        raise ValueError(f'integrator must be one of {", ".join(INTEGRATORS)}, '
                         f'got {integrator!r}')
    rc.check_signs(signs)
    events = [] if torques is None else read_torques(torques, duration)
    if integrator == 'adaptive' and events:
        raise ValueError('the adaptive integrator integrates torque-free runs: use the fixed '
                         'one with torques (they are applied at fixed steps)')
    sim = Simulator(parameters, dt=dt)
    sim.reset(**rc.initial_conditions_to_moore(speed, roll, steer, roll_rate, steer_rate,
                                               0.0, 0.0, 0.0))
    if integrator == 'adaptive':
        summary = _adaptive_summary(sim, duration, fall_angle, steer_limit, rtol)
    else:
        summary = _fixed_summary(sim, duration, fall_angle, steer_limit, events,
                                 command_timeout)
    q, u = summary.pop('q'), summary.pop('u')
    final = {k: float(v) for k, v in rc.signed_state(q, u, signs).items()}
    return dict(summary, signs=signs, final=final, torques=len(events),
                final_speed_m_s=float(u[0] * math.cos(q[2]) + u[1] * math.sin(q[2])))


def _fixed_summary(sim, duration, fall_angle, steer_limit, events, command_timeout):
    """simulate_summary's run through the node's loop (the final state as q and u)."""
    from bicycle_sim.dynamics import names
    from bicycle_sim.dynamics.backend import stop_reason
    from bicycle_sim.interface import settings as st
    from bicycle_sim.loop.clock import rate_of_step
    from bicycle_sim.loop.simulation import SimulationLoop

    dt = sim.dt
    rate = rate_of_step(dt)
    sample = max(1, int(round(SAMPLE_PERIOD / dt)))
    settings = dict(st.defaults(), rate_hz=rate, publish_rate_hz=rate / sample,
                    fall_angle=fall_angle, steer_limit=steer_limit,
                    command_timeout=command_timeout or 0.0)
    loop = SimulationLoop(sim, settings, events=events, reset=False)
    n_total = int(round(duration / dt))
    e0 = sim.energy()
    stats = {'roll': 0.0, 'steer': 0.0, 'hol': 0.0, 'nh': 0.0, 'distance': 0.0,
             'last': (sim.q[names.X], sim.q[names.Y]), 'energy': 0.0}

    def on_sample(*_):
        q = sim.q
        stats['roll'] = max(stats['roll'], abs(q[names.ROLL]))
        stats['steer'] = max(stats['steer'], abs(q[names.STEER]))
        x, y = q[names.X], q[names.Y]
        stats['distance'] += math.hypot(x - stats['last'][0], y - stats['last'][1])
        stats['last'] = (x, y)
        hol, nh = sim.constraint_residuals()
        stats['hol'], stats['nh'] = max(stats['hol'], hol), max(stats['nh'], nh)
        stats['energy'] = max(stats['energy'], abs(sim.energy() - e0) / abs(e0))

    loop.on_publish = loop.on_fall = loop.on_diverge = on_sample
    start = time.perf_counter()
    while sim.steps < n_total and loop.running:
        loop.tick(min(n_total - sim.steps, loop.ticks_to_publication()))
    wall = time.perf_counter() - start
    fell = loop.fallen or loop.diverged
    return {
        'duration_s': sim.time, 'steps': sim.steps, 'wall_s': wall,
        'real_time_factor': sim.time / wall if wall > 0 else math.inf,
        'backend': sim.backend, 'q': sim.q, 'u': sim.u,
        'max_abs_roll_rad': stats['roll'], 'max_abs_steer_rad': stats['steer'],
        'distance_m': stats['distance'],
        'energy_relative_change': (sim.energy() - e0) / abs(e0),
        'max_holonomic_residual_m': stats['hol'],
        'max_nonholonomic_residual_m_s': stats['nh'],
        'fell': fell,
        'fall_time_s': sim.time if fell else None,
        'fall_reason': (loop.fall_reason if loop.fallen else stop_reason(loop.error)
                        if loop.diverged else None),
        'error': None if loop.error is None else str(loop.error),
        'max_abs_energy_relative_change': stats['energy'],
    }


def _adaptive_summary(sim, duration, fall_angle, steer_limit, rtol):
    """simulate_summary with integrator 'adaptive' (the same keys, and 'integrator')."""
    import numpy as np

    from bicycle_sim.dynamics import adaptive, names
    from bicycle_sim.dynamics.backend import stop_reason
    from bicycle_sim.errors import IntegrationError
    n = max(1, int(math.ceil(duration / SAMPLE_PERIOD - 1e-9)))
    times = np.minimum(np.arange(1, n + 1) * SAMPLE_PERIOD, duration)
    e0, q_last, end = sim.energy(), sim.q, None
    s = dict(roll=abs(q_last[names.ROLL]), steer=abs(q_last[names.STEER]), hol=0.0, nh=0.0,
             distance=0.0, energy=0.0, steps=0, reason=None, error=None)
    per_batch = max(1, int(round(ADAPTIVE_BATCH / SAMPLE_PERIOD)))
    start = time.perf_counter()
    for k in range(0, n, per_batch):
        try:
            result = adaptive.advance(sim, times=times[k:k + per_batch], rtol=rtol)
            samples = zip(times[k:k + per_batch], result.q, result.u)
            s['steps'] += result.steps
        except IntegrationError as exc:   # the samples before the failure, then stopped
            s.update(reason=stop_reason(exc), error=str(exc))
            samples = zip(times[k:k + per_batch], *exc.partial)
        for t, q, u in samples:
            s['roll'], s['steer'] = (max(s['roll'], abs(q[names.ROLL])),
                                     max(s['steer'], abs(q[names.STEER])))
            s['distance'] += math.hypot(q[names.X] - q_last[names.X], q[names.Y] - q_last[names.Y])
            hol, nh = sim.constraint_residuals(q, u)
            s['hol'], s['nh'] = max(s['hol'], hol), max(s['nh'], nh)
            s['energy'] = max(s['energy'], abs(sim.energy(q, u) - e0) / abs(e0))
            q_last = q
            if abs(q[names.ROLL]) > fall_angle or abs(q[names.STEER]) > steer_limit:
                s['reason'] = 'roll' if abs(q[names.ROLL]) > fall_angle else 'steer'
                s['error'] = None   # a fall before any failure after it
                end = (t, q, u)
                break
        if end or s['reason']:
            break
    wall = time.perf_counter() - start
    t_end, q, u = end or (sim.time, sim.q, sim.u)
    return {'duration_s': t_end, 'steps': s['steps'], 'wall_s': wall,
            'real_time_factor': t_end / wall if wall > 0 else math.inf,
            'backend': sim.backend, 'q': q, 'u': u, 'max_abs_roll_rad': s['roll'],
            'max_abs_steer_rad': s['steer'], 'distance_m': s['distance'],
            'energy_relative_change': (sim.energy(q, u) - e0) / abs(e0),
            'max_holonomic_residual_m': s['hol'], 'max_nonholonomic_residual_m_s': s['nh'],
            'fell': s['reason'] is not None,
            'fall_time_s': t_end if s['reason'] is not None else None,
            'fall_reason': s['reason'], 'error': s['error'],
            'max_abs_energy_relative_change': s['energy'], 'integrator': 'adaptive'}


def format_summary(s):
    """Human-readable text of a :func:`simulate_summary` result (in its ``signs``)."""
    from bicycle_sim.dynamics.backend import FALL_REASONS
    from bicycle_sim.interface import conventions as rc
    signs = s.get('signs', 'rep103')
    names = rc.state_names(signs)
    f = s['final']
    x, y, yaw, roll, steer = (f[names[i]] for i in (0, 1, 2, 3, 6))
    where = {'model': 'model signs, Moore 2012: y, yaw, steer positive to the right',
             'rep103': 'REP-103 signs: y, yaw, steer positive to the left'}[signs]
    fell = 'fell: no'
    if s['fell']:
        reason = FALL_REASONS.get(s.get('fall_reason'), s.get('fall_reason'))
        error = f": {s['error']}" if s.get('error') and s['fall_reason'] == 'diverged' else ''
        fell = f"fell: at t = {s['fall_time_s']:.3f} s ({s.get('fall_reason')}: {reason}{error})"
    lines = [
        f"simulated {s['duration_s']:.3f} s in {s['steps']} "
        f"{'adaptive ' if s.get('integrator') == 'adaptive' else ''}steps ({s['backend']} model), "
        f"wall time {s['wall_s']:.3f} s, {s['real_time_factor']:.0f}x real time",
        f'final ({where}): x = {x:.4f} m, y = {y:.4f} m, yaw = {yaw:.5f} rad, '
        f'roll = {roll:.3e} rad, steer = {steer:.3e} rad, '
        f"speed = {s['final_speed_m_s']:.4f} m/s",
        f"distance travelled {s['distance_m']:.4f} m; max |roll| {s['max_abs_roll_rad']:.5f} "
        f"rad, max |steer| {s['max_abs_steer_rad']:.5f} rad",
        f"energy change {s['energy_relative_change']:.2e} (relative"
        f"{'; torques acted' if s.get('torques') else ''}); max constraint "
        f"residuals: holonomic {s['max_holonomic_residual_m']:.1e} m, nonholonomic "
        f"{s['max_nonholonomic_residual_m_s']:.1e} m/s",
        fell,
    ]
    return '\n'.join(lines)


def add_parser(subparsers):
    """Register the verb."""
    sim = subparsers.add_parser('simulate', help='headless simulation (no ROS graph); initial '
                                'conditions in REP-103 signs, as the node parameters')
    sim.add_argument('--duration', type=_duration, default=10.0,
                     help=f'[s], at most {MAX_DURATION:g} (10)')
    sim.add_argument('--dt', type=bounded_float(*DT_RANGE, ' s'), default=0.001,
                     help=f'step [s], {DT_RANGE[0]:g} to {DT_RANGE[1]:g} (0.001)')
    add_bicycle_argument(sim)
    sim.add_argument('--speed', type=finite_float, default=4.6, help='[m/s] (4.6)')
    sim.add_argument('--roll-rate', type=finite_float, default=0.5,
                     help='[rad/s], positive leaning right (0.5)')
    sim.add_argument('--roll', type=finite_float, default=0.0,
                     help='[rad], positive leaning right (0)')
    sim.add_argument('--steer', type=finite_float, default=0.0,
                     help='[rad], positive steering left (REP-103, as every input) (0)')
    sim.add_argument('--steer-rate', type=finite_float, default=0.0,
                     help='[rad/s], positive steering left (0)')
    sim.add_argument('--fall-angle', type=positive_float, default=math.pi / 4,
                     help='|roll| beyond this ends the run as a fall [rad] (pi/4)')
    sim.add_argument('--steer-limit', type=bounded_float(0.01, math.pi, ' rad'), default=1.4,
                     help='|steer| beyond this ends the run as a fall [rad], 0.01 to pi: the '
                     'rolling constraints are singular at pi/2 (1.4)')
    sim.add_argument('--output', metavar='RUN.mcap',
                     help="record the node's topics to this MCAP file (not overwritten "
                     'unless --force)')
    add_force_argument(sim)
    sim.add_argument('--torques', metavar='FILE.csv',
                     help='torque schedule: columns time [s] and some of roll_torque, '
                     'rear_wheel_torque, steer_torque [N m, REP-103 signs, as the command '
                     'topics]; each value holds until the next in its column (an empty cell '
                     'keeps it) or to the end of the run')
    sim.add_argument('--command-timeout', type=bounded_float(0.0, 3600.0, ' s'), default=None,
                     metavar='S', help='with --torques: a value counts as zero S s after its '
                     'time unless the next comes first, as live commands on the node (default '
                     '0: values hold)')
    sim.add_argument('--signs', choices=('rep103', 'model'), default=None,
                     help='signs of the printed summary: rep103 (the default, as the inputs '
                     'and every topic: y, yaw, steer positive to the left) or model (Moore '
                     '2012, positive to the right); a recording (--output) is always REP-103')
    sim.add_argument('--publish-rate', type=positive_float, default=100.0,
                     help='with --output: rate [Hz] of the recorded state topics (100)')
    sim.add_argument('--integrator', choices=INTEGRATORS, default='fixed',
                     help='fixed: RK4 steps of --dt through the loop of the node, falls detected '
                     'at every step (the default; the one for --torques); adaptive: DOP853 at '
                     '--rtol, faster and more accurate, falls detected at the samples (the '
                     f'summary every {SAMPLE_PERIOD:g} s, --output at the publication rate)')
    sim.add_argument('--rtol', type=bounded_float(1e-13, 1e-2, ''), default=1e-12,
                     help='with --integrator adaptive: relative tolerance, 1e-13 to 1e-2 '
                     '(1e-12, atol 1e-12: the samples within about 2e-11 of the exact motion)')
    sim.add_argument('--sensors', action='store_true',
                     help='with --output: also record the simulated IMU and encoders (imu, '
                     "sensors/joint_states) with the node's default noise, rates and latency")
    sim.add_argument('--quiet', action='store_true', help='no progress bar')
    sim.set_defaults(func=run)
    return sim


def run(args):
    """Simulate; print the summary or what was recorded."""
    if args.integrator == 'adaptive' and args.torques:
        raise ValueError('--integrator adaptive integrates torque-free runs: use --integrator '
                         'fixed with --torques (commands are applied at fixed steps)')
    if args.command_timeout is not None and not args.torques:
        raise ValueError('--command-timeout applies to the values of a --torques schedule')
    if args.output:
        if args.signs:
            raise ValueError('--signs sets the signs of the printed summary; a recording '
                             '(--output) is in REP-103 signs, as every topic (analyze --signs '
                             'chooses the signs of its analysis)')
        return _record(args)
    if args.sensors:
        raise ValueError('--sensors needs --output (only recorded runs have sensor topics)')
    summary = simulate_summary(duration=args.duration, dt=args.dt, parameters=args.bicycle,
                               speed=args.speed, roll_rate=args.roll_rate, roll=args.roll,
                               steer=args.steer, steer_rate=args.steer_rate,
                               fall_angle=args.fall_angle, steer_limit=args.steer_limit,
                               integrator=args.integrator, rtol=args.rtol,
                               torques=args.torques, command_timeout=args.command_timeout,
                               signs=args.signs or 'rep103')
    print(format_summary(summary))
    return 0


def _record(args):
    check_output(args.output, args.force, inputs=(args.bicycle, args.torques))
    from bicycle_sim.ros import headless   # the ROS message packages, not a node
    rate_hz = 1.0 / args.dt
    if abs(rate_hz - round(rate_hz)) > 1e-9 * rate_hz:
        raise ValueError(f'--dt must be 1/N s for a whole number N with --output, '
                         f'got {args.dt!r}')
    overrides = {'rate_hz': int(round(rate_hz)), 'initial_speed': args.speed,
                 'initial_roll_rate': args.roll_rate, 'initial_roll': args.roll,
                 'initial_steer': args.steer, 'initial_steer_rate': args.steer_rate,
                 'fall_angle': args.fall_angle, 'steer_limit': args.steer_limit,
                 'publish_rate_hz': args.publish_rate, 'sensors': args.sensors}
    if args.command_timeout is not None:
        overrides['command_timeout'] = args.command_timeout
    if args.bicycle:
        overrides['bicycle'] = args.bicycle
    # --force: record beside the old file and replace it only when the run is recorded
    target = args.output
    if os.path.isfile(target):
        head, tail = os.path.split(target)
        target = os.path.join(head, f'.{tail}.{os.getpid()}.partial.mcap')
    try:
        result = headless.simulate_to_mcap(target, args.duration, overrides, args.torques,
                                           progress=sys.stderr.isatty() and not args.quiet,
                                           integrator=args.integrator, rtol=args.rtol)
        if target != args.output:
            os.replace(target, args.output)
    finally:
        if target != args.output and os.path.exists(target):
            os.unlink(target)
    fell = (f', fell at {result["fall_time_s"]:.3f} s ({result.get("fall_reason")})'
            if result['fell'] else '')
    print(f"wrote {args.output}: {result['duration_s']:.3f} s simulated, "
          f"{result['messages']} messages{fell}")
    return 0
