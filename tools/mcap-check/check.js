#!/usr/bin/env node
// Reads an MCAP file with the reference TypeScript library @mcap/core, twice: with
// McapIndexedReader (footer, summary, chunk indexes, message indexes) and with McapStreamReader
// (every record in file order), both validating CRCs. Prints one JSON object on stdout:
//
//   {"file": ..., "profile": "", "library": "...",
//    "indexed": {"message_count": N, "channels": {TOPIC: CHANNEL}, "statistics": {...}},
//    "stream":  {"message_count": N, "channels": {TOPIC: CHANNEL}}}
//   CHANNEL = {"id", "schema_name", "schema_encoding", "message_encoding", "metadata",
//              "messages", "bytes", "crc32" (of the messages' data, concatenated in order)}
//
// The indexed pass also decodes every message of a cdr channel the way Foxglove does (omgidl:
// @foxglove/omgidl-parser + @foxglove/omgidl-serialization; ros2msg: @foxglove/rosmsg +
// @foxglove/rosmsg2-serialization): its CHANNEL has "decoded" (the
// number of messages decoded) and "last" (the last one, as JSON: typed arrays as arrays,
// 64-bit integers as numbers, NaN and infinities as null).
//
// Exit status 0 if both readers read the file (and every message decoded), 1 (with the error on stderr) otherwise, 2 on
// bad arguments.
//   node check.js FILE.mcap

"use strict";
const fs = require("fs");
const { McapIndexedReader, McapStreamReader } = require("@mcap/core");
const { crc32Init, crc32Update, crc32Final } = require("@foxglove/crc");
const { decoderFor, plain } = require("./decode");

function channelEntry(channel, schema) {
  return {
    id: channel.id,
    schema_name: schema ? schema.name : "",
    schema_encoding: schema ? schema.encoding : "",
    message_encoding: channel.messageEncoding,
    metadata: Object.fromEntries(channel.metadata),
    messages: 0,
    bytes: 0,
    crc: crc32Init(),
  };
}

function addMessage(entry, message) {
  entry.messages += 1;
  entry.bytes += message.data.byteLength;
  entry.crc = crc32Update(entry.crc, message.data);
}

function finish(channels) {
  const out = {};
  for (const [topic, e] of Object.entries(channels)) {
    const { crc, ...rest } = e;
    out[topic] = { ...rest, crc32: crc32Final(crc) };
  }
  return out;
}

async function readIndexed(buffer) {
  const readable = {
    size: async () => BigInt(buffer.byteLength),
    read: async (offset, size) => {
      const start = Number(offset);
      return new Uint8Array(buffer.buffer, buffer.byteOffset + start, Number(size));
    },
  };
  const reader = await McapIndexedReader.Initialize({ readable });
  const channels = {};
  for (const channel of reader.channelsById.values()) {
    channels[channel.topic] = channelEntry(channel, reader.schemasById.get(channel.schemaId));
  }
  const decoders = new Map();  // by channel id
  for (const channel of reader.channelsById.values()) {
    const schema = reader.schemasById.get(channel.schemaId);
    if (!schema || channel.messageEncoding !== "cdr") continue;
    const decoder = decoderFor(schema.encoding, schema.name, new TextDecoder().decode(schema.data));
    if (!decoder) continue;
    decoders.set(channel.id, decoder);
    channels[channel.topic].decoded = 0;
  }
  let count = 0;
  for await (const message of reader.readMessages({ validateCrcs: true })) {
    const channel = reader.channelsById.get(message.channelId);
    const entry = channels[channel.topic];
    addMessage(entry, message);
    const decoder = decoders.get(channel.id);
    if (decoder) {
      try {
        entry.last = plain(decoder.readMessage(message.data));
      } catch (e) {
        throw new Error(`${channel.topic}: message ${message.sequence}: decoding failed: ${e.message}`);
      }
      entry.decoded += 1;
    }
    count += 1;
  }
  const s = reader.statistics;
  return {
    header: reader.header,
    result: {
      message_count: count,
      channels: finish(channels),
      statistics: s && {
        message_count: Number(s.messageCount),
        schema_count: s.schemaCount,
        channel_count: s.channelCount,
        chunk_count: s.chunkCount,
        message_start_time: s.messageStartTime.toString(),
        message_end_time: s.messageEndTime.toString(),
        channel_message_counts: Object.fromEntries(
          [...s.channelMessageCounts].map(([id, n]) => [String(id), Number(n)]),
        ),
      },
    },
  };
}

function readStream(buffer) {
  const reader = new McapStreamReader({ validateCrcs: true });
  reader.append(new Uint8Array(buffer.buffer, buffer.byteOffset, buffer.byteLength));
  const schemas = new Map();
  const byId = new Map();
  const channels = {};
  let count = 0;
  for (let record; (record = reader.nextRecord()); ) {
    if (record.type === "Schema") schemas.set(record.id, record);
    if (record.type === "Channel" && !byId.has(record.id)) {
      byId.set(record.id, record);
      channels[record.topic] = channelEntry(record, schemas.get(record.schemaId));
    }
    if (record.type === "Message") {
      addMessage(channels[byId.get(record.channelId).topic], record);
      count += 1;
    }
  }
  if (!reader.done()) {
    throw new Error(`the stream reader did not reach a valid footer (${reader.bytesRemaining()} bytes left)`);
  }
  return { message_count: count, channels: finish(channels) };
}

async function main() {
  if (process.argv.length !== 3) {
    process.stderr.write("usage: node check.js FILE.mcap\n");
    process.exit(2);
  }
  const file = process.argv[2];
  try {
    const buffer = fs.readFileSync(file);
    const indexed = await readIndexed(buffer);
    const stream = readStream(buffer);
    process.stdout.write(
      JSON.stringify({
        file,
        profile: indexed.header.profile,
        library: indexed.header.library,
        indexed: indexed.result,
        stream,
      }) + "\n",
    );
  } catch (e) {
    process.stderr.write(`mcap-check: ${file}: ${e && e.message ? e.message : e}\n`);
    process.exit(1);
  }
}

main();
