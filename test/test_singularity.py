"""The steer singularity (issue 9 item 5) and the fall/reset loop (item 10).

The rolling constraints are singular at |steer| = pi/2: there the dependent speeds grow like
tan(steer) of the independent ones and fixed-step RK4 stepped straight through it (at 2 m/s,
torque-free: energy error 1.9e-4 at t = 0.929 s, 3.3e-2 one step later; ``simulate --speed 2``
reported an 11 % energy change).  Now:

* a run ends as a fall (``fall_reason`` 'steer') at the first step with |steer| > steer_limit
  (default 1.4 rad), so every published or recorded state of a torque-free run conserves
  energy to 1e-6 (measured: at most 5.6e-8 over the scenarios of the README);
* near the singularity the integrator refuses a step whose embedded error estimate says the
  accuracy is lost (IntegrationError, code ACCURACY_LOST), when the steer limit is set higher;
* initial conditions beyond fall_angle or steer_limit are refused (start-up and live), and the
  node's fall warning is throttled.
"""

import math
import re
import subprocess
import time

from conftest import node_executable, ros_environment
import numpy as np
import pytest

from bicycle_sim import IntegrationError, Simulator
from bicycle_sim.cli.simulate import simulate_summary
from bicycle_sim.dynamics import backend as be
from bicycle_sim.dynamics.names import STEER
from bicycle_sim.interface import settings as st

ENERGY_TOL = 1e-6
#: Torque-free scenarios in the model's (Moore) signs: (name, Simulator.reset arguments).
SCENARIOS = [
    ('2 m/s, roll rate 0.5', dict(speed=2.0, roll_rate=0.5)),
    ('1 m/s', dict(speed=1.0, roll_rate=0.5)),
    ('3 m/s, initial steer', dict(speed=3.0, roll_rate=0.5, steer=0.3)),
    ('3 m/s', dict(speed=3.0, roll_rate=0.5)),
    ('backwards 2 m/s', dict(speed=-2.0, roll_rate=0.5)),
]


# ------------------------------------------------------------------------------------------
# the summary (simulate): every sample within 1e-6, the run ends at the steer limit

@pytest.mark.parametrize('fall_angle', [math.pi / 4, 1.55])
@pytest.mark.parametrize('name, ic', SCENARIOS, ids=[s[0] for s in SCENARIOS])
def test_summary_conserves_energy_on_every_sample_until_the_run_ends(name, ic, fall_angle):
    rep103 = {k: -v if k.startswith('steer') else v for k, v in ic.items()}   # its inputs
    s = simulate_summary(duration=3.0, fall_angle=fall_angle, **rep103)
    assert s['max_abs_energy_relative_change'] <= ENERGY_TOL
    assert abs(s['energy_relative_change']) <= ENERGY_TOL
    assert s['fell'] and s['fall_reason'] in ('roll', 'steer')   # not diverged
    if s['fall_reason'] == 'steer':
        # stopped at the first step beyond the limit: it moves < 0.03 rad a step there
        assert 1.4 < abs(s['final']['steer']) < 1.43
        assert s['max_abs_roll_rad'] <= fall_angle
    else:
        assert abs(s['final']['steer']) <= 1.4


def test_2ms_fall_ends_at_the_steer_limit_before_90_degrees():
    s = simulate_summary(duration=3.0, speed=2.0, roll_rate=0.5)
    assert s['fall_reason'] == 'steer' and s['fall_time_s'] == pytest.approx(0.92, abs=0.005)
    assert s['max_abs_steer_rad'] < math.pi / 2 and abs(s['energy_relative_change']) < 1e-7


def test_steer_limit_option_of_the_summary():
    s = simulate_summary(duration=3.0, speed=2.0, roll_rate=0.5, steer_limit=1.0)
    assert s['fall_reason'] == 'steer' and 1.0 < s['max_abs_steer_rad'] < 1.02


def test_simulate_cli_reports_the_steer_fall(capsys):
    from bicycle_sim.cli import main
    assert main(['simulate', '--speed', '2', '--duration', '3']) in (0, None)
    out = capsys.readouterr().out
    change = float(re.search(r'energy change (\S+) \(relative\)', out).group(1))
    assert abs(change) < ENERGY_TOL
    assert 'steer limit' in out
    assert main(['simulate', '--speed', '2', '--duration', '3', '--steer-limit', '1.2']) in (
        0, None)
    assert 'max |steer| 1.2' in capsys.readouterr().out


# ------------------------------------------------------------------------------------------
# the integrator: accuracy lost near the singularity

@pytest.mark.parametrize('backend', ['compiled', pytest.param('numpy', marks=pytest.mark.slow)])
def test_stepping_into_the_singularity_raises_accuracy_lost(backend):
    sim = Simulator(backend=backend)
    sim.reset(speed=2.0, roll_rate=0.5)
    e0, worst = sim.energy(), 0.0
    with pytest.raises(IntegrationError) as info:
        while sim.time < 3.0:
            sim.step(1)
            worst = max(worst, abs(sim.energy() - e0) / abs(e0))
    assert info.value.code == be.ACCURACY_LOST
    assert 'near-singular (steer near 90 degrees): accuracy lost' in str(info.value)
    # refused before 90 degrees, and the state is the last good one
    assert 1.4 < abs(sim.q[STEER]) < math.pi / 2 and info.value.time == sim.time
    assert worst <= ENERGY_TOL and abs(sim.energy() - e0) / abs(e0) <= ENERGY_TOL


def test_accuracy_check_leaves_regular_runs_alone():
    """4.6 m/s for 5 s and a coarse 10 ms step: no accuracy error far from the singularity."""
    for dt in (0.001, 0.01):
        sim = Simulator(dt=dt)
        sim.reset(speed=4.6, roll_rate=0.5)
        sim.step(int(round(5.0 / dt)))
        assert abs(sim.q[STEER]) < 0.5


def test_loop_with_a_high_steer_limit_stops_on_the_accuracy_error():
    from bicycle_sim.loop.simulation import SimulationLoop
    sim = Simulator()
    settings = dict(st.defaults(), initial_speed=2.0, initial_roll_rate=-0.5,  # REP-103 signs
                    steer_limit=math.pi)
    loop = SimulationLoop(sim, settings)
    e0 = sim.energy()
    while loop.running and sim.time < 3.0:
        loop.tick(10)
        assert abs(sim.energy() - e0) / abs(e0) <= ENERGY_TOL
    assert loop.status == 'diverged' and loop.error.code == be.ACCURACY_LOST
    assert loop.fall_reason is None


# ------------------------------------------------------------------------------------------
# recorded runs (simulate --output)

@pytest.mark.slow
@pytest.mark.parametrize('name, ic', SCENARIOS[:3], ids=[s[0] for s in SCENARIOS[:3]])
def test_recorded_states_conserve_energy(tmp_path, name, ic):
    pytest.importorskip('std_msgs.msg')
    from bicycle_sim import load_run
    from bicycle_sim.interface import conventions
    from bicycle_sim.ros.headless import simulate_to_mcap
    ros = {'speed': ic['speed'], 'roll_rate': ic['roll_rate'], 'steer': -ic.get('steer', 0.0)}
    moore = conventions.initial_conditions_to_moore(
        **dict(dict.fromkeys(st.INITIAL, 0.0), **ros))
    assert moore['steer'] == ic.get('steer', 0.0) and moore['roll_rate'] == ic['roll_rate']
    overrides = {'initial_' + k: v for k, v in ros.items()}
    result = simulate_to_mcap(tmp_path / 'run.mcap', 3.0, overrides, progress=False)
    assert result['fell'] and result['fall_reason'] in ('roll', 'steer')
    run = load_run(tmp_path / 'run.mcap')
    sim = Simulator()
    energy = np.array([sim.energy(q, u) for q, u in zip(run.q, run.u)])
    assert len(energy) > 50
    assert np.max(np.abs(energy - energy[0])) / abs(energy[0]) <= ENERGY_TOL
    assert np.max(np.abs(run.q[:, STEER])) < 1.43


# ------------------------------------------------------------------------------------------
# settings: steer_limit, initial conditions against the fall limits

def test_steer_limit_is_a_setting():
    spec = st.SPECS['steer_limit']
    assert spec.default == 1.4 and spec.range == (0.01, math.pi) and not spec.read_only
    assert '[rad]' in spec.description


@pytest.mark.parametrize('changes, words', [
    ({'initial_roll': 1.0}, ('initial_roll', 'fall_angle')),
    ({'initial_roll': -0.8}, ('initial_roll', 'fall_angle')),
    ({'initial_steer': 1.45}, ('initial_steer', 'steer_limit')),
    ({'initial_steer': 0.5, 'steer_limit': 0.4}, ('initial_steer', 'steer_limit')),
])
def test_initial_conditions_beyond_the_fall_limits_are_refused(changes, words):
    settings = dict(st.defaults(), **changes)
    with pytest.raises(ValueError) as info:
        st.check(settings)
    assert all(w in str(info.value) for w in words)
    for name in changes:   # a live change of any of them
        with pytest.raises(ValueError, match=words[1]):
            st.check_change(st.defaults(), changes, name)
    st.check_change(st.defaults(), {'initial_roll': 0.5, 'fall_angle': 1.0})
    st.check_change(st.defaults(), {'initial_speed': 1.0}, 'initial_speed')


# ------------------------------------------------------------------------------------------
# the node (item 10)

@pytest.mark.slow
def test_node_refuses_initial_roll_beyond_fall_angle_at_start_up():
    res = subprocess.run([node_executable(), '--ros-args', '-p', 'initial_roll:=1.0',
                          '-p', 'on_fall:=reset'], capture_output=True, text=True,
                         timeout=60, env=ros_environment())
    out = res.stdout + res.stderr
    assert res.returncode != 0 and 'Traceback' not in out
    assert 'initial_roll' in out and 'fall_angle' in out
    assert 'fell' not in out


@pytest.mark.slow
def test_node_throttles_fall_warnings_refuses_live_changes_and_names_the_reason(
        node_process, probe):
    # falls ~10 ms after every reset: about 100 falls a second
    node = node_process(('initial_roll', 0.78), ('initial_roll_rate', 1.0),
                        ('initial_speed', 0.0), ('on_fall', 'reset'))
    bike = probe()
    bike.wait_ready()
    result = bike.set_parameters(initial_roll=1.0)[0]
    assert not result.successful
    assert 'initial_roll' in result.reason and 'fall_angle' in result.reason
    result = bike.set_parameters(fall_angle=0.5)[0]
    assert not result.successful and 'fall_angle' in result.reason
    t0 = time.monotonic()

    def falls():
        msg = bike.latest('diagnostics')
        if msg is None:
            return 0
        return int({kv.key: kv.value for kv in msg.status[0].values}['falls'])
    bike.wait_for(lambda: falls() >= 100 and time.monotonic() - t0 > 3.0, 30.0,
                  '100 falls and 3 s')
    seconds = time.monotonic() - t0 + 5.0   # the node ran a few seconds before t0
    warnings = node.log().count('the bicycle fell')
    assert 1 <= warnings <= seconds / 1.0 + 2    # at most one a second (plus slack)
    assert 'beyond fall_angle' in node.log()
    # the steer reason: a fall at a low steer limit, stopping
    bike.set_ok(on_fall='stop', initial_roll=0.0, initial_roll_rate=0.0,
                initial_steer_rate=3.0, steer_limit=0.2)
    time.sleep(1.5)   # past the throttle of the last warning
    bike.reset()
    bike.wait_for(lambda: 'beyond steer_limit' in node.log(), 10.0, 'the steer fall warning')
