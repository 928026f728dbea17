"""The measured bicycles and riders (config/bicycles/) against bicycleparameters and yeadon.

Every shipped set is recomputed here with ``bicycleparameters`` (and ``yeadon`` for the riders)
from the raw data copied into test/data/bicycleparameters (a clone has no /work/shared), so
these tests are independent of the script that wrote the files.  Tolerances:

- the files' values against bicycleparameters' recomputation: 1e-13 relative (equal in every
  run seen: the files hold them with repr; NumPy's sums, in yeadon above all, may round the
  last bit differently from one process to another); a rider set's combined rear body
  against bicycleparameters' ``combine_bike_rider``: mass, mass centre and inertia tensor to
  1e-12 relative (measured: mass and mass centre equal, inertia 4e-18 of its largest
  component);
- the model's rear frame mass centre and inertia, upright (Simulator.body_poses, after the
  conversion to Moore's parameters), against bicycleparameters' combination: 1e-12 relative
  (measured 2.2e-16 and 3.2e-16);
- eigenvalues at 0 to 10 m/s by 0.1 against bicycleparameters' ``Bicycle.eig``, each
  eigenvalue to 1e-9 of its own magnitude (measured 8e-12; the smallest eigenvalue on the
  grid is 1.4e-4 /s, silver near its capsize speed);
- weave and capsize speeds (``bicycle_sim bicycles``) against the same root finding on
  bicycleparameters' eigenvalues: 1e-10 m/s (measured 1.1e-13);
- small nonlinear motions (1e-6 rad/s) at 1, 4 and 7 m/s, RK4 at dt = 0.5 ms, against
  exp(A t) of bicycleparameters' Meijaard2007Model: 1e-8 of the current amplitude (measured
  2.7e-9, gyro: RK4's error, 4.3e-8 at dt = 1 ms; the others 1e-11 to 2e-10);
- the data set's Benchmark bicycle equals config/bicycles/benchmark.yaml (Meijaard et al.
  2007 Table 1) exactly.
The ride of every set with a rider is in test_bicycles_ride.py.
"""

import contextlib
import hashlib
import io
from pathlib import Path
import re
import warnings

import numpy as np
import pytest
import yaml

from bicycle_sim import Simulator
from bicycle_sim.dynamics import catalogue, measured
from bicycle_sim.dynamics.linearisation import critical_speeds
from bicycle_sim.dynamics.parameters import (BENCHMARK_PARAMETERS, bicycle_file,
                                             load_parameters, shipped_bicycles,
                                             validate_parameters)
from reference_values import TABLE2_EIGENVALUES

REPO = Path(__file__).resolve().parents[1]
TEST_DATA = REPO / 'test' / 'data' / 'bicycleparameters'
SHARED_DATA = Path('/work/shared/reference/bicycleparameters')
#: Every shipped set: the 13 bicycles of the data set with complete parameters that the
#: validation accepts, and the 8 rider configurations of the data set on their bicycles.
MEASURED = (
    'balanceassistv1', 'balanceassistv1_jason', 'browser_jason', 'browserins',
    'browserins_jason', 'crescendo', 'fisher', 'gyro', 'gyro_child', 'pista', 'rigid',
    'rigid_jason', 'rigidcl', 'rigidcl_charlie', 'rigidcl_luke', 'silver', 'stratos',
    'stratos_jason')
SHIPPED = ('benchmark', 'benchmark_moore') + MEASURED
#: The data set's bicycles the parameter validation refuses (their measured inertia tensors
#: violate the triangle inequality), with the body concerned.
REFUSED = {'Browser': 'rear body B', 'Yellow': 'front handlebar and fork H',
           'Yellowrev': 'front handlebar and fork H'}
SPEEDS = np.linspace(0.0, 10.0, 101)


def _quiet():
    stack = contextlib.ExitStack()
    stack.enter_context(contextlib.redirect_stdout(io.StringIO()))
    stack.enter_context(warnings.catch_warnings())
    warnings.simplefilter('ignore')
    return stack


def _source(name):
    """(data-set bicycle, rider or None, from the raw measurements?) of a shipped set."""
    if name.startswith('benchmark'):
        return 'Benchmark', None, False
    header = measured.file_header(bicycle_file(name))
    rider = header['rider'].split()[0]
    return (header['bicycle'].split()[0], None if rider == 'none' else rider,
            '/RawData/' in header['files'].split()[0])


def _bp_bicycle(bicycle, rider=None, raw=True):
    import bicycleparameters as bp
    with _quiet():
        b = bp.Bicycle(bicycle, pathToData=str(TEST_DATA / 'data'), forceRawCalc=raw)
        if rider:
            b.add_rider(rider, reCalc=True)
    return b


@pytest.fixture(scope='module')
def references():
    """name -> (bicycleparameters Bicycle (with its rider), its nominal benchmark values)."""
    from bicycleparameters.io import remove_uncertainties
    out = {}
    for name in SHIPPED:
        b = _bp_bicycle(*_source(name))
        out[name] = b, {k: float(v) for k, v in
                        remove_uncertainties(b.parameters['Benchmark']).items()
                        if k in BENCHMARK_PARAMETERS}
    return out


def _values(name):
    content = yaml.safe_load(bicycle_file(name).read_text(encoding='utf-8'))
    assert content['parameterisation'] == 'benchmark'
    return {k: float(v) for k, v in content['parameters'].items()}


def test_every_measured_set_is_shipped():
    assert shipped_bicycles() == sorted(SHIPPED)
    for name in SHIPPED:
        load_parameters(name)   # valid, by name
    for name, body in REFUSED.items():
        problems = validate_parameters(_values_of(_bp_bicycle(name)), 'benchmark')
        assert len(problems) == 1 and f'the {body} inertia tensor violates the triangle ' \
            'inequality' in problems[0], problems


def _values_of(b):
    from bicycleparameters.io import remove_uncertainties
    values = remove_uncertainties(b.parameters['Benchmark'])
    return {k: float(values[k]) for k in BENCHMARK_PARAMETERS}


@pytest.mark.parametrize('name', MEASURED)
def test_provenance_names_the_data_and_its_files(name):
    header = measured.file_header(bicycle_file(name))
    assert set(header) == set(measured.HEADER_KEYS)
    assert 'commit e061bc9 of 2026-03-05' in header['source'] and 'BSD' in header['source']
    files = re.findall(r'(\S+\.txt) \(sha256 ([0-9a-f]{16})\)', header['files'])
    bicycle, rider, raw = _source(name)
    assert len(files) == (3 if rider else 1)
    for path, digest in files:   # the files the copy holds, byte for byte
        data = (TEST_DATA / 'data' / path).read_bytes()
        assert hashlib.sha256(data).hexdigest().startswith(digest), path
    assert files[0][0].startswith(f'bicycles/{bicycle}/')
    assert ('forceRawCalc=True' if raw else 'published benchmark parameters') in header['method']
    assert 'bicycleparameters 1.5.2' in header['generated']
    # each value's line gives its uncertainty (silver's published values have none)
    text = bicycle_file(name).read_text(encoding='utf-8')
    assert len(re.findall(r'^  \w+: \S+ +# \+/- ', text, flags=re.M)) == (
        0 if name == 'silver' else len(BENCHMARK_PARAMETERS))


@pytest.mark.parametrize('name', MEASURED)
def test_values_and_the_rider_combination_match_bicycleparameters(name, references):
    b, reference = references[name]
    ours = _values(name)
    bicycle, rider, _ = _source(name)
    rear = set(measured.REAR_BODY)
    for key in BENCHMARK_PARAMETERS:   # all but the rider's body B are bicycleparameters'
        if not (rider and key in rear):
            assert ours[key] == pytest.approx(reference[key], rel=1e-13, abs=0.0), key
    if rider is None:
        return
    assert ours['mB'] == pytest.approx(reference['mB'], rel=1e-12)
    centre = np.array([ours['xB'], ours['zB']])
    expected = np.array([reference['xB'], reference['zB']])
    assert np.max(np.abs(centre - expected)) <= 1e-12 * np.max(np.abs(expected))
    inertia, expected = (measured.inertia_tensor(v, 'B') for v in (ours, reference))
    assert np.max(np.abs(inertia - expected)) <= 1e-12 * np.max(np.abs(expected))
    # The rider is in it: the combination differs from the bicycle alone.
    alone = _values_of(_bp_bicycle(bicycle, None, True))
    assert ours['mB'] - alone['mB'] == pytest.approx(float(b.riderPar['Benchmark']['mB']),
                                                     rel=1e-12)


@pytest.mark.parametrize('name', SHIPPED)
def test_model_rear_frame_is_bicycleparameters_combination(name, references):
    # After the benchmark -> Moore conversion, the upright model's rear frame (C) has the
    # combined mass centre and inertia of bicycleparameters' rear body B (benchmark axes =
    # the model's N axes: x forward, y right, z down, origin at the rear contact).
    _, reference = references[name]
    sim = Simulator(name)
    centre, rotation = sim.body_poses()['rear_frame']
    p = sim.parameters
    ic = np.array([[p['ic11'], 0.0, p['ic31']], [0.0, p['ic22'], 0.0],
                   [p['ic31'], 0.0, p['ic33']]])
    expected = np.array([reference['xB'], 0.0, reference['zB']])
    assert np.max(np.abs(centre - expected)) <= 1e-12 * np.max(np.abs(expected))
    inertia = rotation @ ic @ rotation.T
    expected = measured.inertia_tensor(reference, 'B')
    assert np.max(np.abs(inertia - expected)) <= 1e-12 * np.max(np.abs(expected))
    assert p['mc'] == pytest.approx(reference['mB'], rel=1e-15)


def _matched(ours, theirs):
    """Per-eigenvalue relative differences, eigenvalues paired by the optimal assignment."""
    from scipy.optimize import linear_sum_assignment
    cost = np.abs(ours[:, None] - theirs[None, :])
    i, j = linear_sum_assignment(cost)
    return cost[i, j] / np.abs(theirs[j])


@pytest.mark.parametrize('name', SHIPPED)
def test_eigenvalues_match_bicycleparameters(name, references):
    b, _ = references[name]
    theirs, _ = b.eig(SPEEDS)
    sim = Simulator(name)
    worst = max(_matched(sim.eigenvalues(v), row).max() for v, row in zip(SPEEDS, theirs))
    assert worst <= 1e-9
    # bicycleparameters' eigenvalues are not ours trivially: a different bicycle differs
    other, _ = references['gyro' if name.startswith('benchmark') else 'benchmark'][0].eig(
        SPEEDS[1:2])
    assert _matched(sim.eigenvalues(SPEEDS[1]), other[0]).max() > 1e-3


@pytest.mark.parametrize('name', SHIPPED)
def test_weave_and_capsize_speeds_match_bicycleparameters(name, references):
    b, _ = references[name]
    grid = catalogue.parse_speeds('0:10:0.05')
    expected = critical_speeds(lambda v: np.sort_complex(b.eig(float(v))[0][0]), grid)
    ours = catalogue.describe(name, '0:10:0.05')
    for key in ('weave_speed', 'capsize_speed'):
        if expected[key] is None:
            assert ours[key] is None, key
        else:
            assert ours[key] == pytest.approx(expected[key], abs=1e-10), key
    assert expected['weave_speed'] is not None


def test_the_data_sets_benchmark_is_meijaard_2007(references):
    b, values = references['benchmark']
    assert values == _values('benchmark')
    assert load_parameters(values) == load_parameters('benchmark_moore') or np.allclose(
        list(load_parameters(values).values()),
        list(load_parameters('benchmark_moore').values()), rtol=1e-14, atol=0)
    for speed, expected in TABLE2_EIGENVALUES.items():
        got = b.eig(float(speed))[0][0]
        assert _matched(got, np.array(expected, dtype=complex)).max() < 1e-9, speed


@pytest.mark.parametrize('name', SHIPPED)
def test_small_nonlinear_motions_follow_bicycleparameters_linear_model(name):
    from bicycleparameters.models import Meijaard2007Model
    from bicycleparameters.parameter_sets import Meijaard2007ParameterSet
    from scipy.linalg import expm
    content = yaml.safe_load(bicycle_file(name).read_text(encoding='utf-8'))
    if content['parameterisation'] == 'moore':
        source = 'benchmark'    # the same bicycle; its Moore file is the one simulated
        content = yaml.safe_load(bicycle_file(source).read_text(encoding='utf-8'))
    model = Meijaard2007Model(Meijaard2007ParameterSet(dict(content['parameters'], v=1.0),
                                                       True))
    sim = Simulator(name, dt=0.0005)
    eps = 1e-6
    x0 = np.array([0.0, 0.0, eps, -0.5 * eps])
    for speed in (1.0, 4.0, 7.0):
        A, _ = model.form_state_space_matrices(v=speed)
        sim.reset(speed=speed, roll_rate=x0[2], steer_rate=x0[3])
        for t in (0.25, 0.5, 1.0):
            sim.step(int(round(t / sim.dt)) - sim.steps)
            linear = expm(A * t) @ x0
            ours = np.array([sim.q[3], sim.q[6], sim.u[3], sim.u[6]])
            assert np.max(np.abs(ours - linear)) < 1e-8 * np.max(np.abs(linear)), (speed, t)
            assert np.max(np.abs(linear)) > 0.05 * eps


_VALUE_LINE = re.compile(r'^  (\w+): (\S+) +(# .*)$')


def _same_numbers(shipped, regenerated, name):
    """The same text but for the last bits of the values: each to 1e-13 relative (NumPy's
    sums, in yeadon above all, round differently from one process to another; 4e-16 seen)."""
    old, new = shipped.splitlines(), regenerated.splitlines()
    assert len(old) == len(new), name
    for a, b in zip(old, new):
        ma, mb = _VALUE_LINE.match(a), _VALUE_LINE.match(b)
        if ma is None or mb is None:
            assert a == b, name
            continue
        assert (ma[1], ma[3]) == (mb[1], mb[3]), name
        assert float(ma[2]) == pytest.approx(float(mb[2]), rel=1e-13, abs=0.0), (name, ma[1])


def test_regenerated_files_are_the_shipped_ones():
    if not (SHARED_DATA / 'data' / 'bicycles').is_dir():
        pytest.skip(f'the BicycleParameters data set ({SHARED_DATA}) is absent: the shipped '
                    'bicycle files are not regenerated')
    import importlib.util
    spec = importlib.util.spec_from_file_location('make_bicycles',
                                                  REPO / 'tools' / 'make_bicycles.py')
    make_bicycles = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(make_bicycles)
    texts, refused = make_bicycles.generate(SHARED_DATA)
    assert sorted(name[:-5] for name in texts) == sorted(MEASURED)
    for name, text in texts.items():
        _same_numbers((REPO / 'config' / 'bicycles' / name).read_text(encoding='utf-8'), text,
                      name)
    assert sorted(refused) == sorted(f'{name.lower()}.yaml' for name in REFUSED)
    # The copy the other tests use is the data set's, byte for byte.
    copied = [p for p in (TEST_DATA / 'data').rglob('*') if p.is_file()]
    assert len(copied) == 26
    for path in copied:
        assert path.read_bytes() == (SHARED_DATA / path.relative_to(TEST_DATA)).read_bytes()
    assert (TEST_DATA / 'LICENSE.txt').read_bytes() == (SHARED_DATA / 'LICENSE.txt').read_bytes()
