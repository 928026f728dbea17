"""The ``resume_when_controlled`` node: resumes a paused simulator once its controller answers.

The demo (``bicycle_sim demo --controller``, ``demo.launch.py``) starts the simulator paused
(``start_paused``) so that the ride is controlled from its first step: DDS discovery between
two processes can take longer than the bicycle takes to fall.  This node waits until the
controller has answered the simulator's (frozen) state with :data:`ANSWERS` non-zero
``joint_command`` messages and the simulator's ``pause`` service is ready, then calls
``pause`` with ``data: false`` once and exits with status 0; if that does not happen within
``timeout`` seconds (wall clock) it logs why and exits with status 1.  All names are relative:
it runs in the namespace of the bicycle.

Non-zero answers only: before its first state message the controller publishes zero torques
(its watchdog), which say nothing about whether it hears the simulator.
"""

import sys
import time

from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.task import Future
from sensor_msgs.msg import JointState
from std_srvs.srv import SetBool

from bicycle_sim.ros.runner import run

NODE_NAME = 'resume_when_controlled'
#: Non-zero controller answers heard before resuming.
ANSWERS = 10
#: Default of the ``timeout`` parameter [s, wall clock].
TIMEOUT = 60.0


class ResumeWhenControlled(Node):
    """Counts the controller's answers; resumes the simulator; ``finished`` when done."""

    def __init__(self, **kwargs):
        super().__init__(NODE_NAME, **kwargs)
        self._timeout = self.declare_parameter(
            'timeout', TIMEOUT).get_parameter_value().double_value
        self._deadline = time.monotonic() + self._timeout
        self._answers = 0
        self._call = None
        #: Done when the simulator was resumed, or ``failure`` says why not.
        self.finished = Future()
        self.failure = None
        self.create_subscription(JointState, 'joint_command', self._on_answer, 10)
        self._pause = self.create_client(SetBool, 'pause')
        self.create_timer(0.05, self._check)
        self.get_logger().info(f'waiting for {ANSWERS} controller answers on '
                               f'{self.resolve_topic_name("joint_command")}')

    def _on_answer(self, msg):
        if any(msg.effort):
            self._answers += 1

    def _check(self):
        if self.finished.done() or self._call is not None:
            return
        if self._answers >= ANSWERS and self._pause.service_is_ready():
            self._call = self._pause.call_async(SetBool.Request(data=False))
            self._call.add_done_callback(self._on_resumed)
        elif time.monotonic() > self._deadline:
            self._finish(f'the controller did not answer the simulator within '
                         f'{self._timeout:g} s ({self._answers} answers, pause service '
                         f'{"ready" if self._pause.service_is_ready() else "not found"})')

    def _on_resumed(self, future):
        response = future.result()
        if response is not None and response.success:
            self.get_logger().info(f'resumed the simulator after {self._answers} controller '
                                   f'answers: {response.message}')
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
