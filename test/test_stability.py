"""``bicycle_sim eig``: eigenvalues against speed, weave and capsize speeds, plot, JSON.

References and tolerances: the benchmark's weave and capsize speeds (Meijaard et al. 2007,
4.29238253634111 and 6.02426201538837 m/s) to 1e-6 as the issue asks (they agree to 1e-12);
a second, different bicycle (bicycleparameters' Browser with rider Jason) against
bicycleparameters' independent Meijaard2007Model: eigenvalues to 1e-8, critical speeds to 1e-8.
"""

import json
import math

import numpy as np
import pytest

from bicycle_sim.cli import eig
from bicycle_sim.dynamics import linearisation as linear
from bicycle_sim.dynamics import stability
from bicycle_sim.dynamics.parameters import BENCHMARK_PARAMETERS
from reference_values import CAPSIZE_SPEED as CAPSIZE
from reference_values import TABLE2_EIGENVALUES, WEAVE_SPEED as WEAVE


@pytest.fixture(scope='module')
def benchmark():
    return stability.analyze(None, np.arange(0.0, 10.0 + 1e-9, 0.1))


def test_benchmark_weave_and_capsize_speeds(benchmark):
    assert benchmark['weave_speed'] == pytest.approx(WEAVE, abs=1e-6)
    assert benchmark['capsize_speed'] == pytest.approx(CAPSIZE, abs=1e-6)
    speeds = np.array(benchmark['speeds'])
    stable = np.array(benchmark['stable'])
    np.testing.assert_array_equal(stable, (speeds > WEAVE) & (speeds < CAPSIZE))
    # Meijaard et al. 2007 Table 2 (also checked to 1e-9 in test_simulator).
    for v in (2, 5, 8):
        i = int(round(v / 0.1))
        assert speeds[i] == pytest.approx(v)
        eig = np.array([complex(*z) for z in benchmark['eigenvalues'][i]])
        expected = sorted(TABLE2_EIGENVALUES[v], key=lambda z: (z.real, z.imag))
        np.testing.assert_allclose(eig, expected, rtol=0, atol=1e-9)


@pytest.fixture(scope='module')
def browser(tmp_path_factory):
    """bicycleparameters' Browser bicycle with rider Jason, in a benchmark-form file."""
    import yaml
    from bicycleparameters.parameter_dicts import meijaard2007_browser_jason as values
    assert set(BENCHMARK_PARAMETERS) <= set(values)
    path = tmp_path_factory.mktemp('bicycles') / 'browser_jason.yaml'
    path.write_text(yaml.safe_dump({'parameterisation': 'benchmark', 'parameters': {
        name: float(values[name]) for name in BENCHMARK_PARAMETERS}}))
    return path, dict(values)


def _reference_eigenvalues(values, speeds):
    from bicycleparameters.models import Meijaard2007Model
    from bicycleparameters.parameter_sets import Meijaard2007ParameterSet
    model = Meijaard2007Model(Meijaard2007ParameterSet(values, True))
    evals, _ = model.calc_eigen(v=np.asarray(speeds, dtype=float))
    return np.array([sorted(row, key=lambda z: (z.real, z.imag)) for row in evals])


def test_second_bicycle_against_bicycleparameters(browser):
    path, values = browser
    speeds = np.arange(0.0, 10.0 + 1e-9, 0.25)
    result = stability.analyze(str(path), speeds)
    ours = np.array([[complex(*z) for z in row] for row in result['eigenvalues']])
    ref = _reference_eigenvalues(values, speeds)
    assert not np.allclose(ref, _reference_eigenvalues(
        dict(values, **_benchmark_values()), speeds))   # a different bicycle indeed
    np.testing.assert_allclose(ours, ref, rtol=0, atol=1e-8)
    # Critical speeds: the same root finding on the reference's eigenvalues.
    expected = linear.critical_speeds(lambda v: _reference_eigenvalues(values, [v])[0],
                                      speeds)   # the speeds are the bracketing grid
    assert expected['weave_speed'] is not None and expected['capsize_speed'] is not None
    assert result['weave_speed'] == pytest.approx(expected['weave_speed'], abs=1e-8)
    assert result['capsize_speed'] == pytest.approx(expected['capsize_speed'], abs=1e-8)
    assert abs(result['weave_speed'] - WEAVE) > 0.1
    assert result['parameters'] == str(path)


def _benchmark_values():
    import yaml
    from bicycle_sim.dynamics.parameters import default_parameter_file
    with open(default_parameter_file()) as f:
        return yaml.safe_load(f)['parameters']


def test_command_json_and_plot(tmp_path, capsys):
    png = tmp_path / 'eig.png'
    assert eig.main(['--speeds', '0:10:0.5', '--json', '--plot', str(png)]) == 0
    out = json.loads(capsys.readouterr().out)
    assert set(out) >= {'weave_speed', 'capsize_speed', 'speeds', 'eigenvalues', 'stable'}
    assert out['weave_speed'] == pytest.approx(WEAVE, abs=1e-6)
    assert out['capsize_speed'] == pytest.approx(CAPSIZE, abs=1e-6)
    assert len(out['speeds']) == 21 and out['speeds'][-1] == 10.0
    assert np.array(out['eigenvalues']).shape == (21, 4, 2)
    data = png.read_bytes()
    assert data[:8] == b'\x89PNG\r\n\x1a\n' and len(data) > 20000
    import matplotlib.image
    image = matplotlib.image.imread(str(png))
    assert image.shape[0] > 300 and image.shape[1] > 500
    assert np.unique(image.reshape(-1, image.shape[2]), axis=0).shape[0] > 50  # not blank


def test_command_text(capsys):
    assert eig.main(['--speeds', '4:7:0.5']) == 0
    out = capsys.readouterr().out
    assert 'weave speed 4.292383 m/s, capsize speed 6.024262 m/s' in out
    assert 'self-stable from 4.2924 to 6.0243 m/s' in out


def test_speeds_outside_the_range_are_reported_as_not_found(capsys):
    assert eig.main(['--speeds', '7:9:0.5', '--json']) == 0
    out = json.loads(capsys.readouterr().out)
    assert out['weave_speed'] is None and out['capsize_speed'] is None


@pytest.mark.parametrize('arguments, message', [
    (['--speeds', '1:2'], "'1:2' is not START:STOP:STEP"),
    (['--speeds', 'a:2:1'], "START 'a' in 'a:2:1' is not a number"),
    (['--speeds', '0:nan:1'], "STOP 'nan' in '0:nan:1' is not finite"),
    (['--speeds', '-1001:2:1'], "START '-1001' in '-1001:2:1' is beyond +/- 1000 m/s"),
    (['--speeds', '0:1000.5:1'], "STOP '1000.5' in '0:1000.5:1' is beyond +/- 1000 m/s"),
    (['--speeds', '3:2:1'], "STOP '2' in '3:2:1' is not > START"),
    (['--speeds', '0:2:0'], "STEP '0' in '0:2:0' is not > 0"),
    (['--speeds', '0:1:2'], "'0:1:2' gives fewer than 2 speeds"),
    (['--speeds', '0:10:201'], 'STEP 201 is more than STOP - START = 10 (--speeds is '
                               'START:STOP:STEP)'),
    (['--speeds', '0:1000:0.001'], 'more than 100001'),
    (['--plot', 'eig.txt'], "'eig.txt' does not end in .png, .pdf or .svg"),
    (['--plot', '/no/such/dir/eig.png'], 'does not exist'),
])
def test_bad_arguments_give_one_line_errors(arguments, message, capsys):
    with pytest.raises(SystemExit) as exc:
        eig.main(arguments)
    assert exc.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err[-1].startswith('bicycle_sim eig: error: argument ') and message in err[-1]


def test_bad_parameter_file(tmp_path, capsys):
    bad = tmp_path / 'bad.yaml'
    bad.write_text('parameterisation: benchmark\nparameters: {w: 1.0}\n')
    assert eig.main(['--parameters', str(bad), '--speeds', '0:1:0.5']) == 2
    err = capsys.readouterr().err
    assert err.startswith('bicycle_sim eig: error: ') and 'bad.yaml' in err
    assert eig.main(['--parameters', str(tmp_path / 'none.yaml')]) == 2
    assert 'none.yaml' in capsys.readouterr().err


def test_eig_registers_on_a_subparsers_object():
    import argparse
    parser = argparse.ArgumentParser(prog='bicycle_sim')
    eig.add_parser(parser.add_subparsers(dest='command'))
    args = parser.parse_args(['eig', '--speeds', '1:2:0.5', '--json'])
    assert args.func is eig.run and args.json and args.plot is None
    np.testing.assert_allclose(args.speeds, [1.0, 1.5, 2.0])
    assert math.isclose(parser.parse_args(['eig']).speeds[-1], 10.0)
