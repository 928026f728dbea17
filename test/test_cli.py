"""The ``bicycle_sim`` command: argument validation and the headless summary."""

import json
import math

import pytest

from bicycle_sim import cli, Simulator


def test_simulate_summary_matches_the_simulator():
    summary = cli.simulate_summary(duration=2.0, speed=4.6, roll_rate=0.5)
    sim = Simulator()
    sim.reset(speed=4.6, roll_rate=0.5)
    e0 = sim.energy()
    max_roll = 0.0
    for _ in range(200):
        sim.step(10)
        max_roll = max(max_roll, abs(sim.q[3]))
    assert summary['duration_s'] == pytest.approx(2.0, abs=1e-12)
    assert summary['steps'] == 2000
    from bicycle_sim.interface.conventions import signed_state   # REP-103 by default
    assert summary['signs'] == 'rep103'
    assert summary['final'] == pytest.approx(signed_state(sim.q, sim.u, 'rep103'), rel=1e-13,
                                             abs=1e-13)
    assert summary['max_abs_roll_rad'] == pytest.approx(max_roll, rel=1e-13)
    assert summary['energy_relative_change'] == pytest.approx((sim.energy() - e0) / e0,
                                                              abs=1e-15)
    assert summary['distance_m'] == pytest.approx(4.6 * 2.0, rel=0.01)
    assert not summary['fell'] and summary['fall_time_s'] is None
    assert summary['max_holonomic_residual_m'] < 1e-12
    text = cli.format_summary(summary)
    assert 'fell: no' in text and 'compiled model' in text


def test_simulate_reports_a_fall():
    summary = cli.simulate_summary(duration=10.0, speed=1.0, roll_rate=0.5,
                                   fall_angle=math.radians(30))
    assert summary['fell'] and 0 < summary['fall_time_s'] < 10.0
    assert summary['final']['roll'] > math.radians(30) or \
        summary['final']['roll'] < -math.radians(30)
    assert 'fell: at t =' in cli.format_summary(summary)


@pytest.mark.parametrize('argv, message', [
    (['simulate', '--speed', 'nan'], "'nan' is not finite"),
    (['simulate', '--duration', '-1'], "'-1' is not > 0"),
    (['simulate', '--roll-rate', 'fast'], "'fast' is not a number"),
])
def test_bad_arguments_exit_with_a_message(argv, message, capsys):
    with pytest.raises(SystemExit) as exc:
        cli.main(argv)
    assert exc.value.code == 2
    assert message in capsys.readouterr().err


def test_bad_parameter_file_is_one_line_error(tmp_path, capsys):
    bad = tmp_path / 'bad.yaml'
    bad.write_text('parameterisation: moore\nparameters: {rf: -1}\n')
    assert cli.main(['simulate', '--parameters', str(bad), '--duration', '0.1']) == 2
    err = capsys.readouterr().err
    assert err.startswith('bicycle_sim simulate: error:') and 'rf' in err


def test_generate_uses_the_cache(capsys):
    assert cli.main(['generate']) == 0
    assert 'model code cache ready' in capsys.readouterr().out


# ------------------------------------------------------------------------------------------
# one meaning per option, plain help, a verb's usage with a suggestion, falls with reasons

VERBS_WITH_PARSERS = ('generate', 'simulate', 'analyze', 'replay', 'eig', 'urdf', 'sweep',
                      'stability-map', 'view', 'play', 'demo')


@pytest.mark.parametrize('verb', VERBS_WITH_PARSERS)
def test_help_is_plain_text(verb, capsys):
    with pytest.raises(SystemExit) as exc:
        cli.main([verb, '--help'])
    assert exc.value.code == 0
    out = capsys.readouterr().out
    assert f'usage: bicycle_sim {verb}' in out
    for markup in ('``', ':func:', ':mod:', ':class:', ':data:', ':meth:'):
        assert markup not in out, markup


def test_the_top_level_help_is_plain_text(capsys):
    with pytest.raises(SystemExit):
        cli.main(['--help'])
    assert '``' not in capsys.readouterr().out


@pytest.mark.parametrize('argv, usage, hint', [
    (['simulate', '--sped', '3.0'], 'usage: bicycle_sim simulate', 'did you mean --speed?'),
    (['eig', '--speds', '0:1:0.5'], 'usage: bicycle_sim eig', 'did you mean --speeds?'),
    (['analyze', 'run.mcap', '--plts', 'd'], 'usage: bicycle_sim analyze',
     'did you mean --plots?'),
])
def test_a_misspelt_option_gets_the_verbs_usage_and_a_suggestion(argv, usage, hint, capsys):
    with pytest.raises(SystemExit) as exc:
        cli.main(argv)
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert err.startswith(usage) and hint in err.splitlines()[-1]
    assert 'bicycle_sim: error' not in err   # not the top level's


def test_a_fall_at_the_steer_singularity_is_a_fall_with_its_reason():
    """With no steer limit the simulator's accuracy check stops the 2 m/s run near the
    singularity: a fall ('singularity'), not a numerical failure ('diverged')."""
    s = cli.simulate_summary(duration=3.0, speed=2.0, roll_rate=0.5, steer_limit=math.pi)
    assert s['fell'] and s['fall_reason'] == 'singularity'
    assert 'fell: at t = 0.923 s (singularity: the rolling constraints became near-singular' \
        in cli.format_summary(s)


def test_analyze_gives_the_fall_reason_in_text_and_json(tmp_path, capsys):
    pytest.importorskip('std_msgs.msg')
    path = tmp_path / 'fall.mcap'
    for limit, reason in (('1.4', 'steer'), ('3.14159', 'singularity')):
        assert cli.main(['simulate', '--speed', '2', '--duration', '3', '--steer-limit', limit,
                         '--output', str(path), '--force', '--quiet']) == 0
        assert f'({reason})' in capsys.readouterr().out
        assert cli.main(['analyze', str(path), '--json']) == 0
        summary = json.loads(capsys.readouterr().out)
        assert summary['fell'] and summary['fall_reason'] == reason
        assert cli.main(['analyze', str(path)]) == 0
        text = capsys.readouterr().out
        assert f"fell at {summary['fall_time_s']:.3f} s ({reason}: " in text
    assert cli.main(['simulate', '--speed', '1', '--duration', '10', '--fall-angle', '0.3',
                     '--output', str(path), '--force', '--quiet']) == 0
    capsys.readouterr()
    assert cli.main(['analyze', str(path)]) == 0
    text = capsys.readouterr().out
    assert '(roll: |roll| beyond the fall angle (fall_angle))' in text


@pytest.mark.parametrize('fmt, magic', [('png', b'\x89PNG'), ('pdf', b'%PDF'),
                                        ('svg', b'<?xml')])
def test_figures_are_200_dpi_png_or_vector(fmt, magic, tmp_path, capsys):
    pytest.importorskip('std_msgs.msg')
    path = tmp_path / 'run.mcap'
    assert cli.main(['simulate', '--duration', '1', '--output', str(path), '--quiet']) == 0
    assert cli.main(['analyze', str(path), '--plots', str(tmp_path / 'plots'), '--format',
                     fmt]) == 0
    for name in ('states', 'torques', 'track'):
        data = (tmp_path / 'plots' / f'{name}.{fmt}').read_bytes()
        assert data.startswith(magic), name
    assert cli.main(['eig', '--speeds', '0:10:0.1', '--plot', str(tmp_path / f'eig.{fmt}')]) == 0
    assert (tmp_path / f'eig.{fmt}').read_bytes().startswith(magic)
    if fmt == 'png':   # pixels = inches x 200 dpi
        import matplotlib.image
        assert matplotlib.image.imread(tmp_path / 'plots' / 'states.png').shape[:2] == (
            1360, 2000)   # 10 x 6.8 in
        assert matplotlib.image.imread(tmp_path / 'eig.png').shape[:2] == (920, 1400)


def test_negative_values_parse_without_equals(capsys):
    """argparse reads -1e-3 and -5:5:1 as options; the command joins them to their option."""
    assert cli.main(['simulate', '--duration', '0.01', '--steer', '-1e-3', '--roll', '-0.01',
                     '--signs', 'model']) == 0
    assert cli.main(['eig', '--speeds', '-2:-1:0.5', '--json']) == 0
    assert json.loads(capsys.readouterr().out.splitlines()[-1])['speeds'] == [-2.0, -1.5, -1.0]
