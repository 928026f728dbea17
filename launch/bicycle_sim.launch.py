"""Launch the bicycle_sim node: ``ros2 launch bicycle_sim bicycle_sim.launch.py [name:=value]``.

The node with the shipped parameter file (``params_file``, default
``share/bicycle_sim/config/bicycle_sim.yaml``) and the launch arguments below on top of it:
the settings users change most, with the descriptions ``ros2 param describe`` gives
(``--show-args`` lists them).  Any other setting: a parameter file of your own, or
``ros2 param set`` while it runs.

With ``namespace:=bike1`` every topic and service of the node is under ``/bike1`` and, unless
``frame_prefix`` is given, every frame is prefixed ``bike1/`` (``/tf`` is global: two bicycles
need different frame prefixes).  The node ends the launch when it ends (``duration`` of
simulated time elapsed, or a fall that ends a run with a duration).

The node publishes ``/clock`` (``publish_clock``, true by default) and stamps everything with
the simulation time: start the nodes that consume its topics with ``use_sim_time:=true``
(tf2 lookups at now(), message filters, RViz, the balance controller's watchdog), as the
demo launch does; ``publish_clock:=false`` leaves a consumer on wall time with stamps from
1970.  Each bicycle node is a simulator with a clock of its own: with a ``namespace`` its
``/clock`` is remapped to ``/NAMESPACE/clock`` (two bicycles on one /clock would make every
consumer's time jump between them); start that bicycle's consumers with the same remapping
(``-r /clock:=/bike1/clock``).
"""

import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, EmitEvent, OpaqueFunction, RegisterEventHandler
from launch.event_handlers import OnProcessExit
from launch.events import Shutdown
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node
from launch_ros.parameter_descriptions import ParameterValue

from bicycle_sim.interface.settings import SPECS

#: The node's settings offered as launch arguments (defaults and descriptions: the node's).
SETTINGS = ('bicycle', 'initial_speed', 'initial_roll_rate', 'real_time_factor', 'duration',
            'on_fall', 'record', 'foxglove_port', 'publish_clock', 'start_paused', 'sensors')


def _text(value):
    """A setting's default as a launch-argument string."""
    return ('true' if value else 'false') if isinstance(value, bool) else str(value)


def _typed(name, text):
    """The launch argument ``name:=text`` as the type of the node's setting; ValueError
    (one line, shown by ros2 launch) names the argument and what it accepts."""
    kind = type(SPECS[name].default)
    try:
        if kind is bool:
            if text.lower() not in ('true', 'false'):
                raise ValueError
            return text.lower() == 'true'
        if kind is str:   # as it is: launch_ros would read '1' as an integer
            return ParameterValue(text, value_type=str)
        return kind(text)
    except ValueError:
        allowed = {bool: 'true or false', int: 'an integer', float: 'a number'}[kind]
        raise ValueError(f'launch argument {name}:={text!r}: expected {allowed}') from None


def clock_remapping(namespace):
    """The remapping of /clock for the nodes of a bicycle in ``namespace``: each bicycle node
    is a simulator with a clock of its own, so in a namespace its /clock is ``/NS/clock``
    (its consumers remap /clock the same way; none without a namespace)."""
    return [('/clock', f'/{namespace}/clock')] if namespace else []


def _node(context):
    namespace = LaunchConfiguration('namespace').perform(context).strip('/')
    prefix = LaunchConfiguration('frame_prefix').perform(context)
    if not prefix and namespace:
        prefix = namespace + '/'
    overrides = {name: _typed(name, LaunchConfiguration(name).perform(context))
                 for name in SETTINGS}
    overrides['frame_prefix'] = ParameterValue(prefix, value_type=str)
    node = Node(package='bicycle_sim', executable='bicycle_sim_node', name='bicycle_sim',
                namespace=namespace, output='screen', emulate_tty=True,
                remappings=clock_remapping(namespace),
                parameters=[LaunchConfiguration('params_file').perform(context), overrides],
                arguments=['--ros-args', '--log-level',
                           LaunchConfiguration('log_level').perform(context)])
    return [node, RegisterEventHandler(OnProcessExit(
        target_action=node, on_exit=[EmitEvent(event=Shutdown(reason='bicycle_sim ended'))]))]


def generate_launch_description():
    share = get_package_share_directory('bicycle_sim')
    arguments = [DeclareLaunchArgument(name, default_value=_text(SPECS[name].default),
                                       description=SPECS[name].description)
                 for name in SETTINGS]
    arguments += [
        DeclareLaunchArgument('namespace', default_value='',
                              description='Namespace of the node, its topics and services.'),
        DeclareLaunchArgument('frame_prefix', default_value='',
                              description=SPECS['frame_prefix'].description + ' Default: the '
                              'namespace followed by "/" (none without a namespace).'),
        DeclareLaunchArgument('params_file',
                              default_value=os.path.join(share, 'config', 'bicycle_sim.yaml'),
                              description='ROS parameter file of the node; the launch '
                              'arguments above override its values.'),
        DeclareLaunchArgument('log_level', default_value='info',
                              description='Logging level of the node (debug, info, warn, '
                              'error, fatal).'),
    ]
    return LaunchDescription([*arguments, OpaqueFunction(function=_node)])
