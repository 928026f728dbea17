<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>bicycle_sim</name>
  <version>0.1.0</version>
  <description>
    Real-time simulation of the Carvallo-Whipple bicycle: equations of motion derived with
    sympy (Kane's method, Moore 2012 conventions), generated as C and compiled, integrated with
    the holonomic and nonholonomic constraints and validated against the Meijaard et al. (2007)
    benchmark.  The node bicycle_sim_node takes steer, rear wheel and roll torque commands and
    publishes joint states, pose, odometry, TF, the robot description, markers, diagnostics,
    /clock and optional simulated IMU and encoders; it offers simulation_interfaces control
    services with lockstep stepping, records MCAP and serves a Foxglove live view.  Also a
    balance controller node, launch files, the bicycle_sim command (simulate, analyze, replay,
    play, stability maps, sweeps on Dask, a browser view) and Gymnasium environments.
  </description>
  <maintainer email="bicycle_sim@example.org">bicycle_sim developers</maintainer>
  <license>BSD-3-Clause</license>
  <!-- No <url>: the package has no public website, repository or issue tracker yet. -->

  <!--
    Every dependency is a Jazzy package name or a rosdep key (rosdistro rosdep/base.yaml,
    rosdep/python.yaml) that resolves on Ubuntu noble and Debian bookworm, so rosdep install
    installs it (the pip keys need PIP_BREAK_SYSTEM_PACKAGES=1 there, see the README).
    test/test_package_xml.py checks this, and that every library imported by bicycle_sim/ or
    launch/ (exec_depend) or only by test/ (test_depend) is declared here or listed below as
    having no rosdep key.

    Optional features: REP 149 has no optional dependency.  A library imported only by an
    optional feature is a plain exec_depend where a rosdep key exists: python3-gymnasium-pip
    (bicycle_sim.envs), python3-websockets (bicycle_sim.recording.view_browser, the headless
    Chromium driver that checks bicycle_sim view pages).  No condition attribute:
    conditions are for ROS_VERSION, ROS_DISTRO and ROS_PYTHON_VERSION, and one on a variable
    of our own would be false, the dependency silently dropped, in every rosdep, colcon and
    bloom run of a user who does not know to set it.
  -->

  <!-- ROS 2 packages released in Jazzy. -->
  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>launch</exec_depend>
  <exec_depend>launch_ros</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>ros2launch</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>rosidl_parser</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>simulation_interfaces</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>tf2_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>

  <!-- Libraries, by rosdep key. -->
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-pandas</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-sympy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <!-- pip: mcap-ros2-support requires mcap, which requires lz4 and zstandard (none has a key). -->
  <exec_depend>mcap-ros2-support</exec_depend>
  <exec_depend>python3-websockets</exec_depend>
  <exec_depend>python3-gymnasium-pip</exec_depend>

  <!--
    No rosdep key (pip only, versions pinned in requirements.txt), so not declared; each is
    imported only where its optional feature runs:
      foxglove-sdk   the Foxglove live view (bicycle_sim/ros/foxglove.py, foxglove_port)
      distributed    bicycle_sim sweep (Dask's scheduler; installs dask)
      pyarrow        bicycle_sim sweep (Parquet results)
      pydy           bicycle_sim view (the three.js that pydy ships)
    Test only: bicycleparameters, DynamicistToolKit (independent references of the stability,
    control and parameter tests, which need them).
    A C compiler ($CC, cc, gcc or clang) compiles the generated model at run time; without one
    the pure-NumPy model runs, about 200 times slower.  rosdep has no key for a generic C
    compiler (ROS 2 development installs include one).
  -->

  <test_depend>action_msgs</test_depend>
  <test_depend>python3-catkin-pkg-modules</test_depend>
  <test_depend>python3-flake8</test_depend>
  <test_depend>python3-flake8-import-order</test_depend>
  <test_depend>python3-flake8-quotes</test_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-rosbags-pip</test_depend>
  <test_depend>python3-yourdfpy-pip</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
