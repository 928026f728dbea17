"""The demo: ``ros2 launch bicycle_sim demo.launch.py [speed:=2.0] [rviz:=true] ...``.

What ``make run CONTROLLER=1`` does, the ROS way: the simulator (``bicycle_sim.launch.py``)
started paused, the ``balance_controller`` holding ``speed``, and ``resume_when_controlled``,
which resumes the simulator as soon as the controller answers the state it stands at (no
fixed sleep: DDS discovery takes as long as it takes, and the ride is controlled from its
first step).  If the controller does not answer within ``timeout`` seconds the launch ends
with that reason.  ``rviz:=true`` also starts rviz2 with ``config/bicycle_sim.rviz`` where
rviz2 is installed (where it is not, the demo says so and runs without it).

The simulator publishes ``/clock`` (its default), and the nodes started here that count time
run on it (``use_sim_time: true``): the controller, whose watchdog then stands still while the
simulation is paused, and RViz.  ``resume_when_controlled`` stays on wall time: it waits
while the simulation clock stands.  Start any other node with ``use_sim_time:=true`` too (in
a ``namespace`` also with ``-r /clock:=/NAMESPACE/clock``: bicycle_sim.launch.py remaps the
simulator's clock there, as here the controller's and RViz's).  The launch ends when the
simulator ends (``duration`` of simulated time, or a fall that ends a run with a duration)
or on Ctrl-C.
"""

import os
import shutil

from ament_index_python.packages import get_package_share_directory, PackageNotFoundError
from launch import LaunchDescription
from launch.actions import (DeclareLaunchArgument, EmitEvent, IncludeLaunchDescription, LogInfo,
                            OpaqueFunction, RegisterEventHandler)
from launch.event_handlers import OnProcessExit
from launch.events import Shutdown
from launch.launch_description_sources import PythonLaunchDescriptionSource
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node
from launch_ros.parameter_descriptions import ParameterValue

#: Launch arguments handed on to bicycle_sim.launch.py as they are.
PASSED = ('bicycle', 'duration', 'real_time_factor', 'record', 'foxglove_port', 'namespace',
          'sensors')


def _rviz_installed():
    try:
        get_package_share_directory('rviz2')
        return True
    except PackageNotFoundError:
        return shutil.which('rviz2') is not None


def _on_resumer_exit(event, context):
    if event.returncode == 0:
        return []
    return [EmitEvent(event=Shutdown(reason='the controller did not take over the simulator '
                                     '(resume_when_controlled exited with status '
                                     f'{event.returncode}; its log says why)'))]


def _processes(context):
    share = get_package_share_directory('bicycle_sim')
    config = LaunchConfiguration
    namespace = config('namespace').perform(context).strip('/')
    bicycle = ParameterValue(config('bicycle').perform(context), value_type=str)
    speed = float(config('speed').perform(context))
    clock = [('/clock', f'/{namespace}/clock')] if namespace else []   # its simulator's
    controller = Node(package='bicycle_sim', executable='balance_controller',
                      namespace=namespace, output='screen', emulate_tty=True, remappings=clock,
                      parameters=[{'target_speed': speed, 'bicycle': bicycle,
                                   'use_sim_time': True}])
    resumer = Node(package='bicycle_sim', executable='resume_when_controlled',
                   namespace=namespace, output='screen', emulate_tty=True,
                   parameters=[{'timeout': float(config('timeout').perform(context))}])
    actions = [controller, resumer,
               RegisterEventHandler(OnProcessExit(target_action=resumer,
                                                  on_exit=_on_resumer_exit))]
    if config('rviz').perform(context).lower() == 'true':
        if _rviz_installed():
            actions.append(Node(package='rviz2', executable='rviz2', output='screen',
                                arguments=['-d', os.path.join(share, 'config',
                                                              'bicycle_sim.rviz')],
                                parameters=[{'use_sim_time': True}], remappings=clock))
            if namespace:
                actions.append(LogInfo(msg='rviz: config/bicycle_sim.rviz names the topics and '
                                       'frames of a bicycle without a namespace; for '
                                       f'namespace {namespace!r} change them in its panels'))
        else:
            actions.append(LogInfo(msg='rviz:=true: rviz2 is not installed (apt install '
                                   'ros-jazzy-rviz2); the demo runs without it'))
    simulator = IncludeLaunchDescription(
        PythonLaunchDescriptionSource(os.path.join(share, 'launch', 'bicycle_sim.launch.py')),
        launch_arguments=[(name, config(name).perform(context)) for name in PASSED]
        + [('initial_speed', repr(speed)), ('start_paused', 'true'),
           ('publish_clock', 'true')])
    return [simulator, *actions]


def generate_launch_description():
    return LaunchDescription([
        DeclareLaunchArgument('speed', default_value='4.6', description='Initial speed of the '
                              'bicycle and the speed the controller holds [m/s].'),
        DeclareLaunchArgument('duration', default_value='0.0', description='Simulated time '
                              '[s] after which the demo ends; 0 = until Ctrl-C.'),
        DeclareLaunchArgument('record', default_value='', description='Record the run: a path '
                              'ending in .mcap, or an existing directory for '
                              '<YYYYmmdd-HHMMSS>.mcap; empty = no recording.'),
        DeclareLaunchArgument('rviz', default_value='false', description='Also start rviz2 '
                              'with config/bicycle_sim.rviz (true or false).'),
        DeclareLaunchArgument('foxglove_port', default_value='0', description='Serve the run '
                              'live to the Foxglove app on this port (e.g. 8765); 0 = off.'),
        DeclareLaunchArgument('bicycle', default_value='benchmark', description='Bicycle '
                              'parameter file (path or shipped name) of the simulator and of '
                              'the controller gains.'),
        DeclareLaunchArgument('real_time_factor', default_value='1.0', description='Simulation '
                              's per wall-clock s.'),
        DeclareLaunchArgument('sensors', default_value='false', description='Also publish the '
                              'simulated IMU and encoders (true or false).'),
        DeclareLaunchArgument('namespace', default_value='', description='Namespace of the '
                              'three nodes (frames prefixed by it too).'),
        DeclareLaunchArgument('timeout', default_value='60.0', description='Wall-clock s the '
                              'controller has to answer the paused simulator.'),
        OpaqueFunction(function=_processes),
    ])
