"""The node's interface described without ROS: REP-103 conventions, topics, settings.

Shared by the loop, the recorder, the readers and the ROS layer, so every one of them uses the
same topic names, types, QoS, signs and setting names.  Imports only :mod:`bicycle_sim.dynamics`.
"""
