"""The stability API (``bicycle_sim.self_stability``) and ``--speeds``, one meaning everywhere.

Reference: Meijaard et al. (2007), section 4: the benchmark bicycle's weave and capsize speeds
4.292382536341 and 6.024262015388 m/s, published to 12 decimals, so the tolerance is half a
unit of the last published digit, 5e-13 m/s (measured: 1.1e-13 and 3.6e-13).  ``eig`` and
``stability-map`` both report the function's numbers; ``--speeds START:STOP:STEP`` means the
same in both, takes negative speeds without ``=``, and the CLI and ``Simulator.eigenvalues``
allow the same speeds (|v| <= 1000 m/s, negative: ridden backwards, where the eigenvalues are
those of the forward speed negated).
"""

import json

import numpy as np
import pytest

from bicycle_sim import cli, self_stability, SelfStability, Simulator
from bicycle_sim.dynamics import stability

#: Meijaard et al. (2007), section 4, as published (12 decimals).
WEAVE, CAPSIZE = 4.292382536341, 6.024262015388
#: Half a unit in the last published digit.
PUBLISHED = 5e-13


def test_the_benchmark_against_meijaard_2007():
    found = self_stability()
    assert isinstance(found, SelfStability)
    assert found.weave_speed == pytest.approx(WEAVE, rel=0, abs=PUBLISHED)
    assert found.capsize_speed == pytest.approx(CAPSIZE, rel=0, abs=PUBLISHED)
    assert found.stable_intervals == found[2] and len(found.stable_intervals) == 1
    start, stop = found.stable_band
    assert start == pytest.approx(WEAVE, abs=PUBLISHED) and stop == pytest.approx(
        CAPSIZE, abs=PUBLISHED)


def test_a_sweep_of_one_parameter_is_the_stability_map(capsys):
    trails = [0.0, 0.04, 0.08, 0.12, 5.0]
    found = self_stability(vary=('c', trails))
    assert [f.value for f in found] == trails
    assert found[2].weave_speed == pytest.approx(WEAVE, abs=PUBLISHED)
    assert found[2].capsize_speed == pytest.approx(CAPSIZE, abs=PUBLISHED)
    assert cli.main(['stability-map', '--vary', 'c=0:0.12:4', '--json']) == 0
    mapped = json.loads(capsys.readouterr().out)
    assert [f.weave_speed for f in found[:4]] == mapped['weave_speed']
    assert [f.capsize_speed for f in found[:4]] == mapped['capsize_speed']
    assert found[4].weave_speed is None and found[4].stable_band is None   # none in 0..10
    assert found[0].weave_speed < found[1].weave_speed < found[2].weave_speed
    bad = self_stability(vary=('mB', [-1.0, 85.0]))
    assert 'mB = -1.0: must be > 0' in bad[0].problem and bad[0].weave_speed is None
    assert bad[1].problem is None and bad[1].weave_speed == pytest.approx(WEAVE, abs=1e-12)


def test_eig_reports_the_functions_numbers(capsys):
    assert cli.main(['eig', '--speeds', '0:10:0.05', '--json']) == 0
    out = json.loads(capsys.readouterr().out)
    found = self_stability(speeds=stability.speed_range('0:10:0.05'))
    assert (out['weave_speed'], out['capsize_speed']) == (found.weave_speed,
                                                          found.capsize_speed)
    assert out['stable_intervals'] == [list(found.stable_band)]


@pytest.mark.parametrize('argv', [['eig', '--speeds', '-5:5:1', '--json'],
                                  ['eig', '--speeds=-5:5:1', '--json']])
def test_eig_takes_negative_speeds_without_equals(argv, capsys):
    assert cli.main(argv) == 0
    out = json.loads(capsys.readouterr().out)
    speeds = np.arange(-5.0, 5.5, 1.0)
    np.testing.assert_allclose(out['speeds'], speeds, rtol=0, atol=1e-12)
    sim = Simulator()
    ours = np.array([[complex(*z) for z in row] for row in out['eigenvalues']])
    for v, row in zip(speeds, ours):
        np.testing.assert_allclose(row, sim.eigenvalues(v), rtol=0, atol=1e-12)
    # Ridden backwards: the eigenvalues of the forward speed, negated (t -> -t).
    for v in (1.0, 3.0, 5.0):
        np.testing.assert_allclose(np.sort_complex(sim.eigenvalues(-v)),
                                   np.sort_complex(-sim.eigenvalues(v)), rtol=0, atol=1e-9)
    assert not any(out['stable'][:5])   # never self-stable backwards
    # searched on the forward speeds 0..5 only: the weave speed, no capsize speed below 5
    assert out['weave_speed'] == pytest.approx(WEAVE, abs=PUBLISHED)
    assert out['capsize_speed'] is None


def test_stability_map_takes_negative_speeds_with_the_same_meaning(capsys):
    assert cli.main(['stability-map', '--vary', 'c=0.08:0.08:1', '--speeds', '-5:10:0.05',
                     '--json']) == 0
    out = json.loads(capsys.readouterr().out)
    assert out['speeds'] == {'start': -5.0, 'stop': pytest.approx(10.0),
                             'step': pytest.approx(0.05), 'count': 301}
    assert out['weave_speed'][0] == pytest.approx(WEAVE, abs=PUBLISHED)
    assert out['stable_intervals'][0] == [[pytest.approx(WEAVE, abs=PUBLISHED),
                                           pytest.approx(CAPSIZE, abs=PUBLISHED)]]
    assert cli.main(['eig', '--speeds', '-5:10:0.05', '--json']) == 0
    assert len(json.loads(capsys.readouterr().out)['speeds']) == 301   # the same speeds


@pytest.mark.parametrize('verb', [['eig'], ['stability-map', '--vary', 'c=0:0.1:2']])
def test_the_command_line_and_the_simulator_allow_the_same_speeds(verb, capsys):
    sim = Simulator()
    assert sim.eigenvalues(-1000.0).shape == (4,)
    assert cli.main(verb + ['--speeds', '-1000:-999:0.5', '--json']) == 0
    capsys.readouterr()
    with pytest.raises(ValueError, match=r'speed must be in \[-1000, 1000\] m/s, got 1000.5'):
        sim.eigenvalues(1000.5)
    with pytest.raises(SystemExit) as exc:
        cli.main(verb + ['--speeds', '0:1000.5:0.5'])
    assert exc.value.code == 2
    assert "STOP '1000.5' in '0:1000.5:0.5' is beyond +/- 1000 m/s" in capsys.readouterr().err
    with pytest.raises(ValueError, match='within \\+/- 1000 m/s'):
        self_stability(speeds=[0.0, 1001.0])


def test_speed_ranges_of_the_python_api_are_checked():
    with pytest.raises(ValueError, match='at least 2 finite, strictly increasing'):
        self_stability(speeds=[3.0, 2.0])
    with pytest.raises(ValueError, match=r"'1:2' is not START:STOP:STEP"):
        stability.speed_range('1:2')
    np.testing.assert_allclose(stability.speed_range('0:1:0.25'), [0, 0.25, 0.5, 0.75, 1.0])
