// The independent reader of zmpctl's log.mcap (docs/logs.md): reads the file with @mcap/core
// (McapStreamReader record by record, as a file without a footer must be read; and, for a
// finished file, McapIndexedReader through its summary section), decompressing zstd chunks with
// @mcap/support, and compares every message with the log.csv of the same run: the same ticks,
// the same values as printed ("%.10g" in both), phase events exactly where the phase changes.
//
//   node read_log.js RUN_DIR [--partial]
//
// --partial: the run was killed; the file must be a readable prefix (no footer), its rows a
// prefix of log.csv's. Prints one JSON line of counts; exits 1 naming the first mismatch.
"use strict";
const fs = require("fs");
const path = require("path");
const { McapStreamReader, McapIndexedReader } = require("@mcap/core");
const { loadDecompressHandlers } = require("@mcap/support");

function fail(msg) {
  console.error("read_log: " + msg);
  process.exit(1);
}

function readCsv(file) {
  const lines = fs.readFileSync(file, "utf8").split("\n").filter((l) => l.length > 0);
  const names = lines[0].split(",");
  return { names, rows: lines.slice(1).map((l) => l.split(",")) };
}

// A CSV cell and a JSON value are the same number: both printed by "%.10g"; nan is null.
function same(cell, value) {
  if (cell === "nan") return value === null;
  return value !== null && typeof value === "number" && parseFloat(cell) === value;
}

async function main() {
  const dir = process.argv[2];
  const partial = process.argv.includes("--partial");
  const bytes = fs.readFileSync(path.join(dir, "log.mcap"));
  const csv = readCsv(path.join(dir, "log.csv"));
  const col = (n) => csv.names.indexOf(n);
  const decompressHandlers = await loadDecompressHandlers();

  const reader = new McapStreamReader({ decompressHandlers, validateCrcs: true });
  reader.append(new Uint8Array(bytes.buffer, bytes.byteOffset, bytes.byteLength));
  const channels = new Map();
  const schemas = new Map();
  const byTopic = {};
  let metadata = null;
  let records = 0;
  for (let r; (r = reader.nextRecord()); ) {
    ++records;
    if (r.type === "Schema") schemas.set(r.id, r);
    else if (r.type === "Channel") {
      channels.set(r.id, r);
      if (!byTopic[r.topic]) byTopic[r.topic] = [];
    } else if (r.type === "Message") {
      const ch = channels.get(r.channelId);
      if (!ch) fail("message on unknown channel " + r.channelId);
      byTopic[ch.topic].push({ logTime: r.logTime, data: JSON.parse(new TextDecoder().decode(r.data)) });
    } else if (r.type === "Metadata") metadata = r;
  }
  if (!partial && !reader.done()) fail("the stream reader did not reach the footer");
  if (partial && reader.done()) fail("a killed run's file has a footer");
  for (const [, ch] of channels) {
    if (ch.messageEncoding !== "json") fail(ch.topic + ": message encoding " + ch.messageEncoding);
    const s = schemas.get(ch.schemaId);
    if (!s || s.encoding !== "jsonschema") fail(ch.topic + ": no jsonschema schema");
    JSON.parse(new TextDecoder().decode(s.data));
  }
  if (schemas.get(channels.get([...channels.keys()].find((k) => channels.get(k).topic === "/tf")).schemaId).name !==
      "foxglove.FrameTransforms")
    fail("/tf is not foxglove.FrameTransforms");

  const js = byTopic["/joint_states"];
  const n = js.length;
  if (n === 0) fail("no messages");
  if (partial ? n > csv.rows.length : n !== csv.rows.length)
    fail(`${n} rows in log.mcap, ${csv.rows.length} in log.csv`);
  for (const t of ["/cop", "/phi", "/com", "/load_cells", "/tf"])
    if (byTopic[t].length !== n) fail(`${t}: ${byTopic[t].length} messages, /joint_states ${n}`);

  const joints = csv.names.filter((c) => c.startsWith("q.")).map((c) => c.slice(2));
  const cells = csv.names.filter((c) => c.startsWith("f.")).map((c) => c.slice(2));
  const check = (i, topic, field, cell, value) => {
    if (!same(cell, value)) fail(`row ${i}: ${topic} ${field} ${JSON.stringify(value)}, log.csv ${cell}`);
  };
  let values = 0;
  for (let i = 0; i < n; ++i) {
    const row = csv.rows[i];
    const t = row[col("t")];
    // log_time is round(t·1e9) of the exact t; log.csv prints t to 10 digits.
    const tol = 5e-10 * Math.abs(parseFloat(t)) + 1e-9;
    for (const topic of ["/joint_states", "/cop", "/phi", "/com", "/load_cells"]) {
      const m = byTopic[topic][i];
      if (Math.abs(Number(m.logTime) * 1e-9 - parseFloat(t)) > tol) fail(`row ${i}: ${topic} log_time ${m.logTime}, log.csv t ${t}`);
      check(i, topic, "t_s", t, m.data.t_s);
    }
    const j = js[i].data;
    for (const name of joints) {
      check(i, "/joint_states", "position_rad." + name, row[col("q." + name)], j.position_rad[name]);
      check(i, "/joint_states", "velocity_radps." + name, row[col("qd." + name)], j.velocity_radps[name]);
      check(i, "/joint_states", "effort_nm." + name, row[col("tau." + name)], j.effort_nm[name]);
      values += 3;
    }
    const cop = byTopic["/cop"][i].data;
    check(i, "/cop", "cop_m", row[col("cop")], cop.cop_m);
    check(i, "/cop", "cop_ref_m", row[col("cop_ref")], cop.cop_ref_m);
    if (cop.support !== row[col("support")]) fail(`row ${i}: support ${cop.support}, log.csv ${row[col("support")]}`);
    check(i, "/phi", "phi_rad", row[col("phi")], byTopic["/phi"][i].data.phi_rad);
    check(i, "/com", "com_x_m", row[col("com_x")], byTopic["/com"][i].data.com_x_m);
    const lc = byTopic["/load_cells"][i].data;
    check(i, "/load_cells", "force_total_n", row[col("force_total")], lc.force_total_n);
    for (const c of cells) check(i, "/load_cells", "force_n." + c, row[col("f." + c)], lc.force_n[c]);
    values += 5 + 1 + cells.length;
    const tf = byTopic["/tf"][i].data.transforms;
    if (!Array.isArray(tf) || tf.length === 0) fail(`row ${i}: /tf without transforms`);
    for (const x of tf) {
      const q = x.rotation;
      const norm = q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w;
      if (Math.abs(norm - 1) > 1e-12) fail(`row ${i}: /tf ${x.child_frame_id} rotation not a unit quaternion`);
    }
  }
  // Phase events: at row 0 and exactly where log.csv's phase changes.
  const expected = [];
  for (let i = 0; i < n; ++i)
    if (i === 0 || csv.rows[i][col("phase")] !== csv.rows[i - 1][col("phase")]) expected.push(i);
  const events = byTopic["/phase"];
  if (events.length !== expected.length) fail(`${events.length} phase events, log.csv has ${expected.length}`);
  events.forEach((e, k) => {
    const row = csv.rows[expected[k]];
    if (e.data.phase !== row[col("phase")] || !same(row[col("t")], e.data.t_s))
      fail(`phase event ${k}: ${e.data.phase} at ${e.data.t_s}, log.csv ${row[col("phase")]} at ${row[col("t")]}`);
  });
  const scene = byTopic["/scene"];
  if (scene.length !== 1 || scene[0].data.entities.length !== byTopic["/tf"][0].data.transforms.length)
    fail("/scene: expected one SceneUpdate with an entity per link");

  let indexed = null;
  if (!partial) {
    if (!metadata || metadata.name !== "summary") fail("no summary metadata");
    const summary = JSON.parse(metadata.metadata.get("json"));
    const onDisk = JSON.parse(fs.readFileSync(path.join(dir, "summary.json"), "utf8"));
    if (JSON.stringify(summary) !== JSON.stringify(onDisk)) fail("the summary metadata differs from summary.json");
    // The indexed reader: through the summary section (chunk and message indexes).
    const readable = {
      size: async () => BigInt(bytes.byteLength),
      read: async (offset, length) => new Uint8Array(bytes.buffer, bytes.byteOffset + Number(offset), Number(length)),
    };
    const ir = await McapIndexedReader.Initialize({ readable, decompressHandlers });
    let count = 0;
    let last = -1n;
    for await (const m of ir.readMessages()) {
      if (m.logTime < last) fail("indexed reader: messages out of log-time order");
      last = m.logTime;
      ++count;
    }
    const total = Object.values(byTopic).reduce((a, v) => a + v.length, 0);
    if (count !== total) fail(`indexed reader: ${count} messages, stream reader ${total}`);
    if (ir.statistics.messageCount !== BigInt(total)) fail("statistics message count");
    indexed = { messages: count, chunks: ir.chunkIndexes.length };
  }
  console.log(JSON.stringify({ rows: n, csv_rows: csv.rows.length, values, phase_events: events.length, records,
                               complete: !partial, indexed }));
}

main().catch((e) => fail(e && e.stack ? e.stack : String(e)));
