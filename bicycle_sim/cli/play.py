"""``bicycle_sim play RUN.mcap``: republish a recording (starts a ROS node: needs rclpy).

The verb has its own argument parser in :mod:`bicycle_sim.ros.play`.
"""

HELP = 'republish a recording on its topics (needs rclpy)'


def main(argv=None):
    """Run ``bicycle_sim play`` with the arguments after ``play``."""
    from bicycle_sim.ros import play
    return play.main(argv)
