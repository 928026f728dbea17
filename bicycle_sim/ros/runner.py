"""Running a node process the Jazzy way: :func:`run` (with :class:`StopSignals`), StartupError."""

import signal
import threading

import rclpy
from rclpy.clock import Clock, ClockType
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.signals import SignalHandlerOptions

from bicycle_sim.errors import BicycleSimError

#: The longest [s] the main loop waits between looks at the stop conditions (a signal is
#: handled within about this long; a ``finished`` future wakes it at once).
POLL = 0.2


class StartupError(BicycleSimError):
    """The node cannot start (bad settings or bicycle file); the message says why."""


class StopSignals:
    """SIGINT and SIGTERM as a request to stop, in place of rclpy's signal handlers.

    rclpy's handlers (``SignalHandlerOptions.ALL``) shut the context down at once, from a
    thread of their own, while the node's threads may still be publishing (they then fail
    with RCLError: "publisher's context is invalid").  With these the signal only sets
    ``requested`` (a threading.Event, or the one given); the main loop then ends, the node
    stops its threads and closes its recording, and only then is the context shut down.  A
    second signal while stopping raises KeyboardInterrupt (stop now).

    A context manager: installs the handlers on entry (only possible in the main thread;
    elsewhere ``installed`` is False and rclpy's handlers should be kept), restores the
    previous ones on exit.  ``options`` is the matching ``signal_handler_options`` of
    ``rclpy.init``.
    """

    SIGNALS = (signal.SIGINT, signal.SIGTERM)

    def __init__(self, requested=None):
        self.requested = threading.Event() if requested is None else requested
        self._previous = {}

    @property
    def installed(self):
        return bool(self._previous)

    @property
    def options(self):
        return SignalHandlerOptions.NO if self.installed else SignalHandlerOptions.ALL

    def install(self):
        """Install the handlers (in the main thread only); return self."""
        if threading.current_thread() is threading.main_thread():
            for sig in self.SIGNALS:
                self._previous[sig] = signal.signal(sig, self._handle)
        return self

    def restore(self):
        """Put the previous handlers back."""
        for sig, handler in self._previous.items():
            signal.signal(sig, handler)
        self._previous.clear()

    def __enter__(self):
        return self.install()

    def __exit__(self, *exc):
        self.restore()

    def _handle(self, signum, frame):
        if self.requested.is_set():
            raise KeyboardInterrupt
        self.requested.set()


def spin(node, stop, poll=POLL):
    """Execute the node's callbacks until its ``finished`` future is done, ``stop`` is set or
    the context is shut down.

    Not ``rclpy.spin_until_future_complete``: in Jazzy (rclpy 7.1) it adds a done callback
    to the future at every callback it executes (ros2/rclpy#1371), so a node taking commands
    at 200 Hz grew by about 0.17 MB/s.  A timer of ``poll`` seconds (of the steady clock: on
    ``use_sim_time`` the node's clock stands while the simulation is paused or gone) wakes the
    wait, so that Python runs the signal handlers (the main thread is otherwise blocked in
    rcl_wait).
    """
    executor = SingleThreadedExecutor(context=node.context)
    executor.add_node(node)
    wake = node.create_timer(poll, lambda: None, clock=Clock(clock_type=ClockType.STEADY_TIME))
    # The stepping thread finishing (the end of ``duration``) wakes the wait at once.
    finished = node.create_guard_condition(lambda: None)
    node.finished.add_done_callback(lambda future: finished.trigger())
    try:
        while not stop.is_set() and not node.finished.done() and node.context.ok():
            executor.spin_once()
    finally:
        node.destroy_timer(wake)
        node.destroy_guard_condition(finished)
        executor.remove_node(node)
        executor.shutdown(timeout_sec=0.0)


def run(make_node, name, args=None):
    """Run a node until SIGINT, SIGTERM or its ``finished`` future; return the exit status.

    Jazzy pattern: rclpy.init(); spin; KeyboardInterrupt and ExternalShutdownException end the
    spin quietly; finally destroy the node and try_shutdown.  SIGINT and SIGTERM are handled
    by :class:`StopSignals` (in the main thread; elsewhere by rclpy's handlers): the spin ends,
    the node is destroyed (it stops its threads first) while the context is still valid, then
    the context is shut down.  Exit status 1 when the node cannot start (a StartupError: the
    message says why) or it reports a ``failure``.
    """
    with StopSignals() as signals:
        rclpy.init(args=args, signal_handler_options=signals.options)
        node = None
        status = 0
        try:
            node = make_node()
            spin(node, signals.requested)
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
