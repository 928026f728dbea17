"""Record runs to rosbag2-compatible MCAP files (ROS-free).

Writing (:class:`McapRecorder`) follows rosbag2's MCAP storage plugin (Jazzy):

* header profile ``ros2``; one schema per message type with encoding ``ros2msg`` whose data is
  the complete message definition byte for byte as rosbag2 writes it (the type's ``.msg``
  file, then, depth first, for every nested type once: a newline, a line of 80 ``=``, the
  line ``MSG: `` and the type as the field spells it, e.g. ``std_msgs/Header``, and its
  ``.msg`` file, see :func:`message_definition`);
* channels with message encoding ``cdr`` and metadata ``offered_qos_profiles`` (rosbag2's
  YAML, version 9 form) and ``topic_type_hash`` (RIHS01);
* messages are CDR bytes as ``rclpy.serialization.serialize_message`` gives them, with log
  time = receive/record time and publish time = the message's stamp, in integer nanoseconds;
* zstd-compressed chunks with CRCs (and the data section's CRC), finished and flushed to the
  file at least every ``flush_period`` seconds of wall clock and, with ``flush_every_ns``,
  every that much log time (so after a SIGKILL everything older than about that is on disk,
  however fast the caller records), a summary with
  statistics and indexes at :meth:`McapRecorder.close`, and the ``rosbag2`` metadata record
  (``serialized_metadata``: the bag's metadata.yaml text) that lets ``ros2 bag info`` and
  ``ros2 bag play`` take the bare file.

Writes go through a queue to a writer thread, so recording costs the caller only a queue put;
the writer thread takes what is queued in batches and adds them with
:func:`bicycle_sim.recording.chunk_messages.message_adder` (mcap's records, fast).
A write that fails (disk full, file size limit) makes the recorder *failed*: the first failure
calls ``on_error`` once (from the writer thread), every later message is dropped, the file keeps
the chunks flushed before the failure (readable; no summary is attempted), and :meth:`close`
raises RecordingError ``writing PATH failed after N messages: REASON`` (N: the messages on disk).

The message definitions come from :mod:`bicycle_sim.recording.definitions`; reading back is
:func:`bicycle_sim.recording.reader.read_mcap`.
"""

import pathlib
import queue
import threading
import time
from typing import Dict, NamedTuple, Optional

from bicycle_sim.errors import RecordingError
from bicycle_sim.recording.chunk_messages import message_adder
from bicycle_sim.recording.definitions import message_definition, type_hash

ROSBAG2_VERSION = 9
#: Bytes of messages after which the chunk in progress is finished.
CHUNK_SIZE = 4 * 1024 * 1024
#: Most messages the writer thread takes from the queue at once.
BATCH = 1000
#: After a batch the writer thread sleeps this long [s] (wall clock) before it looks again:
#: a fast caller's messages gather meanwhile, instead of each waking the thread.
PAUSE = 0.0005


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
    flush_every_ns : log time [ns] or None; the chunk is also finished and flushed when a
        message's log time reaches the next multiple of this, and :meth:`write` waits (at most
        once a period) until the writer thread has flushed everything older than one period,
        so a kill loses at most about one period of log time however fast the caller runs
        (headless runs; log times must not decrease).
    compression : 'zstd', 'lz4' or 'none'.
    on_error : called once with the exception when writing first fails (writer thread).
    """

    def __init__(self, path, metadata=None, flush_period=1.0, compression='zstd',
                 clock=time.monotonic, flush_every_ns=None, on_error=None):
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
        comp = {'zstd': CompressionType.ZSTD, 'lz4': CompressionType.LZ4,
                'none': CompressionType.NONE}.get(compression)
        if comp is None:
            self._file.close()
            raise RecordingError(
                f"compression must be 'zstd', 'lz4' or 'none', not {compression!r}")
        self._compression = compression
        # Chunks are finished here (CHUNK_SIZE, flushes), so the count on disk is known.
        self._writer = Writer(self._file, compression=comp, chunk_size=2 ** 62,
                              enable_data_crcs=True)
        self._add_messages = message_adder(self._writer)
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
        self.on_error = on_error
        self._flush_every = None if flush_every_ns is None else int(flush_every_ns)
        self._boundary = None          # next log time at which the chunk is finished
        self._flushed_log = None       # log time before which everything written is on disk
        self._flushed = threading.Condition()
        self._on_disk = 0              # messages flushed to the file
        self._unflushed = 0            # bytes of messages in the chunk in progress
        try:
            self._writer.start(profile='ros2', library='bicycle_sim')
            for name, data in (metadata or {}).items():
                self._writer.add_metadata(name, {str(k): str(v) for k, v in data.items()})
            self._file.flush()
        except OSError as exc:
            try:
                self._file.close()
            except OSError:
                pass
            raise RecordingError(f'cannot write {self.path}: {exc.strerror}') from None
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
        """Queue one serialised message (bytes) on a registered topic; times in ns.

        Once the recorder has failed, messages are dropped (the caller goes on).
        """
        if self._closed:
            raise RecordingError(f'recording {self.path} is closed')
        if topic not in self._topics:
            raise RecordingError(f'topic {topic!r} was not added to the recording')
        if self._error is not None:
            return
        log_time = int(log_time_ns)
        self._queue.put((topic, data if data.__class__ is bytes else bytes(data), log_time,
                         log_time if publish_time_ns is None else int(publish_time_ns)))
        if self._flush_every is not None:
            self._wait_flushed(log_time - self._flush_every)

    def _wait_flushed(self, log_time):
        """Wait until everything queued before log_time is on disk (or the recorder failed)."""
        flushed = self._flushed_log
        if flushed is not None and flushed >= log_time:
            return   # nothing to wait for (it only grows): no lock
        with self._flushed:
            if self._flushed_log is None:   # the first message: nothing older to wait for
                self._flushed_log = log_time + self._flush_every
            while self._flushed_log < log_time and self._error is None:
                self._flushed.wait(0.1)
                if not self._thread.is_alive():
                    return

    @property
    def failed(self):
        """True once a write to the file has failed (see :attr:`error`)."""
        return self._error is not None

    @property
    def error(self):
        """The first exception writing the file raised, or None."""
        return self._error

    @property
    def messages_on_disk(self):
        """Messages flushed to the file so far (after a failure: all the file keeps)."""
        return self._on_disk

    def error_text(self):
        """``writing PATH failed after N messages: REASON`` (None while all is well)."""
        exc = self._error
        if exc is None:
            return None
        reason = getattr(exc, 'strerror', None) or str(exc) or type(exc).__name__
        return f'writing {self.path} failed after {self._on_disk} messages: {reason}'

    def _run(self):
        last_flush = self._clock()
        while True:
            timeout = max(0.0, self._flush_period - (self._clock() - last_flush))
            items = self._take(timeout)
            done = None in items
            if done:
                items = items[:items.index(None)]
            if self._error is None:
                try:
                    if items:
                        self._add_all(items)
                    if self._clock() - last_flush >= self._flush_period:
                        self._flush()
                        last_flush = self._clock()
                except Exception as exc:   # noqa: B902 - disk full, size limit, ...
                    self._fail(exc)
            # else failed: drain the queue, write nothing more
            if done:
                return
            if items:
                time.sleep(PAUSE)

    def _take(self, timeout):
        """What is queued (waiting at most ``timeout`` [s] for the first), up to BATCH."""
        get = self._queue.get_nowait
        try:
            items = [self._queue.get(timeout=timeout)]
        except queue.Empty:
            return []
        try:
            while len(items) < BATCH and items[-1] is not None:
                items.append(get())
        except queue.Empty:
            pass
        return items

    def _fail(self, exc):
        if self._error is not None:
            return
        try:
            self._file.flush()   # what the disk still takes
        except OSError:
            pass
        self._on_disk = self._count_on_disk()
        with self._flushed:
            self._error = exc
            self._flushed.notify_all()
        if self.on_error is not None:
            try:
                self.on_error(exc)
            except Exception:   # noqa: B902 - the callback's problem, not the recording's
                pass

    def _flush(self, log_time=None):
        """Finish the chunk in progress and flush the file; log_time: all before it is out."""
        with self._lock:
            self._writer.flush()
            self._on_disk = sum(self._counts.values())
            self._unflushed = 0
        if log_time is not None:
            with self._flushed:
                self._flushed_log = max(self._flushed_log or log_time, log_time)
                self._flushed.notify_all()

    def _add_all(self, items):
        """Add queued (topic, data, log time, publish time) in order; finish the chunk at the
        flush boundaries of log time and at CHUNK_SIZE."""
        every, start = self._flush_every, 0
        size = self._unflushed
        for i, (_, data, log_time, _) in enumerate(items):
            if every is not None and (self._boundary is None or log_time >= self._boundary):
                if self._boundary is not None:
                    self._add_messages_of(items[start:i])
                    start = i
                    self._flush(log_time)
                    size = 0
                self._boundary = (log_time // every + 1) * every
            size += len(data)
            if size >= CHUNK_SIZE:
                self._add_messages_of(items[start:i + 1])
                start = i + 1
                self._flush()
                size = 0
        self._add_messages_of(items[start:])

    def _add_messages_of(self, items):
        if not items:
            return
        with self._lock:
            topics, counts = self._topics, self._counts
            batch = []
            for topic, data, log_time, publish_time in items:
                count = counts[topic] = counts[topic] + 1
                batch.append((topics[topic].channel_id, count, log_time, publish_time, data))
            self._add_messages(batch)
            self._unflushed += sum(len(item[1]) for item in items)
            low, high = min(item[2] for item in items), max(item[2] for item in items)
            self._first = low if self._first is None else min(self._first, low)
            self._last = high if self._last is None else max(self._last, high)

    @property
    def message_counts(self):
        """Messages written so far by topic (not counting those still queued)."""
        with self._lock:
            return dict(self._counts)

    def close(self):
        """Write everything queued, the rosbag2 metadata, the summary; close the file.

        RecordingError (:meth:`error_text`) if writing failed, now or before; the file then
        keeps what was flushed before the failure.
        """
        if self._closed:
            return
        self._closed = True
        self._queue.put(None)
        self._thread.join()
        if self._error is None:
            try:
                self._flush()
                with self._lock:
                    self._writer.add_metadata('rosbag2', {
                        'serialized_metadata': self._bag_metadata(), 'ROS_DISTRO': 'jazzy'})
                    self._writer.finish()
                    self._file.close()
            except Exception as exc:   # noqa: B902 - disk full at the end
                self._fail(exc)
        if self._error is not None:
            try:
                self._file.close()
            except OSError:
                pass   # the buffered bytes cannot be written either
            self._on_disk = self._count_on_disk()
            raise RecordingError(self.error_text())

    def _count_on_disk(self):
        """The messages the file holds, readable (read back: a chunk may be whole on disk
        although the write of its indexes failed)."""
        from bicycle_sim.recording.reader import read_mcap
        try:
            return len(read_mcap(self.path, decode=False).messages)
        except RecordingError:
            return 0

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
