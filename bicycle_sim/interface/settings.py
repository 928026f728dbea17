"""The simulator's settings (the node's ROS parameters), ROS-free.

"Parameters" in bicycle_sim are the bicycle's physical parameters; what the node declares as
ROS parameters are its *settings*.  The node declares each :data:`SETTINGS` entry as a ROS
parameter; ``bicycle_sim simulate`` uses the same names and defaults, and recordings store
them (:mod:`bicycle_sim.recording.runs`).  Initial conditions use REP-103 signs (see
:mod:`bicycle_sim.interface.conventions`).
"""

import math
import os
from typing import NamedTuple

from bicycle_sim.dynamics.parameters import bicycle_file
from bicycle_sim.sensors.devices import SensorConfig

_PI = math.pi
_SENSOR = SensorConfig()
_FRAME_ID = 'a tf2 frame id: no leading "/", no white space'


class SettingSpec(NamedTuple):
    """One setting (ROS parameter) of a node."""

    name: str
    default: object
    description: str          # with unit and sign convention
    range: tuple = None       # (from, to) inclusive, for numbers
    read_only: bool = False
    #: What the range cannot say (a fixed set of values, a relation to other settings): the
    #: descriptor's additional_constraints, which ``ros2 param describe`` prints.
    constraints: str = ''


#: Every setting of the simulator node.  Initial conditions use REP-103 signs (see
#: bicycle_sim.interface.conventions).
SETTINGS = (
    SettingSpec('rate_hz', 1000, 'Integration rate [Hz]; the fixed step is 1/rate_hz s.',
                (10, 100000), read_only=True),
    SettingSpec('publish_rate_hz', 100.0, 'Publication rate [Hz] of joint_states, pose, odom, '
                'state, markers and /tf; rate_hz / publish_rate_hz must be an integer.',
                (0.1, 100000.0), constraints='rate_hz / publish_rate_hz must be an integer'),
    SettingSpec('real_time_factor', 1.0, 'Simulation seconds per wall-clock second [-]; '
                '0 = as fast as possible.', (0.0, 1000.0)),
    SettingSpec('bicycle', 'benchmark', 'Bicycle parameter file: a path to a YAML file, or '
                'the name of one shipped in share/bicycle_sim/config/bicycles (benchmark, '
                'benchmark_moore, and the measured ones such as browser_jason: bicycle_sim '
                'bicycles lists them).', read_only=True,
                constraints='a path to a YAML bicycle file, or the name of a shipped one'),
    SettingSpec('initial_speed', 4.6, 'Initial forward speed of the rear contact point '
                '[m/s] (applied at start-up and on reset).', (-50.0, 50.0)),
    SettingSpec('initial_roll', 0.0, 'Initial roll [rad], about x forward: positive leans '
                'right.', (-1.5, 1.5), constraints='|initial_roll| < fall_angle'),
    SettingSpec('initial_roll_rate', 0.5, 'Initial roll rate [rad/s], positive leaning '
                'right.', (-50.0, 50.0)),
    SettingSpec('initial_steer', 0.0, 'Initial steer_joint angle [rad], about the steer axis '
                'pointing up: positive steers left.', (-1.5, 1.5),
                constraints='|initial_steer| < steer_limit'),
    SettingSpec('initial_steer_rate', 0.0, 'Initial steer_joint rate [rad/s], positive '
                'steering left.', (-50.0, 50.0)),
    SettingSpec('initial_yaw', 0.0, 'Initial heading [rad] in odom, about z up: positive '
                'turns left.', (-2.0 * _PI, 2.0 * _PI)),
    SettingSpec('initial_x', 0.0, 'Initial rear contact point x [m] in odom.', (-1e6, 1e6)),
    SettingSpec('initial_y', 0.0, 'Initial rear contact point y [m] in odom (left).',
                (-1e6, 1e6)),
    SettingSpec('command_timeout', 0.5, 'A torque topic silent for this long [s] of '
                'simulation time counts as zero; 0 = commands never time out.',
                (0.0, 3600.0)),
    SettingSpec('max_roll_torque', 200.0, 'roll_torque commands are clamped to '
                '+/- this [N m].', (0.0, 1e5)),
    SettingSpec('max_rear_wheel_torque', 100.0, 'rear_wheel_torque commands are clamped to '
                '+/- this [N m].', (0.0, 1e5)),
    SettingSpec('max_steer_torque', 20.0, 'steer_torque commands are clamped to '
                '+/- this [N m].', (0.0, 1e5)),
    SettingSpec('fall_angle', _PI / 4.0, '|roll| beyond this [rad] is a fall.', (0.01, 1.55)),
    SettingSpec('steer_limit', 1.4, '|steer| beyond this [rad] is a fall: the rolling '
                'constraints are singular at |steer| = pi/2 (README: the steer singularity; '
                'up to 1.4 rad a torque-free run conserves energy to 1e-7). Beyond 1.4 the '
                'accuracy check of the integrator may stop the run first (an integration error).',
                (0.01, _PI)),
    SettingSpec('on_fall', 'stop', 'What a fall does: "stop" (the bicycle stops until '
                'reset, the simulation reports STATE_PAUSED; with a duration the run ends '
                'there) or "reset" (back to the initial conditions at once).',
                constraints='one of: stop, reset'),
    SettingSpec('publish_clock', True, 'Publish the simulation time on /clock '
                '(rosgraph_msgs/Clock) before every message stamped later (every publication '
                'and sensor reading), so that nodes with use_sim_time follow it; false: no '
                '/clock.', read_only=True),
    SettingSpec('frame_id', 'odom', 'Fixed frame of pose, odom, markers and /tf.',
                read_only=True, constraints=_FRAME_ID),
    SettingSpec('base_frame_id', 'base_link', 'Child frame of odom: the rear frame at the '
                'rear wheel centre (the root link of robot_description).', read_only=True,
                constraints=_FRAME_ID),
    SettingSpec('frame_prefix', '', 'Prefix of every frame id published (e.g. "bike1/"), so '
                'bicycles in separate namespaces have separate TF trees; the URDF keeps '
                'unprefixed link names, as robot_state_publisher does.', read_only=True,
                constraints='empty, or ' + _FRAME_ID),
    SettingSpec('foxglove_port', 0, 'TCP port [-] of a Foxglove WebSocket server serving the '
                'topics live (the Foxglove app: Open connection, ws://ADDRESS:PORT); 0 = off.',
                (0, 65535), read_only=True),
    SettingSpec('foxglove_address', '127.0.0.1', 'Address the Foxglove WebSocket server '
                'listens on (0.0.0.0: every interface).', read_only=True),
    SettingSpec('record', '', 'Record the run: a path ending in .mcap, or a directory in which '
                '<YYYYmmdd-HHMMSS>.mcap is created; empty = no recording.', read_only=True),
    SettingSpec('duration', 0.0, 'Stop the node after this much simulated time [s] (paused '
                'time does not count), or before at a fall with on_fall "stop" or a failed '
                'integration, as simulate ends; 0 = run until SIGINT/SIGTERM.', (0.0, 1e9),
                read_only=True),
    SettingSpec('lockstep', False, 'With real_time_factor 0: after each publication wait '
                'until every torque topic that has a publisher has answered (or '
                'lockstep_timeout), so simulator and controller run as one deterministic '
                'program.', read_only=True, constraints='true only with real_time_factor 0.0'),
    SettingSpec('lockstep_timeout', 1.0, 'Longest wait [s] of wall time for the answers in '
                'lockstep; a timeout is counted (diagnostics) and the run goes on.',
                (0.001, 3600.0)),
    SettingSpec('start_paused', False, 'Start paused (the state is published, the clock '
                'stands still) until the pause service is called with false.', read_only=True),
) + (
    # The simulated sensors (bicycle_sim.sensors; defaults and their sources in
    # bicycle_sim/sensors/devices.py): imu and sensors/joint_states, imu_link on /tf_static.
    SettingSpec('sensors', False, 'Simulate the sensors: publish imu/data_raw '
                '(sensor_msgs/Imu, imu_link) and sensors/joint_states (the joint encoders).',
                read_only=True),
    SettingSpec('sensor_seed', _SENSOR.sensor_seed, 'Seed [-] of the sensor noise: the same '
                'seed and run give the same readings.', (0, 2**31 - 1), read_only=True),
    SettingSpec('imu_rate_hz', _SENSOR.imu_rate_hz, 'IMU output rate [Hz]; rate_hz / '
                'imu_rate_hz must be an integer.', (0.1, 100000.0), read_only=True,
                constraints='rate_hz / imu_rate_hz must be an integer'),
    SettingSpec('imu_latency', _SENSOR.imu_latency, 'IMU latency [s]: a reading taken at '
                'step k (stamped then) is published at step k + latency rate_hz (whole steps).',
                (0.0, 10.0), read_only=True),
) + tuple(
    SettingSpec(f'imu_{axis}', getattr(_SENSOR, f'imu_{axis}'), f'IMU position {axis} [m] '
                'from the rear wheel centre in base_link axes (x forward, y left, z up).',
                (-10.0, 10.0), read_only=True) for axis in 'xyz'
) + tuple(
    SettingSpec(f'imu_{kind}_{name}', getattr(_SENSOR, f'imu_{kind}_{name}'),
                f'{label} {text} [{unit}].', bounds, read_only=True)
    for kind, label, units in (
        ('gyro', 'Gyro', ('rad/s/sqrt(Hz)', 'rad/s', 'rad/s^2/sqrt(Hz)', 'rad/s')),
        ('accel', 'Accelerometer', ('m/s^2/sqrt(Hz)', 'm/s^2', 'm/s^3/sqrt(Hz)', 'm/s^2')))
    for (name, text, bounds), unit in zip((
        ('noise_density', 'white noise density (standard deviation of a reading: density '
         'sqrt(imu_rate_hz))', (0.0, 100.0)),
        ('bias', 'turn-on bias, on every axis', (-100.0, 100.0)),
        ('bias_random_walk', 'bias random walk (bias increments of random_walk sqrt(1 / '
         'imu_rate_hz) a reading)', (0.0, 100.0)),
        ('resolution', 'output resolution (quantisation step, 0: none)', (0.0, 100.0))),
        units)
) + (
    SettingSpec('encoder_rate_hz', _SENSOR.encoder_rate_hz, 'Encoder output rate [Hz] of '
                'sensors/joint_states; rate_hz / encoder_rate_hz must be an integer.',
                (0.1, 100000.0), read_only=True,
                constraints='rate_hz / encoder_rate_hz must be an integer'),
    SettingSpec('encoder_latency', _SENSOR.encoder_latency, 'Encoder latency [s] (whole '
                'steps), as imu_latency.', (0.0, 10.0), read_only=True),
    SettingSpec('encoder_wheel_counts', _SENSOR.encoder_wheel_counts, 'Resolution of the '
                'wheel encoders [counts/rev]; 0: exact angles.', (0, 2**31 - 1),
                read_only=True),
    SettingSpec('encoder_steer_counts', _SENSOR.encoder_steer_counts, 'Resolution of the '
                'steer encoder [counts/rev]; 0: exact angle.', (0, 2**31 - 1), read_only=True),
    SettingSpec('encoder_velocity', _SENSOR.encoder_velocity, 'Estimate the joint velocities '
                'from successive encoder positions (backward difference); false: no velocity '
                'in sensors/joint_states.', read_only=True),
)
SPECS = {spec.name: spec for spec in SETTINGS}
ON_FALL_CHOICES = ('stop', 'reset')
INITIAL = ('speed', 'roll', 'roll_rate', 'steer', 'steer_rate', 'yaw', 'x', 'y')


def defaults():
    """The default settings, name -> value."""
    return {spec.name: spec.default for spec in SETTINGS}


def publish_ratio(rate_hz, publish_rate_hz):
    """Return the integer steps per publication, or raise ValueError naming the bad values."""
    if not (math.isfinite(publish_rate_hz) and 0.0 < publish_rate_hz <= rate_hz):
        raise ValueError(f'publish_rate_hz must be in (0, rate_hz = {rate_hz}] Hz, '
                         f'got {publish_rate_hz!r}')
    ratio = rate_hz / publish_rate_hz
    if abs(ratio - round(ratio)) > 1e-9 * ratio:
        raise ValueError(f'rate_hz / publish_rate_hz must be an integer, got {rate_hz} / '
                         f'{publish_rate_hz!r} = {ratio:.6g}')
    return int(round(ratio))


def resolve_bicycle(value):
    """Return the parameter file path of the ``bicycle`` parameter (a path or a shipped name)."""
    value = str(value).strip()
    if not value:
        raise ValueError('bicycle must name a parameter file, got an empty string')
    if os.sep in value or os.path.exists(value):
        return value
    return str(bicycle_file(value))


def check_on_fall(value):
    """Raise ValueError unless ``value`` is one of :data:`ON_FALL_CHOICES`."""
    if value not in ON_FALL_CHOICES:
        raise ValueError(f'on_fall must be one of {", ".join(ON_FALL_CHOICES)}, got {value!r}')


#: Initial conditions that must lie within a fall limit: (initial condition, limit).
FALL_LIMITS = (('initial_roll', 'fall_angle'), ('initial_steer', 'steer_limit'))


def check_initial_conditions(settings, pairs=FALL_LIMITS):
    """Raise ValueError unless |initial_roll| < fall_angle and |initial_steer| < steer_limit.

    (An initial condition beyond its limit is a fall at once, again after every reset.)
    """
    for initial, limit in pairs:
        value, bound = float(settings[initial]), float(settings[limit])
        if not abs(value) < bound:
            raise ValueError(f'{initial} = {value:g} rad is beyond {limit} = {bound:g} rad '
                             f'(|{initial}| must be below {limit}, or the bicycle falls at once)')


def check_frame(name, value, empty):
    """Raise ValueError unless value is a tf2 frame id (or prefix): no '/' first, no space."""
    value = str(value)
    if not value and not empty:
        raise ValueError(f'{name} must not be empty')
    if value.startswith('/') or any(c.isspace() for c in value):
        raise ValueError(f'{name} must be a frame id without a leading "/" or white space '
                         f'(tf2 rejects those), got {value!r}')


def check(settings):
    """Check a complete settings dict for what the declared ranges cannot express.

    Raises ValueError naming the setting and what is allowed; returns the publication ratio.
    """
    ratio = publish_ratio(int(settings['rate_hz']), settings['publish_rate_hz'])
    check_on_fall(settings['on_fall'])
    for name in ('frame_id', 'base_frame_id'):
        check_frame(name, settings[name], empty=False)
    check_frame('frame_prefix', settings['frame_prefix'], empty=True)
    check_lockstep(settings)
    check_initial_conditions(settings)
    return ratio


def check_lockstep(settings):
    """Raise ValueError if lockstep is on with a real_time_factor other than 0."""
    if settings['lockstep'] and settings['real_time_factor'] != 0.0:
        raise ValueError(f'lockstep needs real_time_factor 0.0 (as fast as the answers come), '
                         f'got {settings["real_time_factor"]!r}')


def check_change(settings, changes, name=None):
    """Check a live change (name -> value) of the complete ``settings``: ValueError if the
    changed settings are inconsistent (publication ratio, on_fall, the fall limits).

    name: check only what concerns that changed setting (one message per problem).
    """
    new = dict(settings, **changes)
    names = changes if name is None else (name,)
    if 'publish_rate_hz' in names:
        publish_ratio(int(new['rate_hz']), new['publish_rate_hz'])
    if 'on_fall' in names:
        check_on_fall(new['on_fall'])
    if 'real_time_factor' in names:
        check_lockstep(new)
    check_initial_conditions(new, [p for p in FALL_LIMITS if p[0] in names or p[1] in names])
