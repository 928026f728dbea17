"""The ``bicycle_sim`` command: argument validation and the headless summary."""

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
    assert summary['final'] == pytest.approx(sim.state, rel=1e-13, abs=1e-13)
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
