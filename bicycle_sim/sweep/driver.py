"""The sweep driver: the runs of a spec on Dask (``dask.distributed``), or in this process.

:func:`run_sweep` expands the spec, drops the runs an earlier run of the same spec already
finished (``resume``), submits one task per missing run (:func:`bicycle_sim.sweep.run.
simulate_run`, keyed by the run id) to a ``LocalCluster`` on this machine (one thread per
worker process) or to the scheduler at ``scheduler`` (``tcp://host:8786``; its workers need
the same bicycle_sim installed), and writes the rows as they finish
(:mod:`bicycle_sim.sweep.output`).  A worker that dies loses nothing: the scheduler runs its
tasks on another worker, and each future yields one result, so every row is written once.
Each result carries the model key of the process that computed it; one that differs from the
sweep's (a worker with other bicycle_sim sources) stops the sweep with an error.
A text progress bar goes to stderr.
"""

import logging
import os
from pathlib import Path
import sys
import time

from bicycle_sim.errors import missing_dependency
from bicycle_sim.sweep import output as _output
from bicycle_sim.sweep.run import simulate_run
from bicycle_sim.sweep.spec import expand

#: Seconds between part files while a sweep runs (and rows between them, at most).
FLUSH_SECONDS, FLUSH_ROWS = 2.0, 1000


class Progress:
    """A text progress bar on a stream: ``[#####.....] 12/36 runs 1.4 runs/s ETA 17 s``."""

    def __init__(self, total, done, stream=None, width=30):
        self.total, self.done, self.start_done = total, done, done
        self.stream, self.width = stream, width
        self.started = self.last = time.monotonic()
        self.tty = bool(stream is not None and getattr(stream, 'isatty', lambda: False)())
        self.show(force=True)

    def advance(self):
        """Count one finished run."""
        self.done += 1
        self.show(force=self.done == self.total)

    def show(self, force=False):
        """Draw the bar (at most every 0.2 s on a terminal, every 5 s otherwise)."""
        now = time.monotonic()
        if self.stream is None or not (force or now - self.last >= (0.2 if self.tty else 5)):
            return
        self.last = now
        fraction = self.done / self.total if self.total else 1.0
        filled = int(round(self.width * fraction))
        rate = (self.done - self.start_done) / max(now - self.started, 1e-9)
        left = self.total - self.done
        eta = f' ETA {left / rate:.0f} s' if rate > 0 and left else ''
        text = (f'[{"#" * filled}{"." * (self.width - filled)}] {self.done}/{self.total} runs '
                f'{rate:.2f} runs/s{eta}')
        self.stream.write(('\r' + text + ' ' * 8) if self.tty else text + '\n')
        if self.tty and self.done == self.total:
            self.stream.write('\n')
        self.stream.flush()


#: How the ``resume`` and ``force`` choices are named in messages: on the command line and
#: in Python (:func:`run_sweep`'s keyword arguments).
CLI_NAMES = ('--resume', '--force')
PYTHON_NAMES = ('resume=True', 'force=True')


def check_output(output, resume, force, names=CLI_NAMES):
    """Check, before any work, that the sweep may write ``output``; ValueError if not, naming
    the choices as ``names`` (:data:`CLI_NAMES` or :data:`PYTHON_NAMES`)."""
    path = Path(output)
    resume_name, force_name = names
    if resume and force:
        raise ValueError(f'give {resume_name} or {force_name}, not both')
    if path.is_dir():
        raise ValueError(f'{output} is a directory')
    if not path.parent.is_dir():
        raise ValueError(f'directory does not exist: {path.parent}')
    if resume or force:
        return
    if path.exists():
        raise ValueError(f'{output} exists; use {resume_name} to run only its missing runs '
                         f'or {force_name} to start again')
    if _output.parts_directory(output).exists():
        raise ValueError(f'an interrupted sweep left its rows in '
                         f'{_output.parts_directory(output)}; use {resume_name} to continue it '
                         f'or {force_name} to start again')


def _client(scheduler, workers):
    """(client, cluster or None): a client of ``scheduler`` or of a new LocalCluster."""
    try:
        from distributed import Client, LocalCluster
    except ImportError as exc:
        raise missing_dependency('a sweep on Dask', 'sweep', exc) from None
    if scheduler:
        try:
            return Client(scheduler, timeout='20s'), None
        except (OSError, TimeoutError) as exc:
            raise ValueError(f'cannot connect to the Dask scheduler {scheduler}: {exc}') \
                from None
    cluster = LocalCluster(n_workers=workers or os.cpu_count() or 1, threads_per_worker=1,
                           processes=True, dashboard_address=None,
                           silence_logs=logging.ERROR)
    return Client(cluster), cluster


def _failed(run, exc):
    shown = ', '.join(f'{k}={v!r}' for k, v in run['varied'].items())[:200]
    return ValueError(f'run {run["run_index"]} ({shown}) failed: {exc}')


def _in_process(runs, sink):
    for run in runs:
        try:
            result = simulate_run(run)
        except ValueError as exc:
            raise _failed(run, exc) from None
        sink(run, result)


def _on_dask(runs, sink, scheduler, workers, digest):
    client, cluster = _client(scheduler, workers)
    from distributed import as_completed
    try:
        futures = {client.submit(simulate_run, run, key=f'bicycle_sim-{digest[:12]}-'
                                 f'{run["run_id"]}', retries=0): run for run in runs}
        for future in as_completed(list(futures)):
            run = futures.pop(future)
            if future.status == 'error':
                client.cancel(list(futures))
                raise _failed(run, future.exception())
            sink(run, future.result())
            future.release()
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def run_sweep(spec, output, scheduler=None, workers=None, resume=False, force=False,
              progress=sys.stderr):
    """Run the sweep ``spec`` (a :class:`~bicycle_sim.sweep.spec.Spec`) into ``output``.

    ``workers``: 0 runs in this process without Dask (even with ``scheduler``); otherwise the
    LocalCluster's worker count (default: the CPU count), ignored with ``scheduler``.
    ``resume`` keeps the rows of an existing output or of an interrupted sweep (both of the
    same spec) and runs only the missing ones; ``force`` starts again.  Returns {'runs',
    'computed', 'kept', 'seconds', 'output'}.  ValueError for an output that may not be
    written, another spec's results, a run that fails (the finished rows stay in the parts for
    ``resume``).
    """
    check_output(output, resume, force, PYTHON_NAMES)
    if workers is not None and (isinstance(workers, bool) or int(workers) != workers
                                or workers < 0):
        raise ValueError(f'workers must be an integer >= 0, got {workers!r}')
    if force:
        _output.remove_parts(output)
    started = time.monotonic()
    runs = expand(spec)
    schema = _output.schema(spec, runs)
    key = schema.metadata[_output.MODEL_KEY].decode()
    kept = {rid for table in (_output.read_existing(output, spec.digest, model_key=key)
                              if resume else [])
            for rid in table.column('run_id').to_pylist()}
    missing = [run for run in runs if run['run_id'] not in kept]
    writer = _output.PartWriter(output, schema)
    bar = Progress(len(runs), len(runs) - len(missing), progress)
    flushed = [time.monotonic()]

    def sink(run, result):
        if result['model_key'] != key:
            raise ValueError(f'run {run["run_index"]} was computed with model key '
                             f'{result["model_key"]}, this sweep has {key}: every worker needs '
                             'the same bicycle_sim sources')
        writer.add(_output.row(run, result))
        bar.advance()
        if len(writer.pending) >= FLUSH_ROWS or time.monotonic() - flushed[0] >= FLUSH_SECONDS:
            writer.flush()
            flushed[0] = time.monotonic()

    try:
        if missing and workers == 0:
            _in_process(missing, sink)
        elif missing:
            _on_dask(missing, sink, scheduler, workers, spec.digest)
    finally:
        writer.flush()
    table = _output.finish(output, _output.read_existing(output, spec.digest, resume), schema)
    if table.num_rows != len(runs):
        raise ValueError(f'{output}: {table.num_rows} rows written for {len(runs)} runs')
    return {'runs': len(runs), 'computed': len(missing), 'kept': len(runs) - len(missing),
            'seconds': time.monotonic() - started, 'output': str(output)}
