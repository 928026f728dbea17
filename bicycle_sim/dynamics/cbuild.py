"""The C side of the generated code: the expression printer and the compiler flags.

Used by :mod:`bicycle_sim.dynamics.codegen`.  The printer imports sympy (only code generation
needs it); the flags do not.  Both are part of the cache keys (this file is a key source and
the flags are hashed into the compiled key).

Measured on the project's 2-core machine (x86-64, gcc 12; callgrind instruction counts of one
whole state derivative, README "Performance"): ``pow()`` calls for the model's small powers
cost 7 % of a derivative; ``-O3`` unrolls the runtime's fixed-size loops (5 x 5 and 3 x 3
factorisations, the projection), which ``-O2`` leaves as loops; fused multiply-adds
(``-march=x86-64-v3 -ffp-contract=fast``) take a third off the generated expressions.
``-fno-tree-vectorize`` (measured alternating in one process, 2026-12-14): a whole derivative
0.728 us instead of 0.862 us and an RK4 step 3.28 us instead of 3.84 us with gcc's automatic
vectorisation, whose packing of the scalar expressions into vectors cost more than it gave; it
also chose which products to fuse with which sums differently in the scalar functions and
their vector variants (the batch engine's), which then differed in the last bit.
"""

import functools
import pathlib
import platform
import subprocess

from bicycle_sim.errors import BuildError

#: Flags of every build.  -ffp-contract=fast lets the compiler fuse a*b + c into one rounding
#: (ISO C mode, -std=c99, turns it off by default); -fno-tree-vectorize: see the module
#: docstring (the batch engine's vectors are written out, GCC vector extensions).
BASE_CFLAGS = ('-O3', '-fPIC', '-shared', '-std=c99', '-fno-math-errno', '-ffp-contract=fast',
               '-fno-tree-vectorize')
#: x86-64-v3 (AVX2, FMA, BMI1/2, F16C, LZCNT, MOVBE; Intel Haswell and AMD Excavator and
#: later): used when the CPU has every one of these and the compiler knows the level.
X86_64_V3 = ('-march=x86-64-v3',)
_V3_CPU_FLAGS = frozenset({'avx', 'avx2', 'bmi1', 'bmi2', 'f16c', 'fma', 'abm', 'movbe',
                           'xsave'})
#: x86-64-v4 (x86-64-v3 and AVX-512 F, BW, CD, DQ, VL): used instead where the CPU has these
#: too.  Its 32 vector registers of 8 doubles hold 8 bicycles a vector (:data:`LANES`).
X86_64_V4 = ('-march=x86-64-v4',)
_V4_CPU_FLAGS = _V3_CPU_FLAGS | {'avx512f', 'avx512bw', 'avx512cd', 'avx512dq', 'avx512vl'}
#: The argument of the generated functions' variants that receives the sines and cosines of
#: the coordinates (runtime.c computes them once per state).
TRIG_ARRAY = 'tq'
#: Its length: a sine and a cosine of each of the eight coordinates.
TRIG_SIZE = 16
#: Largest |exponent| the printer writes as products (with sqrt for half-integers).
MAX_EXPANDED_POWER = 3


def cpu_flags(path='/proc/cpuinfo'):
    """The CPU feature flags of the first processor in ``path`` (empty if unreadable)."""
    try:
        text = pathlib.Path(path).read_text(errors='replace')
    except OSError:
        return frozenset()
    for line in text.splitlines():
        name, _, value = line.partition(':')
        if name.strip() == 'flags':
            return frozenset(value.split())
    return frozenset()


@functools.lru_cache(maxsize=None)
def _accepts(compiler, flags):
    """Whether ``compiler`` accepts ``flags`` (preprocessing an empty C file)."""
    try:
        return subprocess.run([compiler, *flags, '-E', '-x', 'c', '-'], input='',
                              capture_output=True, text=True, timeout=30).returncode == 0
    except (OSError, subprocess.SubprocessError):
        return False


def compile_flags(compiler, machine=None, cpu=None):
    """The flags the library is compiled with: :data:`BASE_CFLAGS`, plus on an x86-64
    ``machine`` (default this one) :data:`X86_64_V4` if its ``cpu`` flags (default
    :func:`cpu_flags`) include all of x86-64-v4, else :data:`X86_64_V3` if they include all
    of x86-64-v3, when ``compiler`` accepts the level."""
    machine = platform.machine() if machine is None else machine
    if compiler is None or machine.lower() not in ('x86_64', 'amd64'):
        return BASE_CFLAGS
    cpu = set(cpu_flags() if cpu is None else cpu)
    for needed, level in ((_V4_CPU_FLAGS, X86_64_V4), (_V3_CPU_FLAGS, X86_64_V3)):
        if needed <= cpu and _accepts(compiler, level):
            return BASE_CFLAGS + level
    return BASE_CFLAGS


def compile_library(compiler, source, output, flags=None):
    """Compile the library ``output`` from ``source`` (model.c) with ``flags`` (default
    :func:`compile_flags`), as two units at once (runtime.c's BS_UNIT: the scalar code, and
    the batch engine's vector code), then link; BuildError with the compiler's message if that
    fails."""
    flags = compile_flags(compiler) if flags is None else flags
    objects = [output.with_name(f'{output.stem}-{unit}.o') for unit in (1, 2)]
    commands = [[compiler, *flags, f'-DBS_UNIT={unit}', '-c', '-o', str(obj), str(source)]
                for unit, obj in zip((1, 2), objects)]
    link = [compiler, *flags, '-o', str(output), *map(str, objects), '-lm']

    def check(cmd, code, err):
        if code != 0:
            raise BuildError(f'compiling {source} failed ({" ".join(cmd)}):\n{err}')
    try:
        procs = [subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                  text=True) for cmd in commands]
        errors = [proc.communicate()[1] for proc in procs]   # both finish first
        for cmd, proc, err in zip(commands, procs, errors):
            check(cmd, proc.returncode, err)
        proc = subprocess.run(link, capture_output=True, text=True)
        check(link, proc.returncode, proc.stderr)
    finally:
        for obj in objects:   # not part of the cache unit
            obj.unlink(missing_ok=True)


def c_printer(coordinates=()):
    """A sympy C99 printer that writes x**n for 0 < |n| <= 3, n an integer or half-integer,
    as products, ``sqrt`` and one division instead of a call of ``pow()`` (about 140
    instructions each), and sin(q), cos(q) of the symbols ``coordinates[i]`` as the array
    entries ``tq[2 i]``, ``tq[2 i + 1]`` (hoisted: the runtime computes them once per state);
    the indices i it wrote are added to its set ``hoisted``."""
    import sympy as sm
    from sympy.printing.c import C99CodePrinter
    from sympy.printing.precedence import PRECEDENCE
    index = {s: i for i, s in enumerate(coordinates)}

    class ExpressionPrinter(C99CodePrinter):
        hoisted = set()

        def _print_sin(self, expr):
            return self._trig(expr, 0) or super()._print_sin(expr)

        def _print_cos(self, expr):
            return self._trig(expr, 1) or super()._print_cos(expr)

        def _trig(self, expr, offset):
            i = index.get(expr.args[0])
            if i is None:
                return None
            self.hoisted.add(i)
            return f'{TRIG_ARRAY}[{2 * i + offset}]'

        def _print_Pow(self, expr):
            base, exp = expr.as_base_exp()
            if not (exp.is_Rational and exp.q in (1, 2) and 0 < abs(exp) <= MAX_EXPANDED_POWER
                    and exp not in (sm.S.One, sm.S.Half, sm.S.NegativeOne)):
                return super()._print_Pow(expr)
            factors = [self.parenthesize(base, PRECEDENCE['Mul'])] * int(abs(exp))
            if exp.q == 2:
                factors.append(f'sqrt({self._print(base)})')
            # Parenthesised: the Mul printer puts x**(3/2) of a*x**(-3/2) in a denominator.
            product = '*'.join(factors)
            return f'(1.0/({product}))' if exp < 0 else f'({product})'
    return ExpressionPrinter()


#: The expression sets that also get a vector variant ``expr_<set>_v`` for the batch engine.
VECTOR_SETS = ('holonomic', 'constraints', 'dynamics')
#: Bicycles per vector (GCC vector extensions), as the compiler's target decides: 8 doubles in
#: one AVX-512 register (x86-64-v4), else 4 (one AVX2 register, or two SSE2 ones).  Measured
#: (batch of 64, one core, alternating in one process, 2026-12-14): v3 with 4 lanes 751,000
#: bicycle-steps/s, v4 with 4 lanes 805,000/s, v4 with 8 lanes 1,150,000-1,210,000/s; 8 lanes
#: in AVX2 registers ran at half the rate of 4 (twice the registers' worth of live values).
LANES = {'x86-64-v4': 8, 'other': 4}
_BROADCAST = {n: ', '.join(['(x)'] * n) for n in LANES.values()}
#: The vector types and helpers the ``_v`` variants use (emitted once, before them).
VECTOR_PRELUDE = f"""#ifdef __AVX512F__
#define BS_LANES {LANES['x86-64-v4']}
#define VB(x) ((vd){{{_BROADCAST[LANES['x86-64-v4']]}}}) /* a scalar on every lane */
#else
#define BS_LANES {LANES['other']}
#define VB(x) ((vd){{{_BROADCAST[LANES['other']]}}})
#endif
typedef double vd __attribute__((vector_size(8 * BS_LANES)));
typedef long long vl __attribute__((vector_size(8 * BS_LANES)));
static inline vd vsqrt_lanes(vd x)
{{
    for (int l = 0; l < BS_LANES; ++l)
        x[l] = sqrt(x[l]);
    return x;
}}
/* sqrt of a vector lane by lane (correctly rounded, as sqrt), or of a scalar. */
#define vsqrt(x) _Generic((x), vd: vsqrt_lanes, default: sqrt)(x)
"""


def c_functions(func, args, outputs, used, eliminated, cprinter):
    """C lines of one expression set: ``expr_<func>_t(tq, inputs..., outputs...)`` reads the
    sines and cosines of the coordinates q[i] from tq[2 i], tq[2 i + 1] (printer permitting;
    ``EXPR_<FUNC>_TRIG`` is the bit mask of the i it reads), and ``expr_<func>(inputs...,
    outputs...)`` computes those and calls it; for :data:`VECTOR_SETS` (with
    :func:`c_printer`'s printer) also ``expr_<func>_v``, the same operations on
    :data:`LANES` bicycles at once (every array a vector per entry but the parameters p,
    which are the same for all).  ``used``:
    (array, index, symbol) of the inputs read; ``eliminated``: sympy's cse result;
    ``cprinter``: :func:`c_printer`'s (or any C printer, whose functions then compute their
    own sines and cosines)."""
    replacements, reduced = eliminated
    params = ', '.join([f'const double *{a}' for a in args]
                       + [f'double *{name}' for name, _ in outputs])
    hoisted = getattr(cprinter, 'hoisted', set())
    hoisted.clear()
    inputs = [(s, f'{a}[{i}]', a != 'p') for a, i, s in used]
    temporaries = [(sym, cprinter.doprint(e), e.free_symbols) for sym, e in replacements]
    results, k = [], 0
    for name, group in outputs:
        results += [(f'{name}[{j}]', cprinter.doprint(reduced[k + j]), reduced[k + j])
                    for j in range(len(group))]
        k += len(group)
    body = [f'    const double {s} = {text};' for s, text, _ in inputs]
    body += [f'    const double {sym} = {text};' for sym, text, _ in temporaries]
    body += [f'    {target} = {text};' for target, text, _ in results]
    mask = sum(1 << i for i in hoisted)
    trig = [f'    tq[{2 * i}] = sin(q[{i}]);\n    tq[{2 * i + 1}] = cos(q[{i}]);'
            for i in sorted(hoisted)]
    names = ', '.join([*args, *(name for name, _ in outputs)])
    lines = [f'#define EXPR_{func.upper()}_TRIG {mask:#x}',
             f'static void expr_{func}_t(const double *tq, {params})', '{', *body, '}',
             f'static void expr_{func}({params})', '{', f'    double tq[{TRIG_SIZE}];', *trig,
             f'    expr_{func}_t(tq, {names});', '}', '']
    if func in VECTOR_SETS and hasattr(cprinter, 'hoisted'):   # (sin, cos: scalar only)
        lines += _vector_function(func, args, outputs, inputs, temporaries, results)
    return lines


def _vector_function(func, args, outputs, inputs, temporaries, results):
    """``expr_<func>_v``: the lines of ``expr_<func>_t`` on vectors (see c_functions).

    The parameters are put on every lane first, so that every operation is one of vectors as
    in ``_t`` it is one of scalars: the compiler then fuses the same products and sums into
    multiply-adds in both (a product of parameters turned into a vector before it is added
    would be rounded once more), and a member equals a Simulator run but for a rare last
    bit."""
    body = [f'    const vd {s} = ' + (f'VB({text})' if not is_vector else text) + ';'
            for s, text, is_vector in inputs]
    body += [f'    const vd {sym} = ' + (_vector_text(text) if free else f'VB({text})') + ';'
             for sym, text, free in temporaries]
    body += [f'    {target} = ' + (_vector_text(text) if e.free_symbols else f'VB({text})')
             + ';' for target, text, e in results]
    params = ', '.join([f'const {"double" if a == "p" else "vd"} *{a}' for a in args]
                       + [f'vd *{name}' for name, _ in outputs])
    return [f'static void expr_{func}_v(const vd *tq, {params})', '{', *body, '}', '']


def _vector_text(text):
    """A printed expression on vectors: its sqrt is :data:`VECTOR_PRELUDE`'s vsqrt (of a
    vector or of a scalar, whichever its argument is)."""
    return text.replace('sqrt(', 'vsqrt(')
