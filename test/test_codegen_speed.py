"""Issue 12: the cheaper derivative and the fast first build compute what the previous
formulation computed.

The previous formulation (sympy's 'basic' CSE, ``pow()`` for every power, the previous runtime
and flags) is rebuilt by ``benchmarks/previous_model.py``; the current library must give the
same pitch, speeds, accelerations and trajectories to rounding.  The C printer is checked
against Python's own powers, the flag choice and the cache key directly, the faster
substitution of the derivation against sympy's ``subs``.
"""

import hashlib
import math
import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest
import sympy as sm

from bicycle_sim import Simulator
from bicycle_sim.dynamics import cbuild, codegen

BENCHMARKS = pathlib.Path(__file__).resolve().parents[1] / 'benchmarks'
needs_compiler = pytest.mark.skipif(codegen.find_compiler() is None, reason='no C compiler')


@pytest.mark.parametrize('exponent', [2, 3, -2, -3, sm.Rational(3, 2), sm.Rational(-1, 2),
                                      sm.Rational(-3, 2), sm.Rational(5, 2), 4, sm.Rational(4, 3)])
def test_printer_writes_small_powers_without_pow(exponent):
    x, y = sm.symbols('x y')
    exponent = sm.Rational(exponent)
    z, vz = sm.Symbol('z'), 0.3
    for base, value in ((x, {'x': 1.7}), (x + y, {'x': 1.7, 'y': 0.45})):
        power = float(sum(value.values())) ** float(exponent)
        # Alone, and in products and quotients (where the Mul printer moves a negative power
        # into a denominator).
        for expr, want in ((base ** exponent, power), (z * base ** exponent, vz * power),
                           (z / base ** exponent, vz / power), (base ** exponent / z, power / vz),
                           (1 / (z * base ** exponent), 1 / (vz * power))):
            text = cbuild.c_printer().doprint(expr)
            expanded = exponent.q in (1, 2) and abs(exponent) <= 3
            assert ('pow(' in text) != expanded, text
            # The C text is also Python: evaluate it and compare with Python's power.
            got = eval(text, {'sqrt': math.sqrt, 'pow': pow}, value | {'z': vz})  # noqa: S307
            assert got == pytest.approx(want, rel=1e-15, abs=0), (expr, text, got, want)


def test_printer_keeps_the_plain_forms():
    x = sm.Symbol('x')
    assert cbuild.c_printer().doprint(x ** -1) == '1.0/x'
    assert cbuild.c_printer().doprint(sm.sqrt(x)) == 'sqrt(x)'


def test_cpu_flags(tmp_path):
    info = tmp_path / 'cpuinfo'
    info.write_text('processor\t: 0\nflags\t\t: fpu avx2 fma\nbogomips\t: 1\n'
                    'processor\t: 1\nflags\t\t: other\n')
    assert cbuild.cpu_flags(info) == {'fpu', 'avx2', 'fma'}
    assert cbuild.cpu_flags(tmp_path / 'missing') == frozenset()


@needs_compiler
def test_compile_flags_need_the_cpu_and_the_machine():
    cc, v3 = codegen.find_compiler(), set(cbuild._V3_CPU_FLAGS)
    base = cbuild.BASE_CFLAGS
    assert cbuild.compile_flags(cc, 'aarch64', v3) == base
    assert cbuild.compile_flags(cc, 'x86_64', v3 - {'fma'}) == base
    assert cbuild.compile_flags(None, 'x86_64', v3) == base
    assert cbuild.compile_flags('/nonexistent/cc', 'x86_64', v3) == base
    expected = base + cbuild.X86_64_V3 if cbuild._accepts(cc, cbuild.X86_64_V3) else base
    assert cbuild.compile_flags(cc, 'x86_64', v3) == expected
    v4 = set(cbuild._V4_CPU_FLAGS)
    assert cbuild.compile_flags(cc, 'x86_64', v4 - {'avx512vl'}) == expected
    if cbuild._accepts(cc, cbuild.X86_64_V4):
        expected = base + cbuild.X86_64_V4
    assert cbuild.compile_flags(cc, 'x86_64', v4) == expected
    assert cbuild.compile_flags(cc, 'aarch64', v4) == base


@needs_compiler
def test_a_failed_compile_names_the_source_and_leaves_no_objects(tmp_path):
    source = tmp_path / 'broken.c'
    source.write_text('int x = ;\n')
    message = r'(?s)compiling .*broken\.c failed.*error: expected'
    with pytest.raises(codegen.BuildError, match=message):
        cbuild.compile_library(codegen.find_compiler(), source, tmp_path / 'broken.so')
    assert sorted(p.name for p in tmp_path.iterdir()) == ['broken.c']


@needs_compiler
def test_the_two_units_define_each_function_once():
    """The library links two compilations of model.c (BS_UNIT 1 and 2): every bs_ function is
    exported by exactly one, and the batch engine's calls reach unit 1's bs_consistent."""
    lib = Simulator()._backend.library_path
    out = subprocess.run(['nm', '-D', '--defined-only', str(lib)], capture_output=True,
                         text=True, check=True).stdout
    names = [line.split()[-1] for line in out.splitlines() if line.split()[-1].startswith('bs_')]
    assert len(names) == len(set(names))
    assert {'bs_step', 'bs_batch_step', 'bs_consistent', 'bs_adaptive', 'bs_imu'} <= set(names)


@needs_compiler
def test_compiled_key_changes_with_the_flags(monkeypatch):
    cc = codegen.find_compiler()
    key = codegen.compiled_key(cc)
    assert codegen.compiled_key(cc) == key
    monkeypatch.setattr(cbuild, 'compile_flags', lambda compiler: ('-O2', '-fPIC', '-shared'))
    assert codegen.compiled_key(cc) != key


def test_plain_equals_subs_with_derivatives():
    """_plain (xreplace) gives exactly what sympy's subs gave, also for a second derivative."""
    from bicycle_sim.dynamics.model import COORDINATES, INPUTS, SPEEDS, WhippleModel
    m = WhippleModel.__new__(WhippleModel)
    for stage in ('_define_parameters', '_define_frames_and_coordinates', '_define_kinematics'):
        getattr(m, stage)()
    q, u, t = m._q_t, m._u_t, m._t
    m._to_plain = (dict(zip(q, sm.symbols(COORDINATES))) | dict(zip(u, sm.symbols(SPEEDS)))
                   | dict(zip(m._T_t, sm.symbols(INPUTS))))
    m._qdot_to_u = {qi.diff(t): ui for qi, ui in zip(q, u)}
    N, pt = m._frame['N'], m._point
    rate = pt['fn'].pos_from(pt['dn']).dt(N).to_matrix(N)
    axle = pt['do'].pos_from(pt['dn']).dt(N).to_matrix(N)   # small: its second derivative too
    assert rate.has(sm.Derivative)
    assert axle.diff(t).xreplace(m._qdot_to_u).has(sm.Derivative)   # takes the subs path
    for expr in (rate, axle.diff(t)):
        old = sm.sympify(expr).subs(m._qdot_to_u).xreplace(m._to_plain)
        new = m._plain(expr)
        assert new == old
    assert not m._plain(rate).has(sm.Derivative)


@pytest.fixture(scope='module')
def formulations(tmp_path_factory):
    """(previous, current): the two libraries, with the benchmark bicycle's parameters."""
    if codegen.find_compiler() is None:
        pytest.skip('no C compiler')
    sys.path.insert(0, str(BENCHMARKS))
    import previous_model
    sim = Simulator()
    path, _ = previous_model.build_previous_library(tmp_path_factory.mktemp('previous'))
    return (previous_model.RawLibrary(path, sim._p),
            previous_model.RawLibrary(sim._backend.library_path, sim._p))


def _random_states(n, seed=12):
    rng = np.random.default_rng(seed)
    for _ in range(n):
        y = np.zeros(10)
        y[:7] = rng.uniform(-1, 1, 7) * [5, 5, 3, 0.6, 10, 1.2, 10]   # x, y, yaw, roll, ...
        y[7:] = rng.uniform(-1, 1, 3) * [2, 30, 3]                    # roll, wheel, steer rates
        yield y, rng.uniform(-5, 5, 3)


@pytest.mark.slow
def test_derivative_equals_the_previous_formulation(formulations):
    previous, current = formulations
    worst = 0.0
    for y, T in _random_states(200):
        results = [lib.evaluate(y, 0.3, T) for lib in (previous, current)]
        assert results[0][0] == results[1][0] == 0
        (_, q0, u0, a0), (_, q1, u1, a1) = results
        for old, new in ((q0, q1), (u0, u1), (a0, a1)):
            scale = 1.0 + np.max(np.abs(old))
            worst = max(worst, np.max(np.abs(new - old)) / scale)
    # Measured 1.4e-14 (rounding: fused multiply-adds, another elimination and order).
    assert worst < 1e-12, worst


@pytest.mark.slow
def test_trajectory_equals_the_previous_formulation(formulations):
    previous, current = formulations
    sim = Simulator()
    sim.reset(speed=4.6, roll_rate=0.5)
    y0, q50 = sim._y.copy(), float(sim._q5[0])
    for T in (np.zeros(3), np.array([0.5, -0.2, 0.3])):
        (e0, ya, qa), (e1, yb, qb) = (lib.step(y0, q50, T, 0.001, 3000) for lib in formulations)
        assert e0 == e1 == 0
        # 3 s at 1 kHz of the self-stable ride: rounding differences only.
        assert np.max(np.abs(yb - ya)) / (1.0 + np.max(np.abs(ya))) < 1e-11
        assert abs(qb - qa) < 1e-12


@pytest.mark.slow
@needs_compiler
def test_first_build_on_an_empty_cache(tmp_path):
    """An empty cache builds (parts reported) the very library the shared cache holds."""
    sim = Simulator()
    env = dict(os.environ, BICYCLE_SIM_CACHE_DIR=str(tmp_path / 'cache'))
    code = ('from bicycle_sim.dynamics import codegen; d, lib = codegen.generate(verbose=True); '
            'print(lib)')
    proc = subprocess.run([sys.executable, '-c', code], env=env, capture_output=True,
                          text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr
    for part in ('derived the equations of motion in', 'generated code in', 'compiled'):
        assert part in proc.stderr, proc.stderr
    built = pathlib.Path(proc.stdout.split()[-1])
    shared = pathlib.Path(sim._backend.library_path)
    assert built.name == shared.name   # the same compiled key
    digest = [hashlib.sha256((p.parent / 'model.c').read_bytes()).hexdigest()
              for p in (built, shared)]
    assert digest[0] == digest[1]      # generation is deterministic
    sys.path.insert(0, str(BENCHMARKS))
    import previous_model
    sim.reset(speed=4.6, roll_rate=0.5)
    y0, q50, T = sim._y.copy(), float(sim._q5[0]), np.array([0.0, 0.0, 0.1])
    runs = [previous_model.RawLibrary(p, sim._p).step(y0, q50, T, 0.001, 500)
            for p in (built, shared)]
    assert runs[0][0] == 0 and np.array_equal(runs[0][1], runs[1][1])
