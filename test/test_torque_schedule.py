"""Torque schedules hold: each value until the next in its column, or to the end of the run.

The issue's file, ``1.0,,,0.25`` and ``4.0,,,0.0``, must apply a steer torque of 0.25 N m
(REP-103: steering left) from the clock 1 s to the clock 4 s exactly: recorded at every step
(publish rate = step rate, 5 s), the torque applied during the step before a sample is 0.25 for
the samples after 1 s up to 4 s and zero otherwise, in the recording, the DataFrame and the
figure data; the summary without a recording equals the Simulator stepped by hand with
T7 = -0.25 from step 1000 to step 4000 (to 1e-12).  The command timeout is for live
commands: given explicitly (0.5 s) the same file acts from 1 to 1.5 s only.
"""

import numpy as np
import pytest

from bicycle_sim import cli, Simulator
from bicycle_sim.recording.torque_schedule import read_torques

SCHEDULE = 'time,roll_torque,rear_wheel_torque,steer_torque\n1.0,,,0.25\n4.0,,,0.0\n'


@pytest.fixture
def schedule(tmp_path):
    path = tmp_path / 'torques.csv'
    path.write_text(SCHEDULE)
    return path


def _acting(run):
    """The sample times [s] at which the steer torque applied in the step before was not 0,
    and its values there (REP-103 signs, from the DataFrame)."""
    frame = run.dataframe()
    acting = frame['steer_torque'] != 0.0
    return frame.index[acting].to_numpy(), frame['steer_torque'][acting].to_numpy()


@pytest.mark.slow
def test_the_two_row_schedule_acts_from_1_to_4_s_exactly(schedule, tmp_path, capsys):
    pytest.importorskip('std_msgs.msg')
    from bicycle_sim import load_run
    from bicycle_sim.recording.figures import figure_data
    out = tmp_path / 'run.mcap'
    assert cli.main(['simulate', '--duration', '5', '--torques', str(schedule), '--output',
                     str(out), '--publish-rate', '1000', '--quiet']) == 0
    run = load_run(out)
    assert len(run.time) == 5001 and run.settings['command_timeout'] == 0.0
    times, values = _acting(run)
    # The step from the clock 1.000 s takes the 0.25 N m (its sample is stamped 1.001 s);
    # the last is the step to 4.000 s.
    np.testing.assert_allclose(times, np.arange(1001, 4001) * 1e-3, rtol=0, atol=1e-12)
    assert np.all(values == 0.25)
    assert np.all(run.applied[:, 2][run.dataframe()['steer_torque'] != 0] == -0.25)  # T7
    # What the figure draws: applied and commanded alike (commands as received, in signs)
    torques = figure_data(run)['torques']['steer_torque']
    assert np.array_equal(torques['applied'], run.dataframe()['steer_torque'].to_numpy())
    np.testing.assert_allclose(torques['command'][0], [1.0, 4.0], atol=1e-12)
    assert torques['command'][1].tolist() == [0.25, 0.0]
    assert torques['command'][0][-1] == pytest.approx(4.0) and times[-1] == pytest.approx(4.0)


def test_an_explicit_timeout_ends_each_value_after_it(tmp_path):
    pytest.importorskip('std_msgs.msg')
    from bicycle_sim import load_run
    out, schedule = tmp_path / 'timeout.mcap', tmp_path / 'one.csv'
    schedule.write_text('time,steer_torque\n1.0,0.25\n')
    assert cli.main(['simulate', '--duration', '2', '--torques', str(schedule), '--output',
                     str(out), '--publish-rate', '1000', '--quiet',
                     '--command-timeout', '0.5']) == 0
    times, _ = _acting(load_run(out))
    np.testing.assert_allclose(times, np.arange(1001, 1501) * 1e-3, rtol=0, atol=1e-12)


def _by_hand(schedule_steps, total):
    """The Simulator stepped with T7 = -0.25 (REP-103 +0.25) in [first, last) steps."""
    sim = Simulator()
    sim.reset(speed=4.6, roll_rate=0.5)
    first, last = schedule_steps
    sim.step(first)
    sim.step(last - first, steer_torque=-0.25)
    sim.step(total - last)
    return sim


@pytest.mark.parametrize('source', ['file', 'rows', 'mappings'])
def test_the_summary_applies_the_schedule_as_the_simulator_stepped_by_hand(schedule, source):
    torques = {'file': str(schedule), 'rows': [(1.0, None, None, 0.25), (4.0, None, None, 0.0)],
               'mappings': [{'time': 1.0, 'steer_torque': 0.25},
                            {'time': 4.0, 'steer_torque': 0.0}]}[source]
    summary = cli.simulate_summary(duration=7.0, torques=torques, signs='model')
    sim = _by_hand((1000, 4000), 7000)
    assert summary['torques'] == 2 and summary['steps'] == 7000
    np.testing.assert_allclose([summary['final'][f'q{i}'] for i in range(1, 9)], sim.q,
                               rtol=0, atol=1e-12)
    assert 'torques acted' in cli.format_summary(summary)


def test_an_empty_cell_keeps_the_value_and_each_column_holds_its_own(tmp_path):
    path = tmp_path / 'two.csv'
    path.write_text('time,roll_torque,steer_torque\n0.5,1.0,0.2\n1.0,,-0.1\n2.0,0,\n')
    events = read_torques(path, 3.0)
    assert events == [(500_000_000, 'roll_torque', 1.0), (500_000_000, 'steer_torque', 0.2),
                      (1_000_000_000, 'steer_torque', -0.1), (2_000_000_000, 'roll_torque', 0.0)]
    summary = cli.simulate_summary(duration=3.0, torques=path, signs='model')
    sim = Simulator()
    sim.reset(speed=4.6, roll_rate=0.5)
    sim.step(500)
    sim.step(500, roll_torque=1.0, steer_torque=-0.2)    # REP-103 -> T7 = -cmd
    sim.step(1000, roll_torque=1.0, steer_torque=0.1)
    sim.step(1000, roll_torque=0.0, steer_torque=0.1)    # the steer value holds to the end
    np.testing.assert_allclose([summary['final'][f'u{i}'] for i in range(1, 9)], sim.u,
                               rtol=0, atol=1e-12)


@pytest.mark.parametrize('rows, message', [
    ([(1.0, None, None, 0.1, 2.0)], r'torques row 1: expected \(time, roll_torque, '
                                    r'rear_wheel_torque, steer_torque\), got 5 values'),
    ([{'time': 1.0, 'steer': 1.0}], 'torques row 1: the keys must be time and some of'),
    ([(9.0, 0.0, 0.0, 0.0)], r'torques row 1: time must be a finite number in \[0, 7\] s'),
    ([(1.0, 'x', None, None)], 'torques row 1: roll_torque must be a number'),
    (42, 'torques must be a CSV file or rows'),
])
def test_bad_rows_name_the_row_and_what_is_allowed(rows, message):
    with pytest.raises(ValueError, match=message):
        cli.simulate_summary(duration=7.0, torques=rows)


def test_the_command_line_refuses_a_timeout_without_a_schedule(capsys):
    assert cli.main(['simulate', '--duration', '1', '--command-timeout', '0.5']) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == ['bicycle_sim simulate: error: --command-timeout applies to the values of a '
                   '--torques schedule']
