// Reads an MCAP file with readers ftwire did not write and prints one JSON line:
//   node check_mcap.js FILE
// @mcap/core twice — the indexed reader (summary, chunk and message indexes) and the stream reader
// (every record in order, chunk CRCs checked) —, chunks decompressed by fzstd, every schema parsed
// as ros2msg by @foxglove/rosmsg and every message decoded from CDR by
// @foxglove/rosmsg2-serialization. Output: profile, library, schemas, channels (topic, schema
// name, encodings, metadata keys, message counts of both readers, decode failures), statistics,
// and the first decoded message of each channel. Exit 1 with {"error": …} when a reader refuses.
"use strict";
const fs = require("fs");
const { McapIndexedReader, McapStreamReader } = require("@mcap/core");
const fzstd = require("fzstd");
const { parse } = require("@foxglove/rosmsg");
const { MessageReader } = require("@foxglove/rosmsg2-serialization");

const decompressHandlers = {
  zstd: (buffer, size) => {
    const out = fzstd.decompress(buffer, new Uint8Array(Number(size)));
    return out;
  },
};

function plain(v) {
  // BigInt and typed arrays → JSON-friendly values.
  if (typeof v === "bigint") return Number(v);
  if (ArrayBuffer.isView(v)) return Array.from(v, plain);
  if (Array.isArray(v)) return v.map(plain);
  if (v && typeof v === "object") {
    const o = {};
    for (const [k, x] of Object.entries(v)) o[k] = plain(x);
    return o;
  }
  return v;
}

async function main() {
  const file = process.argv[2];
  const bytes = fs.readFileSync(file);
  const readable = {
    size: async () => BigInt(bytes.length),
    read: async (offset, length) => bytes.subarray(Number(offset), Number(offset + length)),
  };
  const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers });
  const out = {
    profile: reader.header.profile,
    library: reader.header.library,
    schemas: [],
    channels: {},
    statistics: null,
    chunks: reader.chunkIndexes.length,
  };
  const decoders = new Map();
  for (const s of reader.schemasById.values()) {
    out.schemas.push({ id: s.id, name: s.name, encoding: s.encoding });
  }
  for (const c of reader.channelsById.values()) {
    const s = reader.schemasById.get(c.schemaId);
    out.channels[c.topic] = {
      schema: s ? s.name : null,
      schemaEncoding: s ? s.encoding : null,
      messageEncoding: c.messageEncoding,
      metadata: Array.from(c.metadata.keys()),
      indexed: 0,
      streamed: 0,
      decodeFailures: 0,
      first: null,
    };
    if (s && s.encoding === "ros2msg") {
      const defs = parse(new TextDecoder().decode(s.data), { ros2: true });
      decoders.set(c.id, new MessageReader(defs));
    }
  }
  if (reader.statistics) {
    out.statistics = {
      messageCount: Number(reader.statistics.messageCount),
      channelMessageCounts: Object.fromEntries(
        Array.from(reader.statistics.channelMessageCounts, ([k, v]) => [reader.channelsById.get(k).topic, Number(v)])),
    };
  }
  let lastLogTime = -1n;
  out.ordered = true;
  for await (const m of reader.readMessages()) {
    const c = reader.channelsById.get(m.channelId);
    const ch = out.channels[c.topic];
    ch.indexed++;
    if (m.logTime < lastLogTime) out.ordered = false;
    lastLogTime = m.logTime;
    try {
      const msg = decoders.get(m.channelId).readMessage(m.data);
      if (ch.first === null) ch.first = plain(msg);
    } catch (e) {
      ch.decodeFailures++;
      if (!ch.decodeError) ch.decodeError = String(e && e.message ? e.message : e);
    }
  }
  const stream = new McapStreamReader({ decompressHandlers, validateCrcs: true });
  stream.append(bytes);
  const streamChannels = new Map();
  let record;
  let sawFooter = false;
  while ((record = stream.nextRecord())) {
    if (record.type === "Channel") streamChannels.set(record.id, record.topic);
    if (record.type === "Message") out.channels[streamChannels.get(record.channelId)].streamed++;
    if (record.type === "Footer") sawFooter = true;
  }
  out.streamComplete = stream.done() && sawFooter;
  console.log(JSON.stringify(out));
}

main().catch((e) => {
  console.log(JSON.stringify({ error: String(e && e.message ? e.message : e) }));
  process.exit(1);
});
