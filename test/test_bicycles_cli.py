"""``bicycle_sim bicycles`` and choosing a shipped bicycle by name everywhere.

The table's numbers are checked against the files (geometry, to 1e-14) and the weave and
capsize speeds against ``bicycle_sim eig`` (1e-10 m/s); a bicycle is chosen by name through
the one resolution (``load_parameters`` / ``bicycle_path`` / ``resolve_bicycle``), and an
unknown name lists the shipped ones.
"""

import json
import math
import os
import subprocess
import sys

import numpy as np
import pytest
import yaml

from bicycle_sim import Simulator
from bicycle_sim.cli import bicycles, main
from bicycle_sim.dynamics import catalogue, measured
from bicycle_sim.dynamics.parameters import bicycle_file, load_parameters, shipped_bicycles
from bicycle_sim.errors import ParameterError
from bicycle_sim.interface.settings import resolve_bicycle


def test_geometry_of_every_benchmark_file_is_its_w_c_lam_and_radii():
    for name in shipped_bicycles():
        content = yaml.safe_load(bicycle_file(name).read_text(encoding='utf-8'))
        if content['parameterisation'] != 'benchmark':
            continue
        p = content['parameters']
        got = measured.geometry(load_parameters(name))
        for key, expected in (('wheelbase', p['w']), ('trail', p['c']),
                              ('steer_axis_tilt', p['lam']), ('rear_wheel_radius', p['rR']),
                              ('front_wheel_radius', p['rF']),
                              ('mass', p['mB'] + p['mH'] + p['mR'] + p['mF'])):
            assert got[key] == pytest.approx(expected, rel=1e-14, abs=1e-15), (name, key)
        assert got['head_angle'] == pytest.approx(90.0 - math.degrees(p['lam']), rel=1e-14)


def test_table_lists_every_shipped_bicycle(capsys):
    assert main(['bicycles']) == 0
    lines = capsys.readouterr().out.splitlines()
    rows = {line.split()[0]: line.split() for line in lines[2:-1]}
    assert list(rows) == shipped_bicycles()
    assert rows['benchmark'][1:3] == ['rigid', '94.00'] and rows['gyro'][1] == '-'
    assert rows['browser_jason'][1] == 'Jason' and rows['gyro_child'][1] == 'Child'
    # the benchmark's weave, capsize speeds and band (Meijaard et al. 2007)
    assert rows['benchmark'][-3:] == ['4.292', '6.024', '4.292-6.024']
    assert 'searched in [0, 12] m/s' in lines[-1]


def test_json_speeds_agree_with_eig(capsys):
    from bicycle_sim.cli import eig
    assert bicycles.main(['--json', '--bicycle', 'stratos_jason', '--bicycle', 'pista',
                          '--speeds', '0:10:0.05']) == 0
    out = json.loads(capsys.readouterr().out)
    assert [entry['name'] for entry in out['bicycles']] == ['stratos_jason', 'pista']
    assert out['speeds'] == {'start': 0.0, 'stop': 10.0, 'count': 201}
    for entry in out['bicycles']:
        assert eig.main(['--bicycle', entry['name'], '--speeds', '0:10:0.05', '--json']) == 0
        reference = json.loads(capsys.readouterr().out)
        for key in ('weave_speed', 'capsize_speed'):
            assert entry[key] == pytest.approx(reference[key], abs=1e-10)
        assert entry['stable_intervals'] == [[pytest.approx(entry['weave_speed'], abs=1e-10),
                                              pytest.approx(entry['capsize_speed'], abs=1e-10)]]
        assert entry['file'] == str(bicycle_file(entry['name']))
    assert out['bicycles'][0]['rider'] == 'Jason' and out['bicycles'][1]['rider'] is None


def test_plot_draws_the_chosen_bicycles_side_by_side(tmp_path, capsys):
    import matplotlib.image
    png = tmp_path / 'real.png'
    assert bicycles.main(['--plot', str(png)]) == 0
    assert f'plot of {", ".join(catalogue.DEFAULT_PLOT)} written' in capsys.readouterr().out
    image = matplotlib.image.imread(str(png))
    assert image.shape[1] > 3 * image.shape[0]     # four panels in a row
    assert np.unique(image.reshape(-1, image.shape[2]), axis=0).shape[0] > 50
    two = tmp_path / 'two.png'
    assert bicycles.main(['--plot', str(two), '--bicycle', 'gyro', '--bicycle',
                          'gyro_child']) == 0
    assert 1.5 < (lambda i: i.shape[1] / i.shape[0])(matplotlib.image.imread(str(two))) < 3
    assert bicycles.main(['--plot', str(two), '--bicycle', 'gyro']) == 2   # exists
    assert 'exists' in capsys.readouterr().err


def test_too_many_to_plot_and_bad_arguments(tmp_path, capsys):
    many = [arg for name in shipped_bicycles()[:7] for arg in ('--bicycle', name)]
    assert bicycles.main(['--plot', str(tmp_path / 'x.png')] + many) == 2
    assert 'at most 6 bicycles' in capsys.readouterr().err
    assert not (tmp_path / 'x.png').exists()
    with pytest.raises(SystemExit) as exc:
        bicycles.main(['--speeds', '0:10'])
    assert exc.value.code == 2
    assert "'0:10' is not START:STOP:STEP" in capsys.readouterr().err
    assert bicycles.main(['--bicycle', 'tandem']) == 2
    err = capsys.readouterr().err
    assert err.startswith('bicycle_sim bicycles: error: ')
    assert 'tandem' in err and 'browser_jason, browserins' in err


def test_the_verb_runs_from_another_directory(tmp_path):
    # what a fresh clone runs: the shipped files are found next to the package
    result = subprocess.run([sys.executable, '-m', 'bicycle_sim.cli', 'bicycles', '--bicycle',
                             'rigidcl_luke'], cwd=tmp_path, capture_output=True, text=True,
                            env=dict(os.environ, PYTHONPATH=str(bicycle_file('benchmark')
                                                                .parents[2])))
    assert result.returncode == 0, result.stderr
    assert result.stdout.splitlines()[2].split()[:2] == ['rigidcl_luke', 'Luke']


def test_an_unknown_name_lists_the_shipped_bicycles():
    with pytest.raises(ParameterError) as raised:
        load_parameters('browser_jsaon')
    assert raised.value.problems == [
        'browser_jsaon: no such file, and no shipped bicycle of that name (the shipped '
        f'bicycles: {", ".join(shipped_bicycles())})']
    with pytest.raises(FileNotFoundError, match='the shipped bicycles: balanceassistv1, '):
        resolve_bicycle('browser_jsaon')
    assert resolve_bicycle('gyro_child') == str(bicycle_file('gyro_child'))


def test_each_bicycle_has_its_own_robot_description():
    from bicycle_sim.cli.urdf import urdf_text
    for name in ('gyro_child', 'browser_jason'):
        p = load_parameters(name)
        text = urdf_text(name)
        for radius in (p['rr'], p['rf']):
            assert f'<cylinder radius="{radius!r}" length="0.04"/>' in text, name
        assert f'<mass value="{p["mc"]!r}"/>' in text


def test_a_name_works_for_the_environment_and_sweeps():
    from bicycle_sim.envs.balance import BicycleBalanceEnv
    from bicycle_sim.sweep import expand, load_spec
    env = BicycleBalanceEnv(parameters='gyro_child')
    assert env.simulator.parameters == Simulator('gyro_child').parameters
    runs = expand(load_spec({'duration': 1.0, 'bicycle': 'gyro_child',
                             'grid': {'c': [0.03, 0.05]}}))
    assert [run['inputs']['c'] for run in runs] == [0.03, 0.05]
    with pytest.raises(ValueError, match="bicycle: 'tandem'.*the shipped bicycles: "):
        load_spec({'duration': 1.0, 'bicycle': 'tandem', 'grid': {'speed': [3.0]}})


def test_a_recording_of_a_named_bicycle_carries_its_parameters(tmp_path, capsys):
    # what the node (bicycle:=gyro_child, through resolve_bicycle), the robot description and
    # bicycle_sim view use: the recorded Moore parameters of that bicycle
    from bicycle_sim import load_run
    path = tmp_path / 'gyro.mcap'
    assert main(['simulate', '--bicycle', 'gyro_child', '--duration', '0.2', '--output',
                 str(path)]) == 0
    run = load_run(path)
    assert run.bicycle == load_parameters('gyro_child')
    assert run.settings['bicycle'] == 'gyro_child'
