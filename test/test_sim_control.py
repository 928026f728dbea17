"""The node's simulation control by the ROS standard (simulation_interfaces), over DDS.

A node started paused (``start_paused``, ``publish_clock``) in a namespace with a frame
prefix: its features, exact stepping (the clock advances by exactly steps / rate_hz and the
state equals a core Simulator stepped as many steps), the refusals and their codes, the entity
state (pose = the ``pose`` topic, twist = the ``odom`` twist rotated into the fixed frame,
acceleration = a finite difference of stepped twists), setting it (round trip, what cannot be
honoured), the resets, the simulation states and the SimulateSteps action (feedback, cancel).
A second node checks that STATE_QUITTING ends the process with status 0.  The first tests
check the ROS-free kinematics of :mod:`bicycle_sim.interface.entity_state` on the core; one
checks the action's feedback after a cancel without DDS (a race seen on a loaded machine).
"""

import math
import re
import time

from conftest import NodeProcess, RosContext, stamp, wait_until
import numpy as np
import pytest

from bicycle_sim.dynamics import names as n
from bicycle_sim.dynamics.simulator import Simulator
from bicycle_sim.interface import conventions as rc, entity_state as es, settings as st
from bicycle_sim.interface.robot import RobotModel

NS, PREFIX = '/simctl', 'sc/'
FRAME = PREFIX + 'odom'
TIMEOUT = 60.0
DEFAULTS = st.defaults()
DT = 1.0 / DEFAULTS['rate_hz']


def _core():
    """A core Simulator of the node's bicycle at the settings' initial conditions."""
    sim = Simulator(st.resolve_bicycle(DEFAULTS['bicycle']), dt=DT)
    robot = RobotModel.of(sim)
    sim.reset(**rc.initial_conditions_to_moore(
        **{name: DEFAULTS['initial_' + name] for name in st.INITIAL}))
    return sim, robot


def _entity(sim, robot):
    """(position, quaternion, linear, angular) of base_link in odom for a core Simulator."""
    position, quaternion = robot.base_pose(sim.points(), sim.body_poses())
    linear, angular = es.base_twist(sim.q, sim.u, robot.parameters['rr'])
    return position, quaternion, linear, angular


# ------------------------------------------------------------------------------------------
# the kinematics, on the core (no ROS graph)

def test_the_twist_is_the_odometry_twist_seen_from_the_fixed_frame():
    sim, robot = _core()
    sim.reset(speed=4.0, roll=0.1, steer=0.2, roll_rate=0.5, steer_rate=-0.3, yaw=0.7, x=1.0)
    sim.step(300)
    linear, angular = es.base_twist(sim.q, sim.u, robot.parameters['rr'])
    body_linear, body_angular = robot.base_velocity(sim.q, sim.u)
    rotation = robot.base_rotation(sim.q)
    assert np.allclose(rotation @ body_linear, linear, rtol=0, atol=1e-14)
    assert np.allclose(rotation @ body_angular, angular, rtol=0, atol=1e-14)


def test_the_acceleration_is_the_derivative_of_the_twist():
    """Against a second-order one-sided difference at two steps: the error falls as h^2 (the
    difference's truncation), so the complex step is the limit."""
    sim, robot = _core()
    sim.step(200)
    q, u, rr = sim.q, sim.u, robot.parameters['rr']
    exact = np.concatenate(es.base_acceleration(q, u, sim.accelerations(), rr))
    errors = []
    for h in (1e-3, 1e-4):
        twists = []
        for k in range(3):
            s = Simulator(st.resolve_bicycle(DEFAULTS['bicycle']), dt=h)
            s.set_state(q, u)
            if k:
                s.step(k)
            twists.append(np.concatenate(es.base_twist(s.q, s.u, rr)))
        errors.append(np.abs((-3 * twists[0] + 4 * twists[1] - twists[2]) / (2 * h)
                             - exact).max())
    assert errors[0] < 1e-4 and 80 < errors[0] / errors[1] < 120   # O(h^2)


def test_solve_state_honours_the_independent_entries_and_refuses_the_rest():
    sim, robot = _core()
    sim.step(100)
    rr, p0 = robot.parameters['rr'], robot.nominal_pitch
    target = Simulator(st.resolve_bicycle(DEFAULTS['bicycle']), dt=DT)
    target.reset(speed=3.0, roll=-0.2, steer=sim.q[n.STEER], roll_rate=0.1,
                 steer_rate=sim.u[n.STEER_RATE], yaw=-2.5, x=-3.0, y=4.0)
    pose = _entity(target, robot)
    q, u = es.solve_state(Simulator(dt=DT), sim.q, sim.u, *pose, rr, p0)
    same = [n.X, n.Y, n.ROLL, n.PITCH, n.STEER]
    assert np.allclose(q[same], target.q[same], rtol=0, atol=1e-12)
    assert math.isclose(math.remainder(q[n.YAW] - target.q[n.YAW], 2 * math.pi), 0.0,
                        abs_tol=1e-12)
    assert np.allclose(u, target.u, rtol=0, atol=1e-12)
    assert q[n.REAR_WHEEL] == sim.q[n.REAR_WHEEL] and q[n.FRONT_WHEEL] == sim.q[n.FRONT_WHEEL]
    position, quaternion, linear, angular = pose

    def tilted(pitch):   # the orientation turned about base_link's y (the rear axle)
        return rc.quaternion_from_rotation(rc.rotation_from_quaternion(quaternion)
                                           @ rc.rot_y(pitch))
    # z and the pitch are solved: off within HEIGHT_ and PITCH_TOLERANCE they give the
    # exact state (yaw and roll are the axle's, which the pitch does not turn).
    for dz, pitch in ((1e-3, 0.0), (0.0, 1.8e-6), (-0.09, 0.24), (0.09, -0.24)):
        qs, us = es.solve_state(Simulator(dt=DT), sim.q, sim.u, position + [0, 0, dz],
                                tilted(pitch), linear, angular, rr, p0)
        assert np.allclose(qs, q, rtol=0, atol=1e-12) and np.allclose(us, u, rtol=0, atol=1e-12)
    assert es.HEIGHT_TOLERANCE == 0.1 and es.PITCH_TOLERANCE == 0.25
    for given, words in (((position + [0, 0, 0.11], quaternion, linear, angular), 'position.z'),
                         ((position, tilted(0.26), linear, angular), 'pitch'),
                         ((position, quaternion, linear + [0, 0, 0.01], angular), 'sideways'),
                         ((position, quaternion, linear, angular + [0, 0, 0.01]), 'yaw rate'),
                         ((position, 1.01 * quaternion, linear, angular), 'unit quaternion')):
        with pytest.raises(ValueError, match=words):
            es.solve_state(Simulator(dt=DT), sim.q, sim.u, *given, rr, p0)


# ------------------------------------------------------------------------------------------
# the node over DDS

class Control(RosContext):
    """The node's simulation_interfaces clients, and its state, pose, odom and /clock."""

    def __init__(self, ns):
        super().__init__('sim_control')
        from geometry_msgs.msg import PoseStamped
        from nav_msgs.msg import Odometry
        from rclpy.action import ActionClient
        from rosgraph_msgs.msg import Clock
        from sensor_msgs.msg import JointState
        from simulation_interfaces import srv
        from simulation_interfaces.action import SimulateSteps

        from rclpy.qos import DurabilityPolicy, QoSProfile

        self.ns, self.srv = ns, srv
        self.got = {topic: [] for topic in ('state', 'pose', 'odom', '/clock')}
        latched = QoSProfile(depth=100, durability=DurabilityPolicy.TRANSIENT_LOCAL)
        for topic, kind in (('state', JointState), ('pose', PoseStamped), ('odom', Odometry),
                            ('/clock', Clock)):
            name = topic if topic.startswith('/') else f'{ns}/{topic}'
            self.node.create_subscription(   # state: latched (the frozen state of the start)
                kind, name, lambda msg, t=topic: self.got[t].append((time.monotonic(), msg)),
                latched if topic == 'state' else 100)
        self.clients = {}
        self.action = ActionClient(self.node, SimulateSteps, f'{ns}/simulate_steps')

    def call(self, name, timeout=TIMEOUT, **fields):
        kind = getattr(self.srv, ''.join(part.title() for part in name.split('_')))
        if name not in self.clients:
            self.clients[name] = self.node.create_client(kind, f'{self.ns}/{name}')
            assert self.clients[name].wait_for_service(timeout_sec=TIMEOUT), name
        future = self.clients[name].call_async(kind.Request(**fields))
        wait_until(future.done, timeout, f'the answer of {name}')
        return future.result()

    def ok(self, name, **fields):
        response = self.call(name, **fields)
        assert response.result.result == 1, (name, response.result)
        return response

    def entity(self):
        return self.ok('get_entity_state', entity='bicycle').state

    def clock(self):
        return self.entity().header.stamp

    def step(self, steps):
        return self.call('step_simulation', steps=steps).result

    def set_state(self, value):
        from simulation_interfaces.msg import SimulationState
        return self.call('set_simulation_state', state=SimulationState(state=value)).result

    def get_state(self):
        return self.ok('get_simulation_state').state.state

    def after(self, topic, clock_ns, since=0.0, timeout=10.0):
        """The newest message of ``topic`` stamped ``clock_ns`` received at the monotonic time
        ``since`` or later.  The node publishes each stamp once (a state after the steps that
        reached it; while it stands still nothing), so this is the state at that clock, or,
        after a reset that kept the clock, the state before the reset)."""
        def found():
            return next((m for t, m in reversed(self.got[topic])
                         if t >= since and _ns(stamp_of(m)) == clock_ns), None)
        return wait_until(found, timeout, f'a {topic} message stamped {clock_ns} ns')


def _ns(t):
    return t.sec * 1_000_000_000 + t.nanosec


def stamp_of(msg):
    return msg.clock if hasattr(msg, 'clock') else msg.header.stamp


def _vec(v):
    return np.array([v.x, v.y, v.z])


def _pose(pose):
    o = pose.orientation
    return _vec(pose.position), np.array([o.x, o.y, o.z, o.w])


@pytest.fixture(scope='module')
def control(tmp_path_factory):
    node = NodeProcess(tmp_path_factory.mktemp('sim_control') / 'node.log',
                       ('start_paused', 'true'), ('publish_clock', 'true'),
                       ('frame_prefix', PREFIX), ros_args=('-r', f'__ns:={NS}'))
    client = Control(NS)
    try:
        client.call('get_simulator_features')
        assert client.action.wait_for_server(timeout_sec=TIMEOUT)
        wait_until(lambda: client.got['state'], TIMEOUT, 'the first state (latched)')
        yield client
    finally:
        client.close()
        code, _ = node.stop()
        assert code == 0, node.log()


def _steer(control):
    """The node's steer angle and rate now, Moore signs (set_entity_state keeps them): of the
    last state published, at the clock now (a reset since would have reset them)."""
    state = control.after('state', _ns(control.clock()))
    index = rc.STATE_NAMES.index('steer')
    return -state.position[index], -state.velocity[index]


def _restart(control):
    """Paused, at the initial conditions with the clock at 0."""
    if control.get_state() != 2:
        control.set_state(2)
    control.ok('reset_simulation')


def test_the_features_are_exactly_the_supported_ones(control):
    from simulation_interfaces.msg import EntityCategory, EntityFilters
    from simulation_interfaces.msg import SimulatorFeatures as F
    features = control.call('get_simulator_features').features
    assert sorted(features.features) == sorted([
        F.ENTITY_CATEGORIES, F.ENTITY_STATE_GETTING, F.ENTITY_STATE_SETTING,
        F.SIMULATION_RESET, F.SIMULATION_RESET_TIME, F.SIMULATION_RESET_STATE,
        F.SIMULATION_STATE_GETTING, F.SIMULATION_STATE_SETTING, F.SIMULATION_STATE_PAUSE,
        F.STEP_SIMULATION_SINGLE, F.STEP_SIMULATION_MULTIPLE, F.STEP_SIMULATION_ACTION])
    assert list(features.spawn_formats) == [] and 'bicycle' in features.custom_info
    assert control.ok('get_entities').entities == ['bicycle']
    for filters, entities in ((EntityFilters(filter='bi.*'), ['bicycle']),
                              (EntityFilters(filter='bi'), []),
                              (EntityFilters(categories=[EntityCategory(category=1)]),
                               ['bicycle']),
                              (EntityFilters(categories=[EntityCategory(category=2)]), [])):
        assert control.ok('get_entities', filters=filters).entities == entities
    filters = EntityFilters()
    filters.tags.tags = ['red']
    assert control.call('get_entities', filters=filters).result.result == 0   # unsupported


def test_granted_steps_advance_the_clock_exactly_as_the_core(control):
    _restart(control)
    assert _ns(control.clock()) == 0
    t0 = time.monotonic()
    assert control.step(500).result == 1
    assert _ns(control.clock()) == 500_000_000
    clock = wait_until(lambda: next((m for t, m in control.got['/clock'][::-1]
                                     if t > t0 and stamp(m) >= 0.5 - 1e-9), None),
                       10.0, 'the /clock after the steps')
    assert _ns(clock.clock) == 500_000_000
    sim, _ = _core()
    sim.step(500)
    state = control.after('state', 500_000_000, since=t0)
    positions, velocities = rc.state_to_ros(sim.q, sim.u)
    assert np.allclose(state.position, positions, rtol=0, atol=1e-12)
    assert np.allclose(state.velocity, velocities, rtol=0, atol=1e-12)
    assert control.step(1).result == 1 and _ns(control.clock()) == 501_000_000


def test_steps_are_refused_with_the_standards_codes(control):
    _restart(control)
    result = control.step(0)
    assert (result.result, 'at least 1' in result.error_message) == (4, True)
    assert control.set_state(1).result == 1   # playing
    result = control.step(10)
    assert result.result == 4 and 'playing' in result.error_message, result
    assert control.set_state(2).result == 1
    for name in ('get_entity_state', 'set_entity_state'):
        result = control.call(name, entity='unicycle').result
        assert result.result == 2 and 'bicycle' in result.error_message
    # Leaning beyond fall_angle (45 degrees): the next step falls, then steps are refused.
    target, robot = _core()
    steer, steer_rate = _steer(control)
    target.reset(speed=1.0, roll=0.9, steer=steer, steer_rate=steer_rate)
    control.ok('set_entity_state', entity='bicycle',
               state=_entity_request(*_entity(target, robot)))
    result = control.step(50)   # the fall ends the grant after the first chunk of steps
    assert result.result == 4 and re.match(r'\d+ of 50 steps taken: the bicycle fell \(roll',
                                           result.error_message), result
    result = control.step(1)   # RESULT_INCORRECT_STATE: the standard's code for the state
    assert result.result == 3 and 'fallen' in result.error_message, result
    control.ok('reset_simulation')
    assert control.step(1).result == 1


def test_the_entity_state_is_the_published_pose_and_odometry(control):
    _restart(control)
    control.step(250)
    entity = control.entity()
    pose, odom = control.after('pose', 250_000_000), control.after('odom', 250_000_000)
    assert entity.header.frame_id == FRAME == pose.header.frame_id
    assert _ns(entity.header.stamp) == 250_000_000 == _ns(pose.header.stamp)
    for got, published in zip(_pose(entity.pose), _pose(pose.pose)):
        assert np.array_equal(got, published)
    rotation = rc.rotation_from_quaternion(_pose(pose.pose)[1])
    assert np.allclose(_vec(entity.twist.linear), rotation @ _vec(odom.twist.twist.linear),
                       rtol=0, atol=1e-12)
    assert np.allclose(_vec(entity.twist.angular), rotation @ _vec(odom.twist.twist.angular),
                       rtol=0, atol=1e-12)


def test_the_acceleration_is_the_derivative_of_the_stepped_twists(control):
    """Five twists one step (h = 1 ms) apart: the five-point central difference at the middle
    one has a truncation error h^4/30 |v^(5)| (~1e-13 here) and the steps' own (RK4) error
    O(h^4); what dominates is the twists' rounding and constraint-solve noise (~1e-14) / h,
    ~1e-11 (measured: 5e-11 with |a| ~ 1.9).  The tolerance 1e-8 m/s^2, rad/s^2 leaves a
    margin of 100 and is far below the error of a 3-point difference (h^2/6 |v'''|, 6e-6
    measured), so it tells the exact derivative from an approximate one."""
    _restart(control)
    control.step(300)
    twists, accelerations = [], []
    for k in range(5):
        entity = control.entity()
        twists.append(np.concatenate([_vec(entity.twist.linear), _vec(entity.twist.angular)]))
        accelerations.append(np.concatenate([_vec(entity.acceleration.linear),
                                             _vec(entity.acceleration.angular)]))
        if k < 4:
            assert control.step(1).result == 1
    v = twists
    difference = (v[0] - 8 * v[1] + 8 * v[3] - v[4]) / (12 * DT)
    assert np.abs(accelerations[2]).max() > 0.1
    assert np.allclose(difference, accelerations[2], rtol=0, atol=1e-8), (
        difference - accelerations[2])


def _entity_request(position, quaternion, linear, angular, frame=''):
    from simulation_interfaces.msg import EntityState
    state = EntityState()
    state.header.frame_id = frame
    p, o = state.pose.position, state.pose.orientation
    p.x, p.y, p.z = map(float, position)
    o.x, o.y, o.z, o.w = map(float, quaternion)
    for vector, values in ((state.twist.linear, linear), (state.twist.angular, angular)):
        vector.x, vector.y, vector.z = map(float, values)
    state.acceleration.linear.x = 99.0   # ignored
    return state


def test_set_entity_state_round_trips_and_refuses_what_the_constraints_fix(control):
    _restart(control)
    control.step(100)
    steer, steer_rate = _steer(control)
    target, robot = _core()
    target.reset(speed=3.5, roll=0.08, steer=steer, roll_rate=-0.2, steer_rate=steer_rate,
                 yaw=1.2, x=2.0, y=-1.5)
    given = _entity(target, robot)
    result = control.call('set_entity_state', entity='bicycle',
                          state=_entity_request(*given, frame=FRAME)).result
    assert result.result == 1, result
    entity = control.entity()
    got = (*_pose(entity.pose), _vec(entity.twist.linear), _vec(entity.twist.angular))
    for a, b in zip(got, given):
        assert np.allclose(a, b, rtol=0, atol=1e-9), (a, b)
    assert _ns(entity.header.stamp) == 100_000_000   # the clock goes on
    # z and the pitch are solved: a pose built from yaw and roll alone (pitch 0, z off by
    # 5 cm) sets the same state as the exact one.
    position, quaternion, linear, angular = given
    yaw, roll, _ = rc.yaw_roll_pitch(rc.rotation_from_quaternion(quaternion))
    level = rc.quaternion_from_rotation(rc.rot_z(yaw) @ rc.rot_x(roll))
    control.ok('set_entity_state', entity='bicycle', state=_entity_request(
        position + [0, 0, 0.05], level, linear, angular))
    again = control.entity()
    for a, b in zip((*_pose(again.pose), _vec(again.twist.linear)), given[:3]):
        assert np.allclose(a, b, rtol=0, atol=1e-9), (a, b)
    # The stamp 100 ms was published before: the new state comes with the next step.
    t0 = time.monotonic()
    assert control.step(1).result == 1
    pose = control.after('pose', 101_000_000, since=t0)
    assert np.allclose(_pose(pose.pose)[0], got[0], rtol=0, atol=3.5 * DT + 1e-4)
    got = (*_pose(control.entity().pose),)
    heading = rc.rotation_from_quaternion(quaternion)[:, 0]
    side = np.cross([0.0, 0.0, 1.0], heading)
    tilted = rc.quaternion_from_rotation(rc.rotation_from_quaternion(quaternion)
                                         @ rc.rot_y(0.3))   # beyond PITCH_TOLERANCE
    for request, words in ((_entity_request(position, tilted, linear, angular), 'pitch'),
                           (_entity_request(position, quaternion, linear + 0.05 * side,
                                            angular), 'sideways'),
                           (_entity_request(position + [0, 0, 0.2], quaternion, linear,
                                            angular), 'position.z'),
                           (_entity_request(*given, frame='map'), 'frame_id')):
        result = control.call('set_entity_state', entity='bicycle', state=request).result
        assert result.result == 4 and words in result.error_message, result
        assert '\n' not in result.error_message
    after = control.entity()
    assert np.array_equal(_pose(after.pose)[0], got[0])   # refusals change nothing


def test_reset_simulation_scopes(control):
    """What each scope resets, seen in the entity state and the published states: a reset of
    the clock to 0 starts the stamps again (the state at 0 is published), one that keeps the
    clock is seen at the next step (that stamp was published)."""
    from simulation_interfaces.srv import ResetSimulation as R
    _restart(control)
    initial, robot = _core()
    start = control.after('state', 0)
    assert np.allclose(start.position, rc.state_to_ros(initial.q, initial.u)[0], rtol=0,
                       atol=1e-12)
    initial_pose = _pose(control.entity().pose)
    control.step(100)
    control.ok('reset_simulation', scope=R.Request.SCOPE_STATE)
    assert _ns(control.clock()) == 100_000_000
    for a, b in zip(_pose(control.entity().pose), initial_pose):
        assert np.allclose(a, b, rtol=0, atol=1e-12)
    control.step(100)
    before = control.after('state', 200_000_000)
    t0 = time.monotonic()
    control.ok('reset_simulation', scope=R.Request.SCOPE_TIME)
    assert _ns(control.clock()) == 0
    state = control.after('state', 0, since=t0)   # a new epoch: stamp 0 again
    assert np.allclose(state.position, before.position, rtol=0, atol=1e-12)
    assert np.allclose(state.velocity, before.velocity, rtol=0, atol=1e-12)
    control.step(100)
    t0 = time.monotonic()
    control.ok('reset_simulation', scope=R.Request.SCOPE_DEFAULT)
    assert _ns(control.clock()) == 0
    state = control.after('state', 0, since=t0)
    assert np.allclose(state.position, start.position, rtol=0, atol=1e-12)
    result = control.call('reset_simulation', scope=R.Request.SCOPE_SPAWNED).result
    assert result.result == 0 and 'spawned' in result.error_message


def test_simulation_state_transitions(control):
    from simulation_interfaces.msg import SimulationState as S
    from simulation_interfaces.srv import SetSimulationState as Set
    _restart(control)
    assert control.get_state() == S.STATE_PAUSED
    assert control.set_state(S.STATE_PAUSED).result == Set.Response.ALREADY_IN_TARGET_STATE
    assert control.set_state(S.STATE_PLAYING).result == 1
    assert control.get_state() == S.STATE_PLAYING
    assert control.set_state(S.STATE_PLAYING).result == Set.Response.ALREADY_IN_TARGET_STATE
    wait_until(lambda: _ns(control.clock()) > 50_000_000, 10.0, 'the clock to run')
    assert control.set_state(S.STATE_STOPPED).result == 1
    assert control.get_state() == S.STATE_STOPPED and _ns(control.clock()) == 0
    time.sleep(0.1)
    assert _ns(control.clock()) == 0   # stopped: paused
    assert control.set_state(S.STATE_STOPPED).result == Set.Response.ALREADY_IN_TARGET_STATE
    assert control.set_state(S.STATE_PAUSED).result == 1
    assert control.get_state() == S.STATE_PAUSED
    for unsupported in (S.STATE_NO_WORLD, S.STATE_LOADING_WORLD):
        assert control.set_state(unsupported).result == 0


def test_simulate_steps_reports_feedback_and_is_cancellable(control):
    from action_msgs.msg import GoalStatus
    from simulation_interfaces.action import SimulateSteps
    _restart(control)
    feedback = []

    def run(steps, cancel=False):
        feedback.clear()
        refused = None
        sent = control.action.send_goal_async(
            SimulateSteps.Goal(steps=steps),
            feedback_callback=lambda m: feedback.append(m.feedback))
        goal = wait_until(lambda: sent.done() and sent.result(), 10.0, 'the goal accepted')
        assert goal.accepted
        if cancel:
            wait_until(lambda: any(f.completed_steps > 0 for f in feedback), 10.0,
                       'feedback with steps taken')
            refused = control.step(10)
            wait_until(goal.cancel_goal_async().done, 10.0, 'the cancel answer')
        done = goal.get_result_async()
        wait_until(done.done, TIMEOUT, 'the result')
        return done.result(), refused

    start = _ns(control.clock())
    outcome, refused = run(10_000_000, cancel=True)
    assert refused.result == 3 and 'still to be taken' in refused.error_message, refused
    assert outcome.status == GoalStatus.STATUS_CANCELED
    taken = int(re.match(r'(\d+) of 10000000 steps taken', outcome.result.result.error_message)
                .group(1))
    assert outcome.result.result.result == 4 and 0 < taken < 10_000_000
    assert _ns(control.clock()) - start == taken * 1_000_000
    assert all(f.completed_steps + f.remaining_steps == 10_000_000 for f in feedback)
    start = _ns(control.clock())
    outcome, _ = run(1500)
    assert outcome.status == GoalStatus.STATUS_SUCCEEDED and outcome.result.result.result == 1
    wait_until(lambda: feedback and (feedback[-1].completed_steps,   # may follow the result
                                     feedback[-1].remaining_steps) == (1500, 0),
               10.0, 'the last feedback')
    assert _ns(control.clock()) - start == 1_500_000_000
    control.set_state(1)
    outcome, _ = run(10)
    assert outcome.status == GoalStatus.STATUS_ABORTED
    assert 'playing' in outcome.result.result.error_message
    control.set_state(2)


def test_feedback_between_a_cancel_and_the_goals_end_counts_the_goals_steps():
    """The feedback timer may fire after a cancel stopped the loop's grant (which zeroes the
    steps it has left) and before the goal ends: completed + remaining is still the goal's."""
    from bicycle_sim.loop.simulation import SimulationLoop
    from bicycle_sim.ros.sim_control import _Grant, SimulationControl
    loop = SimulationLoop(Simulator(), DEFAULTS)
    loop.pause(True)
    loop.grant(100)
    loop.tick(30)
    assert loop.cancel_grant() and loop.granted == 0
    feedback = []

    class Goal:
        publish_feedback = staticmethod(feedback.append)
    control = SimulationControl.__new__(SimulationControl)   # only what _progress reads
    control._loop = loop
    control._grant = grant = _Grant(100, Goal())
    control._progress(grant)
    assert [(f.completed_steps, f.remaining_steps) for f in feedback] == [(30, 70)]


def test_quitting_ends_the_node_with_status_zero(tmp_path):
    from simulation_interfaces.msg import SimulationState as S
    node = NodeProcess(tmp_path / 'quit.log', ('start_paused', 'true'),
                       ros_args=('-r', '__ns:=/simctl_quit'))
    client = Control('/simctl_quit')
    try:
        assert client.set_state(S.STATE_QUITTING).result == 1
        assert node.proc.wait(30.0) == 0, node.log()
    finally:
        client.close()
        node.stop()
