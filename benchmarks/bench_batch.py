"""Benchmark of the batch engine (``make bench``): bicycle-steps per second of BatchSimulator.

Prints, in one run:
- the baseline: one Simulator stepped in one ``step(n)`` call, and ``n`` Simulators stepped one
  after the other (what simulating many bicycles took before the batch engine);
- BatchSimulator at n = 1, 64 and 1024 members on 1 and 2 threads (1 ms RK4 steps, every member
  riding: 4.6 to 5.5 m/s, inside the self-stable speed range, so none falls), with the CPU time
  per bicycle-step and the ratio to the baseline;
- the issue's goal, 300,000 bicycle-steps per second on one core (threads = 1), next to the
  figure measured.

Times are best of several repeats (perf_counter); the baseline is measured in this process.
The machine's other load (2 cores, shared) lowers every figure alike; compare the ratios.
"""

import argparse
import math
import time

import numpy as np

from bicycle_sim import BatchSimulator, Simulator

GOAL = 300_000
#: Bicycle-steps per timed call (about half a second at a few microseconds a step).
WORK = 100_000


class Timer:
    """Best wall time [s] of the calls of one function, with the CPU time [s] of that call;
    ``setup`` runs untimed before each call."""

    def __init__(self, func, setup):
        self.func, self.setup, self.wall, self.cpu = func, setup, math.inf, math.inf

    def __call__(self):
        self.setup()
        cpu, start = time.process_time(), time.perf_counter()
        self.func()
        wall = time.perf_counter() - start
        if wall < self.wall:
            self.wall, self.cpu = wall, time.process_time() - cpu


def interleaved(repeats, *timers):
    """Call the timers in turn ``repeats`` times: the machine's load hits them alike."""
    for _ in range(repeats):
        for timer in timers:
            timer()
    return timers


def _conditions(n):
    """Reset arguments of n riding members."""
    return dict(speed=np.linspace(4.6, 5.5, n), roll_rate=np.linspace(-0.5, 0.5, n))


def simulator_timer(sim):
    """The baseline: one Simulator, WORK steps in one step() call."""
    return Timer(lambda: sim.step(WORK), lambda: sim.reset(speed=4.6, roll_rate=0.5))


def simulators_in_turn_timer(n=64):
    """n Simulators, 10 steps of each in turn (many bicycles before the batch engine)."""
    args = _conditions(n)
    sims = [Simulator() for _ in range(n)]

    def setup():
        for i, s in enumerate(sims):
            s.reset(speed=args['speed'][i], roll_rate=args['roll_rate'][i])

    def many():
        for _ in range(WORK // n // 10):
            for s in sims:
                s.step(10)
    return Timer(many, setup)


def batch_timer(batch):
    """A BatchSimulator's WORK // n steps in one step() call."""
    n = batch.n
    args = _conditions(n)

    def run():
        batch.step(WORK // n)
        if not batch.active.all():
            raise RuntimeError(f'{np.count_nonzero(~batch.active)} of {n} members stopped')
    return Timer(run, lambda: batch.reset(**args))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--repeats', type=int, default=3)
    args = parser.parse_args(argv)
    print('batch engine: bicycle-steps per second, 1 ms RK4 steps (best of '
          f'{args.repeats}, each figure timed in turn with its baseline)')
    # Everything is built first (the library is loaded once, before any timing).
    sim = Simulator()
    batches = {(n, threads): BatchSimulator(n, threads=threads)
               for n in (1, 64, 1024) for threads in (1, 2)}
    base, turn = interleaved(args.repeats, simulator_timer(sim), simulators_in_turn_timer())
    print(f'  baseline Simulator.step({WORK}), one bicycle: {WORK / base.wall:9.0f} /s '
          f'(CPU {base.cpu / WORK * 1e6:.2f} us a step)')
    done = WORK // 64 // 10 * 10 * 64
    print(f'  64 Simulators, step(10) each in turn:     {done / turn.wall:9.0f} /s '
          f'({base.wall / WORK * done / turn.wall:.2f}x the baseline)')
    one_core = (0.0, 0.0, 0.0)
    for (n, threads), engine in batches.items():
        base, batch = interleaved(args.repeats, simulator_timer(sim), batch_timer(engine))
        work = n * (WORK // n)
        rate, cpu_rate = work / batch.wall, work / batch.cpu
        if threads == 1 and rate > one_core[0]:
            one_core = (rate, cpu_rate, WORK / base.wall)
        print(f'  BatchSimulator n={n:<4d} threads={threads}:     {rate:9.0f} /s '
              f'({rate * base.wall / WORK:.2f}x the baseline {WORK / base.wall:.0f} /s; '
              f'CPU {1e6 / cpu_rate:.2f} us a step)')
    rate, cpu_rate, baseline = one_core
    print(f'  goal >= {GOAL} bicycle-steps/s on one core: {rate:.0f} /s wall, {cpu_rate:.0f} '
          f'/s of CPU time ({"met" if rate >= GOAL else "not met"}); baseline {baseline:.0f} /s')


if __name__ == '__main__':
    main()
