#!/usr/bin/env node
// Self-test of check_recording.mjs: writes small MCAP files with @mcap/core's McapWriter (chunked,
// plain and zstd, omgidl schema = idl/dds/swarm.idl, cdr messages), the samples JSONL the way
// `swarmctl info --samples` writes it, and checks that the checker accepts them and rejects damaged
// copies. Also decodes payloads that Fast DDS 2.9.1 (fastddsgen 2.3.0 type support) serialized.
//
//   node tests/mcap/selftest.mjs        (prints "N passed, N failed"; exit 0 when none failed)

import { mkdtempSync, readFileSync, rmSync, writeFileSync } from "node:fs";
import { tmpdir } from "node:os";
import { dirname, join } from "node:path";
import { spawnSync } from "node:child_process";
import { fileURLToPath } from "node:url";
import process from "node:process";

import { McapIndexedReader, McapWriter, TempBuffer } from "@mcap/core";
import { parseIDL } from "@lichtblick/omgidl-parser";
import { MessageWriter } from "@lichtblick/omgidl-serialization";
import { crc32 } from "@foxglove/crc";
import zstd from "@foxglove/wasm-zstd";

const here = dirname(fileURLToPath(import.meta.url));
const CHECKER = join(here, "check_recording.mjs");
const IDL_PATH = join(here, "..", "..", "idl", "dds", "swarm.idl");
const IDL = readFileSync(IDL_PATH, "utf8");
const DEFS = parseIDL(IDL);
const STRUCTS = new Map(DEFS.filter((d) => d.aggregatedKind === "struct").map((d) => [d.name, d]));

// Enumerators in declaration order, written out here (not taken from the checker's mapping).
const E = {
  status: ["ESTIMATE_OK", "ESTIMATE_REFERENCE", "ESTIMATE_NO_MEASUREMENT", "ESTIMATE_INVALID_ANGLE", "ESTIMATE_INVALID_INPUT",
    "ESTIMATE_UNKNOWN_EMITTER", "ESTIMATE_TOO_FEW_EMITTERS", "ESTIMATE_COINCIDENT_EMITTERS", "ESTIMATE_DEGENERATE_GEOMETRY",
    "ESTIMATE_NO_CONVERGENCE", "ESTIMATE_AMBIGUOUS_POSITION", "ESTIMATE_AMBIGUOUS_ASSIGNMENT"],
  method: ["METHOD_NONE", "METHOD_CLOSED_FORM", "METHOD_ML", "METHOD_COOPERATIVE"],
  integrity: ["INTEGRITY_OK", "INTEGRITY_UNAVAILABLE", "INTEGRITY_ALERT"],
  kind: ["COMMAND_DISPLACEMENT", "COMMAND_VELOCITY", "COMMAND_FLIGHT_PLAN"],
  phase: ["PHASE_WAITING_FOR_DRONES", "PHASE_ADJUSTING", "PHASE_CONVERGED", "PHASE_FAILED", "PHASE_FLYING", "PHASE_COMPLETED", "PHASE_KEEPING_STATION"],
  state: ["DRONE_OK", "DRONE_UNLOCATED", "DRONE_LOST", "DRONE_ABSENT"],
};
const ENUM_FIELDS = {
  "swarm::msg::PositionEstimate": { status: E.status, method: E.method, integrity: E.integrity },
  "swarm::msg::MotionCommand": { kind: E.kind },
  "swarm::msg::FormationStatus": { phase: E.phase },
  "swarm::msg::DroneStatus": { state: E.state, integrity: E.integrity },
};

const TOPICS = {
  "swarm/position_estimates": "swarm::msg::PositionEstimates",
  "swarm/formation_status": "swarm::msg::FormationStatus",
  "swarm/imu_state": "swarm::msg::ImuState",
  "swarm/emitter_announcement": "swarm::msg::EmitterAnnouncement",
  "swarm/motion_commands": "swarm::msg::MotionCommands",
};

// ---------------------------------------------------------------------------------------------
// Sample values ("JSON form": enums as names, 64-bit integers as BigInt) and their conversions

/** JSON form -> what MessageWriter takes (enum names -> numbers). */
function toCdrForm(typeName, value) {
  const def = STRUCTS.get(typeName);
  const enums = ENUM_FIELDS[typeName] ?? {};
  const out = {};
  for (const field of def.definitions) {
    const v = value[field.name];
    const one = (x) => (field.isComplex ? toCdrForm(field.type, x) : enums[field.name] ? enums[field.name].indexOf(x) : x);
    out[field.name] = field.isArray ? v.map(one) : one(v);
  }
  return out;
}

/** What swarmctl writes: exact integers, shortest round-trip doubles, null for NaN/infinities. */
function toJson(v) {
  if (typeof v === "bigint") return v.toString();
  if (typeof v === "number") return Number.isFinite(v) ? JSON.stringify(v) : "null";
  if (typeof v === "string" || typeof v === "boolean") return JSON.stringify(v);
  if (Array.isArray(v)) return `[${v.map(toJson).join(",")}]`;
  return `{${Object.entries(v).map(([k, x]) => `${JSON.stringify(k)}:${toJson(x)}`).join(",")}}`;
}

// The samples behind the Fast DDS payloads below.
const FIXTURE_VALUES = {
  PositionEstimates: {
    round: 7,
    estimates: [
      { drone: 3, round: 7, status: "ESTIMATE_OK", method: "METHOD_COOPERATIVE", confirmed: true, position: { x: 1.5, y: -2.25 },
        heading_rad: NaN, cov_xx: 0.1, cov_xy: -1e-300, cov_yy: 3.0000000000000004, residual_rad: 0.0012345678901234567,
        assignment: [{ signal: 4, emitter: 2 }], outliers: 1, protection_level_m: Infinity, integrity: "INTEGRITY_UNAVAILABLE",
        stamp_ns: 1767225600123456789n },
      { drone: 5, round: 7, status: "ESTIMATE_AMBIGUOUS_ASSIGNMENT", method: "METHOD_NONE", confirmed: false, position: { x: 0, y: 123456.789 },
        heading_rad: 1e21, cov_xx: 5e-324, cov_xy: -Infinity, cov_yy: 1.7976931348623157e308, residual_rad: 0,
        assignment: [], outliers: 0, protection_level_m: 12.5, integrity: "INTEGRITY_ALERT", stamp_ns: -9223372036854775808n },
    ],
    stamp_ns: 9007199254740993n, muster_stamp_ns: 9223372036854775807n, scheduled_round: 4294967295,
  },
  FormationStatus: {
    round: 2, phase: "PHASE_KEEPING_STATION", emitters: [0, 1, -1],
    drones: [{ drone: 0, state: "DRONE_LOST", estimate: { x: 10, y: -0.5 }, estimated_error_m: 0.5, assessed: true,
      fix: { x: 10.25, y: -0.75 }, protection_level_m: 1.25, integrity: "INTEGRITY_OK" }],
    max_estimated_error_m: 0.5, emissions_total: 99, unlocated: 1, cooperative: true, converged: false, outliers: 2,
    alerts: 0, unavailable: 3, reacquired: [7], stamp_ns: 1n,
  },
  ImuState: { drone: 9, step: 100, speed_mps: 12.5, heading_rad: -3.141592653589793, stamp_ns: 1767225600000000000n },
  EmitterAnnouncement: {
    round: 1, signal: 3, emitter: -1, odometry: { x: NaN, y: NaN }, leads: true,
    track: { step: 11, speed_mps: 15, commanded_speed_mps: 16, accel_mps2: 0.5, heading_rad: 0.7853981633974483,
      turn_rate_rad_s: -0.01, commanded_turn_rate_rad_s: 0, turn_accel_rad_s2: 0 },
    stamp_ns: 42n,
  },
};

// Payloads of FIXTURE_VALUES serialized by a throwaway C++ program with our generated type support
// (PositionEstimatesPubSubType::serialize etc.: fastddsgen 2.3.0 code, Fast DDS 2.9.1, Fast CDR
// 1.0.26) into a SerializedPayload_t filled with 0xab first: ab bytes are alignment padding,
// which Fast CDR skips without writing. Note the 8-byte alignment of doubles counted from the end
// of the 4-byte encapsulation header (00 01 00 00), and payloads not padded to a multiple of 4.
const FASTDDS = {
  PositionEstimates: "0001000007000000020000000300000007000000000000000300000001ababababababab000000000000f83f00000000000002c0000000000000f87f9a9999999999b93f59f3f8c21f6ea5810100000000000840510e9e2d273a543f01000000040000000200000001000000000000000000f07f01000000abababab15cd55f55172861805000000070000000b0000000000000000ababababababab0000000000000000c976be9f0c24fe4050efe2d6e41a4b440100000000000000000000000000f0ffffffffffffffef7f00000000000000000000000000000000000000000000294002000000abababab00000000000000800100000000002000ffffffffffffff7fffffffff",
  FormationStatus: "000100000200000006000000030000000000000001000000ffffffff010000000000000002000000abababab0000000000002440000000000000e0bf000000000000e03f01ababababababab0000000000802440000000000000e8bf000000000000f43f00000000abababab000000000000e03f63000000010000000100abab02000000000000000300000001000000070000000100000000000000",
  ImuState: "0001000009000000640000000000000000002940182d4454fb2109c00000faed51728618",
  EmitterAnnouncement: "000100000100000003000000ffffffffabababab000000000000f87f000000000000f87f01ababab0b0000000000000000002e400000000000003040000000000000e03f182d4454fb21e93f7b14ae47e17a84bf000000000000000000000000000000002a00000000000000",
};
const FIXTURE_TOPIC = {
  PositionEstimates: "swarm/position_estimates",
  FormationStatus: "swarm/formation_status",
  ImuState: "swarm/imu_state",
  EmitterAnnouncement: "swarm/emitter_announcement",
};

function fromHex(hex) {
  return Uint8Array.from(hex.match(/../g).map((b) => parseInt(b, 16)));
}

/** A mission-like stream of samples: rounds of schedules' answers, status, IMU and commands. */
function makeTimeline() {
  const items = [];
  const t0 = 1767225600000000000n; // beyond 2^53: JSON.parse would round these
  for (let r = 1; r <= 30; r++) {
    const t = t0 + BigInt(r) * 250000001n;
    const n = 1 + (r % 12);
    const estimates = [];
    for (let d = 0; d < n; d++) {
      estimates.push({ drone: d, round: r, status: E.status[(r + d) % E.status.length], method: E.method[d % 4],
        confirmed: d % 2 === 0, position: { x: d * 1.1 + r / 3, y: -d / 7 }, heading_rad: d === 1 ? NaN : Math.PI / (d + 1),
        cov_xx: 1 / (d + 3), cov_xy: -1e-9 * d, cov_yy: 2 ** -30 * r, residual_rad: 0.1 + 0.2,
        assignment: d % 3 === 0 ? [{ signal: d, emitter: -1 }, { signal: d + 1, emitter: d }] : [], outliers: d % 2,
        protection_level_m: d === 2 ? Infinity : d * 0.75, integrity: E.integrity[d % 3], stamp_ns: t + BigInt(d) });
    }
    items.push({ logTime: t, publishTime: t - 17n, topic: "swarm/position_estimates",
      value: { round: r, estimates, stamp_ns: t, muster_stamp_ns: r === 1 ? -1n : 0n, scheduled_round: r } });
    // Same log time, another topic: a tie the JSONL orders the other way round.
    items.push({ logTime: t, publishTime: t, topic: "swarm/imu_state",
      value: { drone: r % 4, step: r * 10, speed_mps: 12.5 + r / 10, heading_rad: -r / 5, stamp_ns: t } });
    items.push({ logTime: t + 1000n, publishTime: t + 999n, topic: "swarm/motion_commands",
      value: { round: r, step: 0, commands: Array.from({ length: n }, (_, d) => ({ drone: d, round: r, kind: E.kind[d % 3],
        displacement: { x: d * 0.001, y: -0 }, step: 0, speed_mps: 0, yaw_rate_rad_s: -d * 1e-3, stamp_ns: t + 1000n })),
      stamp_ns: t + 1000n } });
    items.push({ logTime: t + 2000n, publishTime: t + 2000n, topic: "swarm/formation_status",
      value: { round: r, phase: E.phase[r % 7], emitters: [0, 1, r % 5],
        drones: Array.from({ length: n }, (_, d) => ({ drone: d, state: E.state[d % 4], estimate: { x: d, y: r },
          estimated_error_m: d / 10, assessed: d !== 0, fix: { x: d + 0.5, y: r - 0.5 }, protection_level_m: d === 0 ? Infinity : 3,
          integrity: E.integrity[(d + r) % 3] })),
        max_estimated_error_m: n / 10, emissions_total: 3 * r, unlocated: 0, cooperative: r > 3, converged: r === 30,
        outliers: 0, alerts: 0, unavailable: 0, reacquired: r % 5 === 0 ? [1, 2] : [], stamp_ns: t + 2000n } });
  }
  return items;
}

// ---------------------------------------------------------------------------------------------
// Writing MCAP + JSONL

const writers = new Map();
function cdrFor(topic, value) {
  const type = TOPICS[topic];
  if (!writers.has(type)) writers.set(type, new MessageWriter(type, DEFS, { kind: 1 }));
  const bytes = writers.get(type).writeMessage(toCdrForm(type, value));
  // Fast DDS does not pad; pad some payloads to a multiple of 4 anyway, which the checker allows.
  if (topic === "swarm/imu_state" && bytes.byteLength % 4 !== 0) {
    const padded = new Uint8Array(bytes.byteLength + (4 - (bytes.byteLength % 4)));
    padded.set(bytes);
    return padded;
  }
  return bytes;
}

/**
 * items: [{logTime, publishTime, topic, value, data?}]; returns {mcap: Uint8Array, jsonl: string[]}.
 * The JSONL is in log-time order, ties in reverse write order.
 */
async function writeRecording(items, { compress = false, chunkSize = 4096, schemaName } = {}) {
  const buffer = new TempBuffer();
  const writer = new McapWriter({
    writable: buffer,
    useChunks: true,
    chunkSize,
    compressChunk: compress ? (data) => ({ compression: "zstd", compressedData: zstd.compress(data, 3) }) : undefined,
  });
  await writer.start({ profile: "", library: "silentswarm selftest" });
  const schemaIds = new Map();
  const channelIds = new Map();
  const sequences = new Map();
  const lines = [];
  for (const item of items) {
    if (!channelIds.has(item.topic)) {
      const type = TOPICS[item.topic];
      if (!schemaIds.has(type)) {
        schemaIds.set(type, await writer.registerSchema({ name: schemaName ?? type, encoding: "omgidl", data: new TextEncoder().encode(IDL) }));
      }
      channelIds.set(item.topic, await writer.registerChannel({ topic: item.topic, messageEncoding: "cdr", schemaId: schemaIds.get(type), metadata: new Map() }));
    }
    const sequence = (sequences.get(item.topic) ?? 0) + 1;
    sequences.set(item.topic, sequence);
    await writer.addMessage({ channelId: channelIds.get(item.topic), sequence, logTime: item.logTime, publishTime: item.publishTime,
      data: item.data ?? cdrFor(item.topic, item.value) });
    lines.push({ logTime: item.logTime, order: lines.length,
      text: `{"log_time":${item.logTime},"publish_time":${item.publishTime},"topic":${JSON.stringify(item.topic)},"sequence":${sequence},"sample":${toJson(item.value)}}` });
  }
  await writer.end();
  lines.sort((a, b) => (a.logTime < b.logTime ? -1 : a.logTime > b.logTime ? 1 : b.order - a.order));
  return { mcap: buffer.get().slice(), jsonl: lines.map((l) => l.text) };
}

async function indexOf(mcap) {
  const buffer = new TempBuffer(mcap);
  return McapIndexedReader.Initialize({ readable: buffer });
}

function setDataEndCrc(mcap, reader, crc) {
  const out = mcap.slice();
  new DataView(out.buffer).setUint32(Number(reader.dataEndOffset) + 9, crc >>> 0, true);
  return out;
}

function fixDataCrc(mcap, reader) {
  return setDataEndCrc(mcap, reader, crc32(mcap.subarray(0, Number(reader.dataEndOffset))));
}

// ---------------------------------------------------------------------------------------------
// Harness

const dir = mkdtempSync(join(tmpdir(), "mcap-selftest-"));
let passed = 0;
let failed = 0;
let fileNo = 0;

function save(bytes, ext) {
  const path = join(dir, `f${fileNo++}.${ext}`);
  writeFileSync(path, bytes);
  return path;
}

function run(args) {
  return spawnSync(process.execPath, [CHECKER, ...args], { encoding: "utf8" });
}

function expect(name, args, code, { stderr, stdout } = {}) {
  const r = run(args);
  const problems = [];
  if (r.status !== code) problems.push(`exit ${r.status}, expected ${code}`);
  if (stderr && !stderr.test(r.stderr)) problems.push(`stderr does not match ${stderr}`);
  if (stdout) {
    try {
      const why = stdout(JSON.parse(r.stdout));
      if (why) problems.push(why);
    } catch (error) {
      problems.push(`stdout: ${error.message}`);
    }
  }
  if (problems.length === 0) {
    passed += 1;
    console.log(`ok   ${name}`);
  } else {
    failed += 1;
    console.log(`FAIL ${name}: ${problems.join("; ")}\n--- stdout\n${r.stdout.slice(0, 800)}--- stderr\n${r.stderr.slice(0, 1500)}---`);
  }
  return r;
}

function check(name, condition, detail = "") {
  if (condition) {
    passed += 1;
    console.log(`ok   ${name}`);
  } else {
    failed += 1;
    console.log(`FAIL ${name} ${detail}`);
  }
}

function edit(lines, index, from, to) {
  const out = lines.slice();
  if (!out[index].includes(from)) throw new Error(`selftest bug: line ${index} has no ${from}`);
  out[index] = out[index].replace(from, to);
  return `${out.join("\n")}\n`;
}

// ---------------------------------------------------------------------------------------------

try {
  await zstd.isLoaded;
  const timeline = makeTimeline();
  const total = timeline.length;

  // 1. Good files, plain and zstd chunks.
  const plain = await writeRecording(timeline);
  const packed = await writeRecording(timeline, { compress: true });
  const plainPath = save(plain.mcap, "mcap");
  const packedPath = save(packed.mcap, "mcap");
  const samplesPath = save(`${plain.jsonl.join("\n")}\n`, "jsonl");
  const plainIndex = await indexOf(plain.mcap);
  const packedIndex = await indexOf(packed.mcap);
  const chunks = plainIndex.chunkIndexes.length;
  check("the test file has several chunks", chunks >= 3 && packedIndex.chunkIndexes.length >= 2, `(${chunks})`);
  const okOutput = (n, k) => (out) =>
    out.messages !== n ? `messages ${out.messages}, expected ${n}`
      : out.chunks !== k ? `chunks ${out.chunks}, expected ${k}`
        : out.data_section_crc !== "ok" ? "no data_section_crc ok"
          : out.topics["swarm/position_estimates"] !== 30 ? `topics ${JSON.stringify(out.topics)}` : undefined;
  expect("indexed, plain chunks", ["--file", plainPath, "--samples", samplesPath], 0, { stdout: okOutput(total, chunks) });
  expect("indexed, zstd chunks", ["--file", packedPath, "--samples", samplesPath], 0, { stdout: okOutput(total, packedIndex.chunkIndexes.length) });
  expect("indexed, --idl matches", ["--file", plainPath, "--samples", samplesPath, "--idl", IDL_PATH, "--min-messages", String(total)], 0);
  expect("indexed, --idl differs", ["--file", plainPath, "--samples", samplesPath, "--idl", save(IDL.replace("MAX_DRONES = 1024", "MAX_DRONES = 1025"), "idl")], 1,
    { stderr: /differs from the --idl file/ });
  expect("indexed, --min-messages above the count", ["--file", plainPath, "--samples", samplesPath, "--min-messages", String(total + 1)], 1, { stderr: /min-messages/ });

  // 2. Fast DDS payloads, as the recorder will store them.
  const fixtureItems = Object.entries(FASTDDS).map(([type, hex], i) => ({
    logTime: 1767225600000000000n + BigInt(i), publishTime: 1767225600000000000n + BigInt(i), topic: FIXTURE_TOPIC[type],
    value: FIXTURE_VALUES[type], data: fromHex(hex) }));
  const fixture = await writeRecording(fixtureItems);
  const fixturePath = save(fixture.mcap, "mcap");
  expect("Fast DDS 2.9 payloads decode to the expected values", ["--file", fixturePath, "--samples", save(`${fixture.jsonl.join("\n")}\n`, "jsonl")], 0);
  for (const [type, hex] of Object.entries(FASTDDS)) {
    const ours = new MessageWriter(`swarm::msg::${type}`, DEFS, { kind: 1 }).writeMessage(toCdrForm(`swarm::msg::${type}`, FIXTURE_VALUES[type]));
    const theirs = fromHex(hex);
    const same = ours.byteLength === theirs.byteLength && ours.every((b, i) => b === theirs[i] || (theirs[i] === 0xab && b === 0));
    check(`MessageWriter output equals Fast DDS bytes but padding: ${type}`, same, `(${ours.byteLength} vs ${theirs.byteLength})`);
  }
  const fixtureLines = fixture.jsonl; // line 0: PositionEstimates
  const fixtureMutations = [
    ["double off by one ulp", '"cov_xx":0.1,', '"cov_xx":0.10000000000000002,', /sample\.estimates\[0\]\.cov_xx: JSONL 0\.10000000000000002/],
    ["int64 beyond 2^53 off by one", '"stamp_ns":1767225600123456789', '"stamp_ns":1767225600123456790', /estimates\[0\]\.stamp_ns: JSONL 1767225600123456790, decoded 1767225600123456789/],
    ["int64 2^53+1 written as 2^53", '"stamp_ns":9007199254740993', '"stamp_ns":9007199254740992', /sample\.stamp_ns/],
    ["enum name", '"status":"ESTIMATE_OK"', '"status":"ESTIMATE_REFERENCE"', /estimates\[0\]\.status: JSONL "ESTIMATE_REFERENCE", decoded ESTIMATE_OK/],
    ["enum as number", '"status":"ESTIMATE_OK"', '"status":0', /estimates\[0\]\.status/],
    ["NaN written as 0", '"heading_rad":null', '"heading_rad":0', /estimates\[0\]\.heading_rad: decoded NaN/],
    ["number written as null", '"protection_level_m":12.5', '"protection_level_m":null', /estimates\[1\]\.protection_level_m/],
    ["field missing", '"outliers":1,', "", /estimates\[0\]\.outliers: missing in JSONL/],
    ["extra field", '"round":7,', '"round":7,"extra":1,', /sample\.extra: present in JSONL/],
    ["boolean as number", '"confirmed":true', '"confirmed":1', /estimates\[0\]\.confirmed/],
    ["sequence longer", '"assignment":[{"signal":4,"emitter":2}]', '"assignment":[{"signal":4,"emitter":2},{"signal":5,"emitter":2}]', /assignment: length 2 in JSONL, 1 decoded/],
    ["uint32 max off", '"scheduled_round":4294967295', '"scheduled_round":4294967294', /sample\.scheduled_round/],
    ["sequence number", '"sequence":1,', '"sequence":2,', /sequence: JSONL 2, file 1/],
    ["publish time", '"publish_time":1767225600000000000', '"publish_time":1767225600000000001', /publish_time/],
    ["log time", '"log_time":1767225600000000000', '"log_time":1767225600000000001', /no (JSONL line|message in the file) with that log_time/],
    ["topic", '"topic":"swarm/position_estimates"', '"topic":"swarm/position_estimate"', /topic swarm\/position_estimate/],
  ];
  for (const [name, from, to, stderr] of fixtureMutations) {
    expect(`JSONL edit caught: ${name}`, ["--file", fixturePath, "--samples", save(edit(fixtureLines, 0, from, to), "jsonl")], 1, { stderr });
  }
  expect("JSONL line missing", ["--file", plainPath, "--samples", save(`${plain.jsonl.slice(0, -1).join("\n")}\n`, "jsonl")], 1,
    { stderr: /the file has \d+ messages, the JSONL \d+ lines/ });
  expect("JSONL line duplicated", ["--file", plainPath, "--samples", save(`${[...plain.jsonl, plain.jsonl.at(-1)].join("\n")}\n`, "jsonl")], 1);
  const swapped = plain.jsonl.slice();
  [swapped[2], swapped[3]] = [swapped[3], swapped[2]]; // different log times
  expect("JSONL out of log-time order", ["--file", plainPath, "--samples", save(`${swapped.join("\n")}\n`, "jsonl")], 1);
  const tiesAsWritten = plain.jsonl.slice();
  [tiesAsWritten[0], tiesAsWritten[1]] = [tiesAsWritten[1], tiesAsWritten[0]]; // same log time
  expect("JSONL ties in either order", ["--file", plainPath, "--samples", save(`${tiesAsWritten.join("\n")}\n`, "jsonl")], 0);
  expect("JSONL not JSON", ["--file", plainPath, "--samples", save(`${plain.jsonl[0]}\n{"log_time":\n`, "jsonl")], 1, { stderr: /not JSON/ });

  // 3. Damaged files.
  const [c0, c1] = plainIndex.chunkIndexes;
  const inChunk = (c) => Number(c.chunkStartOffset + c.chunkLength / 2n);
  let damaged = plain.mcap.slice();
  damaged[inChunk(c1)] ^= 0x10;
  expect("byte flipped in a chunk: data section CRC", ["--file", save(damaged, "mcap"), "--samples", samplesPath], 1, { stderr: /data section CRC .* differs/ });
  expect("byte flipped in a chunk, data CRC patched: chunk CRC", ["--file", save(fixDataCrc(damaged, plainIndex), "mcap"), "--samples", samplesPath], 1,
    { stderr: /Incorrect chunk CRC/ });
  damaged = packed.mcap.slice();
  damaged[inChunk(packedIndex.chunkIndexes[1])] ^= 0x10;
  expect("byte flipped in a zstd chunk, data CRC patched", ["--file", save(fixDataCrc(damaged, packedIndex), "mcap"), "--samples", samplesPath], 1,
    { stderr: /readMessages failed/ });
  damaged = plain.mcap.slice();
  damaged[27] ^= 0x01; // in the header's library string (magic 8, opcode 1, length 8, profile 4+0, library 4+...)
  expect("byte flipped in the header", ["--file", save(damaged, "mcap"), "--samples", samplesPath], 1, { stderr: /data section CRC/ });
  expect("data section CRC 0", ["--file", save(setDataEndCrc(plain.mcap, plainIndex, 0), "mcap"), "--samples", samplesPath], 1, { stderr: /data_section_crc is 0/ });
  damaged = plain.mcap.slice();
  damaged[damaged.byteLength - 40] ^= 0x01; // summary
  expect("byte flipped in the summary", ["--file", save(damaged, "mcap"), "--samples", samplesPath], 1, { stderr: /Initialize failed/ });
  expect("file cut short (indexed)", ["--file", save(plain.mcap.subarray(0, inChunk(c1)), "mcap"), "--samples", samplesPath], 1, { stderr: /Initialize failed/ });

  // 4. What the C++ side could get wrong.
  const unscoped = await writeRecording(timeline.slice(0, 4), { schemaName: "PositionEstimates" });
  expect("schema name not fully scoped", ["--file", save(unscoped.mcap, "mcap"), "--samples", save(`${unscoped.jsonl.join("\n")}\n`, "jsonl")], 1,
    { stderr: /no struct named "PositionEstimates"/ });
  const xcdr2 = fromHex(FASTDDS.ImuState);
  xcdr2[1] = 0x07;
  const bad = await writeRecording([{ ...fixtureItems[2], data: xcdr2 }]);
  expect("XCDR2 encapsulation rejected", ["--file", save(bad.mcap, "mcap"), "--samples", save(`${bad.jsonl.join("\n")}\n`, "jsonl")], 1, { stderr: /encapsulation header 00 07/ });
  const long = new Uint8Array(xcdr2.byteLength + 8);
  long.set(fromHex(FASTDDS.ImuState));
  const trailing = await writeRecording([{ ...fixtureItems[2], data: long }]);
  expect("payload with 8 extra bytes", ["--file", save(trailing.mcap, "mcap"), "--samples", save(`${trailing.jsonl.join("\n")}\n`, "jsonl")], 1, { stderr: /payload is 44 bytes/ });
  const wrongType = await writeRecording([{ ...fixtureItems[2], data: fromHex(FASTDDS.EmitterAnnouncement) }]);
  expect("payload of another type", ["--file", save(wrongType.mcap, "mcap"), "--samples", save(`${wrongType.jsonl.join("\n")}\n`, "jsonl")], 1);

  // 5. Stream mode: a writer killed at some byte.
  const chunkEnds = plainIndex.chunkIndexes.map((c) => Number(c.chunkStartOffset + c.chunkLength));
  const streamRun = (bytes) => run(["--file", save(bytes, "mcap"), "--stream"]);
  const messagesAtChunkEnd = chunkEnds.map((end) => {
    const r = streamRun(plain.mcap.subarray(0, end));
    return r.status === 0 ? JSON.parse(r.stdout).messages : -1;
  });
  check("stream: cut at each chunk's end reads a growing number of messages",
    messagesAtChunkEnd.every((n, i) => n > 0 && (i === 0 || n > messagesAtChunkEnd[i - 1])), JSON.stringify(messagesAtChunkEnd));
  for (const k of [0, 1, chunks - 1]) {
    const cut = inChunk(plainIndex.chunkIndexes[k]);
    expect(`stream: cut inside chunk ${k}`, ["--file", save(plain.mcap.subarray(0, cut), "mcap"), "--stream"], 0, {
      stdout: (out) => (out.complete_chunks !== k ? `complete_chunks ${out.complete_chunks}, expected ${k}`
        : out.messages !== (k === 0 ? 0 : messagesAtChunkEnd[k - 1]) ? `messages ${out.messages}`
          : out.done !== false ? "done should be false" : undefined),
    });
  }
  const packedEnds = packedIndex.chunkIndexes.map((c) => Number(c.chunkStartOffset + c.chunkLength));
  expect("stream: zstd, cut inside the last chunk", ["--file", save(packed.mcap.subarray(0, inChunk(packedIndex.chunkIndexes.at(-1))), "mcap"), "--stream", "--min-messages", "1"], 0,
    { stdout: (out) => (out.complete_chunks !== packedEnds.length - 1 ? `complete_chunks ${out.complete_chunks}` : undefined) });
  expect("stream: cut inside the summary", ["--file", save(plain.mcap.subarray(0, plain.mcap.byteLength - 30), "mcap"), "--stream"], 0,
    { stdout: (out) => (out.messages !== total || out.complete_chunks !== chunks || out.done !== false ? JSON.stringify(out) : undefined) });
  expect("stream: whole file", ["--file", plainPath, "--stream", "--min-messages", String(total)], 0,
    { stdout: (out) => (out.messages !== total || out.complete_chunks !== chunks || out.done !== true ? JSON.stringify(out) : undefined) });
  expect("stream: cut inside the header", ["--file", save(plain.mcap.subarray(0, 12), "mcap"), "--stream"], 1, { stderr: /no complete record/ });
  damaged = plain.mcap.slice(0, inChunk(plainIndex.chunkIndexes.at(-1)));
  damaged[inChunk(c0)] ^= 0x10;
  expect("stream: byte flipped in a complete chunk", ["--file", save(damaged, "mcap"), "--stream"], 1, { stderr: /Incorrect chunk CRC/ });
  expect("stream: --min-messages above the count", ["--file", save(plain.mcap.subarray(0, chunkEnds[0]), "mcap"), "--stream", "--min-messages", String(messagesAtChunkEnd[0] + 1)], 1,
    { stderr: /fewer than --min-messages/ });
  expect("stream: not MCAP", ["--file", save(new TextEncoder().encode("hello, this is not an MCAP file at all\n"), "mcap"), "--stream"], 1);

  // 6. Usage.
  expect("usage: no arguments", [], 2, { stderr: /usage/ });
  expect("usage: both --samples and --stream", ["--file", plainPath, "--samples", samplesPath, "--stream"], 2);
  expect("usage: unknown flag", ["--file", plainPath, "--stream", "--fast"], 2);
  expect("usage: missing file", ["--file", join(dir, "nope.mcap"), "--stream"], 2);
  expect("usage: bad --min-messages", ["--file", plainPath, "--stream", "--min-messages", "x"], 2);
} finally {
  rmSync(dir, { recursive: true, force: true });
}

console.log(`${passed} passed, ${failed} failed`);
process.exitCode = failed === 0 ? 0 : 1;
