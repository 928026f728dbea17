"""Lockstep: the node and the balance controller as one deterministic program over DDS.

The node (``lockstep: true``, ``real_time_factor: 0.0``, ``duration: 5.0`` s of simulated
time) waits after each 100 Hz publication for the controller's answer on every torque topic
that has a publisher, then steps on.  Two runs record bit-identical state series (whatever the
two processes' timing), equal to the in-process closed loop (a Simulator and the same
controller, ``simulate_closed_loop`` with a 10 ms period) to 1e-12.
"""

import re
import subprocess
import sys

from conftest import call_idempotent, NodeProcess, ros_environment, RosContext, wait_until
import numpy as np
import pytest

from bicycle_sim import load_run
from bicycle_sim.control.closed_loop import simulate_closed_loop
from bicycle_sim.dynamics.names import ROLL, STEER
from bicycle_sim.dynamics.simulator import Simulator
from bicycle_sim.interface import conventions as rc
from bicycle_sim.interface import settings as st

SPEED = 3.0
DURATION = 5.0
_runs = iter(range(1000))


def _lockstep_run(directory, sensors=False):
    """One recorded lockstep run of node + controller (on the simulated sensors with
    ``sensors``); returns (the recording's path, the node's log)."""
    from diagnostic_msgs.msg import DiagnosticArray
    from simulation_interfaces.srv import GetEntityState
    from std_srvs.srv import SetBool
    ns = f'/lockstep_{next(_runs)}'
    path = directory / f'{ns[1:]}.mcap'
    node = NodeProcess(directory / f'{ns[1:]}.log', ('lockstep', 'true'),
                       ('real_time_factor', 0.0), ('start_paused', 'true'),
                       ('initial_speed', SPEED), ('duration', DURATION), ('record', path),
                       *((('sensors', True), ('lockstep_timeout', 0.3)) if sensors else ()),
                       ros_args=('-r', f'__ns:={ns}'))
    log = open(directory / f'{ns[1:]}_controller.log', 'wb')
    controller = subprocess.Popen(   # on simulation time: no watchdog while paused
        [sys.executable, '-m', 'bicycle_sim.ros.controller_node', '--ros-args', '-r',
         f'__ns:={ns}', '-p', f'target_speed:={SPEED!r}', '-p', 'use_sim_time:=true',
         *(('-p', 'input:=sensors') if sensors else ())],
        env=ros_environment(), stdout=log, stderr=subprocess.STDOUT)
    probe = RosContext('lockstep_probe')
    try:
        waited = []   # whom the node's lockstep waits for (its diagnostics)
        probe.node.create_subscription(DiagnosticArray, '/diagnostics', lambda m: waited.extend(
            kv.value for status in m.status if status.hardware_id == f'{ns}/bicycle_sim'
            for kv in status.values if kv.key == 'lockstep_publishers'), 10)
        pause = probe.node.create_client(SetBool, f'{ns}/pause')
        entity = probe.node.create_client(GetEntityState, f'{ns}/get_entity_state')
        # Resume once the node itself knows the controller's publisher (its graph, not the
        # probe's: DDS discovery reaches the two at different times; lockstep waits only for
        # the publishers it knows) and has taken the state controller's answer to the frozen
        # state (published once, latched; the sensor one has no reading to answer yet): its
        # acceleration is no longer the torque-free one.
        wait_until(lambda: pause.service_is_ready() and 'joint_command=1' in waited
                   and (sensors or _answered(entity)), 60.0,
                   'the paused node knowing the controller', interval=0.1)
        assert call_idempotent(pause, SetBool.Request(data=False)).success
        code = node.proc.wait(120.0)
        assert code == 0, node.log()
    finally:
        probe.close()
        node.stop()
        controller.terminate()
        controller.wait(10.0)
        log.close()
    text = node.log()
    assert 'lockstep' in text and ('lockstep: no answer' not in text or sensors), text
    return path, text


def _answered(client):
    """True once the paused node's entity acceleration is not the torque-free one at the
    initial conditions: it has taken a command (the controller's answer)."""
    from simulation_interfaces.srv import GetEntityState
    from bicycle_sim.interface.entity_state import base_acceleration
    if not client.service_is_ready():
        return False
    future = client.call_async(GetEntityState.Request(entity='bicycle'))
    wait_until(future.done, 10.0, 'the entity state')
    a = future.result().state.acceleration
    sim = Simulator()
    sim.reset(**rc.initial_conditions_to_moore(**{
        name: dict(st.defaults(), initial_speed=SPEED)['initial_' + name]
        for name in st.INITIAL}))
    free = np.concatenate(base_acceleration(sim.q, sim.u, sim.accelerations(),
                                            sim.parameters['rr']))
    got = np.array([a.linear.x, a.linear.y, a.linear.z, a.angular.x, a.angular.y, a.angular.z])
    return np.max(np.abs(got - free)) > 1e-6


@pytest.fixture(scope='module')
def runs(tmp_path_factory):
    directory = tmp_path_factory.mktemp('lockstep')
    return [load_run(_lockstep_run(directory)[0]) for _ in range(2)]


def _resumed(run):
    """Index of the last sample before the run resumed (the frozen state, published once:
    no stamp twice)."""
    return int(np.flatnonzero(run.time_ns == run.time_ns[0])[-1])


def test_two_lockstep_runs_are_bit_identical(runs):
    first, second = (run for run in runs)
    a, b = _resumed(first), _resumed(second)
    assert len(first.time_ns) - a == len(second.time_ns) - b == 501   # 0 .. 5 s at 100 Hz
    assert np.array_equal(first.time_ns[a:], second.time_ns[b:])
    assert np.array_equal(first.q[a:], second.q[b:])
    assert np.array_equal(first.u[a:], second.u[b:])
    assert first.time_ns[-1] - first.time_ns[a] == int(DURATION * 1e9)   # exactly 5 s


def test_lockstep_equals_the_in_process_closed_loop(runs):
    from bicycle_sim.ros.controller_node import design_controller, SETTINGS
    run = runs[0]
    settings = dict(st.defaults(), initial_speed=SPEED)
    sim = Simulator()
    sim.reset(**{k: v for k, v in rc.initial_conditions_to_moore(
        **{name: settings['initial_' + name] for name in st.INITIAL}).items()})
    controller = design_controller(dict({s.name: s.default for s in SETTINGS},
                                        target_speed=SPEED))
    reference = simulate_closed_loop(sim, controller, DURATION, control_period=0.01)
    assert not reference['fell']
    # The run's states from the resume on (the first: the frozen initial state).
    start = _resumed(run)
    roll, steer = run.q[start:, ROLL], run.q[start:, STEER]
    n = len(reference['roll'])
    assert n == 500 and len(roll) >= n
    assert np.max(np.abs(roll[:n] - reference['roll'])) < 1e-12
    assert np.max(np.abs(steer[:n] - reference['steer'])) < 1e-12
    assert np.max(np.abs(roll)) > 1e-3      # the controller had work to do


def test_lockstep_needs_real_time_factor_zero(tmp_path):
    node = NodeProcess(tmp_path / 'node.log', ('lockstep', 'true'))
    code = node.proc.wait(60.0)
    node.stop()
    assert code == 1
    assert 'lockstep needs real_time_factor 0.0' in node.log()
    assert 'Traceback' not in node.log()


def test_lockstep_with_the_controller_on_the_sensors(tmp_path):
    """The sensor-fed controller answers each encoder reading, stamped with its stamp: every
    period is answered but the first, which has no reading yet (one timeout), and the
    bicycle rides."""
    path, text = _lockstep_run(tmp_path, sensors=True)
    statistics = dict(re.findall(r'(lockstep_\w+)=(\d+)', text))
    assert statistics['lockstep_timeouts'] == '1', text
    assert int(statistics['lockstep_answered']) == DURATION * 100 - 1, text
    run = load_run(path)
    assert not run.fallen and np.max(np.abs(run.q[:, ROLL])) < 0.1
