"""Where the node's messages go: its publishers, its recording and its Foxglove live view.

A message comes as a message object or as its CDR bytes (the state topics, from
:meth:`bicycle_sim.ros.messages.BicycleMessages.update`); an object is serialised once when it
is recorded or served live.  The bytes recorded are the bytes published (rclpy publishes
serialised bytes as they are) and the bytes the Foxglove view sends.  :meth:`Outputs.prepare`
records (under the simulation loop's lock, so the file has the messages in the order they
happened), :meth:`Outputs.deliver` publishes (outside it): a topic that has no matched
subscription at that moment is not published (it would reach nobody; asking costs less than
publishing), only recorded and served live, unless it is latched (a late subscriber gets the
last one); of the state topics, ``state`` is latched too, but published every period only when
subscribed (:class:`bicycle_sim.ros.publication.Publication` publishes the state the
simulation stands at whatever the subscriptions).
"""

from rclpy.serialization import serialize_message

from bicycle_sim.errors import MissingDependencyError, RecordingError
from bicycle_sim.interface import topics
from bicycle_sim.recording.definitions import message_definition
from bicycle_sim.ros.messages import message_class, qos_profile
from bicycle_sim.ros.record import record_path, RunRecorder
from bicycle_sim.ros.runner import StartupError


class Outputs:
    """The publishers of the topic table's published topics (``specs``) of a node, with the
    optional recording (:meth:`start_recording`) and Foxglove view (:meth:`start_view`)."""

    def __init__(self, node, specs):
        self._node = node
        self.specs = [spec for spec in specs if spec.direction == 'published']
        self.publishers = {spec.name: node.create_publisher(
            message_class(spec.type), spec.name, qos_profile(spec.qos)) for spec in self.specs}
        self.names = {spec.name: node.resolve_topic_name(spec.name) for spec in specs}
        self.recorder = None
        self.view = None
        #: Published whether or not anyone subscribes: the latched topics published once (not
        #: the state topics: see the module docstring).
        self._always = {spec.name for spec in self.specs
                        if spec.latched and spec.name not in topics.STATE_TOPICS}

    def __contains__(self, topic):
        return topic in self.publishers

    def start_recording(self, target, sim, settings, clock_ns, specs, on_error):
        """Record ``specs`` (the recorded topics) to ``target`` (a ``record`` setting); return
        the path.  StartupError says why the file cannot be created."""
        try:
            path = record_path(target)
            self.recorder = RunRecorder(path, sim, settings, 'node', clock_ns, specs,
                                        self.names.__getitem__, on_error=on_error)
        except ValueError as exc:
            raise StartupError(str(exc)) from None
        except RecordingError as exc:
            raise StartupError(f'record: {exc}') from None
        return path

    def start_view(self, port, address, on_command, parameters, on_warning):
        """Serve every published topic (and take the command topics) on a Foxglove WebSocket
        server at address:port; return its port.  StartupError when it cannot listen."""
        try:
            from bicycle_sim.ros.foxglove import FoxgloveView
        except MissingDependencyError as exc:
            raise StartupError(f'foxglove_port {port}: {exc}') from None
        channels = [(self.names[spec.name], spec.type, message_definition(spec.type))
                    for spec in self.specs]
        commands = {self.names[name]: name for name in topics.COMMAND_TOPICS}
        try:
            self.view = FoxgloveView(
                port, channels, host=address, name=self._node.get_fully_qualified_name(),
                command_topics=tuple(commands), parameters=parameters,
                latched=tuple(self.names[spec.name] for spec in self.specs if spec.latched),
                on_command=lambda topic, value: on_command(commands[topic], value),
                on_warning=on_warning)
        except ValueError as exc:
            raise StartupError(f'foxglove_port: {exc}') from None
        return self.view.port

    def record(self, topic, msg, clock_ns):
        """Add msg to the recording (if any, and if topic is recorded); nothing else."""
        if self.recorder is not None and topic in self.recorder.names:
            self.recorder.write_message(topic, msg, clock_ns)

    def prepare(self, topic, msg, clock_ns):
        """Record msg (a message or its CDR bytes) if recording; return what :meth:`deliver`
        publishes (msg, or its bytes)."""
        recorder = self.recorder
        if recorder is not None and topic in recorder.names:
            if msg.__class__ is bytes:
                recorder.write(topic, msg, clock_ns)
                return msg
            return recorder.write_message(topic, msg, clock_ns)
        if self.view is not None and msg.__class__ is not bytes:
            return serialize_message(msg)
        return msg

    def deliver(self, topic, payload, clock_ns, subscribed=None):
        """Publish what :meth:`prepare` returned (if the topic has subscribers or is latched:
        ``subscribed``, asked now if None), and serve it live."""
        if self.subscribed(topic) if subscribed is None else subscribed:
            self.publishers[topic].publish(payload)
        if self.view is not None:
            if not isinstance(payload, bytes):
                payload = serialize_message(payload)
            self.view.publish(self.names[topic], payload, clock_ns)

    def wanted(self, topics):
        """(those of ``topics`` needed now, {topic: :meth:`subscribed` now}): needed are all
        while recording or serving live, else the subscribed ones (the node builds no others).
        The graph is asked once a topic; :meth:`deliver` takes the answer."""
        subscribed = {topic: self.subscribed(topic) for topic in topics
                      if topic in self.publishers}
        if self.recorder is not None or self.view is not None:
            return list(subscribed), subscribed
        return [topic for topic, on in subscribed.items() if on], subscribed

    def subscribed(self, topic):
        """True if the topic is latched or has a matched subscription now."""
        return topic in self._always or self.publishers[topic].get_subscription_count() > 0

    def broadcast_time(self, clock_ns):
        """Tell the Foxglove view's clients the simulation time (their timeline follows it)."""
        if self.view is not None:
            self.view.broadcast_time(clock_ns)

    def send(self, topic, msg, clock_ns):
        """Record, publish and serve msg."""
        self.deliver(topic, self.prepare(topic, msg, clock_ns), clock_ns)

    def close(self):
        """Stop the view, finish the recording (RecordingError if writing it failed)."""
        view, self.view = self.view, None
        if view is not None:
            view.close()
        recorder, self.recorder = self.recorder, None
        if recorder is not None:
            recorder.close()
        return recorder
