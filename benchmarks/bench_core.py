"""Benchmark of the Simulator core (``make bench``), with the seed's pipeline as the baseline.

Prints, in one run:
- cost of the generated expressions one state derivative needs, of a whole derivative
  (pitch by Newton, dependent speeds, projection) and of one RK4 step;
- the real-time factor of a 10 s headless run at 1 kHz, stepped in one call and stepped one
  call per step (as the ROS node does);
- accuracy against time over the same 10 s scenario: the seed's pipeline (PyDy
  System.integrate with its cython right-hand side, LSODA) as the baseline, from the consistent
  initial state its constraints require (u1 = 0; how far the seed as written, u1 = 4.6 m/s,
  departs is printed), at its default and tighter tolerances; Simulator.integrate and
  Simulator.trajectory (DOP853) at several rtol; fixed RK4 at 1 ms and 10 ms; all against one
  tight reference (trajectory at rtol 1e-13, checked against RK4 at 0.25 ms), and the goal
  ratios (the seed's time over bicycle_sim's at equal accuracy, 1e-9 and 1e-12);
- the cold build time of the generated-code cache and the warm start-up time of a fresh process.

Times are best of several repeats (perf_counter); ratios are against the baseline measured in
this same process.
"""

import argparse
import math
import os
import pathlib
import subprocess
import sys
import tempfile
import time

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

from bicycle_sim import Simulator  # noqa: E402

#: The seed's initial u1 [m/s] (benchmarks/seed_pipeline.py INITIAL_SPEED).
INITIAL_U1 = 4.6


def best_of(repeats, func):
    """Return the smallest wall time [s] of ``repeats`` calls of func()."""
    best = math.inf
    for _ in range(repeats):
        start = time.perf_counter()
        func()
        best = min(best, time.perf_counter() - start)
    return best


def bench_costs(repeats=5, n=20000):
    """Per-call costs [us] of the expressions, the derivative and an RK4 step."""
    sim = Simulator()
    sim.reset(speed=4.6, roll_rate=0.5)
    backend = sim._backend
    y = sim._y.copy()
    T = np.zeros(3)
    expr = best_of(repeats, lambda: backend.repeat(0, y, T, n)) / n * 1e6
    deriv = best_of(repeats, lambda: backend.repeat(1, y, T, n)) / n * 1e6

    def run():
        sim.reset(speed=4.6, roll_rate=0.5)
        sim.step(n)
    step = best_of(repeats, run) / n * 1e6
    return {'expressions_us': expr, 'derivative_us': deriv, 'step_us': step}


def bench_headless(duration=10.0, rate_hz=1000.0, repeats=5):
    """Real-time factors of the seed scenario: one step() call, and one call per step."""
    sim = Simulator(dt=1.0 / rate_hz)
    n = int(round(duration * rate_hz))

    def batch():
        sim.reset(speed=4.6, roll_rate=0.5)
        sim.step(n)

    def per_step():
        sim.reset(speed=4.6, roll_rate=0.5)
        for _ in range(n):
            sim.step(1)
    t_batch = best_of(repeats, batch)
    final = sim.q
    t_single = best_of(max(1, repeats // 2), per_step)
    return {'batch_s': t_batch, 'batch_rtf': duration / t_batch, 'per_step_s': t_single,
            'per_step_rtf': duration / t_single, 'final_q': final}


def bench_seed(repeats=5):
    """The seed's own pipeline, built (see benchmarks/seed_pipeline.py); its build times."""
    import seed_pipeline
    system, info = seed_pipeline.build_seed_system()
    print("the seed's pipeline: derivation "
          f"{info['derivation_s']:.1f} s, code generation + compile {info['generation_s']:.1f} s")
    return system, info


# ----------------------------------------------------------------------------------------
# accuracy against time: the adaptive integrator, fixed RK4 and the seed's pipeline

#: The seed's states that mean what the project's do (its q1, q2, u1, u2 do not: the seed's
#: dn stays put), in the seed's names; q6, q8 the seed does not integrate.
COMPARED = ('q3', 'q4', 'q5', 'q7', 'u3', 'u4', 'u5', 'u6', 'u7', 'u8')
_Q_INDEX = {f'q{i + 1}': ('q', i) for i in range(8)}
_Q_INDEX.update({f'u{i + 1}': ('u', i) for i in range(8)})


def ours_compared(q, u):
    """The COMPARED columns of the project's (n, 8) q and u."""
    return np.column_stack([(q if _Q_INDEX[k][0] == 'q' else u)[:, _Q_INDEX[k][1]]
                            for k in COMPARED])


def seed_compared(timing):
    """The COMPARED columns of a seed trajectory (time_seed_integration's result)."""
    names = list(timing['state_names'])
    return timing['trajectory'][:, [names.index(k) for k in COMPARED]]


def max_error(states, reference):
    """Largest absolute difference over every sample and compared state."""
    return float(np.max(np.abs(states - reference)))


def reference_run(times):
    """The tight reference on the grid: adaptive at rtol 1e-13, atol 1e-15; and its
    difference from fixed RK4 at 0.25 ms (an independent check)."""
    sim = Simulator()
    sim.reset(speed=4.6, roll_rate=0.5)
    ref = ours_compared(*sim.trajectory(times, rtol=1e-13, atol=1e-15))
    rk4 = Simulator(dt=0.00025)
    rk4.reset(speed=4.6, roll_rate=0.5)
    per = int(round((times[1] - times[0]) / rk4.dt))
    q, u = [rk4.q], [rk4.u]
    for _ in times[1:]:
        rk4.step(per)
        q.append(rk4.q)
        u.append(rk4.u)
    return ref, max_error(ours_compared(np.array(q), np.array(u)), ref)


def bench_adaptive(times, ref, repeats=5, rtols=(1e-8, 1e-9, 1e-10, 1e-11, 1e-12)):
    """integrate(10) and trajectory(times) at each rtol (atol = rtol / 100): best wall times,
    steps, evaluations, the error of trajectory on the grid and of integrate at the end."""
    sim = Simulator()
    rows = []
    for rtol in rtols:
        atol = rtol * 1e-2
        sim.reset(speed=4.6, roll_rate=0.5)
        error = max_error(ours_compared(*sim.trajectory(times, rtol=rtol, atol=atol)), ref)
        sim.reset(speed=4.6, roll_rate=0.5)
        result = sim.integrate(times[-1], rtol=rtol, atol=atol)
        final = max_error(ours_compared(sim.q[None], sim.u[None]), ref[-1:])

        def integrate():
            sim.reset(speed=4.6, roll_rate=0.5)
            sim.integrate(times[-1], rtol=rtol, atol=atol)

        def trajectory(grid):
            sim.reset(speed=4.6, roll_rate=0.5)
            sim.trajectory(grid, rtol=rtol, atol=atol)
        sim.reset(speed=4.6, roll_rate=0.5)
        error_100 = max_error(ours_compared(*sim.trajectory(times[::10], rtol=rtol, atol=atol)),
                              ref[::10])
        rows.append({'rtol': rtol, 'error': error, 'final_error': final, 'steps': result.steps,
                     'evaluations': result.evaluations, 'error_100': error_100,
                     'integrate_s': best_of(repeats, integrate),
                     'trajectory_s': best_of(repeats, lambda: trajectory(times)),
                     'trajectory_100_s': best_of(repeats, lambda: trajectory(times[::10]))})
    return rows


def bench_fixed(times, ref, repeats=5):
    """Fixed RK4 at 1 ms and 10 ms: wall time of step(n) over the span, error on the grid
    (at 10 ms on its every tenth sample, where it has states)."""
    rows = []
    for dt in (0.001, 0.01):
        sim = Simulator(dt=dt)
        every = int(round(dt / (times[1] - times[0])))
        sim.reset(speed=4.6, roll_rate=0.5)
        q, u = [sim.q], [sim.u]
        for _ in times[every::every]:
            sim.step(1)
            q.append(sim.q)
            u.append(sim.u)
        error = max_error(ours_compared(np.array(q), np.array(u)), ref[::every])
        n = int(round(times[-1] / dt))

        def run():
            sim.reset(speed=4.6, roll_rate=0.5)
            sim.step(n)
        rows.append({'dt': dt, 'error': error, 'seconds': best_of(repeats, run)})
    return rows


def bench_seed_accuracy(system, info, ref, repeats=5,
                        tolerances=(None, 1e-9, 1e-10, 1e-11, 1e-12, 1e-13)):
    """The seed's equations from its consistent state (u1 = 0) at each tolerance (rtol = atol;
    None: odeint's defaults), and the seed as written (u1 = 4.6 m/s) against that."""
    import seed_pipeline
    written = seed_pipeline.time_seed_integration(system, repeats=1)
    system.initial_conditions = seed_pipeline.consistent_initial_conditions(system, info)
    rows = []
    for tol in tolerances:
        kwargs = {} if tol is None else {'rtol': tol, 'atol': tol}
        timing = seed_pipeline.time_seed_integration(system, repeats=repeats, **kwargs)
        states = seed_compared(timing)
        rows.append({'tol': tol, 'seconds': timing['seconds'], 'rhs': timing['n_rhs_evals'],
                     'error': max_error(states, ref),
                     'final_error': max_error(states[-1:], ref[-1:]),
                     'error_100': max_error(states[::10], ref[::10]), 'timing': timing})
    roll = list(written['state_names']).index('q4')
    departure = float(np.max(np.abs(written['trajectory'][:, roll]
                                    - rows[0]['timing']['trajectory'][:, roll])))
    return rows, written, departure


def cheapest(rows, key, limit, error='error'):
    """The row with the smallest time ``key`` among those with ``error`` <= limit, or None."""
    good = [r for r in rows if r[error] <= limit]
    return min(good, key=lambda r: r[key]) if good else None


def print_accuracy(repeats):
    """The seed scenario over 10 s: the seed's pipeline against integrate and fixed RK4."""
    times = np.linspace(0.0, 10.0, 10001)
    ref, rk4_check = reference_run(times)
    system, info = bench_seed(repeats)
    seed, written, departure = bench_seed_accuracy(system, info, ref, repeats)
    ours = bench_adaptive(times, ref, repeats)
    fixed = bench_fixed(times, ref, repeats)
    print('10 s of the seed scenario; errors: max |difference| of ' + ', '.join(COMPARED)
          + ' from the reference over the 1 kHz samples (grid) and at 10 s (end)')
    print('  reference: trajectory at rtol 1e-13, atol 1e-15; fixed RK4 at 0.25 ms differs '
          f'from it by {rk4_check:.1e}')
    print(f'  the seed as written starts at u1 = {INITIAL_U1} m/s, but its rear no-slip '
          'constraint makes u1 = 0: integrated from that inconsistent state its roll departs')
    print(f'  by up to {departure:.3f} rad within 10 s from the same equations started '
          'consistently (u1 = 0), which the baseline below uses (the seed integrates its')
    print('  dependent speeds with the time derivatives of the constraints, which keep the '
          'initial violation: its rear wheel slides forward at 4.6 m/s throughout)')
    print(f"  the seed's equations (consistent, rtol = atol = 1e-13) differ from the "
          f"reference by {seed[-1]['error']:.1e}")
    print("  baseline: the seed's pipeline (PyDy System.integrate, cython RHS, LSODA), 1 kHz "
          'output')
    for r in seed:
        tol = 'default (1.49e-8)' if r['tol'] is None else f"{r['tol']:.0e}"
        print(f"    rtol = atol {tol:>17}  {r['seconds'] * 1e3:8.2f} ms  error grid "
              f"{r['error']:.1e} end {r['final_error']:.1e}  ({r['rhs']} RHS evaluations)")
    print('  bicycle_sim (DOP853, atol = rtol / 100): integrate(10) (error at the end), '
          'trajectory() at the 1 kHz samples and at 100 Hz (error over them)')
    for r in ours:
        print(f"    rtol {r['rtol']:.0e}  integrate {r['integrate_s'] * 1e3:6.2f} ms  end "
              f"{r['final_error']:.1e}  trajectory 1 kHz {r['trajectory_s'] * 1e3:6.2f} ms "
              f"{r['error']:.1e}, 100 Hz {r['trajectory_100_s'] * 1e3:6.2f} ms "
              f"{r['error_100']:.1e}  ({r['steps']} steps, {r['evaluations']} derivatives)")
    for r in fixed:
        print(f"  fixed RK4 step({int(round(10.0 / r['dt']))}) at {r['dt'] * 1e3:g} ms   "
              f"{r['seconds'] * 1e3:8.2f} ms  error at its steps {r['error']:.1e}")
    for limit in (1e-9, 1e-12):
        for what, key, error in (('integrate', 'integrate_s', 'final_error'),
                                 ('trajectory 1 kHz', 'trajectory_s', 'error'),
                                 ('trajectory 100 Hz', 'trajectory_100_s', 'error_100')):
            print_goal(limit, what, cheapest(seed, 'seconds', limit, error),
                       cheapest(ours, key, limit, error), key, error)


def print_goal(limit, what, s, o, key, error):
    """One goal line: the cheapest seed and bicycle_sim runs within ``limit``."""
    where = {'final_error': 'at the end', 'error': 'over the 1 kHz samples',
             'error_100': 'over the 100 Hz samples'}[error]
    if s is None or o is None:
        who = 'the seed' if s is None else what
        print(f'  goal {what}, to {limit:.0e} {where}: not reached by {who}')
        return
    tol = 'default' if s['tol'] is None else f"{s['tol']:.0e}"
    print(f"  goal {what}, to {limit:.0e} {where}: seed {s['seconds'] * 1e3:.2f} ms (rtol "
          f"{tol}, {s[error]:.1e}), bicycle_sim {o[key] * 1e3:.2f} ms (rtol {o['rtol']:.0e}, "
          f"{o[error]:.1e}): {s['seconds'] / o[key]:.1f}x faster (goal 30x)")


def bench_startup():
    """Cold cache build and warm start-up, each in a fresh process."""
    code = ('import time; t = time.perf_counter(); from bicycle_sim import Simulator; '
            's = Simulator(); s.reset(speed=4.6); s.step(1); '
            'print(time.perf_counter() - t)')
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, BICYCLE_SIM_CACHE_DIR=cache)
        start = time.perf_counter()
        subprocess.run([sys.executable, '-c', code], env=env, check=True,
                       capture_output=True, text=True)
        cold = time.perf_counter() - start
        warm_inside = []
        warm_total = math.inf
        for _ in range(3):
            start = time.perf_counter()
            out = subprocess.run([sys.executable, '-c', code], env=env, check=True,
                                 capture_output=True, text=True).stdout
            warm_total = min(warm_total, time.perf_counter() - start)
            warm_inside.append(float(out.split()[-1]))
    return {'cold_build_s': cold, 'warm_process_s': warm_total,
            'warm_ready_s': min(warm_inside)}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--repeats', type=int, default=5)
    parser.add_argument('--skip-seed', action='store_true', help='no PyDy baseline')
    parser.add_argument('--skip-startup', action='store_true', help='no cold/warm start-up')
    args = parser.parse_args(argv)

    costs = bench_costs(args.repeats)
    print('cost per call (best of %d):' % args.repeats)
    print('  generated expressions of one derivative  '
          f"{costs['expressions_us']:7.3f} us")
    print('  whole derivative (Newton pitch, dependent speeds, projection)'
          f"  {costs['derivative_us']:7.3f} us"
          f"  (+{costs['derivative_us'] - costs['expressions_us']:.3f} us)")
    print(f"  one RK4 step (4 derivatives + final pitch) {costs['step_us']:7.3f} us"
          f"  (+{costs['step_us'] - 4 * costs['expressions_us']:.3f} us over 4 x expressions)")

    head = bench_headless(repeats=args.repeats)
    print('10 s headless run at 1 kHz (benchmark bicycle, 4.6 m/s, roll rate 0.5 rad/s):')
    print(f"  step(10000) in one call   {head['batch_s'] * 1e3:8.2f} ms  "
          f"real-time factor {head['batch_rtf']:7.0f}x")
    print(f"  10000 calls of step(1)    {head['per_step_s'] * 1e3:8.2f} ms  "
          f"real-time factor {head['per_step_rtf']:7.0f}x")

    if not args.skip_seed:
        print_accuracy(args.repeats)

    if not args.skip_startup:
        start = bench_startup()
        print('start-up (fresh process):')
        print('  empty cache: derive, generate, compile and step  '
              f"{start['cold_build_s']:.1f} s  (limit 60 s)")
        print(f"  warm cache: import + ready Simulator {start['warm_ready_s']:.3f} s, whole "
              f"process {start['warm_process_s']:.3f} s  (limit 1.5 s)")
    return 0


if __name__ == '__main__':
    sys.exit(main())
