"""The results file of a sweep: one Parquet row per run, written atomically, kept in parts.

Columns: ``run_id``, ``run_index``, the varied inputs (the grid's, then the random ones), then
:data:`bicycle_sim.sweep.run.OUTPUTS`.  The file's schema metadata holds
``bicycle_sim.spec`` (the spec's YAML text), ``bicycle_sim.spec_sha256`` (its digest, see
:class:`bicycle_sim.sweep.spec.Spec`), ``bicycle_sim.versions`` (JSON: bicycle_sim, numpy,
dask, distributed, pyarrow, python) and ``bicycle_sim.model_key``
(:func:`bicycle_sim.dynamics.codegen.model_key`).

While a sweep runs, finished rows go to part files in ``RESULTS.parquet.parts/`` (each
written to a temporary name and renamed), so an interrupted sweep keeps them; the final file
is written to a temporary name beside the output and renamed over it, then the parts are
removed.  Rows are deduplicated by ``run_id`` (a run recomputed after a worker died, or found
in both the old output and a part).
"""

import importlib.metadata
import json
import os
from pathlib import Path
import platform
import shutil

from bicycle_sim.errors import missing_dependency
from bicycle_sim.sweep.run import OUTPUTS

try:
    import pyarrow as pa
    import pyarrow.parquet as pq
except ImportError as exc:   # one line naming the group, never a traceback
    raise missing_dependency('a sweep (its Parquet output)', 'sweep', exc) from None

#: Metadata keys of the results file.
SPEC_KEY, DIGEST_KEY = b'bicycle_sim.spec', b'bicycle_sim.spec_sha256'
VERSIONS_KEY, MODEL_KEY = b'bicycle_sim.versions', b'bicycle_sim.model_key'


def parts_directory(output):
    """The directory of the part files of ``output``."""
    return Path(str(output) + '.parts')


def versions():
    """{package: version} recorded in the metadata."""
    out = {'python': platform.python_version()}
    for name in ('bicycle_sim', 'numpy', 'dask', 'distributed', 'pyarrow'):
        try:
            out[name] = importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            out[name] = None
    return out


def schema(spec, runs):
    """The Arrow schema of ``spec``'s results (``runs``: its expanded runs, for input types)."""
    from bicycle_sim.dynamics import codegen
    fields = [pa.field('run_id', pa.string()), pa.field('run_index', pa.int64())]
    for name in spec.varied:
        text = runs and isinstance(runs[0]['varied'][name], str)
        fields.append(pa.field(name, pa.string() if text else pa.float64()))
    fields += [pa.field(name, getattr(pa, kind)()) for name, kind in OUTPUTS]
    metadata = {SPEC_KEY: spec.text.encode(), DIGEST_KEY: spec.digest.encode(),
                VERSIONS_KEY: json.dumps(versions()).encode(),
                MODEL_KEY: codegen.model_key().encode()}
    return pa.schema(fields, metadata=metadata)


def row(run, result):
    """The result row of a run: id, index, varied inputs, outputs."""
    out = {'run_id': run['run_id'], 'run_index': run['run_index']}
    out.update(run['varied'])
    out.update({name: result[name] for name, _ in OUTPUTS})
    return out


def _write_atomic(table, path):
    path = Path(path)
    temporary = path.with_name(f'.{path.name}.tmp-{os.getpid()}')
    try:
        pq.write_table(table, temporary)
        os.replace(temporary, path)
    finally:
        if temporary.exists():
            temporary.unlink()


class PartWriter:
    """Writes finished rows of a sweep into numbered part files (each atomically)."""

    def __init__(self, output, schema):
        self.directory = parts_directory(output)
        self.directory.mkdir(exist_ok=True)
        self.schema = schema
        self.pending = []
        self.number = len(list(self.directory.glob('part-*.parquet')))

    def add(self, row):
        """Queue a row (written by the next :meth:`flush`)."""
        self.pending.append(row)

    def flush(self):
        """Write the queued rows to a new part file (nothing when none are queued)."""
        if not self.pending:
            return
        self.number += 1
        table = pa.Table.from_pylist(self.pending, schema=self.schema)
        _write_atomic(table, self.directory / f'part-{self.number:06d}.parquet')
        self.pending = []


def _check_source(path, metadata, digest, model_key):
    found = (metadata or {}).get(DIGEST_KEY, b'').decode()
    if found != digest:
        raise ValueError(f'{path} holds the results of another sweep spec (spec_sha256 '
                         f'{found[:12] or "missing"}, this spec {digest[:12]}); use --force to '
                         'start again')
    found = (metadata or {}).get(MODEL_KEY, b'').decode()
    if model_key is not None and found != model_key:
        raise ValueError(f'{path} was computed with model key {found or "missing"}, this '
                         f'bicycle_sim has {model_key}; use --force to start again')


def read_existing(output, digest, with_output=True, model_key=None):
    """The rows kept from an earlier run of the same spec: the parts' and (``with_output``)
    the output's.

    Raises ValueError when a file holds another spec's results, was computed with another
    ``model_key`` (when given) or cannot be read.
    """
    tables = []
    files = [Path(output)] if with_output and Path(output).is_file() else []
    files += sorted(parts_directory(output).glob('part-*.parquet'))
    for path in files:
        try:
            table = pq.read_table(path)
        except (OSError, pa.ArrowException) as exc:
            raise ValueError(f'{path}: not a readable results file: {exc}') from None
        _check_source(path, table.schema.metadata, digest, model_key)
        tables.append(table)
    return tables


def merge(tables, schema):
    """One table of ``tables`` (same schema), one row per run_id, sorted by run_index."""
    rows, seen = [], set()
    for table in tables:
        for record in table.cast(schema).to_pylist():
            if record['run_id'] not in seen:
                seen.add(record['run_id'])
                rows.append(record)
    rows.sort(key=lambda r: r['run_index'])
    return pa.Table.from_pylist(rows, schema=schema)


def finish(output, tables, schema):
    """Write the merged ``tables`` to ``output`` atomically and remove the parts."""
    table = merge(tables, schema)
    _write_atomic(table, output)
    remove_parts(output)
    return table


def remove_parts(output):
    """Remove the part files of ``output`` (after the final write, or for --force)."""
    shutil.rmtree(parts_directory(output), ignore_errors=True)


def read_results(path):
    """(pandas DataFrame, {'spec': text, 'spec_sha256', 'versions': dict, 'model_key'}) of a
    results file."""
    table = pq.read_table(path)
    meta = table.schema.metadata or {}
    info = {'spec': meta.get(SPEC_KEY, b'').decode(),
            'spec_sha256': meta.get(DIGEST_KEY, b'').decode(),
            'versions': json.loads(meta.get(VERSIONS_KEY, b'{}')),
            'model_key': meta.get(MODEL_KEY, b'').decode()}
    return table.to_pandas(), info
