"""Benchmark of the Simulator core (``make bench``), with the seed's pipeline as the baseline.

Prints, in one run:
- cost of the generated expressions one state derivative needs, of a whole derivative
  (pitch by Newton, dependent speeds, projection) and of one RK4 step;
- the real-time factor of a 10 s headless run at 1 kHz, stepped in one call and stepped one
  call per step (as the ROS node does);
- the same 10 s scenario through the seed's pipeline (PyDy System.integrate with its cython
  right-hand side, LSODA with default tolerances) as the baseline, and the ratio;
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


def bench_seed(duration=10.0, rate_hz=1000.0, repeats=5):
    """The seed's own pipeline on the same scenario (see benchmarks/seed_pipeline.py)."""
    import seed_pipeline
    system, info = seed_pipeline.build_seed_system()
    timing = seed_pipeline.time_seed_integration(system, duration=duration, rate_hz=rate_hz,
                                                 repeats=repeats)
    return info, timing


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
        info, seed = bench_seed(repeats=args.repeats)
        print('baseline: the seed pipeline (PyDy System.integrate, cython RHS, LSODA):')
        print(f"  derivation {info['derivation_s']:.1f} s, code generation + compile "
              f"{info['generation_s']:.1f} s")
        print(f"  integrate() 10 s with 1 kHz output {seed['seconds'] * 1e3:8.2f} ms  "
              f"real-time factor {seed['real_time_factor']:7.0f}x  "
              f"({seed.get('n_rhs_evals', '?')} RHS evaluations)")
        ratio = seed['seconds'] / head['batch_s']
        print(f'  ratio seed time / bicycle_sim time: {ratio:.2f} '
              '(bicycle_sim: fixed 1 ms RK4 steps, 40000 derivatives, exact constraints; '
              'seed: adaptive steps, Baumgarte-stabilised)')
        # Physical agreement of the two at 10 s (roll and steer; the seed's x, y are wrong).
        final = dict(zip(seed['state_names'], seed['final_state']))
        q = head['final_q']
        print(f"  at 10 s: roll seed {final['q4']:+.9f} ours {q[3]:+.9f}; "
              f"steer seed {final['q7']:+.9f} ours {q[6]:+.9f}; "
              f"x seed {final['q1']:.4f} m (constant-speed defect) ours {q[0]:.4f} m")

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
