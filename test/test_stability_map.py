"""Stability maps (``bicycle_sim stability-map``) against published and independent references.

The references: Meijaard et al. (2007)'s weave and capsize speeds of the benchmark bicycle
(``reference_values``), and the canonical matrices M, C1, K0, K2 computed from the benchmark
parameters by DynamicistToolKit (``dtk.bicycle.benchmark_par_to_canonical``, the published
formulas of Meijaard et al. 2007 Appendix A), with the critical speeds found here by other
means: the capsize speed in closed form (det(g K0 + v^2 K2) = 0 is a polynomial in v^2), the
weave speed by Brent's method on the weave pair's real part, the stable speeds by the signs of
the eigenvalues on a dense grid.
"""

import json
import math

import numpy as np
import pytest

from bicycle_sim import Simulator
from bicycle_sim.cli import stability_map as cli
from bicycle_sim.dynamics import linearisation as linear
from bicycle_sim.dynamics import stability_map as sm
from bicycle_sim.dynamics.parameters import bicycle_file
from reference_values import CAPSIZE_SPEED as CAPSIZE
from reference_values import WEAVE_SPEED as WEAVE


def _benchmark():
    return sm.bicycle_values()[1]


def _reference_matrix(values, v):
    """A(v) of the canonical matrices of dtk (which adds IRzz, IFzz to its argument)."""
    from dtk.bicycle import benchmark_par_to_canonical
    M, C1, K0, K2 = benchmark_par_to_canonical(dict(values))
    return np.block([[np.zeros((2, 2)), np.eye(2)],
                     [-np.linalg.solve(M, values['g'] * K0 + v * v * K2),
                      -np.linalg.solve(M, v * C1)]])


def _reference_capsize(values, above):
    """The lowest v > above with det(g K0 + v^2 K2) = 0 (a polynomial of degree <= 2 in v^2)."""
    from dtk.bicycle import benchmark_par_to_canonical
    _, _, K0, K2 = benchmark_par_to_canonical(dict(values))

    def det(x):
        return np.linalg.det(values['g'] * K0 + x * K2)

    a0, a2 = det(0.0), np.linalg.det(K2)
    a1 = det(1.0) - a0 - a2
    roots = np.roots([a2, a1, a0] if abs(a2) > 1e-12 * abs(a1) else [a1, a0])
    speeds = sorted(math.sqrt(r.real) for r in roots if abs(r.imag) < 1e-12 and r.real > 0)
    return min(v for v in speeds if v > above)


def _reference_weave(values, lo, hi):
    """Brent's method on the real part of the reference's complex pair, bracketed finely."""
    from scipy.optimize import brentq

    def weave(v):
        eig = np.linalg.eigvals(_reference_matrix(values, v))
        return max((z.real for z in eig if abs(z.imag) > 1e-9), default=math.nan)

    grid = np.linspace(lo, hi, 401)
    signs = [weave(v) for v in grid]
    i = next(i for i in range(len(grid) - 1) if signs[i] > 0 >= signs[i + 1])
    return brentq(weave, grid[i], grid[i + 1], xtol=1e-14, rtol=1e-15)


def _reference_stable(values, speeds):
    return np.array([np.all(np.linalg.eigvals(_reference_matrix(values, v)).real < 0)
                     for v in speeds])


@pytest.fixture(scope='module')
def trail_map():
    """The issue's example through the command: 41 trails x 201 speeds, as JSON."""
    import contextlib
    import io
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        assert cli.main(['--vary', 'c=0.0:0.2:41', '--speeds', '0:10:0.05', '--json']) == 0
    return json.loads(out.getvalue())


def test_the_benchmark_point_equals_the_published_speeds(trail_map):
    values = trail_map['vary'][0]['values']
    assert trail_map['vary'][0]['name'] == 'c' and len(values) == 41
    i = 16
    assert values[i] == pytest.approx(0.08, abs=1e-15)
    for point in (trail_map['bicycle'], {key: trail_map[key][i] for key in (
            'weave_speed', 'capsize_speed', 'stable_intervals')}):
        assert point['weave_speed'] == pytest.approx(WEAVE, abs=1e-8)
        assert point['capsize_speed'] == pytest.approx(CAPSIZE, abs=1e-8)
        np.testing.assert_allclose(point['stable_intervals'], [[WEAVE, CAPSIZE]], rtol=0,
                                   atol=1e-8)
    assert trail_map['bicycle']['values'] == {'c': 0.08}
    assert trail_map['stable_width'][i] == pytest.approx(CAPSIZE - WEAVE, abs=1e-8)
    assert trail_map['speeds'] == {'start': 0.0, 'stop': 10.0, 'step': pytest.approx(0.05),
                                   'count': 201}
    assert trail_map['parameters'] is None and trail_map['parameterisation'] == 'benchmark'
    assert all(problem is None for problem in trail_map['problems'])


@pytest.mark.parametrize('i', [0, 8, 24, 40])   # c = 0, 0.04, 0.12, 0.2 m
def test_the_trail_map_against_the_canonical_matrices(trail_map, i):
    c = trail_map['vary'][0]['values'][i]
    values = dict(_benchmark(), c=c)
    weave = _reference_weave(values, 0.5, 10.0)
    capsize = _reference_capsize(values, weave)
    assert trail_map['weave_speed'][i] == pytest.approx(weave, abs=1e-8)
    assert trail_map['capsize_speed'][i] == pytest.approx(capsize, abs=1e-8)
    np.testing.assert_allclose(trail_map['stable_intervals'][i], [[weave, capsize]], rtol=0,
                               atol=1e-8)
    # The band against the signs of the reference's eigenvalues at 1000 speeds.
    speeds = np.linspace(0.005, 9.995, 1000)
    inside = (speeds > weave) & (speeds < capsize)
    np.testing.assert_array_equal(_reference_stable(values, speeds), inside)


def test_the_map_changes_with_trail(trail_map):
    weave = np.array(trail_map['weave_speed'])
    capsize = np.array(trail_map['capsize_speed'])
    assert np.all(np.diff(weave) > 0) and np.all(np.diff(capsize) > 0)
    assert capsize[0] - weave[0] < 0.25 < 3.5 < capsize[-1] - weave[-1]


@pytest.mark.parametrize('parameters', [None, 'browser'])
def test_the_linear_form_equals_the_exact_linearisation(parameters, tmp_path):
    values = _benchmark()
    if parameters:   # another bicycle: longer trail, steeper head, heavier fork
        values.update(c=0.12, lam=0.25, mH=6.0, xH=0.95)
    sim = Simulator({'parameterisation': 'benchmark', 'parameters': values})
    form = sm.linear_form(sim)
    for v in (0.3, 2.5, 4.6, 7.0, 10.0):
        exact = sim.linear_model(v)[0]
        assert np.max(np.abs(form.state_matrix(v) - exact)) < 1e-12 * (1 + np.max(np.abs(exact)))
        reference = _reference_matrix(values, v)
        np.testing.assert_allclose(form.state_matrix(v), reference, rtol=0,
                                   atol=1e-10 * np.max(np.abs(reference)))


def test_the_form_check_fails_for_a_state_matrix_not_of_the_form():
    class Cubic:   # a stand-in whose A(v) has a v^3 term
        def linear_model(self, v):
            A = np.zeros((4, 4))
            A[2, 0] = 1.0 + v ** 3
            return A, None

    with pytest.raises(ValueError, match='differs from the form'):
        sm.linear_form(Cubic())


def test_critical_speeds_equal_those_of_eig_on_the_benchmark():
    sim = Simulator()
    form = sm.linear_form(sim)
    grid = np.linspace(0.0, 10.0, 201)
    ours = linear.critical_speeds(form.eigenvalues, grid)
    eig = linear.critical_speeds(sim.eigenvalues, grid)
    assert ours['weave_speed'] == pytest.approx(eig['weave_speed'], abs=1e-12)
    assert ours['capsize_speed'] == pytest.approx(eig['capsize_speed'], abs=1e-12)


def test_critical_speeds_pass_a_bracket_where_the_weave_pair_turns_real():
    """The oscillatory pair's real part 3.2 - v changes sign in the bracket [2, 4], but the pair
    is real on (2.9, 3.5), where Brent's first secant step lands (weave() is NaN there): no
    weave crossing (the old search raised there); the capsize root at 2.5 is still found."""
    def eig(v):
        re = 3.2 - v
        pair = [re, re] if 2.9 < v < 3.5 else [complex(re, 0.5), complex(re, -0.5)]
        return np.array(pair + [-1.0, v - 2.5])

    result = linear.critical_speeds(eig, [0.0, 2.0, 4.0])
    assert result['weave_speed'] is None
    assert result['capsize_speed'] == pytest.approx(2.5, abs=1e-12)


@pytest.fixture(scope='module')
def two_parameters():
    """Trail and steer axis tilt, 3 x 3, one point of which (c 0, lam 0.21) has a weave pair
    that turns real and complex again between grid speeds."""
    return sm.stability_map([('c', [0.0, 0.08, 0.16]), ('lam', [0.15, 0.21, 0.314159])])


def test_two_parameters_against_the_canonical_matrices(two_parameters):
    result = two_parameters
    assert np.asarray(result['weave_speed']).shape == (3, 3)
    assert result['bicycle']['values'] == {'c': 0.08, 'lam': pytest.approx(math.pi / 10)}
    speeds = np.linspace(0.005, 9.995, 1000)
    for i, c in enumerate((0.0, 0.08, 0.16)):
        for j, lam in enumerate((0.15, 0.21, 0.314159)):
            values = dict(_benchmark(), c=c, lam=lam)
            # Stable speeds: the intervals against the reference's eigenvalues (speeds
            # within 1e-6 m/s of an end skipped).
            bands = result['stable_intervals'][i][j]
            inside = np.zeros(len(speeds), bool)
            near = np.zeros(len(speeds), bool)
            for a, b in bands:
                inside |= (speeds > a) & (speeds < b)
                near |= (abs(speeds - a) < 1e-6) | (abs(speeds - b) < 1e-6)
            np.testing.assert_array_equal(_reference_stable(values, speeds)[~near],
                                          inside[~near], err_msg=f'c {c}, lam {lam}')
            assert result['stable_width'][i][j] == pytest.approx(
                sum(b - a for a, b in bands), abs=1e-12)
    # No self-stable band at lam 0.15 (the weave stabilises only above the capsize speed).
    assert result['stable_intervals'][1][0] == [] and result['stable_width'][1][0] == 0
    assert math.isnan(result['weave_speed'][1][0])
    # c 0, lam 0.21: no Hopf crossing of the weave pair (it turns real at 2.07 m/s), so no
    # weave speed; the capsize speed is still det's zero crossing.
    values = dict(_benchmark(), c=0.0, lam=0.21)
    assert math.isnan(result['weave_speed'][0][1])
    assert result['capsize_speed'][0][1] == pytest.approx(_reference_capsize(values, 0.0),
                                                          abs=1e-8)
    weave = _reference_weave(dict(_benchmark(), c=0.16, lam=0.21), 0.5, 10.0)
    assert result['weave_speed'][2][1] == pytest.approx(weave, abs=1e-8)


@pytest.mark.slow
def test_plots(two_parameters, trail_map, tmp_path):
    import matplotlib.image
    for name, result in (('one.png', trail_map), ('two.png', two_parameters)):
        path = tmp_path / name
        sm.plot(result, path)
        image = matplotlib.image.imread(str(path))
        assert image.shape[0] > 400 and image.shape[1] > 600
        assert np.unique(image.reshape(-1, image.shape[2]), axis=0).shape[0] > 50


def test_invalid_values_give_nan_points_with_the_reason(capsys):
    assert cli.main(['--vary', 'mB=-10:100:12', '--speeds', '0:10:0.1', '--json']) == 0
    out = json.loads(capsys.readouterr().out)
    assert out['weave_speed'][:2] == [None, None] and out['stable_width'][1] is None
    assert 'mB = -10.0: must be > 0' in out['problems'][0]
    assert 'mB = 0.0: must be > 0' in out['problems'][1]
    assert all(p is None for p in out['problems'][2:])
    assert all(v is not None for v in out['weave_speed'][2:])
    assert cli.main(['--vary', 'zB=-0.9:0.3:3', '--speeds', '0:10:0.1']) == 0
    text = capsys.readouterr().out
    assert 'zB = 0.3        not a valid bicycle: ' in text and 'above the ground' in text
    assert '1 point(s) not a valid bicycle' in text
    with pytest.raises(ValueError, match='no point of the map is a valid bicycle: .*mR'):
        sm.stability_map({'mR': [-1.0, 0.0]})


def test_a_build_failure_is_an_error_not_an_invalid_point(monkeypatch):
    from bicycle_sim.dynamics import simulator
    from bicycle_sim.errors import BuildError
    calls = []

    def failing(*args, **kwargs):
        calls.append(args)
        raise BuildError('compiling model.c failed')

    monkeypatch.setattr(simulator, 'Simulator', failing)
    with pytest.raises(BuildError, match='compiling model.c failed'):
        sm.stability_map({'c': [0.0, 0.1, 0.2]})
    assert len(calls) == 1   # at the bicycle's own point, before the map


def test_text_output(capsys):
    assert cli.main(['--vary', 'c=0.04:0.08:2', '--speeds', '2:8:0.1']) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0] == 'the benchmark bicycle: stability against c at 61 speeds 2 to 8 m/s'
    assert out[1] == ('the bicycle itself (c = 0.08): weave 4.2924 m/s, capsize 6.0243 m/s, '
                      'self-stable band 4.2924 to 6.0243 m/s')
    assert out[2] == ('  c = 0.04       weave 3.7529 m/s, capsize 4.7672 m/s, self-stable '
                      '3.7529 to 4.7672 m/s')
    assert out[3].startswith('  c = 0.08       weave 4.2924 m/s, capsize 6.0243 m/s')
    assert cli.main(['--vary', 'c=0.04:0.08:2', '--vary', 'w=1.0:1.1:2']) == 0
    assert '2x2 points; self-stable band width' in capsys.readouterr().out


def test_a_moore_bicycle_varies_moore_parameters(tmp_path, capsys):
    path = str(bicycle_file('benchmark_moore'))
    result = sm.stability_map({'d3': [0.02, 0.03207142672761929]}, path)
    assert result['parameterisation'] == 'moore' and result['parameters'] == path
    assert result['bicycle']['weave_speed'] == pytest.approx(WEAVE, abs=1e-8)
    assert result['weave_speed'][1] == pytest.approx(WEAVE, abs=1e-8)
    assert result['capsize_speed'][1] == pytest.approx(CAPSIZE, abs=1e-8)
    assert abs(result['weave_speed'][0] - WEAVE) > 0.01
    assert cli.main(['--bicycle', path, '--vary', 'c=0:0.1:3']) == 2
    err = capsys.readouterr().err
    assert err.startswith("bicycle_sim stability-map: error: 'c' is not a parameter of this "
                          'bicycle (moore form); allowed: rf, rr, d1,')


@pytest.mark.parametrize('arguments, message', [
    (['--vary', 'c=0:1'], "'c=0:1' is not NAME=START:STOP:COUNT (e.g. c=0.0:0.2:41)"),
    (['--vary', 'c=0:1:x'], 'START and STOP must be numbers and COUNT an integer'),
    (['--vary', 'c=0:inf:3'], 'START and STOP must be finite'),
    (['--vary', 'c=0:1:1'], 'COUNT must be >= 2 with START != STOP, or 1 with START == STOP'),
    (['--vary', 'c=0:0:5'], 'COUNT must be >= 2 with START != STOP'),
    (['--vary', 'c=0:1:3', '--speeds', '0:10'], "'0:10' is not START:STOP:STEP"),
    (['--vary', 'c=0:1:3', '--speeds', '5:1:10'], "STOP '1' in '5:1:10' is not > START"),
    (['--vary', 'c=0:1:3', '--speeds', '0:10:201'], 'STEP 201 is more than STOP - START'),
    (['--vary', 'c=0:1:3', '--plot', 'map.txt'], "'map.txt' does not end in .png, .pdf or .svg"),
    (['--speeds', '0:10:0.1'], 'the following arguments are required: --vary'),
])
def test_bad_arguments_give_one_line_errors(arguments, message, capsys):
    with pytest.raises(SystemExit) as exc:
        cli.main(arguments)
    assert exc.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err[-1].startswith('bicycle_sim stability-map: error: ') and message in err[-1]


@pytest.mark.parametrize('arguments, message', [
    (['--vary', 'trail=0:1:3'], "'trail' is not a parameter of this bicycle (benchmark form): "
                                "'trail' is called 'c' here (the trail [m], Meijaard et al. "
                                '2007 names); allowed: w, c, lam, g, rR, mR, IRxx,'),
    (['--vary', 'c=0:1:3', '--vary', 'c=0:1:3'], "'c' is varied twice"),
    (['--vary', 'c=0:1:3', '--vary', 'w=1:2:3', '--vary', 'g=9:10:3'],
     'vary one or two parameters, not 3'),
    (['--vary', 'c=0:1:200', '--vary', 'w=1:2:200'], 'the map has 40000 points, more than 10201'),
])
def test_bad_values_give_one_line_errors(arguments, message, capsys):
    assert cli.main(arguments) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith('bicycle_sim stability-map: error: ')
    assert message in err[0]


def test_a_bad_bicycle_file_is_the_parameter_error(tmp_path, capsys):
    bad = tmp_path / 'bad.yaml'
    bad.write_text('parameterisation: benchmark\nparameters: {w: 1.0}\n')
    for path, message in ((bad, 'missing'), (tmp_path / 'none.yaml', 'file not found')):
        assert cli.main(['--vary', 'c=0:1:3', '--bicycle', str(path)]) == 2
        err = capsys.readouterr().err
        assert err.startswith('bicycle_sim stability-map: error: invalid bicycle parameters '
                              f'from {path}')
        assert message in err


def test_the_plot_is_not_overwritten_without_force(tmp_path, capsys):
    path = tmp_path / 'map.png'
    path.write_bytes(b'old')
    assert cli.main(['--vary', 'c=0:0.1:3', '--plot', str(path)]) == 2
    assert 'exists; use --force' in capsys.readouterr().err and path.read_bytes() == b'old'
    assert cli.main(['--vary', 'c=0:0.1:3', '--plot', str(path), '--force']) == 0
    assert 'plot written to' in capsys.readouterr().out
    assert path.read_bytes()[:8] == b'\x89PNG\r\n\x1a\n'


def test_the_verb_is_registered_on_the_command():
    from bicycle_sim.cli import build_parser
    args = build_parser().parse_args(['stability-map', '--vary', 'lam=0.2:0.4:5'])
    assert args.func is cli.run and args.command == 'stability-map'
    assert args.vary[0][0] == 'lam'
    np.testing.assert_allclose(args.vary[0][1], [0.2, 0.25, 0.3, 0.35, 0.4])
    np.testing.assert_allclose(args.speeds, np.linspace(0.0, 10.0, 201), rtol=0, atol=1e-12)
