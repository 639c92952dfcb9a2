// Reads an MCAP file with the format's reference TypeScript reader (@mcap/core), twice: as a
// stream (every record, CRCs checked) and indexed (summary, statistics, messages through the
// chunk indexes), and decodes every CDR message of a channel with an "omgidl" schema as Foxglove
// does (@foxglove/omgidl-parser, @foxglove/omgidl-serialization); JSON messages are parsed.
// Prints what it found as one JSON object on stdout; exits 1 on any error.
// Usage: node read_mcap.cjs FILE   (NODE_PATH: the node_modules holding those packages)
"use strict";
const fs = require("fs");
const { McapStreamReader, McapIndexedReader } = require("@mcap/core");
const { parseIDL } = require("@foxglove/omgidl-parser");
const { MessageReader } = require("@foxglove/omgidl-serialization");

// BigInt fields (64-bit integers) as strings, typed arrays as plain arrays.
const plain = (v) =>
  JSON.parse(JSON.stringify(v, (k, x) => (typeof x === "bigint" ? x.toString() : ArrayBuffer.isView(x) ? Array.from(x) : x)));

const text = (bytes) => Buffer.from(bytes).toString("base64");

async function main(path) {
  const file = fs.readFileSync(path);
  const out = { header: null, schemas: [], channels: [], messages: [], records: {} };
  const stream = new McapStreamReader({ validateCrcs: true });
  stream.append(file);
  const schemas = new Map(), decoders = new Map();
  let summary = false;  // past the data end: the summary repeats schemas and channels
  for (let r; (r = stream.nextRecord()); ) {
    out.records[r.type] = (out.records[r.type] || 0) + 1;
    if (r.type === "DataEnd") summary = true;
    if (summary) continue;
    if (r.type === "Header") out.header = { profile: r.profile, library: r.library };
    if (r.type === "Schema") {
      out.schemas.push({ id: r.id, name: r.name, encoding: r.encoding, data: text(r.data) });
      schemas.set(r.id, r);
    }
    if (r.type === "Channel") {
      const schema = schemas.get(r.schemaId);
      if (r.messageEncoding === "cdr" && schema && schema.encoding === "omgidl")
        decoders.set(r.id, new MessageReader(schema.name, parseIDL(Buffer.from(schema.data).toString("utf8"))));
      if (r.messageEncoding === "json") decoders.set(r.id, { readMessage: (b) => JSON.parse(Buffer.from(b).toString("utf8")) });
    }
    if (r.type === "Channel")
      out.channels.push({ id: r.id, schemaId: r.schemaId, topic: r.topic, messageEncoding: r.messageEncoding,
                          metadata: Object.fromEntries(r.metadata) });
    if (r.type === "Message") {
      const decoder = decoders.get(r.channelId);
      out.messages.push({ channel: r.channelId, sequence: r.sequence, logTime: r.logTime.toString(),
                          publishTime: r.publishTime.toString(), data: text(r.data),
                          decoded: decoder ? plain(decoder.readMessage(r.data)) : null });
    }
  }
  if (!stream.done()) throw new Error("the stream reader did not reach the end of the file");

  const readable = {
    size: async () => BigInt(file.length),
    read: async (offset, size) => new Uint8Array(file.buffer, file.byteOffset + Number(offset), Number(size)),
  };
  const indexed = await McapIndexedReader.Initialize({ readable });
  const messages = [];
  for await (const m of indexed.readMessages({ validateCrcs: true }))
    messages.push({ channel: m.channelId, sequence: m.sequence, logTime: m.logTime.toString(), data: text(m.data) });
  const s = indexed.statistics;
  out.indexed = {
    chunks: indexed.chunkIndexes.length,
    topics: [...indexed.channelsById.values()].map((c) => c.topic),
    messageCount: s ? s.messageCount.toString() : null,
    messageStartTime: s ? s.messageStartTime.toString() : null,
    messageEndTime: s ? s.messageEndTime.toString() : null,
    channelMessageCounts: s ? Object.fromEntries([...s.channelMessageCounts].map(([k, v]) => [k, v.toString()])) : null,
    messages,
  };
  process.stdout.write(JSON.stringify(out));
}

main(process.argv[2]).catch((e) => {
  process.stderr.write(`read_mcap: ${e.message}\n`);
  process.exit(1);
});
