"""Benchmark: sweep throughput on 2 local Dask workers against the same runs in one process.

The sweep: ``--runs`` (default 48) uncontrolled runs of the benchmark bicycle at self-stable
speeds (4.4 to 5.9 m/s, so none falls early), ``--duration`` (default 20) s of simulated time
each, at 1 kHz.  Timed with the wall clock, each writing its Parquet file:

1. baseline: ``run_sweep(..., workers=0)``, every run in this process, one after another;
2. ``run_sweep(..., workers=2)``: a ``LocalCluster`` of 2 worker processes with one thread
   each, started and closed inside the timing (as ``bicycle_sim sweep`` does);
3. the cluster's start and close alone (what 2 includes besides the runs);
4. from Dask's task stream of the same runs on a new cluster: the fraction of the time the 2
   workers computed, and the mean time of a task (against a run in one process: more means
   the cores were shared with other processes).

Prints runs per second of each (the best of ``--repeats`` timings, default 2, interleaved) and
the speed-up of 2 over 1; on this 2-core machine the bound is 2, reached only when nothing
else runs.  The rows of 1 and 2 are checked to be equal.

Usage: ``python benchmarks/bench_sweep.py [--runs 48] [--duration 20] [--repeats 2]
[--json out]``.
"""

import argparse
import json
import logging
import math
from pathlib import Path
import sys
import tempfile
import time

from bicycle_sim.sweep import expand, load_spec, read_results, run_sweep


def spec(runs, duration):
    """A sweep of ``runs`` runs: speeds x initial roll rates (6 rates)."""
    speeds = [4.4 + 1.5 * i / max(runs // 6 - 1, 1) for i in range(max(runs // 6, 1))]
    return load_spec({'bicycle': 'benchmark', 'duration': float(duration),
                      'grid': {'speed': speeds,
                               'initial_roll_rate': [-0.3, -0.2, -0.1, 0.1, 0.2, 0.3]}})


def timed(function):
    start = time.perf_counter()
    value = function()
    return time.perf_counter() - start, value


def utilisation(runs):
    """(busy fraction of the 2 workers, mean task compute time [s]) from Dask's task stream."""
    from distributed import as_completed, Client, get_task_stream, LocalCluster
    from bicycle_sim.sweep import simulate_run
    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                           dashboard_address=None, silence_logs=logging.ERROR)
    client = Client(cluster)
    try:
        start = time.time()
        with get_task_stream(client) as stream:
            futures = [client.submit(simulate_run, run, key=f'bench-{run["run_id"]}')
                       for run in runs]
            for future in as_completed(futures):
                future.result()
        wall = time.time() - start
        spans = [s['stop'] - s['start'] for t in stream.data for s in t['startstops']
                 if s['action'] == 'compute']
    finally:
        client.close()
        cluster.close()
    return sum(spans) / (2 * wall), sum(spans) / len(spans)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--runs', type=int, default=48)
    parser.add_argument('--duration', type=float, default=20.0)
    parser.add_argument('--repeats', type=int, default=2,
                        help='best of this many timings of each (the machine is shared)')
    parser.add_argument('--json', default=None)
    args = parser.parse_args(argv)
    sweep = spec(args.runs, args.duration)
    count = len(expand(sweep))
    from distributed import Client, LocalCluster
    with tempfile.TemporaryDirectory() as tmp:
        one = Path(tmp) / 'one.parquet'
        two = Path(tmp) / 'two.parquet'
        serial = parallel = math.inf
        for _ in range(args.repeats):
            serial = min(serial, timed(lambda: run_sweep(sweep, one, workers=0, force=True,
                                                         progress=None))[0])
            parallel = min(parallel, timed(lambda: run_sweep(sweep, two, workers=2, force=True,
                                                             progress=None))[0])

        def start_and_close():
            cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                   dashboard_address=None, silence_logs=logging.ERROR)
            Client(cluster).close()
            cluster.close()

        overhead, _ = timed(start_and_close)
        busy, task = utilisation(expand(sweep))
        a, b = read_results(one)[0], read_results(two)[0]
        equal = a.equals(b)
    result = {'runs': count, 'duration_s': args.duration,
              'serial_runs_per_s': count / serial, 'dask_2_runs_per_s': count / parallel,
              'speedup': serial / parallel, 'cluster_start_close_s': overhead,
              'serial_s': serial, 'dask_2_s': parallel, 'rows_equal': bool(equal),
              'worker_busy_fraction': busy, 'mean_task_s': task, 'mean_run_s': serial / count}
    print(f'sweep of {count} runs x {args.duration:g} s simulated (1 kHz):')
    print(f'  one process (baseline): {serial:6.2f} s  {count / serial:6.2f} runs/s')
    print(f'  LocalCluster 2 workers: {parallel:6.2f} s  {count / parallel:6.2f} runs/s '
          f'(speed-up {serial / parallel:.2f}; bound 2 on 2 cores)')
    print(f'  of which cluster start and close: {overhead:.2f} s')
    print(f'  the workers computed {100 * busy:.0f} % of the time from the first submission to '
          f'the last result;\n  a task took {task:.3f} s, a run in one process '
          f'{serial / count:.3f} s (more: the cores were shared)')
    print(f'  rows equal: {equal}')
    if args.json:
        Path(args.json).write_text(json.dumps(result, indent=2))
    return 0 if equal else 1


if __name__ == '__main__':
    sys.exit(main())
