"""A sweep on a real Dask cluster on loopback that loses a worker mid-sweep.

A ``dask scheduler`` and two ``dask worker`` processes (one thread each, no nanny, so a killed
worker stays dead) on 127.0.0.1 with free ports; ``bicycle_sim sweep --scheduler`` runs a
36-run sweep (each run 60 s of simulated time, a quarter to half a second), and once some
rows are in the part files one worker is killed with SIGKILL.  The output must hold every run
exactly once, with values equal to the runs made in this process (1e-12; bit-identical is
expected).  Every process is killed in a finally.
"""

import json
import math
from pathlib import Path
import signal
import subprocess
import sys
import time

import pyarrow.parquet as pq
import pytest
import yaml

from bicycle_sim.sweep import expand, load_spec, OUTPUTS, read_results, simulate_run
from bicycle_sim.sweep.output import parts_directory

DASK = str(Path(sys.executable).with_name('dask'))
BICYCLE_SIM = str(Path(sys.executable).with_name('bicycle_sim'))
SPEC = {'bicycle': 'benchmark', 'duration': 60.0,
        'grid': {'speed': [4.6, 4.8, 5.0, 5.2, 5.4, 5.6],
                 'initial_roll_rate': [-0.3, -0.2, -0.1, 0.1, 0.2, 0.3]}}


def wait_for(condition, timeout, what):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        value = condition()
        if value:
            return value
        time.sleep(0.1)
    raise AssertionError(f'timed out after {timeout} s waiting for {what}')


def rows_in_parts(output):
    count = 0
    for path in parts_directory(output).glob('part-*.parquet'):
        try:
            count += pq.read_metadata(path).num_rows
        except OSError:
            pass
    return count


def stop(process):
    if process.poll() is None:
        process.kill()
    process.wait(timeout=30)


@pytest.mark.slow
def test_a_worker_killed_mid_sweep_loses_no_row(tmp_path):
    spec_path = tmp_path / 'spec.yaml'
    spec_path.write_text(yaml.safe_dump(SPEC))
    output = tmp_path / 'results.parquet'
    log = open(tmp_path / 'dask.log', 'w')
    processes = []

    def spawn(*args):
        processes.append(subprocess.Popen(args, stdout=log, stderr=subprocess.STDOUT,
                                          cwd=tmp_path))
        return processes[-1]

    try:
        scheduler_file = tmp_path / 'scheduler.json'
        spawn(DASK, 'scheduler', '--host', '127.0.0.1', '--port', '0', '--no-dashboard',
              '--scheduler-file', str(scheduler_file))
        wait_for(scheduler_file.exists, 60, 'the scheduler file')
        address = wait_for(lambda: json.loads(scheduler_file.read_text() or '{}').get(
            'address'), 30, 'the scheduler address')
        workers = [spawn(DASK, 'worker', address, '--nthreads', '1', '--no-nanny',
                         '--no-dashboard', '--host', '127.0.0.1', '--name', f'w{i}')
                   for i in range(2)]
        sweep = spawn(BICYCLE_SIM, 'sweep', str(spec_path), '--scheduler', address,
                      '--output', str(output))
        wait_for(lambda: rows_in_parts(output) >= 4 or sweep.poll() is not None, 120,
                 'the first rows')
        assert sweep.poll() is None, 'the sweep ended before a worker could be killed'
        done_before_kill = rows_in_parts(output)
        workers[0].send_signal(signal.SIGKILL)
        workers[0].wait(timeout=10)
        assert sweep.wait(timeout=300) == 0, (tmp_path / 'dask.log').read_text()[-3000:]
    finally:
        for process in reversed(processes):
            stop(process)
        log.close()
    assert done_before_kill < 36
    frame, info = read_results(output)
    runs = expand(load_spec(spec_path))
    assert len(frame) == 36 and sorted(frame['run_id']) == sorted(r['run_id'] for r in runs)
    assert list(frame['run_index']) == list(range(36))
    for run, (_, row) in zip(runs, frame.iterrows()):
        expected = simulate_run(run)
        for name, _ in OUTPUTS:
            a, b = row[name], expected[name]
            if isinstance(b, float):
                assert (math.isnan(a) and math.isnan(b)) or abs(a - b) <= 1e-12, name
            elif b is None:
                assert a is None or a != a, name
            else:
                assert a == b, name
    assert info['spec_sha256'] == load_spec(spec_path).digest
