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
    compiled key (:func:`compiled_key`) adds the compiler and its flags to the model key.

The cache directory is ``$BICYCLE_SIM_CACHE_DIR`` if set, else ``$XDG_CACHE_HOME/bicycle_sim``,
else ``~/.cache/bicycle_sim``.  The expressions live in ``<model key>/``, the library and its
``model.c`` in ``model-<compiled key>/``; each such unit is built in a temporary directory
beside it, with a ``manifest.json`` of the sha256 of every file, and renamed into place
atomically.  Before anything is loaded the unit is checked against its manifest; a mismatch is
rebuilt with a warning naming the file.  A cache directory not owned by the user, writable by
group or others, or that cannot be written when a build is needed, is refused with a warning
and a private temporary cache (mode 0700) is used for the rest of the process.  Nothing here
imports sympy unless the cache must be built.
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

from bicycle_sim.errors import BuildError

PACKAGE_DIR = pathlib.Path(__file__).resolve().parent
#: The hand-written C, appended in this order to the generated expressions: the runtime (one
#: bicycle: pitch, dependent speeds, accelerations, RK4), the adaptive integrator, the batch
#: engine and the sensors.
RUNTIME_SOURCES = tuple(PACKAGE_DIR / name
                        for name in ('runtime.c', 'adaptive.c', 'batch.c', 'sensors.c'))
#: Files whose contents define the generated code.
_KEY_SOURCES = (PACKAGE_DIR / 'model.py', pathlib.Path(__file__).resolve(), *RUNTIME_SOURCES)
#: Version of the model's formulation (recorded in runs); bump with any change of meaning.
MODEL_VERSION = 1
CFLAGS = ('-O2', '-fPIC', '-shared', '-std=c99', '-fno-math-errno')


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
    """Key of the generated expressions: sources, sympy version and Python version."""
    digest = hashlib.sha256(str(MODEL_VERSION).encode())
    for path in _KEY_SOURCES:
        digest.update(path.read_bytes())
    # The generated code reads the parameters in this order.
    from bicycle_sim.dynamics.tables import MOORE_PARAMETERS
    digest.update(' '.join(MOORE_PARAMETERS).encode())
    digest.update(importlib.metadata.version('sympy').encode())
    digest.update(platform.python_version().encode())
    return digest.hexdigest()[:16]


def compiled_key(compiler):
    """Key of the compiled library: the model key plus compiler identity and flags."""
    digest = hashlib.sha256(model_key().encode())
    digest.update(_compiler_identity(compiler).encode())
    digest.update(' '.join(CFLAGS).encode())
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
    }


def generate_sources(model):
    """Return (C source of the expressions, Python source of the expressions)."""
    import sympy as sm
    from sympy.printing.c import C99CodePrinter
    from sympy.printing.pycode import PythonCodePrinter

    cprinter = C99CodePrinter()
    pyprinter = PythonCodePrinter({'fully_qualified_modules': False})
    origin = 'Generated by bicycle_sim.dynamics.codegen from bicycle_sim/dynamics/model.py.'
    c_parts = [f'/* {origin} */',
               '#include <math.h>', '']
    py_parts = [f'"""{origin}"""', '',
                '# The names sin, cos and sqrt are supplied by the loader (math or cmath).', '']
    arrays = {'p': model.p, 'q': model.q, 'u': model.u, 'T': model.T}
    for func, (args, outputs) in _expression_sets(model).items():
        exprs = [sm.sympify(e) for _, group in outputs for e in group]
        free = set().union(*(e.free_symbols for e in exprs))
        unknown = free - set().union(*(arrays[a] for a in args))
        if unknown:
            raise RuntimeError(f'{func}: unexpected symbols {sorted(map(str, unknown))}')
        replacements, reduced = sm.cse(exprs, symbols=sm.numbered_symbols('x'),
                                       optimizations='basic')
        outs = [name for name, _ in outputs]
        # Unpack the array inputs into named locals.
        c_args = ', '.join([f'const double *{a}' for a in args] + [f'double *{o}' for o in outs])
        c_lines = [f'static void expr_{func}({c_args})', '{']
        py_lines = [f'def {func}({", ".join(args)}):']
        for a in args:
            syms = arrays[a]
            used = [(i, s) for i, s in enumerate(syms) if s in free]
            for i, s in used:
                c_lines.append(f'    const double {s} = {a}[{i}];')
            if used:
                py_lines.append(f'    {", ".join(str(s) for _, s in used)}, = '
                                f'{", ".join(f"{a}[{i}]" for i, _ in used)},')
        for sym, expr in replacements:
            c_lines.append(f'    const double {sym} = {cprinter.doprint(expr)};')
            py_lines.append(f'    {sym} = {pyprinter.doprint(expr)}')
        k = 0
        py_out = []
        for name, group in outputs:
            vals = []
            for j in range(len(group)):
                e = reduced[k]
                k += 1
                c_lines.append(f'    {name}[{j}] = {cprinter.doprint(e)};')
                vals.append(pyprinter.doprint(e))
            py_out.append('[' + ', '.join(vals) + ']')
        c_lines.append('}')
        py_lines.append(f'    return {", ".join(py_out)},')
        c_parts += c_lines + ['']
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
                  'model is rebuilt, about 20 s). Fix the directory (chown, chmod go-w) or '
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
    cmd = [compiler, *CFLAGS, '-o', str(directory / lib_name), str(source), '-lm']
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        raise BuildError(f'compiling {source} failed ({" ".join(cmd)}):\n{proc.stderr}')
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
