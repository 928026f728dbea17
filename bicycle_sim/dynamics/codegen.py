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
    The same expressions in C (``model_expr.c``) together with the hand-written runtime
    ``runtime.c`` (pitch by Newton's method, dependent speeds, constrained accelerations, RK4
    stepping), concatenated into ``model.c`` and compiled as a shared library that
    :class:`bicycle_sim.dynamics.backend.CompiledBackend` loads with :mod:`ctypes`.  The
    compiled key (:func:`compiled_key`) adds the compiler and its flags to the model key.

The cache directory is ``$BICYCLE_SIM_CACHE_DIR`` if set, else ``$XDG_CACHE_HOME/bicycle_sim``,
else ``~/.cache/bicycle_sim``.  Nothing here imports sympy unless the cache must be built.
"""

import functools
import hashlib
import importlib.metadata
import os
import pathlib
import platform
import shutil
import subprocess
import sys
import tempfile
import time

from bicycle_sim.errors import BuildError

PACKAGE_DIR = pathlib.Path(__file__).resolve().parent
RUNTIME_SOURCE = PACKAGE_DIR / 'runtime.c'
#: Files whose contents define the generated code.
_KEY_SOURCES = (PACKAGE_DIR / 'model.py', pathlib.Path(__file__).resolve(), RUNTIME_SOURCE)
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


def model_dir():
    """Directory of the current model's cached artefacts."""
    return cache_root() / model_key()


def _atomic_write(path, text):
    path.parent.mkdir(parents=True, exist_ok=True)
    with tempfile.NamedTemporaryFile('w', dir=path.parent, delete=False,
                                     suffix='.tmp') as tmp:
        tmp.write(text)
    os.chmod(tmp.name, 0o644)
    os.replace(tmp.name, path)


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
# Cache management


def ensure_expressions(verbose=False):
    """Make sure the generated sources exist in the cache; return their directory."""
    directory = model_dir()
    c_path, py_path = directory / 'model_expr.c', directory / 'model_expr.py'
    if c_path.exists() and py_path.exists():
        return directory
    from bicycle_sim.dynamics.model import WhippleModel
    start = time.perf_counter()
    model = WhippleModel()
    derived = time.perf_counter()
    c_src, py_src = generate_sources(model)
    _atomic_write(c_path, c_src)
    _atomic_write(py_path, py_src)
    if verbose:
        print(f'derived the equations of motion in {derived - start:.1f} s, '
              f'generated code in {time.perf_counter() - derived:.1f} s -> {directory}',
              file=sys.stderr)
    return directory


def ensure_library(compiler, verbose=False):
    """Build (if needed) the compiled library; return its path."""
    directory = ensure_expressions(verbose=verbose)
    lib = directory / f'model-{compiled_key(compiler)}.so'
    if lib.exists():
        return lib
    source = directory / 'model.c'
    _atomic_write(source, (directory / 'model_expr.c').read_text()
                  + '\n' + RUNTIME_SOURCE.read_text())
    tmp = lib.with_suffix(f'.{os.getpid()}.tmp')
    start = time.perf_counter()
    cmd = [compiler, *CFLAGS, '-o', str(tmp), str(source), '-lm']
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        raise BuildError(f'compiling {source} failed ({" ".join(cmd)}):\n{proc.stderr}')
    os.replace(tmp, lib)
    if verbose:
        print(f'compiled {lib.name} in {time.perf_counter() - start:.1f} s', file=sys.stderr)
    return lib


def generate(verbose=True):
    """Build the whole cache ahead of time (``bicycle_sim generate``); return paths."""
    compiler = find_compiler()
    directory = ensure_expressions(verbose=verbose)
    lib = ensure_library(compiler, verbose=verbose) if compiler else None
    return directory, lib
