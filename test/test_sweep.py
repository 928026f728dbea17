"""Sweeps (bicycle_sim.sweep, ``bicycle_sim sweep``): specs, runs, the Dask driver, Parquet.

Every metric of a run is checked against an independent computation: the same bicycle stepped
directly with :class:`bicycle_sim.Simulator` (falls found step by step, distance as the summed
chords of the contact point's track), the closed loop of
:func:`bicycle_sim.control.closed_loop.simulate_closed_loop`, and the random draws of
``numpy.random.default_rng``.  The Dask runs must equal the in-process ones bit for bit (the
tests allow 1e-12).  The real-cluster test is in test/test_sweep_cluster.py.
"""

import math

import numpy as np
import pyarrow.parquet as pq
import pytest
import yaml

from bicycle_sim import Simulator
from bicycle_sim.cli import main
from bicycle_sim.control.closed_loop import simulate_closed_loop
from bicycle_sim.dynamics.names import ROLL, STEER, X, Y
from bicycle_sim.sweep import driver, expand, load_spec, read_results, run_sweep, simulate_run
from bicycle_sim.sweep.run import integrate, make_controller, OUTPUTS, start

SPEC = {'bicycle': 'benchmark', 'duration': 2.0, 'fixed': {'initial_roll_rate': 0.5},
        'grid': {'c': [0.06, 0.08], 'speed': [3.0, 5.0]}}


def spec_file(tmp_path, content=SPEC, name='spec.yaml'):
    path = tmp_path / name
    path.write_text(yaml.safe_dump(content, sort_keys=False))
    return path


def assert_rows_equal(frame, runs):
    """Every row of ``frame`` equals simulate_run of its run, to 1e-12 (NaN == NaN)."""
    by_id = {run['run_id']: run for run in runs}
    assert sorted(frame['run_id']) == sorted(by_id)
    for _, row in frame.iterrows():
        expected = simulate_run(by_id[row['run_id']])
        for name, _ in OUTPUTS:
            a, b = row[name], expected[name]
            if isinstance(b, float):
                assert (math.isnan(a) and math.isnan(b)) or abs(a - b) <= 1e-12, name
            else:
                assert (a == b) or (a is None and b is None) or (b is None and a != a), name


# ------------------------------------------------------------------------------------------
# specs

def test_every_problem_of_a_spec_is_listed_in_one_error(tmp_path):
    bad = {'bicycle': 'benchmark', 'duration': 2.0, 'colour': 'red', 'dt': 0.0,
           'fixed': {'sped': 3.0, 'controller': 'pid'},
           'grid': {'c': [], 'speed': [1.0, float('nan')], 'mB': [85.0]},
           'random': {'seed': 1, 'count': 0,
                      'draw': {'initial_roll_rate': {'gauss': [0, 1]},
                               'mB': {'uniform': [90.0, 80.0]},
                               'IBxx': {'normal': [9.2, -1.0]}}},
           'disturbances': [{'topic': 'yaw_torque', 'start': 0.0, 'duration': 1.0,
                             'magnitude': 1.0}]}
    with pytest.raises(ValueError) as error:
        load_spec(spec_file(tmp_path, bad))
    text = str(error.value)
    expected = ["unknown key 'colour'", 'dt: must be in (0, 0.1]',
                "fixed.sped: unknown input 'sped'",
                "did you mean 'speed'", 'fixed.controller: must be one of none, balance',
                'grid.c: must be a non-empty list', 'grid.speed[1]: must be finite',
                'random.count: must be an integer >= 1', 'random.draw.initial_roll_rate',
                'low 90.0 must be below high 80.0', 'std -1.0 must be > 0',
                'mB: both in the grid and drawn at random',
                'disturbances[0].topic: must be one of roll_torque']
    for part in expected:
        assert part in text, part
    header = text.splitlines()[0]
    assert header.startswith('invalid sweep spec') and f'{len(text.splitlines()) - 1} ' \
        'problems' in header


def test_runs_that_cannot_start_are_named_with_their_inputs(tmp_path):
    spec = dict(SPEC, grid={'mB': [85.0, -1.0], 'initial_roll': [0.1, 0.9]},
                disturbances=[{'topic': 'roll_torque', 'start': 1.9, 'duration': 0.5,
                               'magnitude': 1.0}])
    with pytest.raises(ValueError) as error:
        load_spec(spec_file(tmp_path, spec))
    text = str(error.value)
    assert 'run 1 (mB=85.0, initial_roll=0.9): |initial_roll| = 0.9 is not below fall_angle' \
        in text
    assert 'run 2 (mB=-1.0, initial_roll=0.1)' in text and 'mB' in text.split('run 2')[1]
    assert 'pulse 1 ends at 2.4 s, after the end of the run (2.0 s)' in text


def test_bad_files_and_missing_duration(tmp_path):
    with pytest.raises(ValueError, match='cannot read the sweep spec'):
        load_spec(tmp_path / 'none.yaml')
    (tmp_path / 'list.yaml').write_text('- 1\n- 2\n')
    with pytest.raises(ValueError, match='a sweep spec is a mapping'):
        load_spec(tmp_path / 'list.yaml')
    with pytest.raises(ValueError, match='duration: missing'):
        load_spec({'grid': {'speed': [3.0]}})
    with pytest.raises(ValueError, match='no runs: give a grid'):
        load_spec({'duration': 1.0})
    with pytest.raises(ValueError, match="grid.c.0.: 'c' is a benchmark parameter, but the "
                       'bicycle file is in moore form: vary its moore names .rf, rr, d1'):
        load_spec({'duration': 1.0, 'bicycle': 'benchmark_moore', 'grid': {'c': [0.1]}})
    moore = expand(load_spec({'duration': 1.0, 'bicycle': 'benchmark_moore',
                              'grid': {'rr': [0.3, 0.35]}}))
    assert [run['inputs']['rr'] for run in moore] == [0.3, 0.35]
    with pytest.raises(ValueError, match="bicycle: 'nope.yaml'"):
        load_spec({'duration': 1.0, 'bicycle': 'nope.yaml', 'grid': {'speed': [3.0]}})


def test_grid_is_the_cartesian_product_with_stable_ids(tmp_path):
    spec = load_spec(spec_file(tmp_path))
    runs = expand(spec)
    assert [r['varied'] for r in runs] == [{'c': c, 'speed': v} for c in (0.06, 0.08)
                                           for v in (3.0, 5.0)]
    assert [r['run_index'] for r in runs] == [0, 1, 2, 3]
    assert runs[1]['inputs']['initial_roll_rate'] == 0.5
    assert runs[1]['inputs']['target_speed'] == 5.0     # default: the initial speed
    again = expand(load_spec(spec_file(tmp_path, name='copy.yaml')))
    assert [r['run_id'] for r in again] == [r['run_id'] for r in runs]
    assert len({r['run_id'] for r in runs}) == 4
    other = expand(load_spec(dict(SPEC, duration=3.0)))
    assert not {r['run_id'] for r in other} & {r['run_id'] for r in runs}


def test_random_draws_follow_the_seed_in_the_order_written():
    spec = load_spec({'duration': 1.0, 'grid': {'speed': [3.0, 4.0]},
                      'random': {'seed': 42, 'count': 5, 'draw': {
                          'initial_roll_rate': {'uniform': [-1.0, 1.0]},
                          'mB': {'normal': [85.0, 5.0]},
                          'controller': {'choice': ['none', 'balance']}}}})
    runs = expand(spec)
    rng = np.random.default_rng(42)
    rates, masses = rng.uniform(-1.0, 1.0, 5), rng.normal(85.0, 5.0, 5)
    kinds = np.array(['none', 'balance'])[rng.integers(0, 2, 5)]
    assert len(runs) == 10
    for i, run in enumerate(runs):
        j = i % 5
        assert run['varied'] == {'speed': 3.0 + i // 5, 'initial_roll_rate': rates[j],
                                 'mB': masses[j], 'controller': kinds[j]}
        assert run['inputs']['mB'] == masses[j]


# ------------------------------------------------------------------------------------------
# runs against direct simulation

def direct(parameters, speed, roll_rate, duration, pulses=(), fall_angle=math.pi / 4):
    """The bicycle stepped one step at a time: (sim, states every 10 ms, fall time or None)."""
    sim = Simulator(parameters)
    sim.reset(speed=speed, roll_rate=roll_rate)
    states, fall = [(sim.q, sim.u)], None
    for k in range(int(round(duration / sim.dt))):
        t4 = sum(m for s, e, m in pulses if s <= k < e)
        sim.step(1, roll_torque=t4)
        if (k + 1) % 10 == 0:
            states.append((sim.q, sim.u))
        if abs(sim.q[ROLL]) > fall_angle:
            fall = sim.time
            break
    return sim, states, fall


def test_an_uncontrolled_run_equals_the_simulator_stepped_directly():
    run = expand(load_spec(dict(SPEC, grid={'c': [0.08], 'speed': [5.0]})))[0]
    result = simulate_run(run)
    sim, states, fall = direct(None, 5.0, 0.5, 2.0)
    assert fall is None and not result['fell'] and result['fall_reason'] is None
    assert math.isnan(result['fall_time_s']) and math.isnan(result['settle_time_s'])
    assert result['max_abs_roll_rad'] == max(abs(q[ROLL]) for q, _ in states)
    assert result['max_abs_steer_rad'] == max(abs(q[STEER]) for q, _ in states)
    first = Simulator()
    first.reset(speed=5.0, roll_rate=0.5)
    energy0 = first.energy()
    assert abs(result['energy_change_rel'] - (sim.energy() - energy0) / energy0) <= 1e-12
    assert abs(result['energy_change_rel']) < 1e-11     # torque-free: conserved
    track = np.array([[q[X], q[Y]] for q, _ in states])
    chords = np.sum(np.hypot(*np.diff(track, axis=0).T))
    assert abs(result['distance_m'] - chords) < 1e-6 * chords
    assert abs(result['final_speed_mps'] - sim.speed) <= 1e-12


def test_a_pulse_that_pushes_the_bicycle_over_is_a_roll_fall_at_the_first_step_past():
    spec = dict(SPEC, grid={'speed': [5.0]}, disturbances=[
        {'topic': 'roll_torque', 'start': 0.5, 'duration': 0.3, 'magnitude': 300.0}])
    result = simulate_run(expand(load_spec(spec))[0])
    sim, _, fall = direct(None, 5.0, 0.5, 2.0, pulses=[(500, 800, 300.0)])
    assert fall is not None and result['fell'] and result['fall_reason'] == 'roll'
    assert result['fall_time_s'] == pytest.approx(fall, abs=1e-12)
    assert result['max_abs_roll_rad'] == pytest.approx(abs(sim.q[ROLL]), abs=1e-12)
    assert result['max_abs_roll_rad'] > math.pi / 4
    assert result['energy_change_rel'] > 1e-3           # the push did work


def test_a_steer_fall_follows_the_loop_rule():
    result = simulate_run(expand(load_spec(dict(SPEC, grid={'c': [-0.02], 'speed': [2.0]})))[0])
    assert result['fell'] and result['fall_reason'] == 'steer'
    assert 1.4 < result['max_abs_steer_rad'] < 1.45      # stopped one step past the limit


def test_a_controller_run_is_the_closed_loop_bit_for_bit():
    spec = load_spec(dict(SPEC, duration=6.0, grid={'speed': [2.5]},
                          fixed={'controller': 'balance', 'initial_roll_rate': 0.5}))
    run = expand(spec)[0]
    _, samples, _, fall, _, _ = integrate(run)
    sim, controller, _ = start(run)
    loop = simulate_closed_loop(sim, controller, 6.0, control_period=0.01)
    assert fall is None and not loop['fell']
    series = np.array(samples)[:-1]      # the last sample is the end state
    for i, key in enumerate(('time', 'roll', 'steer', 'speed', 'steer_torque',
                             'rear_wheel_torque')):
        assert np.array_equal(series[:, i], loop[key]), key
    result = simulate_run(run)
    roll, speed, time = np.array(samples)[:, 1], np.array(samples)[:, 3], np.array(samples)[:, 0]
    outside = np.nonzero((np.abs(roll) > 0.01) | (np.abs(speed - 2.5) > 0.05))[0]
    assert outside[-1] < len(time) - 1 and result['settle_time_s'] == time[outside[-1] + 1]
    assert 0.5 < result['settle_time_s'] < 6.0 and not result['fell']


def test_the_controller_design_is_reused_not_shared():
    spec = load_spec(dict(SPEC, fixed={'controller': 'balance'}, grid={'speed': [3.0, 4.0]}))
    a, b = expand(spec)
    moore = Simulator().parameters
    ca, cb = make_controller(moore, a['inputs']), make_controller(moore, b['inputs'])
    assert ca is not cb and ca.schedule is cb.schedule
    assert (ca.target_speed, cb.target_speed) == (3.0, 4.0)


# ------------------------------------------------------------------------------------------
# the driver and the results file

def test_in_process_sweep_writes_every_row_with_metadata(tmp_path):
    spec = load_spec(spec_file(tmp_path))
    out = tmp_path / 'out.parquet'
    summary = run_sweep(spec, out, workers=0, progress=None)
    assert summary['computed'] == 4 and summary['kept'] == 0
    frame, info = read_results(out)
    assert list(frame.columns) == ['run_id', 'run_index', 'c', 'speed'] + [n for n, _ in OUTPUTS]
    assert_rows_equal(frame, expand(spec))
    assert info['spec'] == spec.text and info['spec_sha256'] == spec.digest
    from bicycle_sim.dynamics import codegen
    assert info['model_key'] == codegen.model_key()
    assert set(info['versions']) >= {'bicycle_sim', 'numpy', 'dask'}
    assert not driver._output.parts_directory(out).exists()


def test_existing_output_needs_resume_or_force(tmp_path, monkeypatch):
    spec = load_spec(spec_file(tmp_path))
    out = tmp_path / 'out.parquet'
    run_sweep(spec, out, workers=0, progress=None)
    # From Python the message names run_sweep's keyword arguments, not the command's flags.
    with pytest.raises(ValueError, match='exists; use resume=True .* or force=True to start'):
        run_sweep(spec, out, workers=0, progress=None)
    with pytest.raises(ValueError, match='give resume=True or force=True, not both'):
        run_sweep(spec, out, workers=0, resume=True, force=True, progress=None)
    assert run_sweep(spec, out, workers=0, force=True, progress=None)['computed'] == 4
    other = load_spec(dict(SPEC, duration=1.0))
    with pytest.raises(ValueError, match='results of another sweep spec'):
        run_sweep(other, out, workers=0, resume=True, progress=None)
    table = pq.read_table(out)
    meta = dict(table.schema.metadata)
    meta[b'bicycle_sim.model_key'] = b'0' * 16
    pq.write_table(table.replace_schema_metadata(meta), out)
    with pytest.raises(ValueError, match='computed with model key 0000000000000000, this '
                       'bicycle_sim has'):
        run_sweep(spec, out, workers=0, resume=True, progress=None)
    assert run_sweep(other, out, workers=0, force=True, progress=None)['computed'] == 4
    frame, info = read_results(out)
    assert info['spec_sha256'] == other.digest
    assert_rows_equal(frame, expand(other))


def test_resume_runs_only_the_missing_rows(tmp_path, monkeypatch):
    spec = load_spec(spec_file(tmp_path))
    runs = expand(spec)
    out = tmp_path / 'out.parquet'
    run_sweep(spec, out, workers=0, progress=None)
    table = pq.read_table(out)
    pq.write_table(table.filter(np.array([True, False, True, False])), out)
    computed = []
    real = driver.simulate_run
    monkeypatch.setattr(driver, 'simulate_run', lambda run: computed.append(run['run_id'])
                        or real(run))
    summary = run_sweep(spec, out, workers=0, resume=True, progress=None)
    assert computed == [runs[1]['run_id'], runs[3]['run_id']]
    assert (summary['computed'], summary['kept']) == (2, 2)
    assert_rows_equal(read_results(out)[0], runs)


def test_an_interrupted_sweep_keeps_its_rows_for_resume(tmp_path, monkeypatch):
    spec = load_spec(spec_file(tmp_path))
    runs = expand(spec)
    out = tmp_path / 'out.parquet'
    real = driver.simulate_run

    def failing(run):
        if run['run_index'] == 2:
            raise ValueError('stopped here')
        return real(run)

    monkeypatch.setattr(driver, 'simulate_run', failing)
    with pytest.raises(ValueError, match=r'run 2 \(c=0.08, speed=3.0\) failed: stopped here'):
        run_sweep(spec, out, workers=0, progress=None)
    assert not out.exists()
    with pytest.raises(ValueError, match='an interrupted sweep left its rows'):
        run_sweep(spec, out, workers=0, progress=None)
    computed = []
    monkeypatch.setattr(driver, 'simulate_run', lambda run: computed.append(run['run_index'])
                        or real(run))
    run_sweep(spec, out, workers=0, resume=True, progress=None)
    assert computed == [2, 3]
    assert_rows_equal(read_results(out)[0], runs)


def test_a_result_of_another_model_stops_the_sweep(tmp_path, monkeypatch):
    spec = load_spec(spec_file(tmp_path))
    real = driver.simulate_run
    monkeypatch.setattr(driver, 'simulate_run', lambda run: dict(real(run), model_key='0' * 16))
    with pytest.raises(ValueError, match='run 0 was computed with model key 0000000000000000, '
                       'this sweep has [0-9a-f]{16}: every worker needs the same'):
        run_sweep(spec, tmp_path / 'out.parquet', workers=0, progress=None)


@pytest.mark.slow
def test_local_cluster_rows_equal_in_process_runs(tmp_path):
    spec = load_spec(dict(SPEC, fixed={'controller': 'balance', 'initial_roll_rate': 0.5},
                          disturbances=[{'topic': 'steer_torque', 'start': 1.0,
                                         'duration': 0.1, 'magnitude': 2.0}]))
    out = tmp_path / 'out.parquet'
    summary = run_sweep(spec, out, workers=2, progress=None)
    assert summary['computed'] == 4
    assert_rows_equal(read_results(out)[0], expand(spec))


def test_the_verb(tmp_path, capsys):
    path = spec_file(tmp_path)
    out = tmp_path / 'r.parquet'
    assert main(['sweep', str(path), '--workers', '0', '--output', str(out)]) == 0
    assert '4 runs in' in capsys.readouterr().out
    assert main(['sweep', str(path), '--workers', '0', '--output', str(out)]) == 2
    err = capsys.readouterr().err
    assert err.startswith('bicycle_sim sweep: error: ') and 'exists; use --resume' in err
    assert main(['sweep', str(path), '--workers', '0', '--output', str(out), '--resume']) == 0
    bad = spec_file(tmp_path, {'duration': -1.0, 'grid': {'speed': [3.0]}}, name='bad.yaml')
    assert main(['sweep', str(bad), '--workers', '0']) == 2
    err = capsys.readouterr().err
    assert 'invalid sweep spec' in err and 'duration: must be in (0, 3600]' in err
    assert 'Traceback' not in err
    assert main(['sweep', str(path), '--workers', '2', '--scheduler', 'tcp://127.0.0.1:1']) == 2
    assert '--workers sets the size of the LocalCluster' in capsys.readouterr().err


def test_the_verb_writes_next_to_the_working_directory(tmp_path, monkeypatch, capsys):
    (tmp_path / 'specs').mkdir()
    path = spec_file(tmp_path / 'specs')
    monkeypatch.chdir(tmp_path)
    assert main(['sweep', str(path), '--workers', '0']) == 0
    assert (tmp_path / 'spec.parquet').is_file()
    assert not (tmp_path / 'specs' / 'spec.parquet').exists()


def test_shipped_specs_are_valid():
    from pathlib import Path
    for path in sorted((Path(__file__).resolve().parents[1] / 'config' / 'sweeps').glob(
            '*.yaml')):
        assert expand(load_spec(path)), path


def test_the_progress_bar_counts_runs():
    import io
    stream = io.StringIO()
    bar = driver.Progress(3, 1, stream, width=10)
    bar.advance()
    bar.advance()
    lines = stream.getvalue().splitlines()
    assert lines[0].startswith('[###.......] 1/3 runs')
    assert lines[-1].startswith('[##########] 3/3 runs') and 'ETA' not in lines[-1]


def test_a_common_parameter_name_points_to_the_benchmark_name(tmp_path):
    with pytest.raises(ValueError) as error:
        load_spec({'duration': 1.0, 'grid': {'trail': [0.05, 0.08], 'head_angle': [0.3]}})
    text = str(error.value)
    assert "grid.trail[0]: unknown input 'trail' ('trail' is called 'c' here (the trail [m]" \
        in text
    assert "'head_angle' is called 'lam' here (the steer axis tilt, pi/2 minus the head " \
        'angle [rad]' in text
    with pytest.raises(ValueError, match="'trail' is the benchmark parameter 'c'"):
        load_spec({'duration': 1.0, 'bicycle': 'benchmark_moore', 'grid': {'trail': [0.1]}})


def test_a_fall_at_the_steer_singularity_is_a_fall_not_a_divergence():
    """Without a steer limit (pi) the accuracy check ends the 2 m/s run near the singularity:
    fall_reason 'singularity'; 'diverged' stays for numerical failures."""
    spec = load_spec({'duration': 3.0, 'steer_limit': math.pi,
                      'fixed': {'initial_roll_rate': 0.5}, 'grid': {'speed': [2.0]}})
    result = simulate_run(expand(spec)[0])
    assert result['fell'] and result['fall_reason'] == 'singularity'
    assert result['fall_time_s'] == pytest.approx(0.923, abs=1e-9)
