"""Running a node process the Jazzy way: :func:`run` and :class:`StartupError`."""

import rclpy
from rclpy.executors import ExternalShutdownException

from bicycle_sim.errors import BicycleSimError


class StartupError(BicycleSimError):
    """The node cannot start (bad settings or bicycle file); the message says why."""


def run(make_node, name, args=None):
    """Run a node until SIGINT, SIGTERM or its ``finished`` future; return the exit status.

    Jazzy pattern: rclpy.init(); spin; KeyboardInterrupt and ExternalShutdownException end the
    spin quietly; finally destroy the node and try_shutdown.  rclpy's own signal handlers
    (SignalHandlerOptions.ALL, the default of rclpy.init) cover SIGTERM as well as SIGINT: they
    shut the context down, so the spin ends with ExternalShutdownException on the same path.
    Exit status 1 when the node cannot start (a StartupError: the message says why) or it
    reports a ``failure``.
    """
    rclpy.init(args=args)
    node = None
    status = 0
    try:
        node = make_node()
        rclpy.spin_until_future_complete(node, node.finished)
        if getattr(node, 'failure', None) is not None:
            status = 1
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except StartupError as exc:
        rclpy.logging.get_logger(name).fatal(str(exc))
        status = 1
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
    return status
