"""Tests of bicycle_sim.parameters: names, the benchmark-to-Moore conversion, loading, errors."""

import math
import os
from pathlib import Path
import pickle
import re
import subprocess
import sys

import pytest
import yaml

from bicycle_sim.dynamics import parameters
from bicycle_sim.dynamics.parameters import (
    BENCHMARK_DESCRIPTIONS, BENCHMARK_PARAMETERS, benchmark_to_moore, bicycle_file,
    default_parameter_file, load_parameters, MOORE_DESCRIPTIONS, MOORE_PARAMETERS,
    ParameterError, validate_parameters,
)

# Meijaard, Papadopoulos, Ruina, Schwab (2007), "Linearized dynamics equations for the balance
# and steer of a bicycle: a benchmark and review", Proc. R. Soc. A 463:1955-1982, Table 1.
TABLE_1 = {
    'w': 1.02, 'c': 0.08, 'lam': math.pi / 10.0, 'g': 9.81,
    'rR': 0.3, 'mR': 2.0, 'IRxx': 0.0603, 'IRyy': 0.12,
    'xB': 0.3, 'zB': -0.9, 'mB': 85.0,
    'IBxx': 9.2, 'IByy': 11.0, 'IBzz': 2.8, 'IBxz': 2.4,
    'xH': 0.9, 'zH': -0.7, 'mH': 4.0,
    'IHxx': 0.05892, 'IHyy': 0.06, 'IHzz': 0.00708, 'IHxz': -0.00756,
    'rF': 0.35, 'mF': 3.0, 'IFxx': 0.1405, 'IFyy': 0.28,
}

# Table 1 converted to the Moore (2012) parameterisation: the constants of the PyDy
# Carvallo-Whipple example (converted with dtk.bicycle.benchmark_to_moore, front frame mass
# centre from the front wheel centre).
TABLE_1_MOORE = {
    'rf': 0.35, 'rr': 0.3,
    'd1': 0.9534570696121849, 'd2': 0.2676445084476887, 'd3': 0.03207142672761929,
    'l1': 0.4707271515135145, 'l2': -0.47792881146460797,
    'l3': -0.00597083392418685, 'l4': -0.3699518200282974,
    'mc': 85.0, 'md': 2.0, 'me': 4.0, 'mf': 3.0,
    'ic11': 7.178169776497895, 'ic22': 11.0, 'ic33': 4.821830223502103,
    'ic31': 3.8225535938357873,
    'id11': 0.0603, 'id22': 0.12,
    'ie11': 0.05841337700152972, 'ie22': 0.06, 'ie33': 0.007586622998470264,
    'ie31': 0.009119225261946298,
    'if11': 0.1405, 'if22': 0.28,
    'g': 9.81,
}

# A second, different bicycle (made up, but physical): longer wheelbase, less trail, steeper
# tilt, different masses and inertias.
OTHER_BICYCLE = {
    'w': 1.1, 'c': 0.06, 'lam': 0.35, 'g': 9.80665,
    'rR': 0.34, 'mR': 2.5, 'IRxx': 0.07, 'IRyy': 0.13,
    'xB': 0.35, 'zB': -1.0, 'mB': 75.0,
    'IBxx': 8.0, 'IByy': 10.0, 'IBzz': 2.5, 'IBxz': 2.0,
    'xH': 0.95, 'zH': -0.8, 'mH': 5.0,
    'IHxx': 0.08, 'IHyy': 0.07, 'IHzz': 0.02, 'IHxz': -0.01,
    'rF': 0.33, 'mF': 2.5, 'IFxx': 0.07, 'IFyy': 0.13,
}

# Relative tolerance of the conversion against the published values and against dtk.  The
# two implementations round differently; l3 is a small difference of larger terms and differs
# by 2.9e-15 relative (1.7e-17 m) for Table 1, every other value by at most 2.4e-16.
REL = 1e-14


def assert_close(actual, expected, rel=REL, abs_=1e-17):
    """Assert two parameter mappings have the same keys and values within tolerance."""
    assert set(actual) == set(expected)
    for name in expected:
        assert actual[name] == pytest.approx(expected[name], rel=rel, abs=abs_), name


def write_file(directory, parameters_, parameterisation='benchmark', name='bicycle.yaml'):
    """Write a parameter file and return its path."""
    path = Path(directory) / name
    content = {'parameterisation': parameterisation, 'parameters': dict(parameters_)}
    path.write_text(yaml.safe_dump(content, sort_keys=False), encoding='utf-8')
    return path


def dtk_benchmark_to_moore(bench):
    """Convert with DynamicistToolKit, an independent implementation, mapped to our names."""
    from dtk.bicycle import benchmark_to_moore as dtk_convert

    converted = dtk_convert(dict(bench))
    # dtk also returns the components the symmetric wheels and the xz-plane symmetry fix.
    assert converted.pop('id33') == converted['id11']
    assert converted.pop('if33') == converted['if11']
    for zero in ('ic12', 'ic23', 'ie12', 'ie23'):
        assert converted.pop(zero) == 0.0
    return converted


def test_names_are_ordered_as_specified():
    assert MOORE_PARAMETERS == (
        'rf', 'rr', 'd1', 'd2', 'd3', 'l1', 'l2', 'l3', 'l4', 'mc', 'md', 'me', 'mf',
        'ic11', 'ic22', 'ic33', 'ic31', 'id11', 'id22', 'ie11', 'ie22', 'ie33', 'ie31',
        'if11', 'if22', 'g')
    assert BENCHMARK_PARAMETERS == tuple(TABLE_1)
    assert len(set(MOORE_PARAMETERS)) == len(set(BENCHMARK_PARAMETERS)) == 26


@pytest.mark.parametrize('names, descriptions', [
    (MOORE_PARAMETERS, MOORE_DESCRIPTIONS),
    (BENCHMARK_PARAMETERS, BENCHMARK_DESCRIPTIONS),
])
def test_every_parameter_has_a_description_with_a_unit(names, descriptions):
    assert tuple(descriptions) == names
    for name in names:
        assert re.search(r'\[(m|kg|rad|kg m\^2|m/s\^2)\]$', descriptions[name]), name


def test_benchmark_to_moore_reproduces_the_published_conversion():
    converted = benchmark_to_moore(TABLE_1)
    assert tuple(converted) == MOORE_PARAMETERS
    assert all(type(value) is float for value in converted.values())
    assert_close(converted, TABLE_1_MOORE)


@pytest.mark.parametrize('bench', [TABLE_1, OTHER_BICYCLE], ids=['table1', 'other'])
def test_benchmark_to_moore_agrees_with_dtk(bench):
    assert_close(benchmark_to_moore(bench), dtk_benchmark_to_moore(bench))


def test_benchmark_to_moore_ignores_extra_keys_and_reports_missing_ones():
    with_extra = dict(TABLE_1, **{'lambda': TABLE_1['lam']})  # dtk's dict has both
    assert benchmark_to_moore(with_extra) == benchmark_to_moore(TABLE_1)
    incomplete = {name: value for name, value in TABLE_1.items() if name not in ('c', 'mB')}
    with pytest.raises(ParameterError, match='missing benchmark parameters: c, mB'):
        benchmark_to_moore(incomplete)


def test_default_file_is_table_1_and_agrees_with_the_moore_file():
    assert default_parameter_file().name == 'benchmark.yaml'
    from_benchmark = load_parameters()
    from_moore = load_parameters(bicycle_file('benchmark_moore'))
    assert tuple(from_benchmark) == tuple(from_moore) == MOORE_PARAMETERS
    assert all(type(value) is float for value in from_benchmark.values())
    assert_close(from_benchmark, from_moore)
    assert_close(from_moore, TABLE_1_MOORE, rel=0.0, abs_=0.0)  # written out in full


def test_shipped_files_hold_the_published_values():
    # Read back with plain PyYAML, independently of load_parameters.
    content = yaml.safe_load(default_parameter_file().read_text(encoding='utf-8'))
    assert content == {'parameterisation': 'benchmark', 'parameters': TABLE_1}
    content = yaml.safe_load(bicycle_file('benchmark_moore').read_text(encoding='utf-8'))
    assert content == {'parameterisation': 'moore', 'parameters': TABLE_1_MOORE}


def test_path_types_and_mappings_are_accepted(tmp_path):
    expected = load_parameters()
    path = write_file(tmp_path, TABLE_1)
    assert load_parameters(path) == expected
    assert load_parameters(str(path)) == expected
    assert load_parameters({'parameterisation': 'benchmark', 'parameters': TABLE_1}) == expected
    assert load_parameters(TABLE_1) == expected  # flat, benchmark names
    assert load_parameters(TABLE_1_MOORE) == TABLE_1_MOORE  # flat, Moore names
    with pytest.raises(TypeError, match='not int'):
        load_parameters(3)


def test_other_bicycle_loads_consistently_with_dtk(tmp_path):
    moore = load_parameters(write_file(tmp_path, OTHER_BICYCLE))
    assert_close(moore, dtk_benchmark_to_moore(OTHER_BICYCLE))
    assert moore['d1'] != pytest.approx(TABLE_1_MOORE['d1'])

    # Rebuild benchmark quantities from the Moore set (z down, C pitched by lam).
    lam, b = OTHER_BICYCLE['lam'], OTHER_BICYCLE
    cos, sin = math.cos(lam), math.sin(lam)
    d13 = moore['d1'] + moore['d3']
    assert d13 * cos + moore['d2'] * sin == pytest.approx(b['w'], rel=1e-14)
    # Both contact points on the ground at pitch lam (the holonomic constraint).
    assert -d13 * sin + moore['d2'] * cos == pytest.approx(b['rR'] - b['rF'], rel=1e-13)
    assert (moore['d1'] + sin * b['rR']) / cos - b['w'] == pytest.approx(b['c'], rel=1e-13)
    assert moore['l1'] * cos + moore['l2'] * sin == pytest.approx(b['xB'], rel=1e-14)
    assert -moore['l1'] * sin + moore['l2'] * cos - b['rR'] == pytest.approx(b['zB'], rel=1e-14)
    assert b['w'] + moore['l3'] * cos + moore['l4'] * sin == pytest.approx(b['xH'], rel=1e-14)
    assert (-moore['l3'] * sin + moore['l4'] * cos - b['rF']
            == pytest.approx(b['zH'], rel=1e-14))
    # A rotation keeps the trace and the determinant of each frame's xz inertia block.
    for body, xx, zz, xz in (('c', 'IBxx', 'IBzz', 'IBxz'), ('e', 'IHxx', 'IHzz', 'IHxz')):
        i11, i33, i31 = (moore[f'i{body}{axes}'] for axes in ('11', '33', '31'))
        assert i11 + i33 == pytest.approx(b[xx] + b[zz], rel=1e-14)
        assert i11 * i33 - i31 ** 2 == pytest.approx(b[xx] * b[zz] - b[xz] ** 2, rel=1e-13)

    # Round trip: write the converted set as a Moore file and read it back unchanged.
    assert load_parameters(write_file(tmp_path, moore, 'moore', 'other_moore.yaml')) == moore


def test_many_problems_are_reported_together(tmp_path):
    bench = dict(TABLE_1)
    del bench['c']                # missing
    bench['zh'] = -0.7            # unknown, close to zH
    bench['IFyy'] = 'heavy'       # non-numeric
    bench['mB'] = -85.0           # negative mass
    bench['IHxz'] = 0.5           # front assembly inertia not positive definite
    path = write_file(tmp_path, bench)
    with pytest.raises(ParameterError) as raised:
        load_parameters(path)
    error = raised.value
    assert isinstance(error, ValueError)
    assert error.source == str(path)
    assert len(error.problems) == 5
    message = str(error)
    assert message.splitlines()[0] == f'invalid bicycle parameters from {path}: 5 problems'
    assert message.splitlines()[1:] == ['  ' + problem for problem in error.problems]
    assert all(problem.startswith(f'{path}') for problem in error.problems)
    assert 'missing benchmark parameters: parameters.c' in message
    assert re.search(r":\d+: parameters\.zh: unknown benchmark parameter \(did you mean 'zH'\?\)",
                     message)
    assert "parameters.IFyy = 'heavy': must be a number (got a str)" in message
    assert 'parameters.mB = -85.0: must be > 0 (rear body (frame and rider) mass [kg])' in message
    assert re.search(r'parameters\.IHxz = 0\.5: the front handlebar and fork H inertia tensor is '
                     r'not positive definite \(principal moments -0\.46\d+, ', message)


def test_problems_carry_the_line_of_the_key(tmp_path):
    path = tmp_path / 'lines.yaml'
    text = default_parameter_file().read_text(encoding='utf-8')
    path.write_text(text.replace('  mB: 85.0 ', '  mB: 0.0  '), encoding='utf-8')
    line = next(number for number, content in enumerate(text.splitlines(), 1)
                if content.startswith('  mB:'))
    with pytest.raises(ParameterError) as raised:
        load_parameters(path)
    assert raised.value.problems == [
        f'{path}:{line}: parameters.mB = 0.0: must be > 0 (rear body (frame and rider) mass [kg])']


@pytest.mark.parametrize('name, value, expected', [
    ('mR', True, 'parameters.mR = True: must be a number (got a bool)'),
    ('w', '1.02', "parameters.w = '1.02': must be a number (got a str; write it without quotes"),
    ('IRxx', '6.03e-2', "parameters.IRxx = '6.03e-2': must be a number (got a str; write it "
                        'without quotes, and an exponent with a decimal point (1.0e-3, not 1e-3)'),
    ('rF', None, 'parameters.rF = None: must be a number (got a NoneType)'),
    ('g', float('nan'), 'parameters.g = nan: must be a finite number'),
    ('xB', float('inf'), 'parameters.xB = inf: must be a finite number'),
    ('g', 0.0, 'parameters.g = 0.0: must be > 0 (gravitational acceleration [m/s^2])'),
    ('rR', -0.3, 'parameters.rR = -0.3: must be > 0 (rear wheel radius [m])'),
    ('w', 0.0, 'parameters.w = 0.0: must be > 0 (wheelbase'),
    ('lam', math.pi / 2.0, f'parameters.lam = {math.pi / 2.0!r}: must be in (-pi/2, pi/2)'),
    ('lam', 18.0, 'parameters.lam = 18.0: must be in (-pi/2, pi/2), i.e. |lam| < '
                  '1.5707963267948966 (degrees given? use radians)'),
    ('IRyy', 0.5, 'parameters.IRxx = 0.0603, parameters.IRyy = 0.5 (symmetric wheel: IRzz = '
                  'IRxx): the rear wheel R inertia tensor violates the triangle inequality'),
    ('IBzz', 30.0, 'the rear body B inertia tensor violates the triangle inequality'),
    ('IFxx', -0.1405, 'parameters.IFxx = -0.1405, parameters.IFyy = 0.28 (symmetric wheel: IFzz '
                      '= IFxx): the front wheel F inertia tensor is not positive definite'),
    ('w', 0.5, 'parameters.w = 0.5, parameters.rR = 0.3, parameters.rF = 0.35: the wheels '
               'overlap: the distance between the wheel centres, 0.502494 m, must exceed the '
               'sum of the wheel radii, 0.65 m'),
])
def test_each_bad_value_is_named(tmp_path, name, value, expected):
    path = write_file(tmp_path, dict(TABLE_1, **{name: value}))
    with pytest.raises(ParameterError) as raised:
        load_parameters(path)
    assert len(raised.value.problems) == 1
    assert expected in raised.value.problems[0]


def test_trail_may_be_negative_and_a_flat_wheel_is_allowed():
    # A thin disc has Iyy = 2 Ixx exactly: the triangle inequality holds with equality.
    bench = dict(TABLE_1, c=-0.02, IRyy=2.0 * TABLE_1['IRxx'], IFyy=0.281)
    assert validate_parameters(bench, 'benchmark') == []
    assert load_parameters(bench)['d3'] > TABLE_1_MOORE['d3']


def test_moore_form_is_validated_too():
    moore = dict(TABLE_1_MOORE, ic31=8.0, md=0.0, d1=0.1, d2=0.1)
    problems = validate_parameters(moore)
    assert len(problems) == 3
    assert problems[0] == 'md = 0.0: must be > 0 (rear wheel mass (body D) [kg])'
    assert problems[1].startswith(
        'ic11 = 7.178169776497895, ic22 = 11.0, ic33 = 4.821830223502103, ic31 = 8.0: the '
        'rear frame C inertia tensor is not positive definite')
    assert 'the wheels overlap' in problems[2]
    assert validate_parameters(TABLE_1_MOORE) == []
    with pytest.raises(ValueError, match="'whipple' is not one of benchmark, moore"):
        validate_parameters(TABLE_1_MOORE, 'whipple')


def test_malformed_yaml_names_the_line(tmp_path):
    path = tmp_path / 'broken.yaml'
    path.write_text('parameterisation: benchmark\nparameters:\n  w: 1.02\n  c: [0.08\n  lam: 1\n',
                    encoding='utf-8')
    with pytest.raises(ParameterError) as raised:
        load_parameters(path)
    (problem,) = raised.value.problems
    assert re.match(re.escape(str(path)) + r':\d+:\d+: YAML syntax error: .+', problem)
    assert 'flow sequence' in problem


@pytest.mark.parametrize('text, expected', [
    ('- 1.02\n- 0.08\n', 'the top level must be a mapping with the keys parameterisation and '
                         'parameters, found a list'),
    ('just a string\n', 'the top level must be a mapping with the keys parameterisation '
                        'and parameters, found a str'),
    ('# nothing but a comment\n', 'the top level must be a mapping with the keys '
                                  'parameterisation and parameters, found an empty document'),
])
def test_top_level_must_be_a_mapping(tmp_path, text, expected):
    path = tmp_path / 'top.yaml'
    path.write_text(text, encoding='utf-8')
    with pytest.raises(ParameterError) as raised:
        load_parameters(path)
    assert raised.value.problems == [f'{path}: {expected}']


def test_flat_file_is_told_to_nest_its_parameters(tmp_path):
    path = tmp_path / 'flat.yaml'
    path.write_text(yaml.safe_dump(TABLE_1), encoding='utf-8')
    with pytest.raises(ParameterError) as raised:
        load_parameters(path)
    assert raised.value.problems == [
        f"{path}: the top level holds parameter names; nest them under a 'parameters' key, "
        "beside 'parameterisation: benchmark'"]


def test_missing_file(tmp_path):
    path = tmp_path / 'nowhere.yaml'
    with pytest.raises(ParameterError) as raised:
        load_parameters(path)
    assert raised.value.problems == [f'{path}: file not found']
    assert str(path) in str(raised.value)


def test_bad_parameterisation_and_top_level_keys(tmp_path):
    path = tmp_path / 'bad.yaml'
    text = default_parameter_file().read_text(encoding='utf-8')
    path.write_text(text.replace('parameterisation: benchmark', 'parameterisation: whipple\n'
                                 'parameter: 1'), encoding='utf-8')
    with pytest.raises(ParameterError) as raised:
        load_parameters(path)
    message = str(raised.value)
    assert "unknown top-level key 'parameter' (did you mean 'parameters'" in message
    assert ("parameterisation = 'whipple': allowed: benchmark, moore (the parameters are "
            "checked as 'benchmark', whose names they match best)") in message
    assert len(raised.value.problems) == 2

    content = {'parameters': dict(TABLE_1, mB=-1.0)}
    with pytest.raises(ParameterError) as raised:
        load_parameters(content)
    assert raised.value.problems[0].startswith("missing top-level key 'parameterisation'")
    assert raised.value.problems[1] == (
        'parameters.mB = -1.0: must be > 0 (rear body (frame and rider) mass [kg])')

    with pytest.raises(ParameterError) as raised:
        load_parameters({'parameterisation': 'moore', 'parameters': [1.0]})
    assert raised.value.problems == [
        'parameters = [1.0]: must be a mapping of parameter name to value']


def test_wrong_parameterisation_is_hinted(tmp_path):
    with pytest.raises(ParameterError) as raised:
        load_parameters(write_file(tmp_path, TABLE_1_MOORE, parameterisation='benchmark'))
    message = str(raised.value)
    assert "the names given look like the 'moore' parameterisation" in message
    assert 'parameters.rf: unknown benchmark parameter' in message


def test_duplicate_keys_are_problems(tmp_path):
    path = tmp_path / 'twice.yaml'
    text = default_parameter_file().read_text(encoding='utf-8')
    path.write_text(text.replace('  mB: 85.0', '  mB: 85.0\n  mB: 58.0'), encoding='utf-8')
    with pytest.raises(ParameterError) as raised:
        load_parameters(path)
    (problem,) = raised.value.problems
    assert re.fullmatch(re.escape(str(path)) + r':(\d+): parameters\.mB: duplicate key \(first '
                        r'on line (\d+)\); each key may appear only once', problem)


def test_flat_mappings_name_keys_without_prefix():
    with pytest.raises(ParameterError) as raised:
        load_parameters(dict(TABLE_1, **{'lambda': 0.3, 'mH': float('nan')}))
    assert raised.value.source is None
    assert raised.value.problems == [
        "lambda: unknown benchmark parameter (did you mean 'lam'?)",
        'mH = nan: must be a finite number (front handlebar and fork assembly mass [kg])']
    with pytest.raises(ParameterError, match='match neither parameterisation'):
        load_parameters({'g': 9.81})


def test_parameter_error_pickles():
    error = pickle.loads(pickle.dumps(ParameterError(['a: bad', 'b: worse'], 'x.yaml')))
    assert error.problems == ['a: bad', 'b: worse']
    assert error.source == 'x.yaml'
    assert str(error) == 'invalid bicycle parameters from x.yaml: 2 problems\n  a: bad\n  b: worse'


def test_bicycle_file_search_order(tmp_path, monkeypatch):
    source_tree = Path(parameters.__file__).resolve().parents[2] / 'config' / 'bicycles'
    assert bicycle_file('benchmark_moore') == source_tree / 'benchmark_moore.yaml'
    assert bicycle_file('benchmark.yaml') == source_tree / 'benchmark.yaml'
    with pytest.raises(ValueError, match='plain file name'):
        bicycle_file('../benchmark')

    # Pretend to be an installed module: no source tree, then the venv, then ament prefixes.
    monkeypatch.setattr(parameters, '__file__',
                        str(tmp_path / 'lib' / 'pkg' / 'dynamics' / 'parameters.py'))
    monkeypatch.setattr(sys, 'prefix', str(tmp_path / 'venv'))
    share = Path('share') / 'bicycle_sim' / 'config' / 'bicycles'
    first, second = tmp_path / 'ws1', tmp_path / 'ws2'
    monkeypatch.setenv('AMENT_PREFIX_PATH', os.pathsep.join([str(first), str(second)]))
    (second / share).mkdir(parents=True)
    (second / share / 'benchmark.yaml').write_text('parameterisation: benchmark\n')
    assert default_parameter_file() == second / share / 'benchmark.yaml'
    (tmp_path / 'venv' / share).mkdir(parents=True)
    (tmp_path / 'venv' / share / 'benchmark.yaml').write_text('parameterisation: benchmark\n')
    assert default_parameter_file() == tmp_path / 'venv' / share / 'benchmark.yaml'

    with pytest.raises(FileNotFoundError) as raised:
        bicycle_file('tandem')
    message = str(raised.value)
    tried = [tmp_path / 'lib' / 'config' / 'bicycles', tmp_path / 'venv' / share, first / share,
             second / share]
    positions = [message.index(f'  {directory / "tandem.yaml"}') for directory in tried]
    assert positions == sorted(positions)


def test_import_is_light():
    # Load the module file on its own, so that the package __init__ does not matter.
    code = (
        'import importlib.util, sys\n'
        f'spec = importlib.util.spec_from_file_location("p", {parameters.__file__!r})\n'
        'spec.loader.exec_module(importlib.util.module_from_spec(spec))\n'
        'print(" ".join(m for m in ("sympy", "scipy", "rclpy", "dtk", "pydy") '
        'if m in sys.modules))\n'
    )
    result = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True,
                            check=True)
    assert result.stdout.strip() == ''
