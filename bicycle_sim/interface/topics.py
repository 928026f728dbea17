"""The one topic table of the simulator: name, message type, QoS, recorded, latched (ROS-free).

The node creates its publishers and subscriptions from :data:`TOPICS`; the recorder, the
headless run, ``play`` and the run reader take names, types and QoS from here too, so a topic
is spelled in one place.  Names are relative (resolved in the node's namespace) except
``/clock``, ``/diagnostics``, ``/tf`` and ``/tf_static``, which are global as ROS tools
expect (two bicycles keep their TF trees apart with ``frame_prefix``).  QoS are rosbag2's
words (``reliable``/``best_effort``, ``volatile``/``transient_local``, ``keep_last``), chosen
by REP-2003 ("Sensor data provided by a sensor driver ... are expected to be provided over a
SystemDefaultsQoS ...  Consumers of sensor data are to use SensorDataQoS"): the simulated
sensors publish reliable (the system default: reliable, volatile, keep last 10), so that
consumers with the sensor-data profile (:data:`SENSOR_DATA_QOS`, best effort) and reliable
ones both match; the subscriptions here are consumers and take both kinds of publisher: the
command subscriptions are best effort (a best-effort reader takes the messages of reliable
and of best-effort writers alike; a reliable reader refuses a best-effort writer), the
balance controller reads the sensors with :data:`SENSOR_DATA_QOS`.  The ground truth is
reliable, and what a late subscriber needs is latched (transient local: depth 1, or 10 for
``state``, published at 100 Hz).
"""

from typing import NamedTuple, Optional


class Qos(NamedTuple):
    """A QoS profile in rosbag2's words (``offered_qos_profiles``)."""

    depth: int = 10
    reliability: str = 'reliable'
    durability: str = 'volatile'
    history: str = 'keep_last'


DEFAULT_QOS = Qos()
#: Reliable, transient local, depth 1: a late subscriber gets the last message ("latched").
LATCHED_QOS = Qos(depth=1, durability='transient_local')
#: REP-2003's profile for consumers of sensor data (rclpy.qos.qos_profile_sensor_data: best
#: effort, volatile, keep last 5).
SENSOR_DATA_QOS = Qos(depth=5, reliability='best_effort')
#: The command subscriptions: best effort, so that reliable and best-effort publishers both
#: match (a reliable reader refuses a best-effort writer).
COMMAND_QOS = Qos(depth=10, reliability='best_effort')
#: ``state``: reliable, keep last 10 as the other state topics (a reader may lag 100 ms at
#: 100 Hz without losing one), and transient local, so that a controller that starts while
#: the simulation stands still gets the state it stands at (the last of the ten).
STATE_QOS = Qos(depth=10, durability='transient_local')


class TopicSpec(NamedTuple):
    """One topic of the node's interface."""

    name: str                 # relative, or global when it starts with '/'
    type: str                 # ROS message type, 'pkg/msg/Type'
    direction: str            # 'published' or 'subscribed'
    description: str
    qos: Qos = DEFAULT_QOS
    recorded: bool = True     # written to the node's recording (record:=...)
    headless: bool = True     # also written by ``bicycle_sim simulate --output``
    when: Optional[str] = None  # the boolean setting that enables the topic, if any

    @property
    def latched(self):
        """True when a late subscriber receives the last message (transient local)."""
        return self.qos.durability == 'transient_local'


#: The state topics, published together every ``rate_hz / publish_rate_hz`` steps, in order.
STATE_TOPICS = ('joint_states', 'state', 'pose', 'odom', 'markers', '/tf')
#: Published once at start (and recorded first): latched, so late subscribers get them.
STATIC_TOPICS = ('robot_description', '/tf_static')
#: The torque command topics (std_msgs/msg/Float64, N m, REP-103 signs), in the order of
#: :data:`bicycle_sim.loop.commands.NAMES`.
COMMAND_TOPICS = ('roll_torque', 'rear_wheel_torque', 'steer_torque')
COMMAND_TYPE = 'std_msgs/msg/Float64'
#: Stamped torque commands (sensor_msgs/msg/JointState: the efforts of rear_wheel_joint and/or
#: steer_joint, header.stamp = the stamp of the state they answer): lockstep matches them to
#: the state by that stamp.  Recorded as the command topics' values they set.
JOINT_COMMAND_TOPIC = 'joint_command'
#: The run's events (std_msgs/msg/String, one JSON object each): recorded, so that analysis and
#: replay know where the run was reset, paused or reconfigured.
EVENTS_TOPIC = 'events'
#: The simulated sensors' topics (with the ``sensors`` setting; bicycle_sim.sensors): REP-145
#: names ``imu/data_raw`` the readings of an IMU without orientation.
IMU_TOPIC, ENCODER_TOPIC = 'imu/data_raw', 'sensors/joint_states'
SENSOR_TOPICS = (IMU_TOPIC, ENCODER_TOPIC)
#: The IMU topic of recordings made before it was named by REP-145 (the run reader takes both).
LEGACY_IMU_TOPIC = 'imu'
#: The variance [m^2, rad^2, (m/s)^2, (rad/s)^2] on the diagonals of ``odom``'s covariances
#: (and of a sensor's without noise): the state is the simulation itself, exact but for its
#: integration error (RK4 at 1 ms: about 6e-11 over 10 s), and nav_msgs / sensor_msgs read an
#: all-zero covariance as "unknown", so the conventional "known, negligible" is a small
#: positive diagonal (a standard deviation of 3e-5).
EXACT_VARIANCE = 1e-9

TOPICS = (
    TopicSpec('joint_states', 'sensor_msgs/msg/JointState', 'published',
              'rear_wheel_joint, steer_joint, front_wheel_joint: position, velocity, effort'),
    TopicSpec('state', 'sensor_msgs/msg/JointState', 'published',
              'the eight coordinates by name (x, y [m] of the rear contact point in odom; '
              'yaw, roll, pitch [rad] of the rear frame, pitch = -q5, about -0.314 upright: '
              "not base_link's, which is 0 there; rear_wheel, steer, front_wheel [rad]), "
              'velocity their rates [m/s, rad/s], effort the applied torques [N m]; latched, '
              'so a controller that starts while the simulation is paused gets the state it '
              'stands at', qos=STATE_QOS),
    TopicSpec('pose', 'geometry_msgs/msg/PoseStamped', 'published',
              'base_link (the rear frame at the rear wheel centre) in odom'),
    TopicSpec('odom', 'nav_msgs/msg/Odometry', 'published',
              'base_link in odom with the twist in base_link; exact ground truth: the '
              f'covariances diagonal, {EXACT_VARIANCE:g} (all zeros would say unknown)'),
    TopicSpec('markers', 'visualization_msgs/msg/MarkerArray', 'published',
              'wheels, spokes, frame members and mass centres in odom'),
    TopicSpec('/tf', 'tf2_msgs/msg/TFMessage', 'published',
              'odom -> base_link and base_link -> rear_wheel, front_frame -> front_wheel, '
              'base_link -> front_frame (REP-105; frames prefixed by frame_prefix)'),
    TopicSpec('/tf_static', 'tf2_msgs/msg/TFMessage', 'published',
              'the fixed frames of the robot description (the mass centres)',
              qos=LATCHED_QOS),
    TopicSpec('robot_description', 'std_msgs/msg/String', 'published',
              'the URDF of the bicycle (bicycle_sim urdf)', qos=LATCHED_QOS),
    TopicSpec('fallen', 'std_msgs/msg/Bool', 'published',
              'true after a fall, false after a reset', qos=LATCHED_QOS),
    TopicSpec(EVENTS_TOPIC, 'std_msgs/msg/String', 'published',
              'resets, pauses and live setting changes: one JSON object each (see '
              'bicycle_sim.loop.simulation)'),
    # Not recorded: a recording's log times are the simulation clock, and ros2 bag play
    # --clock (or bicycle_sim play --clock) publishes /clock from them; a recorded /clock
    # would play as a second clock beside it.
    TopicSpec('/clock', 'rosgraph_msgs/msg/Clock', 'published',
              'the simulation time, before every message stamped with a later time (every '
              'publication and sensor reading), never twice the same', recorded=False,
              headless=False, when='publish_clock'),
    TopicSpec('/diagnostics', 'diagnostic_msgs/msg/DiagnosticArray', 'published',
              'loop statistics at 1 Hz wall clock (also while paused: the heartbeat), status '
              "named after the node's fully qualified name", headless=False),
    TopicSpec(IMU_TOPIC, 'sensor_msgs/msg/Imu', 'published',
              'the simulated IMU in imu_link at imu_rate_hz: angular velocity, specific force '
              '(REP-145 imu/data_raw), no orientation (covariance -1)', when='sensors'),
    TopicSpec(ENCODER_TOPIC, 'sensor_msgs/msg/JointState', 'published',
              'the joint encoders at encoder_rate_hz: rear_wheel_joint, steer_joint, '
              'front_wheel_joint positions (counts) and estimated velocities',
              when='sensors'),
) + tuple(
    TopicSpec(name, COMMAND_TYPE, 'subscribed', f'{name} command [N m], REP-103 signs',
              qos=COMMAND_QOS)
    for name in COMMAND_TOPICS) + (
    TopicSpec(JOINT_COMMAND_TOPIC, 'sensor_msgs/msg/JointState', 'subscribed',
              'stamped torques: effort [N m] of rear_wheel_joint and/or steer_joint (the '
              'signs of joint_states), header.stamp the stamp of the state they answer',
              qos=COMMAND_QOS, recorded=False),
)

BY_NAME = {spec.name: spec for spec in TOPICS}


def absolute(name, namespace=''):
    """The resolved name of a table topic in ``namespace`` ('' or '/ns'): global names stay."""
    return name if name.startswith('/') else f'{namespace}/{name}'


def topic(name):
    """The :class:`TopicSpec` of a topic name as in :data:`TOPICS`."""
    try:
        return BY_NAME[name]
    except KeyError:
        raise KeyError(f'no topic {name!r}; the topics are {", ".join(BY_NAME)}') from None


def enabled(settings, headless=False):
    """The topics a run with these settings has, in table order.

    ``settings`` maps setting names to values (the ``when`` switches); ``headless`` selects
    the topics of ``bicycle_sim simulate --output`` (no real-time loop, no /clock).
    """
    return tuple(spec for spec in TOPICS
                 if (spec.when is None or settings.get(spec.when))
                 and (spec.headless or not headless))


def recorded(settings, headless=False):
    """The topics a recording of a run with these settings holds, in table order."""
    return tuple(spec for spec in enabled(settings, headless) if spec.recorded)
