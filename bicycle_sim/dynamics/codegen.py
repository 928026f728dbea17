"""Generate, compile and cache the numerical code of the bicycle model.

The symbolic model (:mod:`bicycle_sim.dynamics.model`) is turned into two artefacts, kept in a
cache directory under a key that changes whenever the model, this generator, the C runtime,
sympy, Python or the C compiler change:

``model_expr.py``
    Pure-Python functions of the model's expressions (common subexpressions eliminated).  They
    use the free names ``sin``, ``cos`` and ``sqrt``, so the same source runs with :mod:`math`
    (fast real arithmetic, the fallback simulation path) and with :mod:`cmath` (complex-step
    differentiation for the exact linearisation).
``model-<compiled key>.so``
    The same expressions in C (``model_expr.c``) together with the hand-written C of
    :data:`RUNTIME_SOURCES` (``runtime.c``: pitch by Newton's method, dependent speeds,
    constrained accelerations, RK4 stepping; then the adaptive integrator, the batch engine and
    the sensors), concatenated into ``model.c`` and compiled as a shared library that
    :class:`bicycle_sim.dynamics.backend.CompiledBackend` loads with :mod:`ctypes`.  The
    compiled key adds the compiler and its flags (:mod:`bicycle_sim.dynamics.cbuild`).

The cache directory is ``$BICYCLE_SIM_CACHE_DIR`` if set, else ``$XDG_CACHE_HOME/bicycle_sim``,
else ``~/.cache/bicycle_sim``.  The expressions live in ``<model key>/``, the library and its
``model.c`` in ``model-<compiled key>/``; each such unit is built in a temporary directory
beside it, with a ``manifest.json`` of the sha256 of every file, and renamed into place
atomically.  Before anything is loaded the unit is checked against its manifest; a mismatch is
rebuilt with a warning naming the file.  A cache directory not owned by the user, writable by
group or others, or that cannot be written when a build is needed, is refused with a warning
and a private temporary cache (mode 0700) is used for the rest of the process.  sympy is
imported only to build the cache.
"""

import atexit
import errno
import functools
import hashlib
import importlib.metadata
import json
import os
import pathlib
import platform
import shutil
import stat
import subprocess
import sys
import tempfile
import time
import warnings

from bicycle_sim.dynamics import cbuild
from bicycle_sim.errors import BuildError

PACKAGE_DIR = pathlib.Path(__file__).resolve().parent
#: The hand-written C, appended in this order to the generated expressions: the runtime (one
#: bicycle: pitch, dependent speeds, accelerations, RK4), the adaptive integrator, the batch
#: engine and the sensors.
RUNTIME_SOURCES = tuple(PACKAGE_DIR / name
                        for name in ('runtime.c', 'adaptive.c', 'batch.c', 'sensors.c'))
#: Files whose contents define the generated code.
#: Digest of the Python that defines the expressions, as this process imported it (a process
#: that imported them before an edit generates what it imported, under the key of that).
_PY_DIGEST = hashlib.sha256(b''.join((PACKAGE_DIR / n).read_bytes() for n in (
    'model.py', 'codegen.py', 'cbuild.py'))).digest()
#: Version of the model's formulation (recorded in runs); bump with any change of meaning.
MODEL_VERSION = 1


def cache_root():
    """Return the root of the code cache (see the module docstring)."""
    env = os.environ.get('BICYCLE_SIM_CACHE_DIR')
    if env:
        return pathlib.Path(env).expanduser()
    xdg = os.environ.get('XDG_CACHE_HOME')
    base = pathlib.Path(xdg).expanduser() if xdg else pathlib.Path.home() / '.cache'
    return base / 'bicycle_sim'


def find_compiler():
    """Return the C compiler command (``$CC``, ``cc``, ``gcc`` or ``clang``) or None."""
    candidates = [os.environ['CC']] if os.environ.get('CC') else ['cc', 'gcc', 'clang']
    for cand in candidates:
        path = shutil.which(cand)
        if path:
            return path
    return None


@functools.lru_cache(maxsize=None)
def _compiler_identity(compiler):
    """First line of ``compiler --version`` (once per process and compiler)."""
    if compiler is None:
        return 'no-compiler'
    try:
        out = subprocess.run([compiler, '--version'], capture_output=True, text=True,
                             timeout=30, check=True).stdout
    except (OSError, subprocess.SubprocessError):
        return f'{compiler} (version unknown)'
    return f'{compiler} {out.splitlines()[0] if out else ""}'


def model_key():
    """Key of the generated expressions: their Python sources, sympy and Python versions (not
    the C runtime: editing that recompiles without deriving again)."""
    digest = hashlib.sha256(str(MODEL_VERSION).encode())
    digest.update(_PY_DIGEST)
    # The generated code reads the parameters in this order.
    from bicycle_sim.dynamics.tables import MOORE_PARAMETERS
    digest.update(' '.join(MOORE_PARAMETERS).encode())
    digest.update(importlib.metadata.version('sympy').encode())
    digest.update(platform.python_version().encode())
    return digest.hexdigest()[:16]


def compiled_key(compiler):
    """Key of the compiled library: the model key, the C runtime, compiler identity and flags."""
    digest = hashlib.sha256(model_key().encode())
    for path in RUNTIME_SOURCES:
        digest.update(path.read_bytes())
    digest.update(_compiler_identity(compiler).encode())
    digest.update(' '.join(cbuild.compile_flags(compiler)).encode())
    digest.update(platform.machine().encode())
    return digest.hexdigest()[:16]


# --------------------------------------------------------------------------------------------
# Expression generation (imports sympy)


def _expression_sets(model):
    """Return {function: (input arrays, [(output array, flat expressions), ...])}.

    Inputs are the arrays p (parameters, ``MOORE_PARAMETERS`` order), q (q1..q8), u (u1..u8)
    and T (T4, T6, T7); outputs are filled in row-major order.
    """
    import sympy as sm
    mm = model.mass_matrix
    return {
        'holonomic': ('pq', [('h', [model.holonomic, model.holonomic_dq5])]),
        'constraints': ('pq', [('A', list(model.constraint_matrix))]),
        # The mass matrix is symmetric: the upper triangle is generated, the runtime mirrors.
        # The constraint bias b shares most subexpressions with the forcing F.
        'dynamics': ('pquT', [('M', [mm[i, j] if j >= i else sm.S.Zero
                                     for i in range(8) for j in range(8)]),
                              ('F', list(model.forcing)),
                              ('b', list(model.constraint_bias))]),
        'energy': ('pqu', [('E', [model.energy])]),
        'geometry': ('pq', [('P', [c for name in model.points for c in model.points[name]]),
                            ('R', [c for name in model.frames for c in model.frames[name]])]),
        # The IMU (bicycle_sim.dynamics.imu): inputs also the accelerations a (u1'..u8') and
        # the sensor's offset s from the rear wheel centre (rear frame C components).
        'imu': ('pquas', _imu_outputs(model)),
    }


#: The IMU expressions' extra inputs: u1'..u8' (array a), the offset (array s).
IMU_ACCELERATION_NAMES, IMU_OFFSET_NAMES = tuple(f'ud{i}' for i in range(1, 9)), ('s1', 's2', 's3')


def _imu_outputs(model):
    """The rear frame's angular velocity in N and the specific force (acceleration in N minus
    gravity; u' the symbols ud1..ud8) of do + s1 c1 + s2 c2 + s3 c3, in C components."""
    import sympy as sm
    N, A, C = model._frame['N'], model._frame['A'], model._frame['C']
    s = sm.symbols(IMU_OFFSET_NAMES)
    do = model._point['do']
    point = do.locatenew('imu', s[0] * C['1'] + s[1] * C['2'] + s[2] * C['3'])
    point.v2pt_theory(do, N, C)
    force = point.acc(N) - model._par['g'] * A['3']   # gravity is +g a3 (down)
    udot = {u.diff(model._t): a for u, a in zip(model._u_t, sm.symbols(IMU_ACCELERATION_NAMES))}
    return [('omega', list(model._plain(C.ang_vel_in(N).to_matrix(C)))),
            ('force', list(model._plain(force.to_matrix(C).xreplace(udot))))]


def generate_sources(model, cse_optimizations=None, cprinter=None):
    """Return (C source of the expressions, Python source of the expressions).

    Common subexpressions are eliminated without sympy's 'basic' preprocessing (it took nine
    tenths of the generation and left 4 % more operations).  ``cse_optimizations`` and
    ``cprinter`` (default :func:`cbuild.c_printer`) let benchmarks rebuild
    the previous formulation ('basic', sympy's C99 printer) as their baseline."""
    import sympy as sm
    from sympy.printing.pycode import PythonCodePrinter

    cprinter = cprinter or cbuild.c_printer(model.q)
    pyprinter = PythonCodePrinter({'fully_qualified_modules': False})
    origin = 'Generated by bicycle_sim.dynamics.codegen from bicycle_sim/dynamics/model.py.'
    c_parts = [f'/* {origin} */',
               '#include <math.h>', '', cbuild.VECTOR_PRELUDE]
    py_parts = [f'"""{origin}"""', '',
                '# The names sin, cos and sqrt are supplied by the loader (math or cmath).', '']
    arrays = {'p': model.p, 'q': model.q, 'u': model.u, 'T': model.T,
              'a': sm.symbols(IMU_ACCELERATION_NAMES), 's': sm.symbols(IMU_OFFSET_NAMES)}
    for func, (args, outputs) in _expression_sets(model).items():
        exprs = [sm.sympify(e) for _, group in outputs for e in group]
        free = set().union(*(e.free_symbols for e in exprs))
        unknown = free - set().union(*(arrays[a] for a in args))
        if unknown:
            raise RuntimeError(f'{func}: unexpected symbols {sorted(map(str, unknown))}')
        replacements, reduced = sm.cse(exprs, symbols=sm.numbered_symbols('x'),
                                       optimizations=cse_optimizations)
        # Unpack the array inputs into named locals.
        py_lines = [f'def {func}({", ".join(args)}):']
        used = [(a, i, s) for a in args for i, s in enumerate(arrays[a]) if s in free]
        for a in args:
            names = [(i, s) for b, i, s in used if b == a]
            if names:
                py_lines.append(f'    {", ".join(str(s) for _, s in names)}, = '
                                f'{", ".join(f"{a}[{i}]" for i, _ in names)},')
        py_lines += [f'    {sym} = {pyprinter.doprint(expr)}' for sym, expr in replacements]
        k = 0
        py_out = []
        for name, group in outputs:
            py_out.append('[' + ', '.join(pyprinter.doprint(e)
                                          for e in reduced[k:k + len(group)]) + ']')
            k += len(group)
        py_lines.append(f'    return {", ".join(py_out)},')
        c_parts += cbuild.c_functions(func, args, outputs, used, (replacements, reduced),
                                      cprinter)
        py_parts += py_lines + ['', '']
    return '\n'.join(c_parts), '\n'.join(py_parts)


# --------------------------------------------------------------------------------------------
# Cache management: where the cache is, manifests, atomic installation

MANIFEST = 'manifest.json'
#: The files of the two kinds of cache unit (each a directory with its manifest).
EXPRESSION_FILES = ('model_expr.c', 'model_expr.py')
_private_root = None   # the process's private cache (see cache_dir), created on demand
_refused = set()       # configured roots refused in this process (warned once each)


def _untrusted(path, follow):
    """Why the directory ``path`` must not be used (None if it is owned and private)."""
    st = os.stat(path) if follow else os.lstat(path)
    if not stat.S_ISDIR(st.st_mode):
        return 'is not a directory'
    if st.st_uid != os.getuid():
        return (f'is owned by uid {st.st_uid}, not by this user (uid {os.getuid()}), who '
                'could run code in this process')
    if st.st_mode & (stat.S_IWGRP | stat.S_IWOTH):
        return (f'is writable by group or others (mode {stat.S_IMODE(st.st_mode):#o}), who '
                'could run code in this process')
    return None


def _private_cache():
    global _private_root
    if _private_root is None or not _private_root.is_dir():
        _private_root = pathlib.Path(tempfile.mkdtemp(prefix='bicycle_sim-cache-'))  # 0700
        atexit.register(_remove_private, _private_root, os.getpid())
    return _private_root


def _remove_private(path, pid):
    if os.getpid() == pid:
        shutil.rmtree(path, ignore_errors=True)


def _fall_back(root, reason):
    """Refuse ``root`` for the rest of the process; return the private cache."""
    _refused.add(root)
    private = _private_cache()
    warnings.warn(f'bicycle_sim: the code cache directory {root} {reason}; not using it. '
                  f'Using a private temporary cache {private} for this process instead (the '
                  'model is rebuilt, about 10 s). Fix the directory (chown, chmod go-w) or '
                  'set BICYCLE_SIM_CACHE_DIR.', RuntimeWarning, stacklevel=3)
    return private


def cache_dir():
    """The directory the cache is used in: :func:`cache_root`, created (0700) if missing, if
    it is owned by this user and not writable by group or others; else (with one warning) a
    private temporary directory, reused for the rest of the process."""
    root = cache_root()
    if root in _refused:
        return _private_cache()
    try:
        root.mkdir(mode=0o700, parents=True, exist_ok=True)
        reason = _untrusted(root, follow=True)
    except OSError as exc:
        reason = f'cannot be written ({exc})'
    return root if reason is None else _fall_back(root, reason)


def model_dir():
    """Directory of the current model's cached expressions."""
    return cache_dir() / model_key()


def _manifest(directory):
    """The {file name: sha256} of a unit's manifest (ValueError if it is not trustworthy)."""
    path = directory / MANIFEST
    st = os.lstat(path)
    if not stat.S_ISREG(st.st_mode) or st.st_uid != os.getuid() or st.st_mode & 0o022:
        raise ValueError(f'{path} is not a private regular file of this user')
    files = json.loads(path.read_bytes())['files']
    if not isinstance(files, dict):
        raise ValueError(f'{path} lists no files')
    return files


def _sha256(path):
    return hashlib.sha256(path.read_bytes()).hexdigest()


def _check_unit(directory, names):
    """None if ``directory`` holds the files ``names`` as its manifest lists them, 'missing'
    if it does not exist, else what is wrong (naming the file)."""
    try:
        reason = _untrusted(directory, follow=False)
    except FileNotFoundError:
        return 'missing'
    if reason:
        return f'{directory} {reason}'
    try:
        files = _manifest(directory)
    except (OSError, ValueError, KeyError, TypeError) as exc:
        return f'{directory / MANIFEST} is missing or invalid ({exc})'
    for name in names:
        path = directory / name
        try:
            regular = stat.S_ISREG(os.lstat(path).st_mode)
            if not regular or files.get(name) != _sha256(path):
                return f'{path} does not match the sha256 in {MANIFEST}'
        except OSError as exc:
            return f'{path} cannot be read ({exc})'
    return None


def read_verified(directory, name):
    """The bytes of the cached artefact ``directory/name``, checked against its manifest."""
    data = (directory / name).read_bytes()
    try:
        expected = _manifest(directory).get(name)
    except (OSError, ValueError, KeyError, TypeError) as exc:
        raise BuildError(f'{directory / MANIFEST} is missing or invalid ({exc})') from exc
    if hashlib.sha256(data).hexdigest() != expected:
        raise BuildError(f'{directory / name} does not match the sha256 in {MANIFEST}')
    return data


def _install(built, final, names):
    """Move the complete directory ``built`` to ``final`` atomically (replacing a bad one)."""
    for _ in range(5):
        try:
            os.rename(built, final)   # atomic; fails if final exists and is not empty
            return
        except OSError as exc:
            if exc.errno not in (errno.EEXIST, errno.ENOTEMPTY, errno.ENOTDIR):
                raise
        if _check_unit(final, names) is None:
            return   # another process has just installed a good one
        stale = final.with_name(f'.stale-{final.name}-{os.getpid()}-{time.monotonic_ns()}')
        try:
            os.rename(final, stale)
        except FileNotFoundError:
            continue
        shutil.rmtree(stale, ignore_errors=True)
    raise BuildError(f'could not install {final}')


def _ensure_unit(name, names, build):
    """Return the cache directory ``name`` holding the files ``names``, verified against its
    manifest; if it is missing or does not verify (warning naming the file), build it with
    ``build(directory)`` in a new temporary directory and move that into place."""
    while True:
        root = cache_dir()
        final = root / name
        problem = _check_unit(final, names)
        if problem is None:
            return final
        try:
            built = pathlib.Path(tempfile.mkdtemp(prefix=f'.build-{name}-', dir=root))
        except OSError as exc:
            if root == _private_root:
                raise BuildError(f'cannot write the private cache {root}: {exc}') from exc
            _fall_back(root, f'cannot be written ({exc})')
            continue
        if problem != 'missing':
            warnings.warn(f'bicycle_sim: {problem}; rebuilding it', RuntimeWarning,
                          stacklevel=3)
        try:
            build(built)
            manifest = {'files': {n: _sha256(built / n) for n in names}}
            (built / MANIFEST).write_text(json.dumps(manifest, indent=1, sort_keys=True))
            _install(built, final, names)
        finally:
            shutil.rmtree(built, ignore_errors=True)   # nothing left once moved
        return final


def _build_expressions(directory, verbose):
    from bicycle_sim.dynamics.model import WhippleModel
    start = time.perf_counter()
    model = WhippleModel()
    derived = time.perf_counter()
    c_src, py_src = generate_sources(model)
    for name, text in zip(EXPRESSION_FILES, (c_src, py_src)):
        (directory / name).write_text(text)
    if verbose:
        print(f'derived the equations of motion in {derived - start:.1f} s, '
              f'generated code in {time.perf_counter() - derived:.1f} s', file=sys.stderr)


def ensure_expressions(verbose=False):
    """Make sure the generated sources are in the cache (verified); return their directory."""
    return _ensure_unit(model_key(), EXPRESSION_FILES,
                        functools.partial(_build_expressions, verbose=verbose))


def _build_library(directory, compiler, lib_name, verbose):
    expressions = ensure_expressions(verbose=verbose)
    source = directory / 'model.c'
    parts = [read_verified(expressions, 'model_expr.c')]
    parts += [path.read_bytes() for path in RUNTIME_SOURCES]
    source.write_bytes(b'\n'.join(parts))
    start = time.perf_counter()
    cbuild.compile_library(compiler, source, directory / lib_name)
    if verbose:
        print(f'compiled {lib_name} in {time.perf_counter() - start:.1f} s', file=sys.stderr)


def ensure_library(compiler, verbose=False):
    """Build (if needed) the compiled library; return its path (verified)."""
    key = compiled_key(compiler)
    lib_name = f'model-{key}.so'
    unit = _ensure_unit(f'model-{key}', ('model.c', lib_name),
                        functools.partial(_build_library, compiler=compiler,
                                          lib_name=lib_name, verbose=verbose))
    return unit / lib_name


def generate(verbose=True):
    """Build the whole cache ahead of time (``bicycle_sim generate``); return paths."""
    compiler = find_compiler()
    directory = ensure_expressions(verbose=verbose)
    lib = ensure_library(compiler, verbose=verbose) if compiler else None
    return directory, lib
