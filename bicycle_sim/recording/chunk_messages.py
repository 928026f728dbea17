"""Adding many messages to an ``mcap.writer.Writer`` fast (ROS-free).

``Writer.add_message`` costs about 10 us a message in Python (a record object, a builder call
per field); a recording at 100 times real time adds some 60 000 messages a second.
:func:`message_adder` returns a function that adds a list of messages doing exactly what
``Writer.add_message`` does with chunking on and a chunk size the writer never reaches (the
recorder finishes the chunks): the same statistics, chunk times, message indexes and Message
records (opcode, length, channel id, sequence, log time, publish time, data), in one loop,
and message indexes that write their records at once.
It reaches into the Writer's private state of mcap 1.6 (pinned in requirements.txt); when that
state is not there it falls back to ``Writer.add_message``.  ``test/test_fast_messages.py``
checks that both write the same file byte for byte.
"""

from itertools import chain
import struct

from mcap.opcode import Opcode
from mcap.records import MessageIndex

_HEAD = struct.Struct('<BQHIQQ')   # opcode, record length, channel id, sequence, log, publish
_FIXED = _HEAD.size - 9             # record length without the data


class _MessageIndex(MessageIndex):
    """mcap's MessageIndex, its (log time, offset) records written with one ``struct`` call
    (the same bytes; mcap's writes each number with its own call, half of finishing a
    chunk)."""

    def write(self, stream):
        stream.start_record(Opcode.MESSAGE_INDEX)
        stream.write2(self.channel_id)
        stream.write4(len(self.records) * 16)
        stream.write(struct.pack(f'<{2 * len(self.records)}Q', *chain.from_iterable(
            self.records)))
        stream.finish_record()


def message_adder(writer):
    """A function ``add(messages)`` for the Writer: ``messages`` a list of (channel id,
    sequence, log time [ns], publish time [ns], data bytes), in order."""
    stats = getattr(writer, '_Writer__statistics', None)
    chunk = getattr(writer, '_Writer__chunk_builder', None)
    buffer = getattr(getattr(getattr(chunk, 'record_writer', None), '_buffer', None), 'write',
                     None)
    if stats is None or chunk is None or buffer is None or not hasattr(chunk, 'num_messages'):
        def add_each(messages):
            for channel_id, sequence, log_time, publish_time, data in messages:
                writer.add_message(channel_id=channel_id, log_time=log_time, data=data,
                                   publish_time=publish_time, sequence=sequence)
        return add_each

    def add_fast(messages):
        if not messages:
            return
        stream = chunk.record_writer._buffer   # a new BytesIO after every finished chunk
        write, tell = stream.write, stream.tell
        indices, counts, pack = chunk.message_indices, stats.channel_message_counts, _HEAD.pack
        times = [message[2] for message in messages]
        low, high = min(times), max(times)
        # Writer.add_message's statistics and ChunkBuilder.add_message's times, per batch
        stats.message_start_time = (low if stats.message_count == 0
                                    else min(low, stats.message_start_time))
        stats.message_end_time = max(high, stats.message_end_time)
        stats.message_count += len(messages)
        chunk.message_start_time = (low if chunk.num_messages == 0
                                    else min(chunk.message_start_time, low))
        chunk.message_end_time = max(chunk.message_end_time, high)
        chunk.num_messages += len(messages)
        opcode = Opcode.MESSAGE
        for channel_id, sequence, log_time, publish_time, data in messages:
            counts[channel_id] += 1
            index = indices.get(channel_id)
            if index is None:
                index = indices[channel_id] = _MessageIndex(channel_id=channel_id,
                                                            records=[])
            index.records.append((log_time, tell()))
            write(pack(opcode, _FIXED + len(data), channel_id, sequence, log_time, publish_time))
            write(data)
    return add_fast
