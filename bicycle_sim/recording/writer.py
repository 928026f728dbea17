"""Record runs to rosbag2-compatible MCAP files and read them back (ROS-free).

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

Reading (:func:`read_mcap`) takes complete files and files without a summary, tolerating a
truncated last record (a crashed recording), and says which it was.
"""

import json
import os
import pathlib
import queue
import re
import struct
import sys
import threading
import time
from typing import Dict, Iterator, List, NamedTuple, Optional
from bicycle_sim.errors import RecordingError

PRIMITIVE_TYPES = frozenset((
    'bool', 'byte', 'char', 'float32', 'float64', 'int8', 'uint8', 'int16', 'uint16',
    'int32', 'uint32', 'int64', 'uint64', 'string', 'wstring'))
DEFINITION_SEPARATOR = '=' * 80
ROSBAG2_VERSION = 9


# --------------------------------------------------------------------------------------------
# message definitions


def interface_share_dirs():
    """Directories that may hold ``<pkg>/msg/<Type>.msg``: sys.prefix/share, AMENT_PREFIX_PATH."""
    dirs = [pathlib.Path(sys.prefix) / 'share']
    for prefix in os.environ.get('AMENT_PREFIX_PATH', '').split(os.pathsep):
        if prefix:
            dirs.append(pathlib.Path(prefix) / 'share')
    return dirs


def _interface_file(msgtype, suffix):
    pkg, kind, name = _split_type(msgtype)
    tried = []
    for share in interface_share_dirs():
        path = share / pkg / kind / f'{name}{suffix}'
        if path.is_file():
            return path
        tried.append(str(path))
    raise RecordingError(f'no {suffix} file for {msgtype}; looked in: {", ".join(tried)}')


def _split_type(msgtype):
    parts = msgtype.split('/')
    if len(parts) == 2:
        return parts[0], 'msg', parts[1]
    if len(parts) == 3:
        return tuple(parts)
    raise RecordingError(f'not a ROS message type name: {msgtype!r} (expected pkg/msg/Type)')


def _field_types(text, package):
    """Full names of the non-primitive field types used in a .msg text."""
    found = []
    for line in text.splitlines():
        line = line.split('#', 1)[0].strip()
        if not line:
            continue
        type_token = line.split()[0]
        if re.match(r'\w+\s*=', line[len(type_token):].strip()):
            continue   # a constant: TYPE NAME=VALUE
        base = type_token.split('[', 1)[0].split('<=', 1)[0]
        if base in PRIMITIVE_TYPES:
            continue
        if '/' not in base:
            base = f'{package}/{base}'
        pkg, _, name = _split_type(base)
        found.append(f'{pkg}/msg/{name}')
    return found


def message_definition(msgtype):
    """The complete ``ros2msg`` definition of msgtype (rosbag2's layout), from .msg files."""
    pkg, kind, name = _split_type(msgtype)
    root = f'{pkg}/{kind}/{name}'
    text = _interface_file(root, '.msg').read_text()
    parts = [text.rstrip('\n')]
    seen = {root}
    pending = _field_types(text, pkg)
    while pending:
        dep = pending.pop(0)
        if dep in seen:
            continue
        seen.add(dep)
        dep_text = _interface_file(dep, '.msg').read_text()
        parts += [DEFINITION_SEPARATOR, f'MSG: {dep}', dep_text.rstrip('\n')]
        pending += _field_types(dep_text, dep.split('/')[0])
    return '\n'.join(parts) + '\n'


def type_hash(msgtype):
    """The RIHS01 type description hash of msgtype from its .json file, or '' if unknown."""
    try:
        data = json.loads(_interface_file(msgtype, '.json').read_text())
    except (RecordingError, ValueError):
        return ''
    pkg, kind, name = _split_type(msgtype)
    for entry in data.get('type_hashes', []):
        if entry.get('type_name') == f'{pkg}/{kind}/{name}':
            return entry.get('hash_string', '')
    return ''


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


# --------------------------------------------------------------------------------------------
# reading


class RecordedMessage(NamedTuple):
    """One message read back: topic, type, times [ns] and the decoded message (or CDR bytes)."""

    topic: str
    msgtype: str
    log_time: int
    publish_time: int
    message: object


class RecordingContents(NamedTuple):
    """Everything read from an MCAP file."""

    path: pathlib.Path
    profile: str
    topics: Dict[str, str]          # topic -> message type
    qos: Dict[str, str]             # topic -> offered_qos_profiles YAML
    metadata: Dict[str, Dict[str, str]]
    messages: List[RecordedMessage]
    complete: bool                  # the file has its footer (it was closed properly)
    note: str                       # how the file ended, in words


def _records(path) -> Iterator:
    from mcap.stream_reader import StreamReader
    with open(path, 'rb') as f:
        reader = StreamReader(f, skip_magic=False, emit_chunks=False)
        yield from reader.records


def read_mcap(path, decode=True) -> RecordingContents:
    """Read an MCAP file written by this project (or any ros2-profile MCAP).

    With decode=False the messages are left as their CDR bytes.
    Files without a summary (a crashed recording) are read up to the last complete record;
    ``complete`` is then False and ``note`` says where the file ended.
    """
    from mcap import records as r
    from mcap.exceptions import McapError

    path = pathlib.Path(path)
    if not path.is_file():
        raise RecordingError(f'no such file: {path}')
    with open(path, 'rb') as f:
        magic = f.read(8)
    if magic != b'\x89MCAP0\r\n':
        raise RecordingError(f'not an MCAP file: {path}')
    decoders = {}
    schemas, channels = {}, {}
    topics, qos, metadata, messages = {}, {}, {}, []
    profile = ''
    complete = False
    note = 'complete'
    decoder_factory = None
    if decode:
        from mcap_ros2.decoder import DecoderFactory
        decoder_factory = DecoderFactory()
    try:
        for rec in _records(path):
            if isinstance(rec, r.Header):
                profile = rec.profile
            elif isinstance(rec, r.Schema):
                schemas[rec.id] = rec
            elif isinstance(rec, r.Channel):
                channels[rec.id] = rec
                schema = schemas.get(rec.schema_id)
                topics[rec.topic] = schema.name if schema else ''
                qos[rec.topic] = rec.metadata.get('offered_qos_profiles', '')
            elif isinstance(rec, r.Metadata):
                metadata[rec.name] = dict(rec.metadata)
            elif isinstance(rec, r.Message):
                channel = channels[rec.channel_id]
                schema = schemas[channel.schema_id]
                msg = bytes(rec.data)
                if decode:
                    dec = decoders.get(schema.id)
                    if dec is None:
                        dec = decoders[schema.id] = decoder_factory.decoder_for(
                            channel.message_encoding, schema)
                    msg = dec(rec.data)
                messages.append(RecordedMessage(channel.topic, schema.name, rec.log_time,
                                                rec.publish_time, msg))
            elif isinstance(rec, r.Footer):
                complete = True
    except (McapError, EOFError, ValueError, KeyError, OSError, struct.error) as exc:
        note = f'truncated: read up to the last complete record ({type(exc).__name__})'
    if not complete and note == 'complete':
        note = 'truncated: the file ends without a summary'
    messages.sort(key=lambda m: m.log_time)
    return RecordingContents(path, profile, topics, qos, metadata, messages, complete, note)
