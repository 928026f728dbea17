"""The node's simulated sensors over DDS (``sensors:=true``): ``imu/data_raw`` and
``sensors/joint_states`` with their frame ids, rates and covariances, ``imu_link`` on
/tf_static and in robot_description; the recording of a headless run holds them.

References: the settings given (rates: stamps exactly 1 / rate apart; the covariances the
noise model's variance density^2 rate + resolution^2 / 12; the imu_link translation the
configured position) and, for the exact values with zero noise, the ROS-free IMU model on
the same state (test_imu.py checks that one against the kinematics).
"""

import math
from pathlib import Path

from conftest import NodeProcess, RosContext, stamp, wait_until
import numpy as np
import pytest

pytest.importorskip('tf2_msgs.msg', reason='tf2_msgs is not installed (make setup builds it)')

PREFIX = 'bike1/'
POSITION = (0.25, -0.05, 0.55)
PARAMS = (('sensors', True), ('frame_prefix', PREFIX), ('imu_rate_hz', 250.0),
          ('imu_x', POSITION[0]), ('imu_y', POSITION[1]), ('imu_z', POSITION[2]),
          ('encoder_rate_hz', 50.0), ('sensor_seed', 3))


class Listener(RosContext):
    def __init__(self):
        super().__init__('sensors')
        from rclpy.qos import DurabilityPolicy, QoSProfile
        from sensor_msgs.msg import Imu, JointState
        from std_msgs.msg import String
        from tf2_msgs.msg import TFMessage
        latched = QoSProfile(depth=10, durability=DurabilityPolicy.TRANSIENT_LOCAL)
        self.got = {name: [] for name in ('imu/data_raw', 'sensors/joint_states',
                                          '/tf_static', 'robot_description')}
        for name, kind, qos in (('imu/data_raw', Imu, 1000),
                                ('sensors/joint_states', JointState, 1000),
                                ('/tf_static', TFMessage, latched),
                                ('robot_description', String, latched)):
            self.node.create_subscription(kind, name, self.got[name].append, qos)


@pytest.fixture(scope='module')
def received(tmp_path_factory):
    log = tmp_path_factory.mktemp('sensor_node') / 'node.log'
    node = NodeProcess(log, *PARAMS)
    listener = Listener()
    try:
        wait_until(lambda: len(listener.got['imu/data_raw']) >= 500
                   and listener.got['/tf_static']
                   and len(listener.got['sensors/joint_states']) >= 100, 60.0,
                   'sensor messages')
        yield {name: list(messages) for name, messages in listener.got.items()}
    finally:
        listener.close()
        code, _ = node.stop()
        assert code == 0, node.log()


def _spacings(messages):
    stamps = np.array([stamp(m) for m in messages])
    return np.round(np.diff(stamps) * 1e9).astype(np.int64)


def test_imu_messages_have_the_frame_rate_and_covariances(received):
    from bicycle_sim.sensors.devices import SensorConfig
    imu = received['imu/data_raw']
    assert {m.header.frame_id for m in imu} == {PREFIX + 'imu_link'}
    spacing = _spacings(imu)
    # 250 Hz: stamps 4 ms apart (a message lost on the way would show as a multiple).
    assert np.all(spacing % 4_000_000 == 0) and np.mean(spacing == 4_000_000) > 0.5
    c = SensorConfig()
    gyro = c.imu_gyro_noise_density ** 2 * 250.0 + c.imu_gyro_resolution ** 2 / 12
    accel = c.imu_accel_noise_density ** 2 * 250.0 + c.imu_accel_resolution ** 2 / 12
    m = imu[-1]
    assert m.orientation_covariance[0] == -1.0
    assert np.allclose(np.reshape(m.angular_velocity_covariance, (3, 3)), gyro * np.eye(3),
                       rtol=1e-12, atol=0)
    assert np.allclose(np.reshape(m.linear_acceleration_covariance, (3, 3)),
                       accel * np.eye(3), rtol=1e-12, atol=0)
    # Upright at 4.6 m/s: about +g up, noisy.
    f = np.array([[x.linear_acceleration.x, x.linear_acceleration.y, x.linear_acceleration.z]
                  for x in imu])
    assert np.all(np.abs(f[:, 2] - 9.81) < 1.0)
    assert len({tuple(row) for row in f}) > 0.9 * len(f)   # the noise


def test_encoder_messages_have_the_joints_and_the_rate(received):
    joints = received['sensors/joint_states']
    assert all(list(m.name) == ['rear_wheel_joint', 'steer_joint', 'front_wheel_joint']
               for m in joints)
    spacing = _spacings(joints)
    assert np.all(spacing % 20_000_000 == 0) and np.mean(spacing == 20_000_000) > 0.5
    counts = np.array([m.position for m in joints]) * 4096 / (2 * math.pi)
    assert np.abs(counts - np.round(counts)).max() < 1e-6   # whole counts
    assert all(len(m.velocity) == 3 and not m.effort for m in joints)
    # Rolling forward at about 4.6 m/s: the rear wheel turns at about 4.6 / 0.3 rad/s.
    assert abs(joints[-1].velocity[0] - 4.6 / 0.3) < 1.0


def test_the_imu_frame_is_on_tf_static_and_in_the_description(received):
    transforms = {tr.child_frame_id: tr for msg in received['/tf_static']
                  for tr in msg.transforms}
    imu = transforms[PREFIX + 'imu_link']
    assert imu.header.frame_id == PREFIX + 'base_link'
    t, r = imu.transform.translation, imu.transform.rotation
    assert (t.x, t.y, t.z) == POSITION and (r.x, r.y, r.z, r.w) == (0.0, 0.0, 0.0, 1.0)
    assert PREFIX + 'rear_frame_mass_centre' in transforms
    assert '<link name="imu_link">' in received['robot_description'][-1].data


def test_a_headless_recording_holds_the_sensor_topics(tmp_path):
    from bicycle_sim.dynamics.imu import ImuModel
    from bicycle_sim.dynamics.simulator import Simulator
    from bicycle_sim.recording import read_mcap
    from bicycle_sim.ros.headless import simulate_to_mcap
    from bicycle_sim.sensors.devices import ZERO_NOISE
    path = tmp_path / 'run.mcap'
    settings = dict(ZERO_NOISE, sensors=True, imu_rate_hz=100.0, initial_roll_rate=0.0)
    simulate_to_mcap(path, 0.5, settings, progress=False)
    contents = read_mcap(path)
    assert contents.topics['/imu/data_raw'] == 'sensor_msgs/msg/Imu'
    assert contents.topics['/sensors/joint_states'] == 'sensor_msgs/msg/JointState'
    imu = [m.message for m in contents.messages if m.topic == '/imu/data_raw']
    assert len(imu) == 50
    # Zero noise at the steady 4.6 m/s straight run: the exact values of the model.
    sim = Simulator()
    sim.reset(speed=4.6)
    omega, force = ImuModel(sim).measure()
    last = imu[-1]
    got = [last.linear_acceleration.x, last.linear_acceleration.y, last.linear_acceleration.z]
    assert np.abs(np.array(got) - force).max() < 1e-9
    assert np.abs([last.angular_velocity.x, last.angular_velocity.y,
                   last.angular_velocity.z] - omega).max() < 1e-9


def test_load_run_reads_the_imu_and_analyze_plots_it_against_the_truth(tmp_path):
    from bicycle_sim.recording.imu_analysis import imu_against_truth, plot_imu
    from bicycle_sim.recording.runs import load_run
    from bicycle_sim.ros.headless import simulate_to_mcap
    from bicycle_sim.sensors.devices import ZERO_NOISE
    path = tmp_path / 'run.mcap'
    simulate_to_mcap(path, 1.0, dict(ZERO_NOISE, sensors=True, imu_x=0.4, imu_z=0.7),
                     progress=False)
    run = load_run(path)
    assert len(run.imu['time_ns']) == 200 and run.imu['angular_velocity'].shape == (200, 3)
    compared = imu_against_truth(run)
    assert len(compared['time_ns']) == 100   # every state sample (100 Hz) has a reading
    for field in ('angular_velocity', 'linear_acceleration'):
        assert np.abs(compared[field] - compared['exact_' + field]).max() < 1e-9, field
    assert np.abs(compared['angular_velocity']).max() > 0.3   # it does roll and yaw
    assert plot_imu(run, tmp_path).stat().st_size > 10_000


@pytest.mark.slow
def test_the_controller_node_rides_on_the_sensors_alone(tmp_path, probe):
    """Simulator (sensors:=true, default noise) and balance_controller (input:=sensors) over
    DDS at 3 m/s from a roll rate of 0.5 rad/s: |roll| < 5 deg after 5 s, as with the truth
    (test_controller_e2e.py); the bicycle alone falls within about a second there.  At 1x
    real time: at 2x, with one core kept busy by another process, the late answers let it
    fall after 8.6 s in one run of three."""
    import shutil
    import subprocess
    import sys

    from conftest import ros_environment
    from sensor_msgs.msg import JointState
    from simulation_interfaces.srv import StepSimulation
    ns = '/sensor_rides'   # not the module's node's namespace: its sensors would mix in
    clock = ('-r', f'/clock:={ns}/clock')   # and so would its /clock
    node = NodeProcess(tmp_path / 'node.log', ('sensors', True), ('initial_speed', 3.0),
                       ('start_paused', True), ('real_time_factor', 1.0),
                       ros_args=('-r', f'__ns:={ns}', *clock))
    controller_path = shutil.which('balance_controller', path=str(Path(sys.prefix) / 'bin'))
    log = open(tmp_path / 'controller.log', 'wb')
    controller = subprocess.Popen(
        [controller_path, '--ros-args', '-r', f'__ns:={ns}', *clock, '-p', 'input:=sensors',
         '-p', 'target_speed:=3.0', '-p', 'use_sim_time:=true'],
        stdout=log, stderr=subprocess.STDOUT, env=ros_environment())
    p = probe(ns)
    try:
        p.wait_ready()
        graph = p.node
        answers = []
        graph.create_subscription(JointState, f'{ns}/joint_command',
                                  lambda m: any(m.effort) and answers.append(m), 10)
        step = graph.create_client(StepSimulation, f'{ns}/step_simulation')
        wait_until(lambda: graph.count_subscribers(f'{ns}/sensors/joint_states') > 0
                   and graph.count_subscribers(f'{ns}/imu/data_raw') > 0
                   and graph.count_publishers(f'{ns}/joint_command') > 0
                   and step.service_is_ready(), 60.0, 'the controller')

        def answered():   # no reading while paused: 10 steps give one to answer
            if not answers:
                p.result(step.call_async(StepSimulation.Request(steps=10)))
            return answers
        wait_until(answered, 60.0, 'the controller answering a reading', interval=0.2)
        start = p.pause(False)
        p.wait_for(lambda: (lambda m: m is not None and stamp(m) >= start + 12.0)(
            p.latest('state')), 60.0, '12 s of riding')
        with p.lock:
            states = [m for _, m in p.messages['state'] if stamp(m) >= start]
        assert not any(p.fallen)
        late = [m.position[3] for m in states if stamp(m) >= start + 5.0]
        # (A loaded machine may drop some of the probe's messages: at least 1 s of them.)
        assert len(late) > 100 and max(abs(r) for r in late) < math.radians(5.0)
    finally:
        controller.send_signal(2)
        try:
            controller.wait(10)
        except subprocess.TimeoutExpired:
            controller.kill()
        log.close()
        node.stop()


def test_sensors_need_the_fixed_step_integrator(tmp_path):
    from bicycle_sim.ros.headless import simulate_to_mcap
    with pytest.raises(ValueError, match='sensors'):   # they are driven by the loop's steps
        simulate_to_mcap(tmp_path / 'run.mcap', 0.1, {'sensors': True}, progress=False,
                         integrator='adaptive')
    assert not (tmp_path / 'run.mcap').exists()


def test_simulate_records_the_sensors_with_sensors_and_needs_output(tmp_path, capsys):
    from bicycle_sim.cli import main
    from bicycle_sim.recording import read_mcap
    path = tmp_path / 'run.mcap'
    assert main(['simulate', '--quiet', '--duration', '0.5', '--output', str(path),
                 '--sensors']) == 0
    topics = read_mcap(path).topics
    assert topics['/imu/data_raw'] == 'sensor_msgs/msg/Imu'
    assert topics['/sensors/joint_states'] == 'sensor_msgs/msg/JointState'
    assert main(['simulate', '--quiet', '--duration', '0.5', '--output',
                 str(tmp_path / 'plain.mcap')]) == 0
    assert '/imu/data_raw' not in read_mcap(tmp_path / 'plain.mcap').topics
    capsys.readouterr()
    assert main(['simulate', '--duration', '0.5', '--sensors']) == 2
    assert capsys.readouterr().err.strip() == (
        'bicycle_sim simulate: error: --sensors needs --output (only recorded runs have '
        'sensor topics)')
