"""Read MCAP files back (ROS-free): complete, crashed or damaged.

:func:`read_mcap` reads the records of the data section in file order, so whatever a recorder
flushed before a crash is there, and says how the file ended.  It checks what the format lets
it check and skips what fails, counting it:

* every chunk's CRC (over its uncompressed records) when the chunk has one: a chunk that fails
  it, or cannot be decompressed, or whose records cannot be parsed, is skipped whole, and its
  messages (counted from the message indexes that follow it) are *damaged*, even those that
  would decode (only its schemas and channels are taken, when nothing else defines them);
* a message that cannot be decoded, or is on an unknown channel, is damaged;
* after a record that cannot be read (a damaged length or opcode) reading resumes at the next
  chunk (found by its record structure), so one bad byte costs at most a chunk;
* the data section's CRC (``DataEnd``) and the summary's CRC (``Footer``) when present: a
  mismatch is reported in ``note``.  The summary is used only for the schemas and channels
  (those of the data section replace them) and the message count, so a damaged summary loses
  nothing.

Messages in an encoding without a decoder (anything but ``cdr`` with ``ros2msg`` schemas) are
kept as bytes; ``encodings`` says which encoding each topic has.
"""

import io
import pathlib
import struct
from typing import Dict, List, NamedTuple
import zlib

from bicycle_sim.errors import RecordingError

MAGIC = b'\x89MCAP0\r\n'
_HEAD = struct.Struct('<BQ')          # record opcode, length
_FOOTER = 1 + 8 + 8 + 8 + 4           # opcode, length, summary start, offsets start, crc
_CHUNK_FIXED = 8 + 8 + 8 + 4          # start, end, uncompressed size, crc
_COMPRESSIONS = (b'', b'zstd', b'lz4')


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
    note: str                       # how the file ended, and what failed its CRC, in words
    damaged: int = 0                # messages skipped: failed CRC, undecodable, unreadable
    damaged_chunks: int = 0         # chunks skipped whole
    encodings: Dict[str, str] = {}  # topic -> message encoding (cdr, json, ...)


def _stream(data):
    from mcap.data_stream import ReadDataStream
    return ReadDataStream(io.BytesIO(data))


def _read_record(opcode, payload):
    """A record from its opcode and payload bytes (None for opcodes this reader skips)."""
    from mcap import records as r
    from mcap.opcode import Opcode
    kinds = {Opcode.HEADER: r.Header, Opcode.SCHEMA: r.Schema, Opcode.CHANNEL: r.Channel,
             Opcode.CHUNK: r.Chunk, Opcode.METADATA: r.Metadata, Opcode.DATA_END: r.DataEnd,
             Opcode.MESSAGE_INDEX: r.MessageIndex, Opcode.FOOTER: r.Footer,
             Opcode.STATISTICS: r.Statistics}
    if opcode == Opcode.MESSAGE:
        return r.Message.read(_stream(payload), len(payload))
    kind = kinds.get(opcode)
    return None if kind is None else kind.read(_stream(payload))


def _known(opcode):
    """Opcodes of the MCAP specification (0x01..0x10) and the user range (0x80..0xff)."""
    return 0x01 <= opcode <= 0x10 or opcode >= 0x80


def _chunk_at(data, p):
    """True if a complete, self-consistent Chunk record starts at offset p."""
    if p + 9 + _CHUNK_FIXED + 4 > len(data) or data[p] != 0x06:
        return False
    length = _HEAD.unpack_from(data, p)[1]
    q = p + 9 + _CHUNK_FIXED
    name_len = struct.unpack_from('<I', data, q)[0]
    if name_len > 4 or q + 4 + name_len + 8 > len(data) or p + 9 + length > len(data):
        return False
    if bytes(data[q + 4:q + 4 + name_len]) not in _COMPRESSIONS:
        return False
    records_len = struct.unpack_from('<Q', data, q + 4 + name_len)[0]
    return length == _CHUNK_FIXED + 4 + name_len + 8 + records_len


def _indexed_before(data, start, end):
    """Messages counted by the chain of MessageIndex records that ends at end (skipped
    bytes from start: a damaged chunk and its indexes), 0 if there is none."""
    p = data.find(b'\x07', start, end)
    while p >= 0:
        q, count = p, 0
        while q + 15 <= end and data[q] == 0x07:
            length = _HEAD.unpack_from(data, q)[1]
            entries = struct.unpack_from('<I', data, q + 11)[0]
            if length != 6 + entries or entries % 16 or q + 9 + length > end:
                break
            count += entries // 16
            q += 9 + length
        if q == end and q > p:
            return count
        p = data.find(b'\x07', p + 1, end)
    return 0


def _next_chunk(data, start):
    """Offset of the next chunk record at or after start, or None."""
    p = data.find(b'\x06', start)
    while p >= 0:
        if _chunk_at(data, p):
            return p
        p = data.find(b'\x06', p + 1)
    return None


def _decompress(chunk):
    if chunk.compression == 'zstd':
        import zstandard
        return zstandard.decompress(chunk.data, chunk.uncompressed_size)
    if chunk.compression == 'lz4':
        import lz4.frame
        return lz4.frame.decompress(chunk.data)
    if chunk.compression == '':
        return chunk.data
    raise RecordingError(f'unsupported chunk compression {chunk.compression!r}')


class _Contents:
    """What the records read so far say; :meth:`add` takes them one by one, in file order."""

    def __init__(self, decode):
        self.schemas, self.channels, self.decoders = {}, {}, {}
        self.topics, self.qos, self.metadata, self.messages = {}, {}, {}, []
        self.encodings = {}
        self.profile = ''
        self.damaged = 0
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
            self.encodings[rec.topic] = rec.message_encoding
        elif isinstance(rec, r.Metadata):
            self.metadata[rec.name] = dict(rec.metadata)
        elif isinstance(rec, r.Message):
            self._add_message(rec)

    def _decoder(self, channel, schema):
        if self.decoder_factory is None or schema is None:
            return None
        if schema.id not in self.decoders:
            try:
                self.decoders[schema.id] = self.decoder_factory.decoder_for(
                    channel.message_encoding, schema)
            except Exception:   # a schema the decoder cannot parse: keep the bytes
                self.decoders[schema.id] = None
        return self.decoders[schema.id]

    def _add_message(self, rec):
        channel = self.channels.get(rec.channel_id)
        if channel is None:
            self.damaged += 1
            return
        schema = self.schemas.get(channel.schema_id)
        msg = bytes(rec.data)
        decoder = self._decoder(channel, schema)
        if decoder is not None:
            try:
                msg = decoder(rec.data)
            except Exception:   # undecodable bytes: damaged, skipped
                self.damaged += 1
                return
        self.messages.append(RecordedMessage(channel.topic, schema.name if schema else '',
                                             rec.log_time, rec.publish_time, msg))


class _Scan:
    """One pass over a file's bytes: the summary (schemas, channels), then the data section."""

    def __init__(self, data, got):
        self.data, self.got = data, got
        self.notes: List[str] = []
        self.damaged_chunks = 0
        self.cut = False                 # the data section ends inside a record
        self.statistics = None           # the summary's message count, when it holds
        self._pending = None             # a damaged chunk: [lost, index entries, passed on]
        self.footer = self._footer()

    def _footer(self):
        """(offset, Footer) of a file that was closed, else None."""
        data = self.data
        pos = len(data) - 8 - _FOOTER
        if pos < 8 or data[-8:] != MAGIC:
            return None
        opcode, length = _HEAD.unpack_from(data, pos)
        if opcode != 0x02 or length != _FOOTER - 9:
            return None
        return pos, _read_record(opcode, data[pos + 9:pos + _FOOTER])

    def summary(self):
        """Take the summary's schemas and channels if its CRC holds; note when it fails."""
        from mcap import records as r
        if self.footer is None or self.footer[1].summary_start == 0:
            return
        pos, footer = self.footer
        start = footer.summary_start
        if not 8 <= start <= pos:
            self.notes.append('the footer is damaged (not used)')
            return
        records, readable = _chunk_records(self.data[start:pos])
        if footer.summary_crc and \
                zlib.crc32(self.data[start:pos + _FOOTER - 4]) != footer.summary_crc:
            self.notes.append('the summary fails its CRC (only its channels are used, where '
                              'the data section does not define them)')
            readable = False
        elif not readable:
            self.notes.append('the summary cannot be read (not used)')
        for rec in records:
            if isinstance(rec, r.Statistics) and readable:
                self.statistics = rec.message_count
            elif isinstance(rec, (r.Schema, r.Channel)):   # replaced by the data section's
                self.got.add(rec)

    def data_section(self):
        """Read the records up to DataEnd, skipping to the next chunk past damage."""
        data, pos, end = self.data, 8, len(self.data)
        while pos < end:
            problem, rec, opcode, length = None, None, 0, 0
            if pos + 9 > end:
                problem = 'cut'
            else:
                opcode, length = _HEAD.unpack_from(data, pos)
                if not _known(opcode):
                    problem = 'damaged'
                elif pos + 9 + length > end:
                    problem = 'cut'
            if problem is None:
                try:
                    rec = _read_record(opcode, data[pos + 9:pos + 9 + length])
                except Exception:   # a damaged record whose length may hold: skip it alone
                    self._end_chunk()
                    self.notes.append(f'unreadable record (opcode {opcode:#04x}) at offset '
                                      f'{pos}: skipped')
                    self.got.damaged += opcode == 0x05   # a message outside chunks
                    if opcode == 0x06:
                        self.damaged_chunks += 1
                        self._pending = [0, 0, 0]
                    pos += 9 + length
                    continue
            if problem is not None:
                self._end_chunk()
                resume = _next_chunk(data, pos + 1)
                if resume is None and problem == 'cut' and self.footer is None:
                    self.cut = True
                    return
                self.notes.append(f'unreadable record at offset {pos}: '
                                  + ('skipped to the next chunk' if resume is not None
                                     else 'the rest of the data section is skipped'))
                if resume is None:
                    return
                self.got.damaged += _indexed_before(data, pos + 1, resume)
                pos = resume
                continue
            if opcode in (0x0F, 0x02):   # DataEnd, Footer: the end of the data section
                self._end_chunk()
                if opcode == 0x0F and rec.data_section_crc and \
                        zlib.crc32(memoryview(data)[:pos]) != rec.data_section_crc:
                    self.notes.append('the data section fails its CRC')
                return
            self._record(rec)
            pos += 9 + length
        self._end_chunk()

    def _record(self, rec):
        from mcap import records as r
        if isinstance(rec, r.MessageIndex):
            if self._pending is not None:
                self._pending[1] += len(rec.records)
            return
        self._end_chunk()
        if isinstance(rec, r.Chunk):
            self._chunk(rec)
        elif rec is not None:
            self.got.add(rec)

    def _chunk(self, chunk):
        """Pass a chunk's records on if it is intact, else count its messages as damaged."""
        from mcap import records as r
        try:
            raw = _decompress(chunk)
        except Exception:   # zstd/lz4 errors: the compressed data is damaged
            raw = None
        if raw is not None and chunk.uncompressed_crc and \
                zlib.crc32(raw) != chunk.uncompressed_crc:
            records, _ = _chunk_records(raw)
            self._pending = [sum(isinstance(x, r.Message) for x in records), 0, 0]
            self._salvage(records)
        elif raw is None:
            self._pending = [0, 0, 0]
        else:   # intact, or without a CRC: pass on what can be read
            records, readable = _chunk_records(raw)
            for rec in records:
                self.got.add(rec)
            if readable:
                return
            self._pending = [0, 0, sum(isinstance(x, r.Message) for x in records)]
        self.damaged_chunks += 1

    def _salvage(self, records):
        """Schemas and channels of a chunk that failed its CRC, where none is known by their
        id (from the summary, or intact chunks): the later, intact messages need them."""
        from mcap import records as r
        for rec in records:
            known = self.got.schemas if isinstance(rec, r.Schema) else self.got.channels
            if isinstance(rec, (r.Schema, r.Channel)) and rec.id not in known:
                self.got.add(rec)

    def _end_chunk(self):
        if self._pending is not None:
            lost, indexed, passed = self._pending
            self.got.damaged += max(lost, indexed - passed)
            self._pending = None


def _chunk_records(raw):
    """(records, readable): the records in raw in order, up to one that cannot be read."""
    records, pos = [], 0
    try:
        while pos + 9 <= len(raw):
            opcode, length = _HEAD.unpack_from(raw, pos)
            if pos + 9 + length > len(raw) or not _known(opcode):
                return records, False
            rec = _read_record(opcode, raw[pos + 9:pos + 9 + length])
            if rec is not None:
                records.append(rec)
            pos += 9 + length
    except Exception:   # a damaged record
        return records, False
    return records, pos == len(raw)


def read_mcap(path, decode=True) -> RecordingContents:
    """Read an MCAP file written by this project (or any ros2-profile MCAP).

    With decode=False the messages are left as their CDR bytes.
    Files without a summary (a crashed recording) are read up to the last complete record;
    ``complete`` is then False and ``note`` says where the file ended.  Damaged chunks and
    messages are skipped and counted (``damaged``, ``damaged_chunks``; see the module
    docstring).
    """
    path = pathlib.Path(path)
    if not path.is_file():
        raise RecordingError(f'no such file: {path}')
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise RecordingError(f'cannot read {path}: {exc.strerror}') from None
    if data[:8] != MAGIC:
        raise RecordingError(f'not an MCAP file: {path}')
    got = _Contents(decode)
    scan = _Scan(data, got)
    scan.summary()
    scan.data_section()
    if scan.statistics is not None:   # what the summary counted and was not read
        got.damaged = max(got.damaged, scan.statistics - len(got.messages))
    notes = []
    if scan.footer is None:
        notes.append('truncated: read up to the last complete record' if scan.cut
                     else 'truncated: the file ends without a summary')
    if got.damaged or scan.damaged_chunks:
        chunks = scan.damaged_chunks
        notes.append(f'{got.damaged} messages damaged, skipped' + (
            f' ({chunks} chunk{"s" * (chunks != 1)} failed its CRC or could not be read)'
            if chunks else ''))
    got.messages.sort(key=lambda m: m.log_time)
    return RecordingContents(path, got.profile, got.topics, got.qos, got.metadata,
                             got.messages, scan.footer is not None,
                             '; '.join(notes + scan.notes) or 'complete', got.damaged,
                             scan.damaged_chunks, got.encodings)
