"""Benchmark of issue 12's goals (``make bench``): the derivative, the RK4 step, the first build.

Prints each goal next to its figure and its baseline, all measured in this run:

- one whole state derivative (``bs_repeat`` what = 1: Newton pitch, dependent speeds,
  projection) and one RK4 step (``bs_step``), current library against the previous
  formulation (``previous_model.py``: sympy's 'basic' CSE, pow(), the previous runtime and
  -O2), alternating the two, best of several repeats;
- the first build on an empty cache (derive, generate, compile; a fresh process with its own
  empty ``BICYCLE_SIM_CACHE_DIR``) against the seed's own derivation plus its cython build
  (``seed_pipeline.build_seed_system``), also alternating, each in a fresh process.

The machine's load (``os.getloadavg``) is printed before and after: on the shared 2-core
machine every absolute figure depends on it, the ratios much less.
"""

import argparse
import json
import math
import os
import pathlib
import re
import subprocess
import sys
import tempfile
import time

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

from bench_core import best_of  # noqa: E402, I100 (found by the path set above)
import previous_model  # noqa: E402

from bicycle_sim import Simulator  # noqa: E402

#: The goals and the issue's figures of the previous formulation on the loaded machine
#: (2.09 us, 9.0 us, 43 s): the derivative and the step goals are ratios to those, met when
#: the ratio measured here (both formulations under the same load) is at least as large.
GOALS = {'derivative_us': (1.0, 2.09), 'step_us': (4.5, 9.0), 'first_build_s': (15.0, 43.0)}
_FIRST_BUILD = ('import time; t = time.perf_counter(); from bicycle_sim.dynamics import codegen; '
                'codegen.generate(verbose=True); from bicycle_sim import Simulator; '
                's = Simulator(); s.reset(speed=4.6); s.step(1); '
                'print("TOTAL", time.perf_counter() - t)')
_SEED_BUILD = ('import json, sys; sys.path.insert(0, sys.argv[1]); import seed_pipeline; '
               'system, info = seed_pipeline.build_seed_system(); '
               'print("SEED", json.dumps({k: info[k] for k in '
               '("derivation_s", "generation_s", "compile_s")}))')


def load():
    """The 1-minute load average, as a string."""
    return '%.2f' % os.getloadavg()[0]


def first_build():
    """One first build on an empty cache in a fresh process: {total_s, derive_s, ...}."""
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, BICYCLE_SIM_CACHE_DIR=cache)
        start = time.perf_counter()
        proc = subprocess.run([sys.executable, '-c', _FIRST_BUILD], env=env, check=True,
                              capture_output=True, text=True)
        wall = time.perf_counter() - start
    parts = {'wall_s': wall}
    for key, pattern in (('derive_s', r'derived the equations of motion in ([\d.]+) s'),
                         ('generate_s', r'generated code in ([\d.]+) s'),
                         ('compile_s', r'compiled \S+ in ([\d.]+) s')):
        found = re.search(pattern, proc.stderr)
        parts[key] = float(found.group(1)) if found else math.nan
    return parts


def seed_build():
    """The seed's derivation and cython build in a fresh process: {wall_s, ...}."""
    start = time.perf_counter()
    proc = subprocess.run([sys.executable, '-c', _SEED_BUILD, str(HERE)], check=True,
                          capture_output=True, text=True)
    wall = time.perf_counter() - start
    line = [ln for ln in proc.stdout.splitlines() if ln.startswith('SEED ')][-1]
    return {'wall_s': wall, **json.loads(line[5:])}


def bench_builds(repeats):
    """Best (by wall time) of ``repeats`` alternating first builds and seed builds."""
    ours, seed = [], []
    for _ in range(repeats):
        ours.append(first_build())
        seed.append(seed_build())
    return min(ours, key=lambda r: r['wall_s']), min(seed, key=lambda r: r['wall_s'])


def bench_derivative(previous, current, y, q5, repeats, n=20000, steps=5000):
    """Per-call costs [us] of both libraries' derivative and RK4 step, alternating."""
    T = np.zeros(3)
    costs = {name: {'derivative_us': math.inf, 'step_us': math.inf}
             for name in ('previous', 'current')}
    for _ in range(repeats):
        for name, lib in (('previous', previous), ('current', current)):
            d = best_of(1, lambda: lib.repeat(1, y, T, n)) / n * 1e6
            s = best_of(1, lambda: lib.step(y, q5, T, 0.001, steps)) / steps * 1e6
            costs[name]['derivative_us'] = min(costs[name]['derivative_us'], d)
            costs[name]['step_us'] = min(costs[name]['step_us'], s)
    return costs


_DRIVER = r"""
#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
typedef int (*repeat_t)(int, const double *, const double *, const double *, long);
typedef int (*step_t)(const double *, double *, double *, const double *, double, long, long *,
                      double *, double *);
int main(int argc, char **argv)
{
    void *lib = dlopen(argv[1], RTLD_NOW);
    if (!lib) { fprintf(stderr, "%s\n", dlerror()); return 2; }
    int what = atoi(argv[2]);
    long n = atol(argv[3]);
    double p[26], y[10], q5 = atof(argv[4]), T[3] = {0, 0, 0}, q[8], u[8];
    long done;
    for (int i = 0; i < 26; ++i) p[i] = atof(argv[5 + i]);
    for (int i = 0; i < 10; ++i) y[i] = atof(argv[31 + i]);
    if (what < 2)
        return ((repeat_t)dlsym(lib, "bs_repeat"))(what, p, y, T, n);
    return ((step_t)dlsym(lib, "bs_step"))(p, y, &q5, T, 0.001, n, &done, q, u);
}
"""


def instructions(libraries, parameters, y, q5, n=2000):
    """Instructions per derivative and per RK4 step of each library (callgrind: repeatable
    under any load), or None without valgrind or a C compiler."""
    import shutil
    from bicycle_sim.dynamics import codegen
    compiler = codegen.find_compiler()
    if compiler is None or shutil.which('valgrind') is None:
        return None
    with tempfile.TemporaryDirectory() as work:
        driver = pathlib.Path(work) / 'driver'
        (driver.parent / 'driver.c').write_text(_DRIVER)
        subprocess.run([compiler, '-O2', '-o', str(driver), str(driver) + '.c', '-ldl'],
                       check=True, capture_output=True)
        numbers = [repr(float(v)) for v in (q5, *parameters, *y)]
        counts = {}
        for name, path in libraries.items():
            for key, what, calls in (('derivative', 1, n), ('step', 2, n // 4)):
                out = pathlib.Path(work) / f'cg-{name}-{key}'
                subprocess.run(['valgrind', '--tool=callgrind', f'--callgrind-out-file={out}',
                                '--toggle-collect=bs_repeat', '--toggle-collect=bs_step',
                                str(driver), str(path), str(what), str(calls), *numbers],
                               check=True, capture_output=True)
                total = re.search(r'^(?:summary|totals):\s+(\d+)', out.read_text(), re.M)
                counts[name, key] = int(total.group(1)) / calls
    return counts


def _countable(library, directory):
    """(a build of the current model.c that valgrind can run, a note for the output): valgrind
    runs no AVX-512, so an x86-64-v4 library is counted as its x86-64-v3 build."""
    from bicycle_sim.dynamics import cbuild, codegen
    compiler = codegen.find_compiler()
    library = pathlib.Path(library)
    if compiler is None or cbuild.X86_64_V4[0] not in cbuild.compile_flags(compiler):
        return library, ''
    v3 = pathlib.Path(directory) / 'current-v3.so'
    cbuild.compile_library(compiler, library.parent / 'model.c', v3,
                           cbuild.BASE_CFLAGS + cbuild.X86_64_V3)
    return v3, '; of the x86-64-v3 build: valgrind runs no AVX-512'


def _goal_line(label, key, figure, baseline, unit, absolute=False):
    """One goal: figure, baseline, their ratio, the goal and whether it is met (by the ratio
    against the issue's figure, or with ``absolute`` by the figure itself)."""
    goal, issue = GOALS[key]
    met = figure <= goal if absolute else baseline / figure >= issue / goal
    need = f'<= {goal:g} {unit}' if absolute else f'<= {goal:g} {unit} = {issue / goal:.2f}x'
    return (f'  {label:<34} {figure:8.3f} {unit}  baseline {baseline:8.3f} {unit}  '
            f'ratio {baseline / figure:5.2f}x  goal {need}: {"met" if met else "NOT met"}')


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--repeats', type=int, default=7, help='repeats of the timings')
    parser.add_argument('--build-repeats', type=int, default=2, help='first builds of each')
    parser.add_argument('--skip-build', action='store_true', help='no first-build timings')
    args = parser.parse_args(argv)
    print(f'issue 12 goals (load average {load()} at the start; 2 cores):')
    sim = Simulator()
    sim.reset(speed=4.6, roll_rate=0.5)
    with tempfile.TemporaryDirectory() as directory:
        path, built = previous_model.build_previous_library(directory)
        previous = previous_model.RawLibrary(path, sim._p)
        current = previous_model.RawLibrary(sim._backend.library_path, sim._p)
        costs = bench_derivative(previous, current, sim._y.copy(), float(sim._q5[0]),
                                 args.repeats)
        counted, note = _countable(current.path, directory)
        counts = instructions({'previous': path, 'current': counted}, sim._p,
                              sim._y, float(sim._q5[0]))
    print(f'cost per call, best of {args.repeats} alternating (baseline: the previous '
          "formulation, built in this run; goal: the issue's ratio):")
    for label, key in (('whole derivative', 'derivative_us'), ('one RK4 step', 'step_us')):
        print(_goal_line(label, key, costs['current'][key], costs['previous'][key], 'us'))
    if counts:
        parts = [f"{key} {counts['current', key]:.0f} against {counts['previous', key]:.0f} "
                 f"({counts['previous', key] / counts['current', key]:.2f}x)"
                 for key in ('derivative', 'step')]
        print(f'  instructions per call (callgrind, independent of the load{note}): '
              + ', RK4 '.join(parts))
    print(f'  (the previous formulation built here: derive {built["derive_s"]:.1f} s, '
          f"'basic' CSE + printing {built['generate_s']:.1f} s, -O2 {built['compile_s']:.1f} s)")
    if not args.skip_build:
        ours, seed = bench_builds(args.build_repeats)
        print(f'first build on an empty cache, best of {args.build_repeats} alternating '
              '(fresh processes):')
        print(_goal_line('derive + generate + compile + step', 'first_build_s', ours['wall_s'],
                         seed['wall_s'], 's', absolute=True).replace('baseline', 'seed    '))
        print(f"  parts: derive {ours['derive_s']:.1f} s, generate {ours['generate_s']:.1f} s, "
              f"compile {ours['compile_s']:.1f} s; seed (PyDy derivation + cython build): "
              f"derive {seed['derivation_s']:.1f} s, generate + build "
              f"{seed['generation_s']:.1f} s (of which compiling {seed['compile_s']:.1f} s)")
    print(f'load average {load()} at the end')
    return 0


if __name__ == '__main__':
    sys.exit(main())
