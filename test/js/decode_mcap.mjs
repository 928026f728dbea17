#!/usr/bin/env node
// Decode an MCAP recording with the Foxglove app's own libraries; print one JSON line a message.
//
//   node decode_mcap.mjs FILE [--mode indexed|stream]
//
// indexed (the default): McapIndexedReader (@mcap/core) over a file handle, messages in log
// time order, CRCs checked.  stream: McapStreamReader over the file's bytes, appended in
// pieces, records in file order; the file must end with a valid footer.  Chunks are
// decompressed with @mcap/support's handlers.  Every channel must have a ros2msg schema, parsed
// with @foxglove/rosmsg (ros2 mode), and cdr messages, decoded with
// @foxglove/rosmsg2-serialization's MessageReader.
//
// Output, one JSON object a line: {"topic", "schema", "logTime", "publishTime" (nanoseconds,
// decimal strings), "bytes" (CDR size), "decodedBytes" (what the reader consumed), "message"},
// then {"end": {"mode", "messages", "statisticsMessageCount", "topics"}}.  In the message,
// bigints are decimal strings, typed arrays are arrays, and the numbers JSON cannot hold are
// {"$float": "nan" | "inf" | "-inf" | "-0"}; other numbers are printed with full round-trip
// precision.  Any failure: a one-line error on stderr and exit code 1 (2 for a usage error).

import { open } from 'node:fs/promises';

import { parse } from '@foxglove/rosmsg';
import { MessageReader } from '@foxglove/rosmsg2-serialization';
import { McapIndexedReader, McapStreamReader } from '@mcap/core';
import { loadDecompressHandlers } from '@mcap/support';

const USAGE = 'usage: node decode_mcap.mjs FILE [--mode indexed|stream]';
const STREAM_PIECE = 64 * 1024;

class UsageError extends Error {}

function parseArgs(argv) {
  let file;
  let mode = 'indexed';
  for (let i = 0; i < argv.length; i++) {
    const arg = argv[i];
    if (arg === '--mode') {
      mode = argv[++i];
      if (mode === undefined) {
        throw new UsageError('--mode needs a value');
      }
      if (mode !== 'indexed' && mode !== 'stream') {
        throw new UsageError(`--mode must be indexed or stream, not ${mode}`);
      }
    } else if (arg.startsWith('-') || file !== undefined) {
      throw new UsageError(`unexpected argument ${arg}`);
    } else {
      file = arg;
    }
  }
  if (file === undefined) {
    throw new UsageError('no FILE given');
  }
  return { file, mode };
}

/** An @mcap/core IReadable over a node file handle. */
class FileHandleReadable {
  #handle;
  #size;

  constructor(handle, size) {
    this.#handle = handle;
    this.#size = size;
  }

  async size() {
    return this.#size;
  }

  async read(offset, size) {
    if (offset + size > this.#size) {
      throw new Error(`read of ${size} bytes at ${offset} is past the end (${this.#size})`);
    }
    const buffer = new Uint8Array(Number(size));
    let done = 0;
    while (done < buffer.length) {
      const { bytesRead } = await this.#handle.read(
        buffer, done, buffer.length - done, Number(offset) + done);
      if (bytesRead === 0) {
        throw new Error(`unexpected end of file at ${Number(offset) + done}`);
      }
      done += bytesRead;
    }
    return buffer;
  }
}

/** A JSON-safe copy of a decoded value. */
function plain(value) {
  if (typeof value === 'bigint') {
    return value.toString();
  }
  if (typeof value === 'number') {
    if (Number.isNaN(value)) {
      return { $float: 'nan' };
    }
    if (value === Infinity || value === -Infinity) {
      return { $float: value > 0 ? 'inf' : '-inf' };
    }
    return Object.is(value, -0) ? { $float: '-0' } : value;
  }
  if (ArrayBuffer.isView(value)) {
    return Array.from(value, plain);
  }
  if (Array.isArray(value)) {
    return value.map(plain);
  }
  if (value !== null && typeof value === 'object') {
    return Object.fromEntries(Object.entries(value).map(([k, v]) => [k, plain(v)]));
  }
  if (value === undefined) {
    throw new Error('a decoded field is undefined');
  }
  return value;
}

/** Decodes the messages of the channels it is told about. */
class Decoder {
  #schemas = new Map();
  #channels = new Map();
  #readers = new Map();   // schema id -> MessageReader
  count = 0;
  topics = {};

  addSchema(schema) {
    this.#schemas.set(schema.id, schema);
  }

  addChannel(channel) {
    const schema = this.#schemas.get(channel.schemaId);
    if (schema === undefined) {
      throw new Error(`channel ${channel.topic} has unknown schema id ${channel.schemaId}`);
    }
    if (schema.encoding !== 'ros2msg' || channel.messageEncoding !== 'cdr') {
      throw new Error(`channel ${channel.topic}: schema encoding ${schema.encoding}, message ` +
        `encoding ${channel.messageEncoding} (expected ros2msg, cdr)`);
    }
    if (!this.#readers.has(schema.id)) {
      let definitions;
      try {
        const text = new TextDecoder('utf-8', { fatal: true }).decode(schema.data);
        definitions = parse(text, { ros2: true });
      } catch (err) {
        throw new Error(`schema ${schema.name} does not parse: ${err.message}`);
      }
      this.#readers.set(schema.id, new MessageReader(definitions));
    }
    this.#channels.set(channel.id, channel);
  }

  decode(message) {
    const channel = this.#channels.get(message.channelId);
    if (channel === undefined) {
      throw new Error(`message on unknown channel id ${message.channelId}`);
    }
    const schema = this.#schemas.get(channel.schemaId);
    const reader = this.#readers.get(schema.id);
    let decoded;
    try {
      decoded = plain(reader.readMessage(message.data));
    } catch (err) {
      throw new Error(`${channel.topic} message at log time ${message.logTime} (${schema.name}) ` +
        `does not decode: ${err.message}`);
    }
    this.count += 1;
    this.topics[channel.topic] = (this.topics[channel.topic] ?? 0) + 1;
    return JSON.stringify({
      topic: channel.topic,
      schema: schema.name,
      logTime: message.logTime.toString(),
      publishTime: message.publishTime.toString(),
      bytes: message.data.byteLength,
      decodedBytes: reader.lastReadByteLength(),
      message: decoded,
    });
  }
}

function emit(line) {
  process.stdout.write(line + '\n');
}

async function readIndexed(file, decompressHandlers, decoder) {
  const handle = await open(file, 'r');
  try {
    const { size } = await handle.stat();
    const reader = await McapIndexedReader.Initialize({
      readable: new FileHandleReadable(handle, BigInt(size)),
      decompressHandlers,
    });
    for (const schema of reader.schemasById.values()) {
      decoder.addSchema(schema);
    }
    for (const channel of reader.channelsById.values()) {
      decoder.addChannel(channel);
    }
    for await (const message of reader.readMessages({ validateCrcs: true })) {
      emit(decoder.decode(message));
    }
    return reader.statistics?.messageCount;
  } finally {
    await handle.close();
  }
}

async function readStream(file, decompressHandlers, decoder) {
  const handle = await open(file, 'r');
  let bytes;
  try {
    bytes = await handle.readFile();
  } finally {
    await handle.close();
  }
  const reader = new McapStreamReader({ decompressHandlers, validateCrcs: true });
  let statistics;
  for (let offset = 0; offset < bytes.length || offset === 0; offset += STREAM_PIECE) {
    reader.append(bytes.subarray(offset, offset + STREAM_PIECE));
    for (let record; (record = reader.nextRecord()) !== undefined;) {
      if (record.type === 'Schema') {
        decoder.addSchema(record);
      } else if (record.type === 'Channel') {
        decoder.addChannel(record);
      } else if (record.type === 'Message') {
        emit(decoder.decode(record));
      } else if (record.type === 'Statistics') {
        statistics = record.messageCount;
      }
    }
  }
  if (!reader.done()) {
    throw new Error(`${file} is not a complete MCAP file (${reader.bytesRemaining()} bytes ` +
      'left unparsed, no footer)');
  }
  return statistics;
}

async function main() {
  const { file, mode } = parseArgs(process.argv.slice(2));
  const decompressHandlers = await loadDecompressHandlers();
  const decoder = new Decoder();
  const read = mode === 'indexed' ? readIndexed : readStream;
  const statistics = await read(file, decompressHandlers, decoder);
  emit(JSON.stringify({
    end: {
      mode,
      messages: decoder.count,
      statisticsMessageCount: statistics === undefined ? null : statistics.toString(),
      topics: decoder.topics,
    },
  }));
}

process.stdout.on('error', (err) => {   // e.g. EPIPE: the reader went away
  process.stderr.write(`decode_mcap: cannot write the output: ${err.message}\n`);
  process.exit(1);
});

main().catch((err) => {
  const usage = err instanceof UsageError;
  const text = String(err?.message ?? err).replace(/\s*\n\s*/g, ' ');
  process.stderr.write(`decode_mcap: ${text}${usage ? ` (${USAGE})` : ''}\n`);
  process.exitCode = usage ? 2 : 1;
});
