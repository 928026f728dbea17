"""The ``resume_when_controlled`` node: resumes a paused simulator once its controller answers.

The demo (``bicycle_sim demo --controller``, ``demo.launch.py``) starts the simulator paused
(``start_paused``) so that the ride is controlled from its first step: DDS discovery between
two processes can take longer than the bicycle takes to fall.  The paused simulator
publishes the state it stands at once, latched (``state`` is transient local: a controller
that starts later gets it; no stamp is published twice).  This node reads that state too and
waits until the controller has answered it (a non-zero ``joint_command`` stamped with its
stamp) and the simulator holds that answer (its ``/diagnostics`` status, named after its full
name ``<namespace>/bicycle_sim``, reports the stamp of the last ``joint_command`` it took:
the same one), so that the ride is controlled from its first step; then, once the
simulator's ``pause`` service is ready, it calls ``pause`` with ``data: false`` once and exits
with status 0.  If that does not happen within ``timeout``
seconds (wall clock) it logs why and exits with status 1.  All names are relative: it runs in
the namespace of the bicycle.

Non-zero answers only: before its first state message the controller publishes zero torques
(its watchdog), which say nothing about whether it hears the simulator.  The controller
answers the frozen state once; if this node's subscription or the simulator's was matched
only after that answer (the three processes start together), the answer is not seen there:
then, once a ``joint_command`` publisher has been known for :data:`NUDGE` s without both, it
asks the simulator for one step (``step_simulation``, 1 step: a new state with a new stamp,
which the controller answers), and again every :data:`NUDGE` s.  Such a ride starts with
torque-free steps of 1 ms, one a nudge; without the race it is controlled from its first
step.
"""

import sys
import time

from diagnostic_msgs.msg import DiagnosticArray
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.task import Future
from sensor_msgs.msg import JointState
from simulation_interfaces.srv import StepSimulation
from std_srvs.srv import SetBool

from bicycle_sim.interface import topics
from bicycle_sim.loop.clock import ns_from_stamp
from bicycle_sim.ros.messages import qos_profile
from bicycle_sim.ros.runner import run

NODE_NAME = 'resume_when_controlled'
#: Default of the ``timeout`` parameter [s, wall clock].
TIMEOUT = 60.0
#: With a controller known for this long [s, wall clock] and no answer to the frozen state
#: (seen here and held by the simulator, whose diagnostics come at 1 Hz: discovery and a
#: diagnostics period took more than 2 s in a test on a loaded 2-core machine), one step is
#: asked for (a new state to answer).
NUDGE = 5.0


class ResumeWhenControlled(Node):
    """Waits for the controller's answer to the frozen state; resumes the simulator;
    ``finished`` when done."""

    def __init__(self, **kwargs):
        super().__init__(NODE_NAME, **kwargs)
        self._timeout = self.declare_parameter(
            'timeout', TIMEOUT).get_parameter_value().double_value
        self._deadline = time.monotonic() + self._timeout
        self._frozen_ns = None        # the stamp of the (latched) state the simulator is at
        self._answered = set()        # the stamps of the non-zero answers heard
        self._held_ns = None          # the simulator's last joint_command stamp (diagnostics)
        self._known = self._nudged = None   # when a controller / the last nudge was seen
        self._call = None
        #: Done when the simulator was resumed, or ``failure`` says why not.
        self.finished = Future()
        self.failure = None
        self.create_subscription(JointState, 'state', self._on_state,
                                 qos_profile(topics.topic('state').qos))
        self.create_subscription(JointState, topics.JOINT_COMMAND_TOPIC, self._on_answer,
                                 qos_profile(topics.topic(topics.JOINT_COMMAND_TOPIC).qos))
        self._status = f'{self.get_namespace().rstrip("/")}/bicycle_sim: simulation loop'
        self.create_subscription(DiagnosticArray, '/diagnostics', self._on_diagnostics, 10)
        self._pause = self.create_client(SetBool, 'pause')
        self._step = self.create_client(StepSimulation, 'step_simulation')
        self.create_timer(0.05, self._check)
        self.get_logger().info(f'waiting for the controller to answer the state on '
                               f'{self.resolve_topic_name(topics.JOINT_COMMAND_TOPIC)}')

    def _on_state(self, msg):
        self._frozen_ns = ns_from_stamp(msg.header.stamp)

    def _on_answer(self, msg):
        if any(msg.effort):
            self._answered.add(ns_from_stamp(msg.header.stamp))

    def _on_diagnostics(self, msg):
        for status in msg.status:
            if status.name == self._status:
                held = {kv.key: kv.value for kv in status.values}.get('joint_command_stamp_ns')
                self._held_ns = int(held) if held and held.isdigit() else None

    def _check(self):
        if self.finished.done() or self._call is not None:
            return
        now = time.monotonic()
        answered = self._frozen_ns in self._answered and self._held_ns == self._frozen_ns
        if answered and self._pause.service_is_ready():
            self._call = self._pause.call_async(SetBool.Request(data=False))
            self._call.add_done_callback(self._on_resumed)
        elif now > self._deadline:
            self._finish(f'the controller did not answer the simulator within '
                         f'{self._timeout:g} s ({len(self._answered)} non-zero answers heard; '
                         f'the simulator stands at the stamp {self._frozen_ns} ns and holds '
                         f'the answer to {self._held_ns}; pause service '
                         f'{"ready" if self._pause.service_is_ready() else "not found"})')
        elif not answered:
            self._nudge(now)

    def _nudge(self, now):
        """Ask for one step once a controller has been known for NUDGE s without answering
        (the answer to the frozen state came before this node heard it)."""
        if not self.count_publishers(self.resolve_topic_name(topics.JOINT_COMMAND_TOPIC)):
            self._known = None
            return
        self._known = self._known or now
        if (now - max(self._known, self._nudged or 0.0) >= NUDGE
                and self._step.service_is_ready()):
            self._nudged = now
            self.get_logger().info('no answer to the frozen state heard: asking for one step')
            self._step.call_async(StepSimulation.Request(steps=1))

    def _on_resumed(self, future):
        response = future.result()
        if response is not None and response.success:
            self.get_logger().info(f'resumed the simulator: the controller answered the state '
                                   f'stamped {self._frozen_ns} ns ({response.message})')
            self._finish(None)
        else:
            self._finish('the simulator refused to resume: '
                         + (response.message if response is not None else 'no answer'))

    def _finish(self, failure):
        if failure is not None:
            self.failure = failure
            self.get_logger().error(failure)
        if not self.finished.done():
            self.finished.set_result(failure is None)


def resume_when_controlled(context, alive=lambda: True):
    """Run the node in ``context`` until it is done; True if it resumed the simulator.

    ``alive()`` false (e.g. the simulator's process ended) stops the wait early.
    """
    node = ResumeWhenControlled(context=context)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(node)
    try:
        while not node.finished.done() and alive():
            executor.spin_once(timeout_sec=0.05)
        return node.finished.done() and node.failure is None
    finally:
        executor.shutdown(timeout_sec=0.0)
        node.destroy_node()


def main(args=None):
    """The ``resume_when_controlled`` executable (see :func:`bicycle_sim.ros.runner.run`)."""
    return run(ResumeWhenControlled, NODE_NAME, args)


if __name__ == '__main__':
    sys.exit(main())
