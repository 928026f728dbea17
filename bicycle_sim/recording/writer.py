"""Record runs to rosbag2-compatible MCAP files (ROS-free).

Writing (:class:`McapRecorder`) follows rosbag2's MCAP storage plugin (Jazzy):

* header profile ``ros2``; one schema per message type with encoding ``ros2msg`` whose data is
  the complete message definition (the type's ``.msg`` text, then for every nested type a line
  of 80 ``=`` and ``MSG: pkg/msg/Type`` and its text, see :func:`message_definition`);
* channels with message encoding ``cdr`` and metadata ``offered_qos_profiles`` (rosbag2's
  YAML, version 9 form) and ``topic_type_hash`` (RIHS01);
* messages are CDR bytes as ``rclpy.serialization.serialize_message`` gives them, with log
  time = receive/record time and publish time = the message's stamp, in integer nanoseconds;
* zstd-compressed chunks, finished and flushed to the file at least every ``flush_period``
  seconds (so after a SIGKILL everything older than about that is on disk), a summary with
  statistics and indexes at :meth:`McapRecorder.close`, and the ``rosbag2`` metadata record
  (``serialized_metadata``: the bag's metadata.yaml text) that lets ``ros2 bag info`` and
  ``ros2 bag play`` take the bare file.

Writes go through a queue to a writer thread, so recording costs the caller only a queue put.

The message definitions come from :mod:`bicycle_sim.recording.definitions`; reading back is
:func:`bicycle_sim.recording.reader.read_mcap`.
"""

import pathlib
import queue
import threading
import time
from typing import Dict, NamedTuple, Optional

from bicycle_sim.errors import RecordingError
from bicycle_sim.recording.definitions import message_definition, type_hash

ROSBAG2_VERSION = 9


# --------------------------------------------------------------------------------------------
# QoS in rosbag2's YAML form

_INFINITE = {'sec': 2147483647, 'nsec': 4294967295}


def qos_profile(depth=10, reliability='reliable', durability='volatile', history='keep_last'):
    """A QoS profile in rosbag2's (metadata version 9) dict form."""
    return {
        'history': history, 'depth': int(depth), 'reliability': reliability,
        'durability': durability, 'deadline': dict(_INFINITE), 'lifespan': dict(_INFINITE),
        'liveliness': 'automatic', 'liveliness_lease_duration': dict(_INFINITE),
        'avoid_ros_namespace_conventions': False,
    }


def _yaml(data):
    import yaml
    return yaml.safe_dump(data, default_flow_style=False, sort_keys=False).strip()


# --------------------------------------------------------------------------------------------
# writing


class Topic(NamedTuple):
    """A recorded topic."""

    name: str
    msgtype: str
    qos: dict
    channel_id: int


class McapRecorder:
    """Write a rosbag2-compatible MCAP file from CDR-serialised messages.

    Parameters
    ----------
    path : path of the ``.mcap`` file to create (its directory must exist; an existing file
        is not overwritten).
    metadata : {record name: {key: str value}} written as MCAP metadata records at once.
    flush_period : seconds; chunks are finished and flushed at least this often.
    """

    def __init__(self, path, metadata=None, flush_period=1.0, compression='zstd',
                 clock=time.monotonic):
        from mcap.writer import CompressionType, Writer
        self.path = pathlib.Path(path)
        if self.path.suffix != '.mcap':
            raise RecordingError(f'recording path must end in .mcap: {self.path}')
        if not self.path.parent.is_dir():
            raise RecordingError(f'directory does not exist: {self.path.parent}')
        try:
            self._file = open(self.path, 'xb')
        except OSError as exc:
            raise RecordingError(f'cannot create {self.path}: {exc.strerror}') from None
        comp = {'zstd': CompressionType.ZSTD, 'lz4': CompressionType.LZ4}.get(compression)
        if comp is None:
            raise RecordingError(f"compression must be 'zstd' or 'lz4', not {compression!r}")
        self._compression = compression
        self._writer = Writer(self._file, compression=comp, chunk_size=4 * 1024 * 1024)
        self._writer.start(profile='ros2', library='bicycle_sim')
        self._topics: Dict[str, Topic] = {}
        self._schemas: Dict[str, int] = {}
        self._counts: Dict[str, int] = {}
        self._first = self._last = None
        self._flush_period = float(flush_period)
        self._clock = clock
        self._queue: 'queue.SimpleQueue' = queue.SimpleQueue()
        self._lock = threading.Lock()
        self._closed = False
        self._error: Optional[BaseException] = None
        for name, data in (metadata or {}).items():
            self._writer.add_metadata(name, {str(k): str(v) for k, v in data.items()})
        self._thread = threading.Thread(target=self._run, name='mcap-recorder', daemon=True)
        self._thread.start()

    def add_topic(self, name, msgtype, qos=None):
        """Register a topic (absolute name) with its message type and offered QoS."""
        with self._lock:
            if name in self._topics:
                return self._topics[name]
            qos = qos or qos_profile()
            if msgtype not in self._schemas:
                self._schemas[msgtype] = self._writer.register_schema(
                    msgtype, 'ros2msg', message_definition(msgtype).encode())
            channel = self._writer.register_channel(
                topic=name, message_encoding='cdr', schema_id=self._schemas[msgtype],
                metadata={'offered_qos_profiles': _yaml([qos]),
                          'topic_type_hash': type_hash(msgtype)})
            topic = Topic(name, msgtype, qos, channel)
            self._topics[name] = topic
            self._counts[name] = 0
            return topic

    def write(self, topic, data, log_time_ns, publish_time_ns=None):
        """Queue one serialised message (bytes) on a registered topic; times in ns."""
        if self._closed:
            raise RecordingError(f'recording {self.path} is closed')
        if topic not in self._topics:
            raise RecordingError(f'topic {topic!r} was not added to the recording')
        self._queue.put((topic, bytes(data), int(log_time_ns),
                         int(log_time_ns if publish_time_ns is None else publish_time_ns)))

    def _run(self):
        last_flush = self._clock()
        while True:
            timeout = max(0.0, self._flush_period - (self._clock() - last_flush))
            try:
                item = self._queue.get(timeout=timeout)
            except queue.Empty:
                item = ()
            try:
                if item is None:
                    return
                if item:
                    self._add(*item)
                if self._clock() - last_flush >= self._flush_period:
                    with self._lock:
                        self._writer.flush()
                    last_flush = self._clock()
            except Exception as exc:   # reported by close(); keep draining the queue
                self._error = exc

    def _add(self, topic, data, log_time, publish_time):
        with self._lock:
            t = self._topics[topic]
            self._counts[topic] += 1
            self._writer.add_message(channel_id=t.channel_id, log_time=log_time,
                                     publish_time=publish_time, sequence=self._counts[topic],
                                     data=data)
            self._first = log_time if self._first is None else min(self._first, log_time)
            self._last = log_time if self._last is None else max(self._last, log_time)

    @property
    def message_counts(self):
        """Messages written so far by topic (not counting those still queued)."""
        with self._lock:
            return dict(self._counts)

    def close(self):
        """Write everything queued, the rosbag2 metadata, the summary; close the file."""
        if self._closed:
            return
        self._closed = True
        self._queue.put(None)
        self._thread.join()
        with self._lock:
            self._writer.add_metadata('rosbag2', {'serialized_metadata':
                                                  self._bag_metadata(), 'ROS_DISTRO': 'jazzy'})
            self._writer.finish()
            self._file.close()
        if self._error is not None:
            raise RecordingError(f'writing {self.path} failed: {self._error}')

    def _bag_metadata(self):
        start = self._first or 0
        duration = (self._last or 0) - start
        count = sum(self._counts.values())
        info = {
            'version': ROSBAG2_VERSION,
            'storage_identifier': 'mcap',
            'duration': {'nanoseconds': duration},
            'starting_time': {'nanoseconds_since_epoch': start},
            'message_count': count,
            'topics_with_message_count': [
                {'topic_metadata': {'name': t.name, 'type': t.msgtype,
                                    'serialization_format': 'cdr',
                                    'offered_qos_profiles': [t.qos],
                                    'type_description_hash': type_hash(t.msgtype)},
                 'message_count': self._counts[t.name]}
                for t in self._topics.values()],
            'compression_format': '',
            'compression_mode': '',
            'relative_file_paths': [self.path.name],
            'files': [{'path': self.path.name,
                       'starting_time': {'nanoseconds_since_epoch': start},
                       'duration': {'nanoseconds': duration}, 'message_count': count}],
            'custom_data': {},
            'ros_distro': 'jazzy',
        }
        return _yaml(info)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
