"""Benchmark of the Gymnasium environments (``make bench``): env-steps per second.

Prints, in one run: the vector environment (``bicycle_sim/BicycleBalance-v0`` through
``gymnasium.make_vec(..., vectorization_mode='vector_entry_point')``, on the batch engine) at
``--envs`` environments (64) with a 10 ms control period (10 simulation steps of 1 ms) and
random actions, with 1 and 2 batch threads, next to the bare batch engine stepping the same
members (the upper bound); the single environment stepping in the same process; and their
ratio.  The goal is 50,000 env-steps per second at 64 environments.  Episodes
end (falls, the time limit) and autoreset as in training; each figure is the best of
``--repeats`` timed runs of ``--steps`` vector steps.
"""

import argparse
import math
import os
import time

import gymnasium
import numpy as np

import bicycle_sim.envs  # noqa: F401 (registers the environment)
from bicycle_sim.envs import ENV_ID

#: The issue's goal [env-steps/s] at 64 environments and a 10 ms control period.
GOAL = 50000


def vector_rate(envs, threads, steps, repeats, seed=0):
    """Best env-steps per second of the vector environment."""
    env = gymnasium.make_vec(ENV_ID, num_envs=envs, vectorization_mode='vector_entry_point',
                             threads=threads)
    rng = np.random.default_rng(seed)
    bound = env.config.action_bounds
    env.reset(seed=seed)
    actions = rng.uniform(-1, 1, (steps, envs, len(bound))) * bound
    best = math.inf
    for _ in range(repeats):
        start = time.perf_counter()
        for k in range(steps):
            env.step(actions[k])
        best = min(best, time.perf_counter() - start)
    env.close()
    return envs * steps / best


def batch_rate(envs, threads, steps, repeats, seed=0):
    """Best member-periods per second of the bare batch engine (the env's upper bound):
    torque-free bicycles at self-stable speeds, so that none falls (a fallen member costs
    nothing)."""
    from bicycle_sim import BatchSimulator
    batch = BatchSimulator(envs, threads=threads)
    rng = np.random.default_rng(seed)
    best = math.inf
    for _ in range(repeats):
        batch.reset(speed=rng.uniform(4.6, 5.6, envs), roll_rate=rng.uniform(-0.5, 0.5, envs))
        start = time.perf_counter()
        for k in range(steps):
            batch.step(10)
        best = min(best, time.perf_counter() - start)
    assert batch.active.all()
    return envs * steps / best


def single_rate(steps, repeats, seed=0):
    """Best env-steps per second of the single environment (reset when an episode ends)."""
    env = gymnasium.make(ENV_ID).unwrapped
    rng = np.random.default_rng(seed)
    bound = env.config.action_bounds
    actions = rng.uniform(-1, 1, (steps, len(bound))) * bound
    best = math.inf
    for _ in range(repeats):
        env.reset(seed=seed)
        start = time.perf_counter()
        for k in range(steps):
            _, _, terminated, truncated, _ = env.step(actions[k])
            if terminated or truncated:
                env.reset()
        best = min(best, time.perf_counter() - start)
    return steps / best


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--envs', type=int, default=64)
    parser.add_argument('--steps', type=int, default=300, help='vector steps per timed run')
    parser.add_argument('--repeats', type=int, default=3)
    args = parser.parse_args(argv)
    load = ', '.join(f'{x:.1f}' for x in os.getloadavg())
    print(f'Gymnasium environments ({ENV_ID}), 10 ms control period, random actions '
          f'(load average {load} on {os.cpu_count()} CPUs)')
    single = single_rate(args.steps * 4, args.repeats)
    print(f'  single env (Simulator):              {single:10,.0f} env-steps/s')
    for threads in (1, 2):
        rate = vector_rate(args.envs, threads, args.steps, args.repeats)
        verdict = 'meets' if rate >= GOAL else 'below'
        bare = batch_rate(args.envs, threads, args.steps, args.repeats)
        print(f'  vector env, {args.envs} envs, {threads} thread(s):   {rate:10,.0f} env-steps/s '
              f'({rate / single:.1f}x the single env; {verdict} the goal of {GOAL:,})')
        print(f'    the bare batch engine, 10 steps a call: {bare:10,.0f} member-periods/s '
              f'(the env takes {100 * (1 - rate / bare):.0f} % of the time on top)')


if __name__ == '__main__':
    main()
