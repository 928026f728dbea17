"""The one place that maps Moore's q1..q8, u1..u8, T4, T6, T7 to physical names.

Frames and signs follow Moore (2012) and the PyDy Carvallo-Whipple example: the Newtonian
frame N has n1, n2 in the ground plane and n3 pointing *down*; the yaw frame A rotates about
n3, the roll frame B about a1, the rear frame C about b2 (pitch), the rear wheel D about c2,
the front frame E about c3 (steer axis), the front wheel F about e2.  Every angle is positive
by the right-hand rule about the axis named.  Forward rolling therefore has *negative* wheel
rates (the wheel axes c2 and e2 point to the rider's right).

ROS-facing code converts from these conventions in :mod:`bicycle_sim.interface.conventions`.

Every position of an entry in q, u or the simulator's integrated state y is derived here from
the tables (:data:`COORDINATE_INDEX`, :data:`SPEED_INDEX`, :data:`INTEGRATED_INDEX` and the
constants below); no other module writes such a position as a number.
"""

from typing import NamedTuple


class Entry(NamedTuple):
    """One state or input entry."""

    symbol: str        # Moore's symbol
    name: str          # physical name used in the API
    unit: str
    description: str   # meaning, frame and sign convention


COORDINATES = (
    Entry('q1', 'x', 'm', 'rear contact point position along n1 (ground plane)'),
    Entry('q2', 'y', 'm', 'rear contact point position along n2 (ground plane; n2 points '
          'right of n1 since n3 points down)'),
    Entry('q3', 'yaw', 'rad', 'rear frame yaw, rotation of A about n3 (down): positive turns '
          'the heading from n1 towards n2 (to the right seen from above)'),
    Entry('q4', 'roll', 'rad', 'rear frame roll, rotation of B about a1 (forward): positive '
          'leans the bicycle to the right'),
    Entry('q5', 'pitch', 'rad', 'rear frame pitch, rotation of C about b2 (right); dependent: '
          'solved from the holonomic constraint (front wheel on the ground); about 0.3142 '
          '(the steer axis tilt) for the upright benchmark bicycle'),
    Entry('q6', 'rear_wheel', 'rad', 'rear wheel rotation relative to the rear frame about c2 '
          '(right); decreases when rolling forward'),
    Entry('q7', 'steer', 'rad', 'steer angle, rotation of the front frame E relative to C about '
          'the steer axis c3 (down): positive steers to the right'),
    Entry('q8', 'front_wheel', 'rad', 'front wheel rotation relative to the front frame about '
          'e2 (right); decreases when rolling forward'),
)

SPEEDS = (
    Entry('u1', 'x_rate', 'm/s', 'n1 component of the velocity of the rear contact point (the '
          "point of the ground under the rear wheel); u1 = q1'; dependent"),
    Entry('u2', 'y_rate', 'm/s', 'n2 component of the velocity of the rear contact point; '
          "u2 = q2'; dependent"),
    Entry('u3', 'yaw_rate', 'rad/s', "yaw rate q3'; dependent"),
    Entry('u4', 'roll_rate', 'rad/s', "roll rate q4'; independent"),
    Entry('u5', 'pitch_rate', 'rad/s', "pitch rate q5'; dependent"),
    Entry('u6', 'rear_wheel_rate', 'rad/s', "rear wheel rate q6' about c2; independent; "
          'negative when rolling forward (-speed/rr when upright)'),
    Entry('u7', 'steer_rate', 'rad/s', "steer rate q7'; independent"),
    Entry('u8', 'front_wheel_rate', 'rad/s', "front wheel rate q8' about e2; dependent; "
          'negative when rolling forward'),
)

INPUTS = (
    Entry('T4', 'roll_torque', 'N m', 'torque about a1 applied by the ground (N) to the rear '
          'frame C; positive rolls the bicycle to the right (a disturbance)'),
    Entry('T6', 'rear_wheel_torque', 'N m', 'torque about c2 applied by the rear frame to the '
          'rear wheel (reaction on the frame); positive drives the wheel about c2, i.e. '
          '*brakes* forward motion'),
    Entry('T7', 'steer_torque', 'N m', 'torque about the steer axis c3 applied by the rear '
          'frame to the front frame (reaction on the rear frame); positive steers right'),
)

COORDINATE_NAMES = tuple(e.name for e in COORDINATES)
SPEED_NAMES = tuple(e.name for e in SPEEDS)
INPUT_NAMES = tuple(e.name for e in INPUTS)

#: Index (0-based, into q and u) of each coordinate / speed name.
COORDINATE_INDEX = {e.name: i for i, e in enumerate(COORDINATES)}
SPEED_INDEX = {e.name: i for i, e in enumerate(SPEEDS)}
#: Index (0-based, into T) of each input name.
INPUT_INDEX = {e.name: i for i, e in enumerate(INPUTS)}

#: The integrated (independent) state of the simulator, in order.
INTEGRATED_STATE = ('x', 'y', 'yaw', 'roll', 'rear_wheel', 'steer', 'front_wheel',
                    'roll_rate', 'rear_wheel_rate', 'steer_rate')

#: Index (0-based, into the integrated state y) of each name of :data:`INTEGRATED_STATE`.
INTEGRATED_INDEX = {name: i for i, name in enumerate(INTEGRATED_STATE)}
#: Positions in q of the integrated coordinates (y[:len(Y_COORDINATES)]), in y's order.
Y_COORDINATES = tuple(COORDINATE_INDEX[n] for n in INTEGRATED_STATE if n in COORDINATE_INDEX)
#: Positions in u of the independent speeds (the rest of y), in y's order.
INDEPENDENT_SPEEDS = tuple(SPEED_INDEX[n] for n in INTEGRATED_STATE if n in SPEED_INDEX)
#: Positions in u of the dependent speeds (solved from the velocity constraints).
DEPENDENT_SPEEDS = tuple(i for i, n in enumerate(SPEED_NAMES) if n not in INTEGRATED_STATE)

# Positions in q of single coordinates.
X = COORDINATE_INDEX['x']
Y = COORDINATE_INDEX['y']
YAW = COORDINATE_INDEX['yaw']
ROLL = COORDINATE_INDEX['roll']
PITCH = COORDINATE_INDEX['pitch']
REAR_WHEEL = COORDINATE_INDEX['rear_wheel']
STEER = COORDINATE_INDEX['steer']
FRONT_WHEEL = COORDINATE_INDEX['front_wheel']
# Positions in u of single speeds.
X_RATE = SPEED_INDEX['x_rate']
Y_RATE = SPEED_INDEX['y_rate']
YAW_RATE = SPEED_INDEX['yaw_rate']
ROLL_RATE = SPEED_INDEX['roll_rate']
PITCH_RATE = SPEED_INDEX['pitch_rate']
REAR_WHEEL_RATE = SPEED_INDEX['rear_wheel_rate']
STEER_RATE = SPEED_INDEX['steer_rate']
FRONT_WHEEL_RATE = SPEED_INDEX['front_wheel_rate']
