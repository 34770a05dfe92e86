#!/usr/bin/env node
// The other direction of the interop check: writes OUT with @mcap/core's reference McapWriter
// (data section and summary CRCs, uncompressed chunks unless --unchunked, an attachment and a
// metadata record for the reader to skip), so comap's McapReader can be tested on a file it
// did not write. Message i (0-based) is on channel "t/a" when i is even, "t/b" when odd, with
// sequence i, log_time 1000 + 10 i, publish_time 999 + 10 i and data bytes (i * 7 + k) & 255,
// k < i % 50.
import { open } from "node:fs/promises";

import { McapWriter } from "@mcap/core";

const [out, ...flags] = process.argv.slice(2);
if (!out) {
  process.stderr.write("usage: write.mjs OUT.mcap [--unchunked] [--count N]\n");
  process.exit(2);
}
const countAt = flags.indexOf("--count");
const count = countAt >= 0 ? Number(flags[countAt + 1]) : 300;

const handle = await open(out, "w");
let position = 0n;
const writable = {
  position: () => position,
  write: async (buffer) => {
    await handle.write(buffer);
    position += BigInt(buffer.byteLength);
  },
};

const writer = new McapWriter({
  writable,
  useChunks: !flags.includes("--unchunked"),
  chunkSize: 2048,
});
await writer.start({ profile: "x-reference", library: "@mcap/core" });
const schemaId = await writer.registerSchema({
  name: "t::P",
  encoding: "omgidl",
  data: new TextEncoder().encode("module t { struct P { uint32 a; }; };"),
});
const channels = [
  await writer.registerChannel({
    schemaId,
    topic: "t/a",
    messageEncoding: "cdr",
    metadata: new Map([["robot", "r1"]]),
  }),
  await writer.registerChannel({ schemaId, topic: "t/b", messageEncoding: "cdr", metadata: new Map() }),
];
for (let i = 0; i < count; i++) {
  if (i === 10) {
    await writer.addAttachment({
      name: "calib.txt",
      logTime: 1000n,
      createTime: 0n,
      mediaType: "text/plain",
      data: new TextEncoder().encode("fx=500"),
    });
    await writer.addMetadata({ name: "run", metadata: new Map([["id", "42"]]) });
  }
  const data = new Uint8Array(i % 50);
  for (let k = 0; k < data.length; k++) data[k] = (i * 7 + k) & 255;
  await writer.addMessage({
    channelId: channels[i % 2],
    sequence: i,
    logTime: BigInt(1000 + 10 * i),
    publishTime: BigInt(999 + 10 * i),
    data,
  });
}
await writer.end();
await handle.close();
