"""The ROS 2 layer: thin wiring of the ROS-free core to rclpy (the only layer that imports it).

Messages, the two nodes, parameter descriptors, headless recording with ROS serialisation and
``play``.
"""
