"""The ``bicycle_sim`` command: generate, simulate, analyze, replay, play, eig, demo.

The verbs only parse arguments and delegate to plain functions that tests call directly.
"""

import argparse
import math
import sys
import time


def finite_float(text):
    """Argparse type: a finite real number."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f'{text!r} is not a number') from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f'{text!r} is not finite')
    return value


def positive_float(text):
    """Argparse type: a finite number > 0."""
    value = finite_float(text)
    if value <= 0:
        raise argparse.ArgumentTypeError(f'{text!r} is not > 0')
    return value


def simulate_summary(duration=10.0, dt=0.001, parameters=None, speed=4.6, roll_rate=0.5,
                     roll=0.0, steer=0.0, steer_rate=0.0, fall_angle=math.pi / 4):
    """Run a torque-free headless simulation; return a dict summarising it.

    The run ends early when |roll| exceeds fall_angle [rad] (a fall) or the model cannot be
    evaluated any more.

    Initial conditions in the model's (Moore) signs.
    Keys: duration_s, steps, wall_s, real_time_factor, backend, final (state by name),
    max_abs_roll_rad, max_abs_steer_rad, distance_m, energy_relative_change,
    max_holonomic_residual_m, max_nonholonomic_residual_m_s, fell, fall_time_s.
    """
    from bicycle_sim.dynamics.simulator import Simulator
    from bicycle_sim.errors import IntegrationError

    sim = Simulator(parameters, dt=dt)
    sim.reset(speed=speed, roll_rate=roll_rate, roll=roll, steer=steer, steer_rate=steer_rate)
    n_total = int(round(duration / dt))
    chunk = max(1, int(round(0.01 / dt)))   # sample every 10 ms
    e0 = sim.energy()
    max_roll = max_steer = max_hol = max_nh = distance = 0.0
    fall_time = None
    x_prev, y_prev = sim.q[0], sim.q[1]
    wall = 0.0
    done = 0
    while done < n_total:
        n = min(chunk, n_total - done)
        start = time.perf_counter()
        try:
            sim.step(n)
        except IntegrationError:
            fall_time = sim.time
            break
        wall += time.perf_counter() - start
        done += n
        q = sim.q
        max_roll = max(max_roll, abs(q[3]))
        max_steer = max(max_steer, abs(q[6]))
        distance += math.hypot(q[0] - x_prev, q[1] - y_prev)
        x_prev, y_prev = q[0], q[1]
        hol, nh = sim.constraint_residuals()
        max_hol, max_nh = max(max_hol, hol), max(max_nh, nh)
        if abs(q[3]) > fall_angle:
            fall_time = sim.time
            break
    return {
        'duration_s': sim.time,
        'steps': sim.steps,
        'wall_s': wall,
        'real_time_factor': sim.time / wall if wall > 0 else math.inf,
        'backend': sim.backend,
        'final': sim.state,
        'max_abs_roll_rad': max_roll,
        'max_abs_steer_rad': max_steer,
        'distance_m': distance,
        'energy_relative_change': (sim.energy() - e0) / abs(e0),
        'max_holonomic_residual_m': max_hol,
        'max_nonholonomic_residual_m_s': max_nh,
        'fell': fall_time is not None,
        'fall_time_s': fall_time,
    }


def format_summary(s):
    """Human-readable text of a :func:`simulate_summary` result."""
    f = s['final']
    lines = [
        f"simulated {s['duration_s']:.3f} s in {s['steps']} steps ({s['backend']} model), "
        f"wall time {s['wall_s']:.3f} s, {s['real_time_factor']:.0f}x real time",
        f"final: x = {f['x']:.4f} m, y = {f['y']:.4f} m, yaw = {f['yaw']:.5f} rad, "
        f"roll = {f['roll']:.3e} rad, steer = {f['steer']:.3e} rad, "
        f"speed = {math.hypot(f['x_rate'], f['y_rate']):.4f} m/s",
        f"distance travelled {s['distance_m']:.4f} m; max |roll| {s['max_abs_roll_rad']:.5f} "
        f"rad, max |steer| {s['max_abs_steer_rad']:.5f} rad",
        f"energy change {s['energy_relative_change']:.2e} (relative); max constraint "
        f"residuals: holonomic {s['max_holonomic_residual_m']:.1e} m, nonholonomic "
        f"{s['max_nonholonomic_residual_m_s']:.1e} m/s",
        f"fell: at t = {s['fall_time_s']:.3f} s" if s['fell'] else 'fell: no',
    ]
    return '\n'.join(lines)


def _cmd_generate(args):
    from bicycle_sim.dynamics import codegen
    start = time.perf_counter()
    directory, lib = codegen.generate(verbose=True)
    print(f'model code cache ready in {time.perf_counter() - start:.1f} s: {directory}')
    if lib is None:
        print('no C compiler found: only the pure-NumPy model is available')
    else:
        print(f'compiled library: {lib}')
    return 0


def _cmd_simulate(args):
    from bicycle_sim.interface import conventions as rc
    if args.output:
        from bicycle_sim.ros import headless
        rate_hz = 1.0 / args.dt
        if abs(rate_hz - round(rate_hz)) > 1e-9 * rate_hz:
            raise ValueError(f'--dt must be 1/N s for a whole number N with --output, '
                             f'got {args.dt!r}')
        overrides = {'rate_hz': int(round(rate_hz)), 'initial_speed': args.speed,
                     'initial_roll_rate': args.roll_rate, 'initial_roll': args.roll,
                     'initial_steer': args.steer, 'initial_steer_rate': args.steer_rate,
                     'fall_angle': args.fall_angle, 'publish_rate_hz': args.publish_rate}
        if args.parameters:
            overrides['bicycle'] = args.parameters
        result = headless.simulate_to_mcap(args.output, args.duration, overrides,
                                           args.torques,
                                           progress=sys.stderr.isatty() and not args.quiet)
        fell = f', fell at {result["fall_time_s"]:.3f} s' if result['fell'] else ''
        print(f"wrote {result['output']}: {result['duration_s']:.3f} s simulated, "
              f"{result['messages']} messages{fell}")
        return 0
    if args.torques:
        raise ValueError('--torques needs --output (torques are applied to recorded runs)')
    ic = rc.initial_conditions_to_moore(args.speed, args.roll, args.steer, args.roll_rate,
                                        args.steer_rate, 0.0, 0.0, 0.0)
    summary = simulate_summary(duration=args.duration, dt=args.dt, parameters=args.parameters,
                               speed=ic['speed'], roll_rate=ic['roll_rate'], roll=ic['roll'],
                               steer=ic['steer'], steer_rate=ic['steer_rate'],
                               fall_angle=args.fall_angle)
    print(format_summary(summary))
    return 0


def _load_run(path):
    from bicycle_sim.recording import runs
    return runs.load_run(path)


def _cmd_analyze(args):
    import json

    from bicycle_sim.recording import analysis
    run = _load_run(args.path)
    summary = analysis.summarize(run)
    if args.csv:
        analysis.write_csv(run, args.csv)
    if args.plots:
        analysis.plot(run, args.plots)
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        print(analysis.format_summary(summary))
        if args.plots:
            print(f'plots written to {args.plots}')
    return 0


def _cmd_replay(args):
    import json

    from bicycle_sim.recording import replay
    result = replay.replay(_load_run(args.path))
    if args.json:
        print(json.dumps(result, indent=2))
    else:
        print(f"replayed {result['duration_s']:.3f} s with {result['commands_applied']} "
              f"commands: largest deviation from the {result['samples_compared']} recorded "
              f"states {result['max_state_deviation']:.3e}")
    return 0


#: Verbs with their own argument parsers (they start ROS): verb -> (module, help).
_DELEGATED = {
    'play': ('bicycle_sim.ros.play', 'republish a recording on its topics (needs rclpy)'),
    'demo': ('bicycle_sim.cli.demo', 'the node (and controller) with a recording: make run'),
}


def build_parser():
    """Return the argument parser of the ``bicycle_sim`` command."""
    parser = argparse.ArgumentParser(prog='bicycle_sim', description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest='command', required=True)
    gen = sub.add_parser('generate', help='derive, generate and compile the model code cache')
    gen.set_defaults(func=_cmd_generate)
    sim = sub.add_parser('simulate', help='headless simulation (no ROS graph); initial '
                         'conditions in REP-103 signs, as the node parameters')
    sim.add_argument('--duration', type=positive_float, default=10.0, help='[s] (10)')
    sim.add_argument('--dt', type=positive_float, default=0.001, help='step [s] (0.001)')
    sim.add_argument('--parameters', default=None,
                     help='bicycle parameter file (default: the benchmark bicycle)')
    sim.add_argument('--speed', type=finite_float, default=4.6, help='[m/s] (4.6)')
    sim.add_argument('--roll-rate', type=finite_float, default=0.5, help='[rad/s] (0.5)')
    sim.add_argument('--roll', type=finite_float, default=0.0, help='[rad], + right (0)')
    sim.add_argument('--steer', type=finite_float, default=0.0, help='[rad], + left (0)')
    sim.add_argument('--steer-rate', type=finite_float, default=0.0, help='[rad/s] (0)')
    sim.add_argument('--fall-angle', type=positive_float, default=math.pi / 4,
                     help='|roll| beyond this ends the run as a fall [rad] (pi/4)')
    sim.add_argument('--output', metavar='RUN.mcap',
                     help="record the node's topics to this MCAP file")
    sim.add_argument('--torques', metavar='FILE.csv', help='torque commands: columns time [s], '
                     'roll_torque, rear_wheel_torque, steer_torque [N m, REP-103 signs]')
    sim.add_argument('--publish-rate', type=positive_float, default=100.0,
                     help='with --output: rate [Hz] of the recorded state topics (100)')
    sim.add_argument('--quiet', action='store_true', help='no progress bar')
    sim.set_defaults(func=_cmd_simulate)
    ana = sub.add_parser('analyze', help='summary, plots and CSV of a recorded run')
    ana.add_argument('path', help='RUN.mcap')
    ana.add_argument('--plots', metavar='DIR', help='write states.png, torques.png, track.png')
    ana.add_argument('--csv', metavar='FILE', help='write the state series as CSV')
    ana.add_argument('--json', action='store_true', help='print the summary as JSON')
    ana.set_defaults(func=_cmd_analyze)
    rep = sub.add_parser('replay', help='re-simulate a recorded run and compare')
    rep.add_argument('path', help='RUN.mcap')
    rep.add_argument('--json', action='store_true', help='print the result as JSON')
    rep.set_defaults(func=_cmd_replay)
    for verb, (_, text) in _DELEGATED.items():
        sub.add_parser(verb, help=text + f' (see bicycle_sim {verb} --help)', add_help=False)
    from bicycle_sim.dynamics import stability
    stability.add_eig_parser(sub)
    return parser


def main(argv=None):
    """Entry point of the ``bicycle_sim`` console script."""
    from bicycle_sim.dynamics.parameters import ParameterError
    from bicycle_sim.recording import RecordingError
    argv = sys.argv[1:] if argv is None else list(argv)
    if argv and argv[0] in _DELEGATED:
        import importlib
        return importlib.import_module(_DELEGATED[argv[0]][0]).main(argv[1:])
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except (ParameterError, RecordingError, ValueError, FileNotFoundError) as exc:
        print(f'bicycle_sim {args.command}: error: {exc}', file=sys.stderr)
        return 2


if __name__ == '__main__':
    sys.exit(main())
