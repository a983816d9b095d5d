// Decode every message of an MCAP bag with Foxglove's own libraries, as Foxglove does:
// @mcap/core reads the records (CRCs checked, zstd/lz4 chunks via @mcap/support),
// @foxglove/rosmsg parses each ros2msg schema (ros2: true), @foxglove/ros2idl-parser each
// ros2idl one (as Foxglove's channel parser does: the first struct is the root), and
// @foxglove/rosmsg2-serialization decodes each CDR payload. No fix-ups.
// Usage: node foxglove_decode.mjs BAG.mcap [TOPIC ...]   (prints one JSON object on stdout:
// per topic the decoded and failed counts and the first error; for each TOPIC named, its last
// decoded message).
import { readFileSync } from "node:fs";
import { McapStreamReader } from "@mcap/core";
import { loadDecompressHandlers } from "@mcap/support";
import { parse } from "@foxglove/rosmsg";
import { parseRos2idl } from "@foxglove/ros2idl-parser";
import { MessageReader } from "@foxglove/rosmsg2-serialization";

const [path, ...show] = process.argv.slice(2);
const reader = new McapStreamReader({
  decompressHandlers: await loadDecompressHandlers(),
  validateCrcs: true,
});
reader.append(readFileSync(path));
const schemas = new Map();
const channels = new Map();
const topics = {};
const last = {};
const text = new TextDecoder();
let profile = null;
for (let rec; (rec = reader.nextRecord()); ) {
  if (rec.type === "Header") {
    profile = rec.profile;
  } else if (rec.type === "Schema") {
    schemas.set(rec.id, rec);
  } else if (rec.type === "Channel") {
    const schema = schemas.get(rec.schemaId);
    let decoder;
    try {
      if (!schema) throw new Error(`no schema ${rec.schemaId}`);
      if (rec.messageEncoding !== "cdr") throw new Error(`message encoding ${rec.messageEncoding}`);
      const definition = text.decode(schema.data);
      if (schema.encoding === "ros2msg") {
        decoder = new MessageReader(parse(definition, { ros2: true }));
      } else if (schema.encoding === "ros2idl") {
        decoder = new MessageReader(parseRos2idl(definition));
      } else {
        throw new Error(`schema encoding ${schema.encoding}`);
      }
    } catch (e) {
      decoder = e instanceof Error ? e : new Error(String(e));
    }
    channels.set(rec.id, { topic: rec.topic, type: schema?.name, decoder });
    topics[rec.topic] ??= { type: schema?.name, decoded: 0, failed: 0, error: null };
  } else if (rec.type === "Message") {
    const ch = channels.get(rec.channelId);
    const t = topics[ch.topic];
    try {
      if (ch.decoder instanceof Error) throw ch.decoder;
      const m = ch.decoder.readMessage(rec.data);
      t.decoded += 1;
      if (show.includes(ch.topic)) last[ch.topic] = m;
    } catch (e) {
      t.failed += 1;
      t.error ??= String(e && e.message ? e.message : e);
    }
  }
}
// JSON has no NaN or infinity: a float that is not finite is written as Python's repr of it, as
// tests/python/node_record_check.py does ("nan", "inf", "-inf").
const finite = (v) => (Number.isNaN(v) ? "nan" : v === Infinity ? "inf" : v === -Infinity ? "-inf" : v);
const replacer = (_k, v) =>
  typeof v === "bigint" ? Number(v) : ArrayBuffer.isView(v) ? Array.from(v, finite) : finite(v);
console.log(JSON.stringify({ profile, complete: reader.done(), topics, last }, replacer));
