"""The node's torque command inputs: the Float64 topics, the stamped ``joint_command``, lockstep.

Every command goes to :meth:`bicycle_sim.loop.simulation.SimulationLoop.receive` (which clamps,
drops non-finite values and records it on its command topic) through the stepping thread's
:meth:`bicycle_sim.loop.driver.Driver.submit` (in real time it acts from the step that was due
when it arrived); in lockstep each one taken is reported to the
:class:`bicycle_sim.loop.driver.Lockstep`, which the stepping thread waits on.

``joint_command`` (sensor_msgs/msg/JointState) sets the efforts of ``rear_wheel_joint`` and/or
``steer_joint`` (the signs of ``joint_states``, equal to the command topics') in one message,
stamped with the state it answers.  In lockstep only a command stamped with the state the node
waits on is applied; one for an earlier state is dropped (counted as ``lockstep_stale``).
"""

import time

from bicycle_sim.interface import conventions as rc, topics
from bicycle_sim.loop.clock import ns_from_stamp, s_from_ns
from bicycle_sim.loop.driver import Lockstep
from bicycle_sim.ros.messages import message_class, qos_profile

#: Least time [s] between two repeated warnings of the node (rclpy throttling).
THROTTLE = 1.0
#: While running, the graph is asked for the command publishers at most this often [s].
_SOURCES_MAX_AGE = 0.5


class CommandInputs:
    """The command subscriptions of ``node`` (its topic specs ``specs``) into ``loop``."""

    def __init__(self, node, loop, specs, settings):
        self._node, self._loop = node, loop
        self._logger = node.get_logger()
        #: The lockstep gate (with the ``lockstep`` setting), else None.
        self.lockstep = (Lockstep(settings['lockstep_timeout'], self._sources,
                                  self._on_lockstep_timeout)
                         if settings['lockstep'] else None)
        self._source_cache = (float('-inf'), {})
        #: ``submit(apply)`` runs ``apply()``, which puts a command into the loop: at once by
        #: default; the node hands it to its stepping thread (``Driver.submit``).
        self.submit = _at_once
        #: The stamp [ns] of the last ``joint_command`` taken (None before one): reported in
        #: the diagnostics, so that a starter can see the simulator holds the controller's
        #: answer to the state it stands at (bicycle_sim.ros.starter).
        self.last_stamp_ns = None
        self.names = []
        for spec in specs:
            if spec.direction != 'subscribed':
                continue
            if spec.name == topics.JOINT_COMMAND_TOPIC:
                callback = self._on_joint_command
            else:
                def callback(msg, name=spec.name):
                    self.receive(name, msg.data)
            node.create_subscription(message_class(spec.type), spec.name, callback,
                                     qos_profile(spec.qos))
            self.names.append(spec.name)

    def receive(self, name, value):
        """A torque command on the Float64 topic ``name`` (a subscription or the Foxglove
        view; any thread)."""
        self.submit(lambda: self._apply(name, value))
        if self.lockstep is not None:
            self.lockstep.received(name)

    def _on_joint_command(self, msg):
        try:
            values = rc.joint_command_values(msg.name, msg.effort)
        except ValueError as exc:
            self._logger.warn(f'{topics.JOINT_COMMAND_TOPIC} ignored: {exc}',
                              throttle_duration_sec=THROTTLE)
            return
        lockstep, stamp_ns = self.lockstep, ns_from_stamp(msg.header.stamp)
        if lockstep is not None and not lockstep.accepts(stamp_ns):
            return
        self.last_stamp_ns = stamp_ns
        self.submit(lambda: [self._apply(name, value) for name, value in values.items()])
        if lockstep is not None:
            lockstep.received(topics.JOINT_COMMAND_TOPIC)

    def _apply(self, name, value):
        warning = self._loop.receive(name, value)
        # One call site per kind: rclpy throttles per call site.
        if warning is None:
            return
        kind, text = warning
        if kind == 'dropped':
            self._logger.warn(text, throttle_duration_sec=THROTTLE)
        else:
            self._logger.warn(text, throttle_duration_sec=THROTTLE)

    def _on_lockstep_timeout(self, missing):
        self._logger.warn(
            f'lockstep: no answer on {", ".join(missing)} within lockstep_timeout '
            f'{self.lockstep.timeout:g} s at clock {s_from_ns(self._loop.clock_ns):.3f} s '
            f'({self.lockstep.timeouts} timeouts); stepping on',
            throttle_duration_sec=THROTTLE)

    def _sources(self):
        """{command topic: publishers} (lockstep waits for those); asked of the graph at
        every publication while nothing moves, every 0.5 s of wall time while running."""
        now = time.monotonic()
        checked, counts = self._source_cache
        if now - checked > _SOURCES_MAX_AGE or not self._loop.running:
            node = self._node
            counts = {name: node.count_publishers(node.resolve_topic_name(name))
                      for name in self.names}
            self._source_cache = (now, counts)
        return counts


def _at_once(apply):
    apply()
