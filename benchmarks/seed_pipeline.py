"""Baseline: the seed's own PyDy pipeline for the Carvallo-Whipple bicycle.

This module reproduces the PyDy "Carvallo-Whipple Bicycle Model" example (the project seed)
exactly: the same reference frames, points, constraints, Baumgarte stabilisation (alpha = 10),
``KanesMethod(..., constraint_solver='CRAMER')``, benchmark constants, ``fsolve`` for the
initial pitch angle, and ``System.generate_ode_function(generator='cython',
linear_sys_solver='sympy:CRAMER')``.  It then times ``System.integrate()`` (scipy ``odeint``,
PyDy's default solver, with its default tolerances) over the benchmark run: 4.6 m/s, initial
roll rate 0.5 rad/s, 10 s, output sampled at 1 kHz.

State order used by PyDy (``System.states`` = ``KanesMethod.q`` + ``KanesMethod.u``, i.e.
independent then dependent)::

    q1, q2, q3, q4, q7, q5, u4, u6, u7, u1, u2, u3, u5, u8

Nothing heavy happens at import time; sympy and pydy are imported inside the functions.
"""

import contextlib
import shutil
import sys
import tempfile
import time

import numpy as np

#: Names of the states in the order PyDy uses for this model.
STATE_NAMES = ('q1', 'q2', 'q3', 'q4', 'q7', 'q5',
               'u4', 'u6', 'u7', 'u1', 'u2', 'u3', 'u5', 'u8')

#: ``System.evaluate_ode()`` at the initial state as printed in the seed (same state order).
SEED_INITIAL_XDOT = np.array([
    4.6, 0.0, 0.0, 0.5, 0.0, 0.0,
    -2.42701635e-01, 1.86020828e-14, 8.45665204e+00, -0.0, -0.0, 6.30804237e-01,
    -6.77562581e-15, 1.59446424e-14,
])

INITIAL_SPEED = 4.6  # m/s
INITIAL_ROLL_RATE = 0.5  # rad/s
#: The speeds the seed's velocity constraints determine from u4, u6, u7.
DEPENDENT_SPEEDS = ('u1', 'u2', 'u3', 'u5', 'u8')


def _derive_seed_model():
    """Derive the seed's equations of motion symbolically.

    Returns
    =======
    kane : sympy.physics.mechanics.KanesMethod
        With ``kanes_equations`` already called.
    syms : dict
        Name -> sympy symbol / dynamicsymbol for every constant, coordinate and speed, plus
        ``'holonomic'`` (the configuration constraint expression).
    """
    import sympy as sm
    import sympy.physics.mechanics as mec

    class ReferenceFrame(mec.ReferenceFrame):
        """Subclass that enforces the desired unit vector indice style."""

        def __init__(self, *args, **kwargs):
            kwargs.pop('indices', None)
            kwargs.pop('latexs', None)
            lab = args[0].lower()
            tex = r'\hat{{{}}}_{}'
            super().__init__(*args, indices=('1', '2', '3'),
                             latexs=(tex.format(lab, '1'), tex.format(lab, '2'),
                                     tex.format(lab, '3')),
                             **kwargs)

    N = ReferenceFrame('N')
    A = ReferenceFrame('A')
    B = ReferenceFrame('B')
    C = ReferenceFrame('C')
    D = ReferenceFrame('D')
    E = ReferenceFrame('E')
    F = ReferenceFrame('F')

    q1, q2, q3, q4 = mec.dynamicsymbols('q1 q2 q3 q4')
    q5, q6, q7, q8 = mec.dynamicsymbols('q5 q6 q7 q8')
    u1, u2, u3, u4 = mec.dynamicsymbols('u1 u2 u3 u4')
    u5, u6, u7, u8 = mec.dynamicsymbols('u5 u6 u7 u8')

    # Orientations: yaw, roll, pitch of the rear frame, then steer of the front frame.
    A.orient(N, 'Axis', (q3, N['3']))
    B.orient(A, 'Axis', (q4, A['1']))
    C.orient(B, 'Axis', (q5, B['2']))
    E.orient(C, 'Axis', (q7, C['3']))

    rf, rr = sm.symbols('rf rr')
    d1, d2, d3 = sm.symbols('d1 d2 d3')
    l1, l2, l3, l4 = sm.symbols('l1 l2 l3 l4')
    g = sm.symbols('g')
    mc, md, me, mf = sm.symbols('mc md me mf')
    ic11, ic22, ic33, ic31 = sm.symbols('ic11 ic22 ic33 ic31')
    id11, id22 = sm.symbols('id11 id22')
    ie11, ie22, ie33, ie31 = sm.symbols('ie11 ie22 ie33 ie31')
    if11, if22 = sm.symbols('if11 if22')

    T4, T6, T7 = mec.dynamicsymbols('T4 T6 T7')

    o = mec.Point('o')
    dn = mec.Point('dn')
    dn.set_pos(o, q1*N['1'] + q2*N['2'])
    do = mec.Point('do')
    do.set_pos(dn, -rr*B['3'])
    co = mec.Point('co')
    co.set_pos(do, l1*C['1'] + l2*C['3'])
    ce = mec.Point('ce')
    ce.set_pos(do, d1*C['1'])
    fo = mec.Point('fo')
    fo.set_pos(ce, d2*E['3'] + d3*E['1'])
    eo = mec.Point('eo')
    eo.set_pos(fo, l3*E['1'] + l4*E['3'])
    fn = mec.Point('fn')
    fn.set_pos(fo, rf*E['2'].cross(A['3']).cross(E['2']).normalize())

    holonomic = fn.pos_from(dn).dot(A['3'])

    t = mec.dynamicsymbols._t
    kinematical = [q1.diff(t) - u1,
                   q2.diff(t) - u2,
                   q3.diff(t) - u3,
                   q4.diff(t) - u4,
                   q5.diff(t) - u5,
                   q7.diff(t) - u7]

    A.set_ang_vel(N, u3*N['3'])
    B.set_ang_vel(A, u4*A['1'])
    C.set_ang_vel(B, u5*B['2'])
    D.set_ang_vel(C, u6*C['2'])
    E.set_ang_vel(C, u7*C['3'])
    F.set_ang_vel(E, u8*E['2'])

    o.set_vel(N, 0*N['1'])
    dn.set_vel(N, u1*N['1'] + u2*N['2'])
    do.v2pt_theory(dn, N, D)
    co.v2pt_theory(do, N, C)
    ce.v2pt_theory(do, N, C)
    fo.v2pt_theory(ce, N, E)
    eo.v2pt_theory(fo, N, E)
    fn.v2pt_theory(fo, N, F)

    nonholonomic = [
        dn.vel(N).dot(A['1']),
        dn.vel(N).dot(A['2']),
        fn.vel(N).dot(A['1']),
        fn.vel(N).dot(A['2']),
        fn.vel(N).dot(A['3']),
    ]

    Ic = mec.inertia(C, ic11, ic22, ic33, 0, 0, ic31)
    Id = mec.inertia(C, id11, id22, id11, 0, 0, 0)
    Ie = mec.inertia(E, ie11, ie22, ie33, 0, 0, ie31)
    If = mec.inertia(E, if11, if22, if11, 0, 0, 0)

    rear_frame = mec.RigidBody('Rear Frame', co, C, mc, (Ic, co))
    rear_wheel = mec.RigidBody('Rear Wheel', do, D, md, (Id, do))
    front_frame = mec.RigidBody('Front Frame', eo, E, me, (Ie, eo))
    front_wheel = mec.RigidBody('Front Wheel', fo, F, mf, (If, fo))
    bodies = [rear_frame, rear_wheel, front_frame, front_wheel]

    Fco = (co, mc*g*A['3'])
    Fdo = (do, md*g*A['3'])
    Feo = (eo, me*g*A['3'])
    Ffo = (fo, mf*g*A['3'])
    Tc = (C, T4*A['1'] - T6*B['2'] - T7*C['3'])
    Td = (D, T6*C['2'])
    Te = (E, T7*C['3'])
    loads = [Fco, Fdo, Feo, Ffo, Tc, Td, Te]

    # Baumgarte stabilisation of the holonomic constraint.
    acc_constraints = [c.diff(t) for c in nonholonomic]
    alpha = sm.symbols('alpha')
    acc_constraints[-1] += 2*alpha*nonholonomic[-1] + alpha**2*holonomic

    kane = mec.KanesMethod(N,
                           [q1, q2, q3, q4, q7],
                           [u4, u6, u7],
                           kd_eqs=kinematical,
                           q_dependent=[q5],
                           configuration_constraints=[holonomic],
                           u_dependent=[u1, u2, u3, u5, u8],
                           velocity_constraints=nonholonomic,
                           acceleration_constraints=acc_constraints,
                           constraint_solver='CRAMER')
    kane.kanes_equations(bodies, loads)

    syms = {str(s): s for s in (
        rf, rr, d1, d2, d3, l1, l2, l3, l4, g, mc, md, me, mf, ic11, ic22, ic33, ic31,
        id11, id22, ie11, ie22, ie33, ie31, if11, if22, alpha)}
    syms.update({s.name: s for s in (q1, q2, q3, q4, q5, q7, u1, u2, u3, u4, u5, u6, u7, u8)})
    syms['holonomic'] = holonomic
    syms['nonholonomic'] = nonholonomic
    return kane, syms


def _seed_constants(syms):
    """Return the seed's benchmark constants (Meijaard 2007 in Moore 2012 form)."""
    values = {
        'rf': 0.35,
        'rr': 0.3,
        'd1': 0.9534570696121849,
        'd3': 0.03207142672761929,
        'd2': 0.2676445084476887,
        'l1': 0.4707271515135145,
        'l2': -0.47792881146460797,
        'l4': -0.3699518200282974,
        'l3': -0.00597083392418685,
        'mc': 85.0,
        'md': 2.0,
        'me': 4.0,
        'mf': 3.0,
        'id11': 0.0603,
        'id22': 0.12,
        'if11': 0.1405,
        'if22': 0.28,
        'ic11': 7.178169776497895,
        'ic22': 11.0,
        'ic31': 3.8225535938357873,
        'ic33': 4.821830223502103,
        'ie11': 0.05841337700152972,
        'ie22': 0.06,
        'ie31': 0.009119225261946298,
        'ie33': 0.007586622998470264,
        'g': 9.81,
        'alpha': 10.0,
    }
    return {syms[k]: v for k, v in values.items()}


@contextlib.contextmanager
def _time_cython_build(record):
    """Time the ``setup.py build_ext`` subprocess(es) PyDy runs inside code generation.

    PyDy's ``CythonMatrixGenerator.compile`` calls ``subprocess.check_output`` once to cythonize
    and compile the generated sources.  This temporarily wraps that call (in the
    ``pydy.codegen.cython_code`` namespace only) to accumulate its wall time in
    ``record['compile_s']`` and keep its output in ``record['build_log']``.
    """
    import subprocess

    from pydy.codegen import cython_code

    class _TimedSubprocess:
        STDOUT = subprocess.STDOUT
        CalledProcessError = subprocess.CalledProcessError

        @staticmethod
        def check_output(*args, **kwargs):
            start = time.perf_counter()
            try:
                out = subprocess.check_output(*args, **kwargs)
            except subprocess.CalledProcessError as err:
                record['build_log'] = (err.output or b'').decode(errors='replace')
                raise
            finally:
                record['compile_s'] = (record.get('compile_s', 0.0)
                                       + time.perf_counter() - start)
            record['build_log'] = out.decode(errors='replace')
            return out

    original = cython_code.subprocess
    cython_code.subprocess = _TimedSubprocess
    try:
        yield record
    finally:
        cython_code.subprocess = original


def build_seed_system(cache_dir=None):
    """Build the seed's PyDy ``System`` with its cython right-hand side.

    Parameters
    ==========
    cache_dir : str or None
        Directory for PyDy's generated sources and build artifacts (kept afterwards).  If None,
        a fresh temporary directory is used and removed once the module has been imported.
        PyDy always regenerates and recompiles; nothing is reused between calls.

    Returns
    =======
    system : pydy.system.System
        With constants, initial conditions, ``times`` (the seed's 30 fps, 10 s grid) and the
        generated cython ``evaluate_ode_function`` set.
    info : dict
        ``derivation_s`` (frames through ``kanes_equations``), ``generation_s`` (the whole
        ``generate_ode_function`` call), ``compile_s`` (its cython + C compiler subprocess),
        ``codegen_s`` (``generation_s - compile_s``: sympy CRAMER solve, CSE, C printing),
        ``initial_pitch`` (rad), ``build_dir`` (None if temporary), ``state_names``,
        ``eval_holonomic`` (callable ``(q5, q4, q7) -> constraint residual [m]``) and
        ``build_log`` (output of the build subprocess).
    """
    import sympy as sm
    from pydy.system import System
    from scipy.optimize import fsolve

    start = time.perf_counter()
    kane, syms = _derive_seed_model()
    derivation_s = time.perf_counter() - start

    system = System(kane)
    system.constants = _seed_constants(syms)
    c = system.constants
    d1, d2, d3, rf, rr = (syms[k] for k in ('d1', 'd2', 'd3', 'rf', 'rr'))
    q4, q5, q7 = syms['q4'], syms['q5'], syms['q7']

    holonomic_func = sm.lambdify((q5, q4, q7, d1, d2, d3, rf, rr), syms['holonomic'])
    geometry = (c[d1], c[d2], c[d3], c[rf], c[rr])
    initial_pitch = fsolve(holonomic_func, 0.0, args=(0.0, 0.0) + geometry)[0]

    s = syms
    system.initial_conditions = {
        s['q1']: 0.0,
        s['q2']: 0.0,
        s['q3']: 0.0,
        s['q4']: 0.0,
        s['q5']: initial_pitch,
        s['q7']: 0.0,
        s['u1']: INITIAL_SPEED,
        s['u2']: 0.0,
        s['u3']: 0.0,
        s['u4']: INITIAL_ROLL_RATE,
        s['u5']: 0.0,
        s['u6']: -INITIAL_SPEED/c[rr],
        s['u7']: 0.0,
        s['u8']: -INITIAL_SPEED/c[rf],
    }
    fps = 30
    duration = 10.0
    system.times = np.linspace(0.0, duration, num=int(duration*fps))

    state_names = tuple(str(x).replace('(t)', '') for x in system.states)
    if state_names != STATE_NAMES:
        raise RuntimeError(f'unexpected PyDy state order {state_names}')

    build_dir = cache_dir if cache_dir is not None else tempfile.mkdtemp(
        prefix='bicycle_sim_seed_', suffix='.pydy_compile')
    record = {'compile_s': 0.0, 'build_log': ''}
    start = time.perf_counter()
    try:
        with _time_cython_build(record):
            system.generate_ode_function(generator='cython',
                                         linear_sys_solver='sympy:CRAMER',
                                         tmp_dir=build_dir)
    except Exception as err:
        raise RuntimeError(f'PyDy cython build failed in {build_dir}:\n'
                           f'{record["build_log"][-4000:]}') from err
    finally:
        if cache_dir is None:
            shutil.rmtree(build_dir, ignore_errors=True)
    generation_s = time.perf_counter() - start

    def eval_holonomic(q5_value, q4_value, q7_value):
        """Holonomic constraint residual [m] for the seed's constants."""
        return holonomic_func(q5_value, q4_value, q7_value, *geometry)

    # The seed's own velocity constraints, linear in the speeds: A_dep u_dep + A_ind u_ind = 0.
    nh = sm.Matrix(syms['nonholonomic']).subs(c)
    dep = [s[k] for k in DEPENDENT_SPEEDS]
    ind = [s[k] for k in ('u4', 'u6', 'u7')]
    coords = [s[k] for k in ('q3', 'q4', 'q5', 'q7')]
    constraint_matrices = sm.lambdify(coords, (nh.jacobian(dep), nh.jacobian(ind)))

    info = {
        'derivation_s': derivation_s,
        'generation_s': generation_s,
        'compile_s': record['compile_s'],
        'codegen_s': generation_s - record['compile_s'],
        'initial_pitch': float(initial_pitch),
        'build_dir': cache_dir,
        'state_names': state_names,
        'eval_holonomic': eval_holonomic,
        'constraint_matrices': constraint_matrices,
        'build_log': record['build_log'],
    }
    return system, info


def consistent_initial_conditions(system, info):
    """The seed's initial conditions with u1, u2, u3, u5, u8 solved from its constraints.

    The seed starts from u1 = 4.6 m/s, but its first no-slip constraint (the velocity of the
    point dn along a1, which the seed's kinematics make the rear wheel's material contact
    point) is u1 cos q3 + u2 sin q3 = 0: its own constraints make u1 = u2 = 0 (the seed's q1, q2
    do not follow the contact point; they stay put when the equations are used consistently).
    The other dependent speeds follow from u4, u6, u7 in the same solve.  Returns a new dict
    for ``system.initial_conditions``.
    """
    ic = dict(system.initial_conditions)
    by_name = {str(k).replace('(t)', ''): k for k in ic}
    values = {name: ic[sym] for name, sym in by_name.items()}
    A_dep, A_ind = info['constraint_matrices'](*(values[k] for k in ('q3', 'q4', 'q5', 'q7')))
    u_ind = np.array([values[k] for k in ('u4', 'u6', 'u7')], dtype=float)
    u_dep = np.linalg.solve(np.array(A_dep, dtype=float), -np.array(A_ind, dtype=float) @ u_ind)
    for name, value in zip(DEPENDENT_SPEEDS, u_dep):
        ic[by_name[name]] = float(value)
    return ic


def time_seed_integration(system, duration=10.0, rate_hz=1000.0, repeats=3, **solver_kwargs):
    """Time ``system.integrate()`` (the seed's odeint pipeline) over ``duration`` seconds.

    Sets ``system.times = np.linspace(0, duration, int(duration*rate_hz) + 1)`` so that the
    output is sampled like the project's fixed-step simulator, then runs ``integrate()``
    ``repeats`` times and keeps the best wall time (``time.perf_counter``).  ``solver_kwargs``
    (e.g. ``rtol``, ``atol``) go to ``odeint`` (default: its defaults, rtol = atol = 1.49e-8).

    Returns
    =======
    dict
        ``seconds`` (best integration time), ``all_seconds``, ``real_time_factor``
        (``duration / seconds``), ``duration``, ``rate_hz``, ``n_samples``, ``final_state``
        (ndarray, PyDy state order), ``n_steps`` and ``n_rhs_evals`` (odeint's internal step
        and RHS evaluation counts, from one extra untimed run), ``initial_xdot`` (a copy of
        ``system.evaluate_ode()`` at the initial state), ``state_names``, ``trajectory``
        (ndarray, one row a sample).
    """
    system.times = np.linspace(0.0, duration, int(duration*rate_hz) + 1)
    # PyDy's generated RHS returns the same preallocated xdot buffer on every call, so copy it
    # before odeint overwrites it.
    initial_xdot = np.array(system.evaluate_ode(), dtype=float, copy=True)

    all_seconds = []
    trajectory = None
    for _ in range(max(1, int(repeats))):
        start = time.perf_counter()
        trajectory = system.integrate(**solver_kwargs)
        all_seconds.append(time.perf_counter() - start)
    seconds = min(all_seconds)

    # One extra, untimed run for odeint's statistics (same solver, same tolerances).
    _, stats = system.integrate(full_output=True, **solver_kwargs)

    return {
        'seconds': seconds,
        'all_seconds': all_seconds,
        'real_time_factor': duration/seconds,
        'duration': duration,
        'rate_hz': rate_hz,
        'n_samples': len(system.times),
        'final_state': np.array(trajectory[-1], dtype=float),
        'n_steps': int(stats['nst'][-1]),
        'n_rhs_evals': int(stats['nfe'][-1]),
        'initial_xdot': initial_xdot,
        'state_names': tuple(str(x).replace('(t)', '') for x in system.states),
        'trajectory': np.array(trajectory, dtype=float),
    }


def main():
    """Build the seed system, time a 10 s run at 1 kHz output and print the numbers."""
    system, info = build_seed_system()
    print(f'derivation (frames .. kanes_equations): {info["derivation_s"]:8.2f} s')
    print(f'generate_ode_function (cython, CRAMER): {info["generation_s"]:8.2f} s')
    print(f'  of which cython + C compile:          {info["compile_s"]:8.2f} s')
    print(f'  of which sympy solve/CSE/C printing:  {info["codegen_s"]:8.2f} s')
    print(f'initial pitch: {np.rad2deg(info["initial_pitch"]):.6f} deg')

    result = time_seed_integration(system)
    np.set_printoptions(precision=8, linewidth=99)
    print('state order:', ' '.join(result['state_names']))
    print('evaluate_ode() at x0:')
    print(result['initial_xdot'])
    error = np.max(np.abs(result['initial_xdot'] - SEED_INITIAL_XDOT))
    print(f'max |difference| from seed printout: {error:.3e}')
    print(f'integrate() {result["duration"]:g} s, {result["n_samples"]} samples: '
          f'best {result["seconds"]:.4f} s of '
          + ', '.join(f'{s:.4f}' for s in result['all_seconds'])
          + f' -> real-time factor {result["real_time_factor"]:.1f}')
    print(f'odeint: {result["n_steps"]} steps, {result["n_rhs_evals"]} RHS evaluations')
    print('final state:')
    print(result['final_state'])
    x = result['final_state']
    residual = info['eval_holonomic'](x[5], x[3], x[4])
    print(f'holonomic constraint residual at t = {result["duration"]:g} s: {residual:.3e} m')
    return 0


if __name__ == '__main__':
    sys.exit(main())
