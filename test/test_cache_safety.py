"""The generated-code cache is not trusted blindly (manifest, atomic build, ownership rule).

Every case that loads damaged artefacts runs in a subprocess: a truncated shared library can
kill its process with a bus error.  The cache is built once per module (``base_cache``) and
copied for each case; the cases whose expressions must be regenerated, or that fall back to a
private cache, derive the model again (about 20 s) and are marked slow.
"""

import hashlib
import json
import os
import shutil
import stat
import subprocess
import sys
import time
import warnings

import pytest

from bicycle_sim.dynamics import codegen

#: Simulate 100 steps, print the roll angle, and (for 'linear') the linear model's size.
SCRIPT = """
import sys
from bicycle_sim import Simulator
sim = Simulator(backend=sys.argv[1])
sim.reset(speed=4.6, roll=0.01, roll_rate=0.2)
sim.step(100, steer_torque=0.1)
print('ROLL', repr(float(sim.q[3])), sim.backend)
if len(sys.argv) > 2:
    A, B = sim.linear_model(4.6)
    print('LINEAR', A.shape, B.shape)
"""
#: Print the directory that the model's artefacts would be used from (builds nothing).
WHERE = ('from bicycle_sim.dynamics import codegen; import os, stat; d = codegen.model_dir(); '
         'r = d.parent; print("DIR", d); print("ROOTMODE", oct(stat.S_IMODE(os.stat(r).st_mode)),'
         ' os.stat(r).st_uid)')
PWNED = "raise SystemExit('pwned')\n"


def _run(cache, tmp, *args, code=SCRIPT):
    """Run ``code`` in a fresh interpreter with the cache at ``cache``; return the process."""
    env = dict(os.environ, BICYCLE_SIM_CACHE_DIR=str(cache), TMPDIR=str(tmp))
    env.pop('PYTHONWARNINGS', None)
    return subprocess.run([sys.executable, '-c', code, *args], capture_output=True, text=True,
                          env=env, timeout=600)


def _roll(proc):
    assert proc.returncode == 0, (proc.returncode, proc.stdout, proc.stderr)
    line = [ln for ln in proc.stdout.splitlines() if ln.startswith('ROLL')][0]
    return float(line.split()[1]), line.split()[2]


def _warnings(proc):
    return [ln for ln in proc.stderr.splitlines() if 'bicycle_sim:' in ln]


@pytest.fixture(scope='module')
def base_cache(tmp_path_factory):
    """A complete cache (expressions and compiled library) and the reference roll angles."""
    tmp = tmp_path_factory.mktemp('cache_safety')
    cache = tmp / 'base'
    proc = _run(cache, tmp, code='from bicycle_sim.dynamics import codegen; codegen.generate()')
    assert proc.returncode == 0, proc.stderr
    reference = {b: _roll(_run(cache, tmp, b)) for b in ('compiled', 'numpy')}
    return cache, reference


@pytest.fixture
def cache(base_cache, tmp_path):
    """A private copy of the complete cache."""
    copy = tmp_path / 'cache'
    shutil.copytree(base_cache[0], copy)
    (tmp_path / 'tmp').mkdir()
    return copy


def _artefact(cache, pattern):
    found = sorted(p for p in cache.rglob(pattern) if '.build-' not in str(p))
    assert len(found) == 1, found
    return found[0]


def _replace_consistently(path, text):
    """Replace an artefact, updating its manifest too (what a writer of the cache could do)."""
    path.write_text(text)
    manifest = path.parent / 'manifest.json'
    if manifest.exists():
        data = json.loads(manifest.read_text())
        data['files'][path.name] = hashlib.sha256(path.read_bytes()).hexdigest()
        manifest.write_text(json.dumps(data))


def _assert_rebuilt_and_works(cache, tmp, reference, backend, damaged, *extra):
    proc = _run(cache, tmp, backend, *extra)
    assert 'pwned' not in proc.stdout + proc.stderr
    assert _roll(proc) == reference[backend]
    messages = _warnings(proc)
    assert any(damaged.name in m and 'rebuild' in m for m in messages), proc.stderr
    if extra:
        assert 'LINEAR (4, 4) (4, 2)' in proc.stdout
    # The rebuilt artefact is in place: the next process loads it without a warning.
    again = _run(cache, tmp, backend, *extra)
    assert _roll(again) == reference[backend] and not _warnings(again), again.stderr
    assert not [p for p in cache.iterdir() if p.name.startswith('.')], list(cache.iterdir())


def test_warm_cache_has_manifests_and_loads_silently(base_cache, cache, tmp_path):
    for manifest in cache.rglob('manifest.json'):
        files = json.loads(manifest.read_text())['files']
        for name, digest in files.items():
            assert hashlib.sha256((manifest.parent / name).read_bytes()).hexdigest() == digest
    listed = {n for m in cache.rglob('manifest.json') for n in json.loads(m.read_text())['files']}
    so = _artefact(cache, '*.so').name
    assert {'model_expr.c', 'model_expr.py', 'model.c', so} <= listed
    proc = _run(cache, tmp_path / 'tmp', 'compiled')
    assert _roll(proc) == base_cache[1]['compiled'] and not _warnings(proc)


def test_truncated_library_is_rebuilt_not_loaded(base_cache, cache, tmp_path):
    lib = _artefact(cache, '*.so')
    with open(lib, 'r+b') as f:
        f.truncate(lib.stat().st_size // 3)
    _assert_rebuilt_and_works(cache, tmp_path / 'tmp', base_cache[1], 'compiled', lib)


def test_corrupt_library_is_rebuilt_not_loaded(base_cache, cache, tmp_path):
    lib = _artefact(cache, '*.so')
    data = bytearray(lib.read_bytes())
    data[:64] = os.urandom(64)
    lib.write_bytes(bytes(data))
    _assert_rebuilt_and_works(cache, tmp_path / 'tmp', base_cache[1], 'compiled', lib)


@pytest.mark.slow
def test_truncated_expressions_are_regenerated(base_cache, cache, tmp_path):
    py = _artefact(cache, 'model_expr.py')
    py.write_text(py.read_text()[:len(py.read_text()) // 2].rsplit('\n', 1)[0] + '\n')
    _assert_rebuilt_and_works(cache, tmp_path / 'tmp', base_cache[1], 'numpy', py, 'linear')


@pytest.mark.slow
def test_replaced_expressions_do_not_run(base_cache, cache, tmp_path):
    py = _artefact(cache, 'model_expr.py')
    py.write_text(PWNED)
    _assert_rebuilt_and_works(cache, tmp_path / 'tmp', base_cache[1], 'numpy', py, 'linear')


def _assert_refused(proc, cache, tmp, words):
    """The process warned about ``cache`` and used a private 0700 cache under ``tmp``."""
    assert 'pwned' not in proc.stdout + proc.stderr
    assert proc.returncode == 0, proc.stderr
    messages = _warnings(proc)
    assert any(str(cache) in m and words in m and 'private' in m for m in messages), proc.stderr
    where = [ln.split(None, 1)[1] for ln in proc.stdout.splitlines() if ln.startswith('DIR')]
    if where:
        assert not where[0].startswith(str(cache)) and where[0].startswith(str(tmp)), where
        line = [ln.split()[1:] for ln in proc.stdout.splitlines() if ln.startswith('ROOTMODE')]
        assert line[0] == ['0o700', str(os.getuid())]


@pytest.mark.slow
def test_group_writable_cache_is_refused(base_cache, cache, tmp_path):
    # Whoever can write the cache can replace the code and its manifest together.
    _replace_consistently(_artefact(cache, 'model_expr.py'), PWNED)
    os.chmod(cache, 0o777)
    tmp = tmp_path / 'tmp'
    _assert_refused(_run(cache, tmp, code=WHERE), cache, tmp, 'writable by group or others')
    proc = _run(cache, tmp, 'auto', 'linear')
    _assert_refused(proc, cache, tmp, 'writable by group or others')
    assert _roll(proc) == base_cache[1]['compiled']
    assert 'LINEAR (4, 4) (4, 2)' in proc.stdout


def test_cache_owned_by_another_user_is_refused(cache, tmp_path):
    if os.getuid() != 0:
        pytest.skip('only root can give a directory to another user')
    _replace_consistently(_artefact(cache, 'model_expr.py'), PWNED)
    os.chown(cache, 65534, 65534)
    tmp = tmp_path / 'tmp'
    _assert_refused(_run(cache, tmp, code=WHERE), cache, tmp, 'owned by uid 65534')


def test_unwritable_cache_falls_back_to_a_private_one(tmp_path):
    (tmp_path / 'file').write_text('not a directory')
    (tmp_path / 'tmp').mkdir()
    cache = tmp_path / 'file' / 'cache'
    proc = _run(cache, tmp_path / 'tmp', code=WHERE)
    _assert_refused(proc, cache, tmp_path / 'tmp', 'cannot be written')


def test_read_only_cache_falls_back_to_a_private_one(monkeypatch, tmp_path):
    """A build that cannot write into the cache builds in the private one (no sympy needed)."""
    root = tmp_path / 'ro'
    monkeypatch.setenv('BICYCLE_SIM_CACHE_DIR', str(root))
    monkeypatch.setenv('TMPDIR', str(tmp_path))
    monkeypatch.setattr(codegen.tempfile, 'tempdir', None)
    monkeypatch.setattr(codegen, '_private_root', None)
    monkeypatch.setattr(codegen, '_refused', set())
    real_mkdtemp = codegen.tempfile.mkdtemp

    def mkdtemp(*args, dir=None, **kwargs):
        if dir is not None and str(dir).startswith(str(root)):
            raise PermissionError(13, 'Permission denied', str(dir))
        return real_mkdtemp(*args, dir=dir, **kwargs)

    monkeypatch.setattr(codegen.tempfile, 'mkdtemp', mkdtemp)
    built = []

    def build(directory):
        built.append(directory)
        (directory / 'a.txt').write_text('artefact')

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter('always')
        unit = codegen._ensure_unit('unit', ('a.txt',), build)
        again = codegen._ensure_unit('unit', ('a.txt',), build)
    assert unit == again and len(built) == 1 and (unit / 'a.txt').read_text() == 'artefact'
    private = unit.parent
    assert not str(private).startswith(str(root)) and str(private).startswith(str(tmp_path))
    assert stat.S_IMODE(private.stat().st_mode) == 0o700
    messages = [str(w.message) for w in caught]
    assert len(messages) == 1 and str(root) in messages[0] and 'cannot be written' in messages[0]
    assert codegen.model_dir().parent == private   # reused for the rest of the process


def test_read_only_cache_directory_mode_falls_back(base_cache, cache, tmp_path):
    if os.getuid() == 0:
        pytest.skip('root writes into a 0555 directory (covered by the monkeypatched case)')
    lib = _artefact(cache, '*.so')
    lib.write_bytes(b'\0' * 100)
    for d in [cache, *[p for p in cache.iterdir() if p.is_dir()]]:
        os.chmod(d, 0o555)
    try:
        proc = _run(cache, tmp_path / 'tmp', 'compiled')
        assert _roll(proc) == base_cache[1]['compiled']
        assert any('cannot be written' in m for m in _warnings(proc)), proc.stderr
    finally:
        for d in [cache, *[p for p in cache.iterdir() if p.is_dir()]]:
            os.chmod(d, 0o755)


def test_a_changed_artefact_is_rebuilt_with_a_warning(monkeypatch, tmp_path):
    monkeypatch.setenv('BICYCLE_SIM_CACHE_DIR', str(tmp_path / 'c'))
    built = []

    def build(directory):
        built.append(directory)
        (directory / 'a.txt').write_text('artefact')

    unit = codegen._ensure_unit('unit', ('a.txt',), build)
    assert (unit / 'manifest.json').exists() and len(built) == 1
    assert codegen.read_verified(unit, 'a.txt') == b'artefact'
    (unit / 'a.txt').write_text('tampered')
    with pytest.raises(codegen.BuildError, match='a.txt'):
        codegen.read_verified(unit, 'a.txt')
    with pytest.warns(RuntimeWarning, match=r'a\.txt.*rebuild'):
        assert codegen._ensure_unit('unit', ('a.txt',), build) == unit
    assert len(built) == 2 and (unit / 'a.txt').read_text() == 'artefact'
    assert sorted(p.name for p in (tmp_path / 'c').iterdir()) == ['unit']


@pytest.mark.timing
def test_manifest_check_is_cheap_at_warm_start(base_cache, cache, monkeypatch):
    monkeypatch.setenv('BICYCLE_SIM_CACHE_DIR', str(cache))
    compiler = codegen.find_compiler()
    codegen.ensure_library(compiler)
    start = time.perf_counter()
    for _ in range(20):
        codegen.ensure_library(compiler)
    assert (time.perf_counter() - start) / 20 < 0.02
