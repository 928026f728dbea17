"""Build the previous formulation of the compiled model (before issue 12) as a baseline.

The previous formulation: the same sympy model, common subexpressions eliminated with sympy's
'basic' preprocessing, printed by sympy's own C99 printer (``pow()`` for every power),
concatenated with the previous runtime (``benchmarks/previous_runtime.c``, a verbatim copy of
``runtime.c`` as of commit e97ee67) and compiled with the previous flags.  The library has the
same entry points (``bs_step``, ``bs_evaluate``, ``bs_repeat``, ...), so
:class:`bicycle_sim.dynamics.backend.CompiledBackend` loads it; benchmarks/bench_build.py times
it against the current library in the same run and test/test_codegen_speed.py checks that
both compute the same derivatives.  Building it derives the model and runs the slow 'basic'
elimination (about 20 s on an idle 2-core machine).
"""

import pathlib
import subprocess
import time

HERE = pathlib.Path(__file__).resolve().parent
PREVIOUS_RUNTIME = HERE / 'previous_runtime.c'
#: The compiler flags of the previous formulation.
PREVIOUS_CFLAGS = ('-O2', '-fPIC', '-shared', '-std=c99', '-fno-math-errno')
LIBRARY = 'model-previous.so'


def build_previous_library(directory, model=None):
    """Build the previous formulation's library in ``directory``; return (path, timings).

    ``model`` is a derived :class:`bicycle_sim.dynamics.model.WhippleModel` (derived here if
    None).  timings: ``derive_s``, ``generate_s``, ``compile_s``.
    """
    from sympy.printing.c import C99CodePrinter

    from bicycle_sim.dynamics import codegen
    from bicycle_sim.dynamics.model import WhippleModel

    directory = pathlib.Path(directory)
    start = time.perf_counter()
    model = WhippleModel() if model is None else model
    derived = time.perf_counter()
    c_src, _ = codegen.generate_sources(model, cse_optimizations='basic',
                                        cprinter=C99CodePrinter())
    generated = time.perf_counter()
    source = directory / 'model-previous.c'
    source.write_text(c_src + '\n' + PREVIOUS_RUNTIME.read_text())
    compiler = codegen.find_compiler()
    if compiler is None:
        raise RuntimeError('no C compiler found (tried $CC, cc, gcc, clang)')
    cmd = [compiler, *PREVIOUS_CFLAGS, '-o', str(directory / LIBRARY), str(source), '-lm']
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        raise RuntimeError(f'compiling {source} failed ({" ".join(cmd)}):\n{proc.stderr}')
    timings = {'derive_s': derived - start, 'generate_s': generated - derived,
               'compile_s': time.perf_counter() - generated}
    return directory / LIBRARY, timings


class RawLibrary:
    """The entry points both formulations share, called with ctypes (no CompiledBackend, so
    that entry points added to the current library only do not matter)."""

    def __init__(self, path, parameters):
        import ctypes

        import numpy as np
        self._np = np
        lib = ctypes.CDLL(str(path))
        vp, lg = ctypes.c_void_p, ctypes.c_long
        lib.bs_repeat.argtypes = [ctypes.c_int, vp, vp, vp, lg]
        lib.bs_evaluate.argtypes = [vp] * 6
        lib.bs_step.argtypes = [vp, vp, vp, vp, ctypes.c_double, lg, vp, vp, vp]
        for name in ('bs_repeat', 'bs_evaluate', 'bs_step'):
            getattr(lib, name).restype = ctypes.c_int
        self._lib, self.path = lib, path
        self._p = np.ascontiguousarray(parameters, dtype=float)

    def repeat(self, what, y, T, n):
        """bs_repeat: n evaluations of the expressions (what 0) or the derivative (1)."""
        return self._lib.bs_repeat(what, self._p.ctypes.data, y.ctypes.data, T.ctypes.data, n)

    def evaluate(self, y, q5, T):
        """(error code, q, u, u') at the integrated state y (pitch warm start q5)."""
        np = self._np
        q, u, ud = np.zeros(8), np.empty(8), np.empty(8)
        q[4] = q5
        y = np.ascontiguousarray(y, dtype=float)
        T = np.ascontiguousarray(T, dtype=float)
        err = self._lib.bs_evaluate(self._p.ctypes.data, y.ctypes.data, T.ctypes.data,
                                    q.ctypes.data, u.ctypes.data, ud.ctypes.data)
        return err, q, u, ud

    def step(self, y, q5, T, dt, n):
        """(error code, y, q5) after n RK4 steps of size dt from (y, q5)."""
        np = self._np
        y = np.array(y, dtype=float)
        q5a, done = np.array([q5], dtype=float), np.zeros(1, dtype=np.int64)
        q, u = np.empty(8), np.empty(8)
        T = np.ascontiguousarray(T, dtype=float)
        err = self._lib.bs_step(self._p.ctypes.data, y.ctypes.data, q5a.ctypes.data,
                                T.ctypes.data, dt, n, done.ctypes.data, q.ctypes.data,
                                u.ctypes.data)
        return err, y, float(q5a[0])
