"""Tests of bicycle_sim.interface.robot: the URDF, checked with an independent URDF library.

yourdfpy parses the XML and computes the forward kinematics (origin * axis rotation, its own
rpy and rotation code); composed with odom -> base_link from ``RobotModel.base_pose``, every
link and every inertial frame must be where the Simulator has the bodies (converted to ROS)
in general states: rolled, steered, yawed, pitched away from the nominal pitch, wheels turned.

Tolerances: positions and rotations 1e-9 (m, and rotation matrix entries); the design is
exact, so the errors found are rounding, about 1e-15 (the rotations are composed from up to
four factors of size 1, the positions are a few metres).  Masses and inertia tensors 1e-12
(kg, kg m^2; the parameters are written with repr, exact).  Velocities: 1e-8 (m/s, rad/s),
see :func:`test_base_velocity_is_the_derivative_of_base_pose`.
"""

import io
import subprocess
import sys

import numpy as np
import pytest

from bicycle_sim import cli
from bicycle_sim.dynamics import names
from bicycle_sim.dynamics.simulator import Simulator
from bicycle_sim.interface import conventions as rc
from bicycle_sim.interface import robot, settings

yourdfpy = pytest.importorskip('yourdfpy')

TOL, MASS_TOL, RATE_TOL = 1e-9, 1e-12, 1e-8
#: General states: reset arguments and the steps taken after the reset (1 ms each).
STATES = [
    (dict(speed=4.6, roll_rate=0.5), 700),
    (dict(speed=3.5, roll=0.2, steer=-0.1, roll_rate=-0.3, steer_rate=0.4, yaw=1.0, x=2.0,
          y=-3.0), 300),
    (dict(speed=5.5, roll=-0.1, steer=0.12, yaw=-2.5, x=-4.0, y=1.5), 450),
    (dict(speed=4.0, roll=0.3, steer=0.1, roll_rate=0.2, yaw=0.3), 150),
]
#: Simulator point of each link's origin.
LINK_POINTS = {'base_link': 'rear_wheel_centre', 'rear_wheel': 'rear_wheel_centre',
               'front_frame': 'steer_axis_point', 'front_wheel': 'front_wheel_centre',
               'rear_frame_mass_centre': 'rear_frame_mass_centre',
               'front_frame_mass_centre': 'front_frame_mass_centre'}
#: Simulator body whose frame each link's frame is (base_link is C pitched by -p0).
LINK_BODIES = {'rear_wheel': 'rear_wheel', 'front_frame': 'front_frame',
               'front_wheel': 'front_wheel', 'rear_frame_mass_centre': 'rear_frame',
               'front_frame_mass_centre': 'front_frame'}
#: Moore central inertia (body axes) of each body: (i11, i22, i33, i31) parameter names.
INERTIAS = {'rear_frame': ('ic11', 'ic22', 'ic33', 'ic31'),
            'rear_wheel': ('id11', 'id22', 'id11', None),
            'front_frame': ('ie11', 'ie22', 'ie33', 'ie31'),
            'front_wheel': ('if11', 'if22', 'if11', None)}
MASSES = {'rear_frame': 'mc', 'rear_wheel': 'md', 'front_frame': 'me', 'front_wheel': 'mf'}


@pytest.fixture(scope='module')
def sim():
    return Simulator()


@pytest.fixture(scope='module')
def model(sim):
    return robot.RobotModel.of(sim)


@pytest.fixture(scope='module')
def states(sim):
    """[(q, u, points, bodies)] of the general STATES (the simulator is left upright)."""
    out = []
    for reset, steps in STATES:
        sim.reset(**reset)
        sim.step(steps)
        out.append((sim.q, sim.u, sim.points(), sim.body_poses()))
    sim.reset()
    return out


def load(text):
    return yourdfpy.URDF.load(io.BytesIO(text.encode()), load_meshes=False)


def matrix(translation, quaternion):
    T = np.eye(4)
    T[:3, :3] = rc.rotation_from_quaternion(quaternion)
    T[:3, 3] = translation
    return T


def configured(urdf, q):
    urdf.update_cfg(dict(zip(rc.JOINT_NAMES, rc.joint_positions(q))))
    return urdf


# ------------------------------------------------------------------------------------------
# the XML


def test_the_urdf_is_valid_and_names_the_links_and_joints(model):
    text = model.urdf()
    assert text.startswith('<?xml version="1.0"?>\n')
    urdf = load(text)
    assert urdf.validate(), urdf.errors
    assert urdf.robot.name == 'bicycle'
    assert urdf.base_link == 'base_link'
    assert sorted(link.name for link in urdf.robot.links) == sorted(robot.LINKS)
    assert [j.name for j in urdf.robot.joints] == list(robot.JOINTS)
    assert tuple(urdf.actuated_joint_names) == rc.JOINT_NAMES == robot.MOVING_JOINTS
    wheels = ('rear_wheel_joint', 'front_wheel_joint')
    assert all(urdf.joint_map[name].type == 'continuous' for name in wheels)
    assert all(urdf.joint_map[name].type == 'fixed' for name in robot.FIXED_JOINTS)
    # The steer joint is revolute within the limits the simulation applies (the settings'
    # defaults: steer_limit, a fall beyond it; max_steer_torque, the command clamp).
    steer = urdf.joint_map['steer_joint']
    assert steer.type == 'revolute'
    defaults = settings.defaults()
    assert (steer.limit.lower, steer.limit.upper, steer.limit.effort, steer.limit.velocity) == (
        -defaults['steer_limit'], defaults['steer_limit'], defaults['max_steer_torque'],
        settings.SPECS['initial_steer_rate'].range[1])
    # Something to see in RViz: every link has visuals.
    assert all(link.visuals for link in urdf.robot.links)
    # The root carries no inertia (KDL ignores it); the four bodies' masses are elsewhere.
    assert urdf.link_map['base_link'].inertial is None
    assert {name for name, link in urdf.link_map.items() if link.inertial} == set(
        robot.BODY_LINKS.values())


def test_the_steer_joint_has_the_limits_it_is_given(sim):
    urdf = load(robot.RobotModel.of(sim, steer_limit=0.9, steer_effort=3.5).urdf())
    limit = urdf.joint_map['steer_joint'].limit
    assert (limit.lower, limit.upper, limit.effort) == (-0.9, 0.9, 3.5)
    # A live change of the settings: the same model but for the limits.
    model = robot.RobotModel.of(sim)
    assert model.with_steer_limits(0.9, 3.5).urdf() == robot.RobotModel.of(
        sim, steer_limit=0.9, steer_effort=3.5).urdf()
    with pytest.raises(ValueError, match='steer_limit must be in'):
        robot.RobotModel.of(sim, steer_limit=0.0)


def test_the_root_link_can_be_renamed(sim):
    model = robot.RobotModel.of(sim, base_link='chassis')
    urdf = load(model.urdf())
    assert urdf.base_link == 'chassis' and 'base_link' not in urdf.link_map
    parents = {parent for parent, *_ in model.joint_transforms([0.1, 0.2, 0.3])}
    parents |= {parent for parent, *_ in model.static_transforms()}
    assert parents == {'chassis', 'front_frame'}
    with pytest.raises(ValueError, match='base_link'):
        robot.RobotModel.of(sim, base_link='rear_wheel')


def test_the_model_needs_the_upright_pitch():
    sim = Simulator()
    sim.reset(roll=0.1)
    with pytest.raises(ValueError, match='upright'):
        robot.RobotModel.of(sim)


def test_upright_and_straight_base_link_is_level_at_the_axle_height(sim, model):
    translation, quaternion = model.base_pose(sim.points(), sim.body_poses())
    assert np.allclose(quaternion, [0.0, 0.0, 0.0, 1.0], atol=1e-15)
    assert np.allclose(translation, [0.0, 0.0, sim.parameters['rr']], atol=1e-15)


# ------------------------------------------------------------------------------------------
# forward kinematics against the simulator


def test_the_states_are_general(sim, states):
    p0 = robot.RobotModel.of(sim).nominal_pitch
    pitch = [abs(q[names.PITCH] - p0) for q, *_ in states]
    assert max(pitch) > 1e-3 and min(pitch) > 1e-5
    for q, *_ in states:
        assert min(abs(q[i]) for i in (names.YAW, names.ROLL, names.STEER, names.REAR_WHEEL,
                                       names.FRONT_WHEEL)) > 1e-3


def test_links_are_where_the_simulator_has_the_bodies(model, states):
    urdf = load(model.urdf())
    for q, _, points, bodies in states:
        configured(urdf, q)
        base = matrix(*model.base_pose(points, bodies))
        for link, point in LINK_POINTS.items():
            T = base @ urdf.get_transform(frame_to=link, frame_from='base_link')
            assert np.abs(T[:3, 3] - rc.position_to_ros(points[point])).max() < TOL, link
            if link in LINK_BODIES:
                R = rc.rotation_to_ros(bodies[LINK_BODIES[link]][1])
                assert np.abs(T[:3, :3] - R).max() < TOL, link
        # base_link is the rear frame turned back by the nominal pitch.
        R = rc.rotation_to_ros(bodies['rear_frame'][1] @ rc.rot_y(-model.nominal_pitch))
        assert np.abs(base[:3, :3] - R).max() < TOL


def test_inertial_frames_are_the_bodies_at_their_mass_centres(model, states):
    urdf = load(model.urdf())
    p = model.parameters
    for q, _, points, bodies in states:
        configured(urdf, q)
        base = matrix(*model.base_pose(points, bodies))
        for body, link in robot.BODY_LINKS.items():
            inertial = urdf.link_map[link].inertial
            T = base @ urdf.get_transform(frame_to=link, frame_from='base_link') \
                @ inertial.origin
            centre, frame = bodies[body]
            assert np.abs(T[:3, 3] - rc.position_to_ros(centre)).max() < TOL, body
            assert np.abs(T[:3, :3] - rc.rotation_to_ros(frame)).max() < TOL, body
            assert abs(inertial.mass - p[MASSES[body]]) <= MASS_TOL, body
            # The tensor in odom axes: the URDF's, and the parameters' (Moore body axes).
            i11, i22, i33, i31 = (p[k] if k else 0.0 for k in INERTIAS[body])
            moore = np.array([[i11, 0.0, i31], [0.0, i22, 0.0], [i31, 0.0, i33]])
            R = rc.S @ frame       # body axes -> odom
            expected = R @ moore @ R.T
            assert np.abs(T[:3, :3] @ inertial.inertia @ T[:3, :3].T - expected).max() \
                < MASS_TOL, body


def test_the_inertia_numbers_are_the_parameters(model):
    urdf, p = load(model.urdf()), model.parameters
    rear = urdf.link_map['rear_frame_mass_centre'].inertial
    assert rear.mass == p['mc']
    assert np.array_equal(rear.inertia, [[p['ic11'], 0.0, -p['ic31']], [0.0, p['ic22'], 0.0],
                                         [-p['ic31'], 0.0, p['ic33']]])
    assert np.array_equal(urdf.link_map['rear_wheel'].inertial.inertia,
                          np.diag([p['id11'], p['id22'], p['id11']]))


def test_joint_transforms_are_the_urdf_joints(model, states):
    urdf = load(model.urdf())
    for q, *_ in states:
        configured(urdf, q)
        moving = model.joint_transforms(rc.joint_positions(q))
        assert [(parent, child) for parent, child, *_ in moving] == [
            (urdf.joint_map[name].parent, urdf.joint_map[name].child)
            for name in robot.MOVING_JOINTS]
        for parent, child, translation, quaternion in moving + model.static_transforms():
            T = urdf.get_transform(frame_to=child, frame_from=parent)
            assert np.abs(matrix(translation, quaternion) - T).max() < 1e-14, child
    assert [child for _, child, *_ in model.static_transforms()] == [
        'rear_frame_mass_centre', 'front_frame_mass_centre']


# ------------------------------------------------------------------------------------------
# why base_link is at the rear axle


def test_a_base_link_at_the_rear_contact_would_need_a_pitch_joint(model, states):
    """With base_link at the rear contact point and fixed offsets (the rear axle rr above it
    along base_link's z), the rear axle would be off by about rr |pitch - p0|: 0.1 to 1.1 mm
    in these states."""
    errors = []
    for _, _, points, bodies in states:
        R = rc.base_rotation(bodies['rear_frame'][1], model.nominal_pitch)
        axle = rc.position_to_ros(points['rear_contact']) + R @ [0.0, 0.0, model.parameters['rr']]
        errors.append(np.linalg.norm(axle - rc.position_to_ros(points['rear_wheel_centre'])))
    assert max(errors) > 1e-4


# ------------------------------------------------------------------------------------------
# the twist


def _derivative(samples, h):
    """Fourth-order central difference at the middle of five samples h apart."""
    f = np.asarray(samples)
    return (f[0] - 8.0 * f[1] + 8.0 * f[3] - f[4]) / (12.0 * h)


def test_base_velocity_is_the_derivative_of_base_pose(model):
    """Along a run (1 ms steps), the twist equals the fourth-order central difference of
    base_pose.  Truncation h^4/30 |x^(5)| ~ 1e-13, rounding 1.5 eps |x| / h ~ 1e-12 and the
    integrator's error (RK4: global h^4, its derivative ~1e-11) give 2e-11 m/s and 6e-11
    rad/s as measured; 1e-8 leaves a factor 100 while the rear contact's velocity (off by the
    roll rate times rr and more, >0.1 m/s here) fails by far."""
    sim = Simulator()
    sim.reset(speed=4.0, roll=0.1, steer=0.05, roll_rate=0.6, steer_rate=-0.3, yaw=0.7)
    sim.step(100)
    h = sim.dt
    positions, rotations, twists, contact = [], [], [], []
    for _ in range(60):
        translation, quaternion = model.base_pose(sim.points(), sim.body_poses())
        positions.append(translation)
        rotations.append(rc.rotation_from_quaternion(quaternion))
        twists.append(model.base_velocity(sim.q, sim.u))
        R = model.base_rotation(sim.q)
        assert np.abs(R - rotations[-1]).max() < 1e-12
        contact.append(R.T @ rc.position_to_ros([sim.u[0], sim.u[1], 0.0]))
        sim.step()
    worst_linear = worst_angular = 0.0
    for k in range(2, len(positions) - 2):
        R = rotations[k]
        linear = R.T @ _derivative(positions[k - 2:k + 3], h)
        W = R.T @ _derivative(rotations[k - 2:k + 3], h)
        angular = np.array([W[2, 1] - W[1, 2], W[0, 2] - W[2, 0], W[1, 0] - W[0, 1]]) / 2.0
        worst_linear = max(worst_linear, np.abs(linear - twists[k][0]).max())
        worst_angular = max(worst_angular, np.abs(angular - twists[k][1]).max())
        assert np.abs(linear - contact[k]).max() > 100 * RATE_TOL
    assert worst_linear < RATE_TOL and worst_angular < RATE_TOL, (worst_linear, worst_angular)
    assert max(np.abs(t[1]).max() for t in twists) > 0.1   # it did rotate


# ------------------------------------------------------------------------------------------
# the command


def test_the_command_prints_the_urdf(model, capsys):
    assert cli.main(['urdf']) == 0
    out = capsys.readouterr().out
    assert out == model.urdf()
    assert load(out).validate()


def test_the_command_writes_a_file_only_with_force(model, tmp_path, capsys):
    path = tmp_path / 'bicycle.urdf'
    assert cli.main(['urdf', '--output', str(path)]) == 0
    assert path.read_text() == model.urdf()
    path.write_text('precious')
    assert cli.main(['urdf', '--output', str(path)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.splitlines() == [f'bicycle_sim urdf: error: {path} exists; use --force to '
                                'overwrite it']
    assert path.read_text() == 'precious'
    assert cli.main(['urdf', '--output', str(path), '--force', '--base-link', 'chassis']) == 0
    assert load(path.read_text()).base_link == 'chassis'


@pytest.mark.parametrize('content', [None, 'rr: [\n', 'rf: -1.0\n'])
def test_a_bad_bicycle_file_is_one_error_line(tmp_path, content):
    path = tmp_path / 'bad.yaml'
    if content is not None:
        path.write_text(content)
    proc = subprocess.run([sys.executable, '-m', 'bicycle_sim.cli', 'urdf', '--bicycle',
                           str(path)], capture_output=True, text=True, timeout=120)
    err = proc.stderr.strip()
    assert proc.returncode == 2 and not proc.stdout, (proc.returncode, err)
    assert 'Traceback' not in err, err
    lines = err.splitlines()
    # The error line (a ParameterError lists its problems below it, as for every verb).
    assert lines[0].startswith('bicycle_sim urdf: error: ') and 'bad.yaml' in lines[0], err
    assert len(lines) <= 3, err
