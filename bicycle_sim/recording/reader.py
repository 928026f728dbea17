"""Read MCAP files back (ROS-free), complete or not.

:func:`read_mcap` takes complete files and files without a summary, tolerating a truncated
last record (a crashed recording), and says which it was.  It reads the records in file order
(the mcap package's stream reader), so whatever a recorder flushed before a crash is there.
"""

import pathlib
import struct
from typing import Dict, Iterator, List, NamedTuple

from bicycle_sim.errors import RecordingError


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


class _Contents:
    """What the records read so far say; :meth:`add` takes them one by one, in file order."""

    def __init__(self, decode):
        self.schemas, self.channels, self.decoders = {}, {}, {}
        self.topics, self.qos, self.metadata, self.messages = {}, {}, {}, []
        self.profile = ''
        self.complete = False
        self.decoder_factory = None
        if decode:
            from mcap_ros2.decoder import DecoderFactory
            self.decoder_factory = DecoderFactory()

    def add(self, rec):
        from mcap import records as r
        if isinstance(rec, r.Header):
            self.profile = rec.profile
        elif isinstance(rec, r.Schema):
            self.schemas[rec.id] = rec
        elif isinstance(rec, r.Channel):
            self.channels[rec.id] = rec
            schema = self.schemas.get(rec.schema_id)
            self.topics[rec.topic] = schema.name if schema else ''
            self.qos[rec.topic] = rec.metadata.get('offered_qos_profiles', '')
        elif isinstance(rec, r.Metadata):
            self.metadata[rec.name] = dict(rec.metadata)
        elif isinstance(rec, r.Message):
            self._add_message(rec)
        elif isinstance(rec, r.Footer):
            self.complete = True

    def _add_message(self, rec):
        channel = self.channels[rec.channel_id]
        schema = self.schemas[channel.schema_id]
        msg = bytes(rec.data)
        if self.decoder_factory is not None:
            dec = self.decoders.get(schema.id)
            if dec is None:
                dec = self.decoders[schema.id] = self.decoder_factory.decoder_for(
                    channel.message_encoding, schema)
            msg = dec(rec.data)
        self.messages.append(RecordedMessage(channel.topic, schema.name, rec.log_time,
                                             rec.publish_time, msg))


def read_mcap(path, decode=True) -> RecordingContents:
    """Read an MCAP file written by this project (or any ros2-profile MCAP).

    With decode=False the messages are left as their CDR bytes.
    Files without a summary (a crashed recording) are read up to the last complete record;
    ``complete`` is then False and ``note`` says where the file ended.
    """
    from mcap.exceptions import McapError

    path = pathlib.Path(path)
    if not path.is_file():
        raise RecordingError(f'no such file: {path}')
    with open(path, 'rb') as f:
        magic = f.read(8)
    if magic != b'\x89MCAP0\r\n':
        raise RecordingError(f'not an MCAP file: {path}')
    got = _Contents(decode)
    note = 'complete'
    try:
        for rec in _records(path):
            got.add(rec)
    except (McapError, EOFError, ValueError, KeyError, OSError, struct.error) as exc:
        note = f'truncated: read up to the last complete record ({type(exc).__name__})'
    if not got.complete and note == 'complete':
        note = 'truncated: the file ends without a summary'
    got.messages.sort(key=lambda m: m.log_time)
    return RecordingContents(path, got.profile, got.topics, got.qos, got.metadata,
                             got.messages, got.complete, note)
