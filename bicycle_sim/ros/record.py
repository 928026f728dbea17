"""Recording a run of the node or of a headless simulation: the topics of the topic table,
serialised once by rclpy (the bytes published are the bytes recorded)."""

import pathlib
import time

from rclpy.serialization import serialize_message

from bicycle_sim.recording import McapRecorder, qos_profile
from bicycle_sim.recording.runs import run_metadata


def record_path(target):
    """The .mcap file of a ``record`` setting: the path itself, or a time-stamped file in a
    directory.  ValueError when the directory does not exist."""
    path = pathlib.Path(target).expanduser()
    if path.suffix != '.mcap':
        path = path / time.strftime('%Y%m%d-%H%M%S.mcap')
    if not path.parent.is_dir():
        raise ValueError(f'record: directory does not exist: {path.parent}')
    return path


class RunRecorder:
    """An MCAP recording of the topics ``specs`` (:class:`TopicSpec`) of a run.

    ``resolve`` maps a topic name of the table to the recorded (absolute) name, e.g. the
    node's ``resolve_topic_name``.  Raises RecordingError when the file cannot be created.
    ``flush_every_ns`` and ``on_error``: see :class:`McapRecorder` (headless runs flush on log
    time; the node is told of a failed write through ``on_error``).
    """

    def __init__(self, path, sim, settings, source, clock_ns, specs, resolve,
                 flush_every_ns=None, on_error=None):
        self.names = {spec.name: resolve(spec.name) for spec in specs}
        #: Added to the clock for the log times: the clocks before resets of the clock to 0,
        #: so the file's log times never go backwards (:meth:`restart_time`).
        self.offset_ns = 0
        settings = {k: v for k, v in settings.items() if k != 'record'}
        self.recorder = McapRecorder(path, run_metadata(sim, settings, source, clock_ns),
                                     flush_every_ns=flush_every_ns, on_error=on_error)
        for spec in specs:
            self.recorder.add_topic(self.names[spec.name], spec.type,
                                    qos_profile(**spec.qos._asdict()))

    @property
    def path(self):
        """The file being written."""
        return self.recorder.path

    def write(self, topic, data, clock_ns):
        """Record serialised bytes on a topic of the table at the simulation clock [ns]."""
        self.recorder.write(self.names[topic], data, clock_ns + self.offset_ns, clock_ns)

    def write_message(self, topic, msg, clock_ns):
        """Serialise msg and record it; return the bytes (to publish the same ones)."""
        data = serialize_message(msg)
        self.write(topic, data, clock_ns)
        return data

    def restart_time(self, from_ns):
        """The clock restarts at 0 from ``from_ns``: later log times go on from there."""
        self.offset_ns += int(from_ns)

    def message_count(self):
        """Messages written so far."""
        return sum(self.recorder.message_counts.values())

    @property
    def failed(self):
        """True once writing the file failed (McapRecorder.failed)."""
        return self.recorder.failed

    def error_text(self):
        """``writing PATH failed after N messages: REASON``, or None."""
        return self.recorder.error_text()

    def close(self):
        """Finish the file (see McapRecorder.close: RecordingError if writing failed)."""
        self.recorder.close()
