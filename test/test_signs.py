"""One sign convention at the user surface: REP-103 by default, the model's on request.

One run, ``simulate --steer 0.1 --roll-rate 0 --duration 2`` (REP-103 input: steered 0.1 rad
to the left), through every surface a user reads: the printed summary, the same run recorded
(``--output``) and read by ``analyze`` (text and JSON), the DataFrame and its CSV, and the
data the figures draw.  Every one reports the same signed numbers (to 1e-12: the summary and
the recording step the same loop; the printed text to its digits), in REP-103 signs: the
initial steer is +0.1 as given and the bicycle first turns left (yaw rate > 0); with
``--signs model`` / ``signs='model'`` every one reports the negated y, yaw and steer under
Moore's symbols.
"""

import json
import math
import re

import numpy as np
import pytest

from bicycle_sim import cli
from bicycle_sim.interface import conventions as rc

ARGS = ['--steer', '0.1', '--roll-rate', '0', '--duration', '2']


@pytest.fixture(scope='module')
def run(tmp_path_factory):
    pytest.importorskip('std_msgs.msg')
    from bicycle_sim import load_run
    path = tmp_path_factory.mktemp('signs') / 'run.mcap'
    assert cli.main(['simulate'] + ARGS + ['--output', str(path), '--quiet']) == 0
    return path, load_run(path)


def _printed_final(text):
    """x, y, yaw, roll, steer of the printed 'final'/'last state' line."""
    line = next(line for line in text.splitlines() if line.startswith(('final', 'last state')))
    return {name: float(re.search(rf'\b{name} = (\S+?)(?: m| rad|,)', line).group(1))
            for name in ('x', 'y', 'yaw', 'roll', 'steer')}, line


@pytest.mark.parametrize('signs', ['rep103', 'model'])
def test_every_surface_reports_the_same_signed_values(run, signs, tmp_path, capsys):
    from bicycle_sim.recording.figures import figure_data
    path, recorded = run
    names = rc.state_names(signs)
    keys = dict(zip(('x', 'y', 'yaw', 'roll', 'steer'), (names[i] for i in (0, 1, 2, 3, 6))))
    flip = -1.0 if signs == 'model' else 1.0   # y, yaw and steer change sign

    summary = cli.simulate_summary(duration=2.0, steer=0.1, roll_rate=0.0, signs=signs)
    option = [] if signs == 'rep103' else ['--signs', signs]
    assert cli.main(['simulate'] + ARGS + option) == 0
    printed, line = _printed_final(capsys.readouterr().out)
    assert ('REP-103 signs' if signs == 'rep103' else 'model signs, Moore 2012') in line
    csv = tmp_path / 'run.csv'
    assert cli.main(['analyze', str(path), '--json', '--csv', str(csv)] + option) == 0
    analyzed = json.loads(capsys.readouterr().out)
    assert cli.main(['analyze', str(path)] + option) == 0
    analyzed_text, _ = _printed_final(capsys.readouterr().out)
    frame = recorded.dataframe(signs)
    import pandas as pd
    from_csv = pd.read_csv(csv, index_col='time')
    figure = figure_data(recorded, signs)

    assert summary['signs'] == analyzed['signs'] == signs
    assert frame.attrs['signs'] == rc.SIGN_NAMES[signs]
    last = {
        'summary': summary['final'], 'analyze JSON': analyzed['final'],
        'DataFrame': frame.iloc[-1].to_dict(), 'CSV': from_csv.iloc[-1].to_dict(),
        'figure data': {keys['x']: figure['x_m'][-1], keys['y']: figure['y_m'][-1],
                        keys['yaw']: math.radians(figure['yaw_deg'][-1]),
                        keys['roll']: math.radians(figure['roll_deg'][-1]),
                        keys['steer']: math.radians(figure['steer_deg'][-1])},
    }
    reference = summary['final']
    for surface, values in last.items():
        for key in keys.values():
            assert values[key] == pytest.approx(reference[key], rel=1e-12, abs=1e-12), \
                f'{surface}: {key}'
    for text in (printed, analyzed_text):
        for name, key in keys.items():
            assert text[name] == pytest.approx(reference[key], rel=1e-3, abs=1e-3), name
    # REP-103: the input's sign, the first turn to the left; model: the negated values
    assert frame[keys['steer']].iloc[0] == pytest.approx(flip * 0.1, abs=1e-15)
    assert figure['steer_deg'][0] == pytest.approx(flip * math.degrees(0.1), abs=1e-12)
    yaw_rate = frame[names[10]]
    assert flip * yaw_rate.iloc[1] > 0.0
    assert figure['speed_m_s'][-1] == pytest.approx(analyzed['final_speed_m_s'], abs=1e-12)
    assert summary['final_speed_m_s'] == pytest.approx(analyzed['final_speed_m_s'], abs=1e-12)


def test_the_conventions_are_each_others_negation_where_they_differ(run):
    _, recorded = run
    rep, model = recorded.dataframe(), recorded.dataframe('model')
    assert list(rep.columns[:3]) == ['x', 'y', 'yaw'] and list(model.columns[:3]) == [
        'q1', 'q2', 'q3']
    for k, name in enumerate(rc.STATE_NAMES, start=1):
        sign = rc.STATE_SIGNS[name]
        np.testing.assert_array_equal(rep[name], sign * model[f'q{k}'])
        np.testing.assert_array_equal(rep[f'{name}_rate'], sign * model[f'u{k}'])
    np.testing.assert_array_equal(rep['roll_torque'], model['T4'])
    np.testing.assert_array_equal(rep['steer_torque'], -model['T7'])
    np.testing.assert_array_equal(rep['rear_wheel_torque'], -model['T6'])
    np.testing.assert_array_equal(rep['speed'], model['speed'])


def test_the_dataframe_has_the_roll_torque(tmp_path):
    pytest.importorskip('std_msgs.msg')
    from bicycle_sim import load_run
    from bicycle_sim.ros.headless import simulate_to_mcap
    path = tmp_path / 'push.mcap'
    simulate_to_mcap(path, 1.0, {}, torques=[(0.2, 3.0, None, None), (0.4, 0.0, None, None)],
                     progress=False)
    frame = load_run(path).dataframe()
    pushed = frame['roll_torque'] != 0
    np.testing.assert_allclose(frame.index[pushed], np.arange(21, 41) * 0.01, atol=1e-12)
    assert np.all(frame['roll_torque'][pushed] == 3.0)


def test_a_bad_sign_convention_names_the_allowed_ones(capsys):
    with pytest.raises(ValueError, match="signs must be 'rep103'.* or 'model'"):
        cli.simulate_summary(duration=0.1, signs='ros')
    with pytest.raises(SystemExit):
        cli.main(['simulate', '--signs', 'moore'])
    assert "--signs: invalid choice: 'moore'" in capsys.readouterr().err
    assert cli.main(['simulate', '--duration', '0.1', '--signs', 'model', '--output',
                     '/tmp/never.mcap']) == 2
    assert 'a recording (--output) is in REP-103 signs' in capsys.readouterr().err
