"""The simulator's settings (the node's ROS parameters), ROS-free.

The node declares each :data:`PARAMETERS` entry as a ROS parameter; ``bicycle_sim simulate``
uses the same names and defaults, and recordings store them (:mod:`bicycle_sim.runs`).
Initial conditions use REP-103 signs (see :mod:`bicycle_sim.ros_conventions`).
"""

import math
import os
from typing import NamedTuple

from bicycle_sim.dynamics.parameters import bicycle_file

_PI = math.pi


class ParameterSpec(NamedTuple):
    """One ROS parameter of the node."""

    name: str
    default: object
    description: str          # with unit and sign convention
    range: tuple = None       # (from, to) inclusive, for numbers
    read_only: bool = False


#: Every parameter of the node.  Initial conditions use REP-103 signs (see ros_conventions).
PARAMETERS = (
    ParameterSpec('rate_hz', 1000, 'Integration rate [Hz]; the fixed step is 1/rate_hz s.',
                  (10, 100000), read_only=True),
    ParameterSpec('publish_rate_hz', 100.0, 'Publication rate [Hz] of joint_states, pose, odom, '
                  'state, markers and /clock; rate_hz / publish_rate_hz must be an integer.',
                  (0.1, 100000.0)),
    ParameterSpec('real_time_factor', 1.0, 'Simulation seconds per wall-clock second [-]; '
                  '0 = as fast as possible.', (0.0, 1000.0)),
    ParameterSpec('bicycle', 'benchmark', 'Bicycle parameter file: a path to a YAML file, or '
                  'the name of one shipped in share/bicycle_sim/config/bicycles (benchmark, '
                  'benchmark_moore).', read_only=True),
    ParameterSpec('initial_speed', 4.6, 'Initial forward speed of the rear contact point '
                  '[m/s] (applied at start-up and on reset).', (-50.0, 50.0)),
    ParameterSpec('initial_roll', 0.0, 'Initial roll [rad], about x forward: positive leans '
                  'right.', (-1.5, 1.5)),
    ParameterSpec('initial_roll_rate', 0.5, 'Initial roll rate [rad/s], positive leaning '
                  'right.', (-50.0, 50.0)),
    ParameterSpec('initial_steer', 0.0, 'Initial steer_joint angle [rad], about the steer axis '
                  'pointing up: positive steers left.', (-1.5, 1.5)),
    ParameterSpec('initial_steer_rate', 0.0, 'Initial steer_joint rate [rad/s], positive '
                  'steering left.', (-50.0, 50.0)),
    ParameterSpec('initial_yaw', 0.0, 'Initial heading [rad] in odom, about z up: positive '
                  'turns left.', (-2.0 * _PI, 2.0 * _PI)),
    ParameterSpec('initial_x', 0.0, 'Initial rear contact point x [m] in odom.', (-1e6, 1e6)),
    ParameterSpec('initial_y', 0.0, 'Initial rear contact point y [m] in odom (left).',
                  (-1e6, 1e6)),
    ParameterSpec('command_timeout', 0.5, 'A torque topic silent for this long [s] of '
                  'simulation time counts as zero; 0 = commands never time out.',
                  (0.0, 3600.0)),
    ParameterSpec('max_roll_torque', 200.0, 'roll_torque commands are clamped to '
                  '+/- this [N m].', (0.0, 1e5)),
    ParameterSpec('max_rear_wheel_torque', 100.0, 'rear_wheel_torque commands are clamped to '
                  '+/- this [N m].', (0.0, 1e5)),
    ParameterSpec('max_steer_torque', 20.0, 'steer_torque commands are clamped to '
                  '+/- this [N m].', (0.0, 1e5)),
    ParameterSpec('fall_angle', _PI / 4.0, '|roll| beyond this [rad] is a fall.', (0.01, 1.55)),
    ParameterSpec('on_fall', 'stop', 'What a fall does: "stop" (the bicycle stops until '
                  'reset) or "reset" (back to the initial conditions at once).'),
    ParameterSpec('publish_clock', False, 'Publish the simulation time on /clock '
                  '(rosgraph_msgs/Clock) at publish_rate_hz.', read_only=True),
    ParameterSpec('frame_id', 'odom', 'Fixed frame of pose, odom and markers.',
                  read_only=True),
    ParameterSpec('base_frame_id', 'base_link', 'Child frame of odom (the rear frame at the '
                  'rear contact point).', read_only=True),
    ParameterSpec('record', '', 'Record the run: a path ending in .mcap, or a directory in which '
                  '<YYYYmmdd-HHMMSS>.mcap is created; empty = no recording.', read_only=True),
    ParameterSpec('duration', 0.0, 'Stop the node after this much wall-clock time [s]; '
                  '0 = run until SIGINT/SIGTERM.', (0.0, 1e9), read_only=True),
)
SPECS = {spec.name: spec for spec in PARAMETERS}
ON_FALL_CHOICES = ('stop', 'reset')
INITIAL = ('speed', 'roll', 'roll_rate', 'steer', 'steer_rate', 'yaw', 'x', 'y')




def defaults():
    """The default settings, name -> value."""
    return {spec.name: spec.default for spec in PARAMETERS}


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
