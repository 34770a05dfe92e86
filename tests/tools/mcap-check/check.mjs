#!/usr/bin/env node
// Checks that a comap MCAP log works with the standard tooling: opens FILE with @mcap/core's
// indexed reader (which trusts the summary: Footer, ChunkIndex, MessageIndex, Statistics),
// reads every message with chunk CRCs validated, and decodes each one as CDR with the channel's
// embedded omgidl schema (@foxglove/omgidl-parser + @foxglove/omgidl-serialization).
//
// Prints one JSON object:
//   {channels: [{topic, schema, message_encoding, count, first}], messages, decoded_ok, errors}
// where `first` is the first decoded message of the channel. Exits 1 on any failure.
import { open } from "node:fs/promises";

import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";
import { McapIndexedReader } from "@mcap/core";
import { decompress } from "fzstd";

const path = process.argv[2];
if (!path) {
  process.stderr.write("usage: check.mjs FILE.mcap\n");
  process.exit(2);
}

// The IReadable @mcap/core wants: random access by (offset, length).
async function openReadable(file) {
  const handle = await open(file, "r");
  const { size } = await handle.stat();
  return {
    handle,
    size: async () => BigInt(size),
    read: async (offset, length) => {
      const buffer = new Uint8Array(Number(length));
      const { bytesRead } = await handle.read(buffer, 0, buffer.length, Number(offset));
      if (bytesRead !== buffer.length) {
        throw new Error(`short read at offset ${offset}: ${bytesRead} of ${length} bytes`);
      }
      return buffer;
    },
  };
}

const decompressHandlers = {
  zstd: (data, size) => {
    const out = decompress(data, new Uint8Array(Number(size)));
    if (out.length !== Number(size)) {
      throw new Error(`zstd chunk gave ${out.length} bytes, expected ${size}`);
    }
    return out;
  },
};

// JSON cannot hold bigints or typed arrays; show them as strings and plain arrays.
const jsonSafe = (_key, value) => {
  if (typeof value === "bigint") return value.toString();
  if (ArrayBuffer.isView(value)) return Array.from(value, (v) => (typeof v === "bigint" ? v.toString() : v));
  return value;
};

async function main() {
  const readable = await openReadable(path);
  const errors = [];
  const result = { channels: [], messages: 0, decoded_ok: 0, errors };
  try {
    const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers });

    const decoders = new Map();
    const perChannel = new Map();
    for (const channel of reader.channelsById.values()) {
      const schema = reader.schemasById.get(channel.schemaId);
      const entry = {
        topic: channel.topic,
        schema: schema?.name ?? null,
        message_encoding: channel.messageEncoding,
        count: 0,
        first: null,
      };
      perChannel.set(channel.id, entry);
      result.channels.push(entry);
      if (channel.messageEncoding !== "cdr" || schema?.encoding !== "omgidl") {
        errors.push(`channel ${channel.id} (${channel.topic}): expected cdr messages with an omgidl schema`);
        continue;
      }
      try {
        const text = new TextDecoder().decode(schema.data);
        decoders.set(channel.id, new MessageReader(schema.name, parseIDL(text)));
      } catch (error) {
        errors.push(`schema ${schema.id} (${schema.name}): ${error.message}`);
      }
    }

    for await (const message of reader.readMessages({ validateCrcs: true })) {
      result.messages += 1;
      const entry = perChannel.get(message.channelId);
      if (!entry) {
        errors.push(`message ${message.sequence} on unknown channel ${message.channelId}`);
        continue;
      }
      entry.count += 1;
      const decoder = decoders.get(message.channelId);
      if (!decoder) continue;
      try {
        const decoded = decoder.readMessage(message.data);
        if (entry.first === null) entry.first = decoded;
        result.decoded_ok += 1;
      } catch (error) {
        if (errors.length < 20) {
          errors.push(`message ${message.sequence} on ${entry.topic}: ${error.message}`);
        }
      }
    }

    // The Statistics record must agree with what the index led us to.
    const stats = reader.statistics;
    if (!stats) {
      errors.push("no Statistics record in the summary");
    } else {
      if (stats.messageCount !== BigInt(result.messages)) {
        errors.push(`Statistics says ${stats.messageCount} messages, the index gave ${result.messages}`);
      }
      for (const [id, count] of stats.channelMessageCounts) {
        const seen = perChannel.get(id)?.count ?? 0;
        if (count !== BigInt(seen)) errors.push(`Statistics says ${count} messages on channel ${id}, read ${seen}`);
      }
    }
  } catch (error) {
    errors.push(error.message);
  } finally {
    await readable.handle.close();
  }
  process.stdout.write(JSON.stringify(result, jsonSafe) + "\n");
  return errors.length === 0 ? 0 : 1;
}

process.exitCode = await main();
