#!/usr/bin/env node
// Checks a SilentSwarm MCAP recording with readers no one here wrote: @mcap/core (Foxglove) for the
// container and the Lichtblick OMG IDL parser and CDR deserializer for the messages.
//
//   node tests/mcap/check_recording.mjs --file REC.mcap --samples SAMPLES.jsonl [--idl swarm.idl] [--min-messages N]
//       indexed check of a finished file against what `swarmctl info --samples REC.mcap` printed
//   node tests/mcap/check_recording.mjs --file REC.mcap --stream [--idl swarm.idl] [--min-messages N]
//       stream check of a file whose writer was killed (no summary, no footer, likely a torn chunk)
//
// Exit status: 0 all checks passed (one JSON line on stdout), 1 a check failed (reasons on stderr),
// 2 usage error. Node 18 or newer; dependencies pinned in package.json and package-lock.json beside
// this file: `npm ci --prefix tests/mcap` installs them. `node tests/mcap/selftest.mjs` tests this.

import { open, readFile, stat } from "node:fs/promises";
import { createReadStream } from "node:fs";
import { createInterface } from "node:readline";
import process from "node:process";

import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { loadDecompressHandlers } from "@mcap/support";
import { parseIDL } from "@lichtblick/omgidl-parser";
import { MessageReader, MessageWriter } from "@lichtblick/omgidl-serialization";
import { parse as parseLosslessJson, isLosslessNumber } from "lossless-json";
import { crc32Init, crc32Update, crc32Final } from "@foxglove/crc";

const USAGE = `usage:
  node check_recording.mjs --file REC.mcap --samples SAMPLES.jsonl [--idl FILE.idl] [--min-messages N]
  node check_recording.mjs --file REC.mcap --stream [--idl FILE.idl] [--min-messages N]`;

const MAX_REPORTED = 10; // mismatches printed in full; the rest are only counted
const STREAM_PIECE = 64 * 1024;
const CRC_PIECE = 1 << 20;

class UsageError extends Error {}
class CheckError extends Error {}

// ---------------------------------------------------------------------------------------------
// Failure collection

class Failures {
  count = 0;
  lines = [];
  add(text) {
    this.count += 1;
    if (this.lines.length < MAX_REPORTED) this.lines.push(text);
  }
  get ok() {
    return this.count === 0;
  }
  throwIfAny(what) {
    if (this.ok) return;
    const more = this.count > this.lines.length ? `\n  ... and ${this.count - this.lines.length} more` : "";
    throw new CheckError(`${what}: ${this.count} problem(s)\n  ${this.lines.join("\n  ")}${more}`);
  }
}

// ---------------------------------------------------------------------------------------------
// Arguments

function parseArgs(argv) {
  const opts = { file: undefined, samples: undefined, stream: false, idl: undefined, minMessages: undefined };
  for (let i = 0; i < argv.length; i++) {
    const arg = argv[i];
    const value = () => {
      if (i + 1 >= argv.length) throw new UsageError(`${arg} needs a value`);
      return argv[++i];
    };
    switch (arg) {
      case "--file": opts.file = value(); break;
      case "--samples": opts.samples = value(); break;
      case "--stream": opts.stream = true; break;
      case "--idl": opts.idl = value(); break;
      case "--min-messages": {
        const text = value();
        if (!/^\d+$/.test(text)) throw new UsageError(`--min-messages needs a non-negative integer, got "${text}"`);
        opts.minMessages = Number(text);
        break;
      }
      case "-h": case "--help":
        throw new UsageError("");
      default:
        throw new UsageError(`unknown argument "${arg}"`);
    }
  }
  if (opts.file == undefined) throw new UsageError("--file is required");
  if (opts.stream === (opts.samples != undefined)) throw new UsageError("give exactly one of --samples FILE and --stream");
  return opts;
}

async function requireFile(path, flag) {
  try {
    const s = await stat(path);
    if (!s.isFile()) throw new UsageError(`${flag} ${path}: not a regular file`);
  } catch (error) {
    if (error instanceof UsageError) throw error;
    throw new UsageError(`${flag} ${path}: ${error.message}`);
  }
}

// ---------------------------------------------------------------------------------------------
// Schemas: OMG IDL text -> MessageReader plus the type information needed to compare samples

const utf8 = new TextDecoder("utf-8", { fatal: true });

/**
 * Strips line and block comments, leaving string and character literals alone (the enum probe below
 * must not see braces or "enum" in comments).
 */
function stripComments(text) {
  let out = "";
  for (let i = 0; i < text.length; i++) {
    const c = text[i];
    if (c === '"' || c === "'") {
      let j = i + 1;
      while (j < text.length && text[j] !== c) j += text[j] === "\\" ? 2 : 1;
      out += text.slice(i, j + 1);
      i = j;
    } else if (c === "/" && text[i + 1] === "/") {
      while (i < text.length && text[i] !== "\n") i++;
      out += "\n";
    } else if (c === "/" && text[i + 1] === "*") {
      const end = text.indexOf("*/", i + 2);
      out += " ";
      i = end < 0 ? text.length : end + 1;
    } else {
      out += c;
    }
  }
  return out;
}

const ENUM_PROBE_MEMBER = "enum_probe_value";

/**
 * Parses one schema's IDL with @lichtblick/omgidl-parser's parseIDL (its only runtime export).
 * parseIDL gives each enum as a module of constants (the parser's own numbering: 0.. in
 * declaration order, or @value) but turns enum-typed members into plain uint32 and drops which
 * enum they were. To learn that without resolving scopes here, the IDL is parsed a second time
 * with every `enum E {...}` replaced by `struct E { unsigned long ...; }`: the parser then names the
 * (scoped) type of each such member itself. The two parses must agree on every struct and member,
 * or the check fails.
 */
function compileSchema(schema, expectedIdlText) {
  const where = `schema ${schema.id} "${schema.name}"`;
  if (schema.encoding !== "omgidl") throw new CheckError(`${where}: encoding is "${schema.encoding}", expected "omgidl"`);
  let text;
  try {
    text = utf8.decode(schema.data);
  } catch {
    throw new CheckError(`${where}: schema data is not valid UTF-8`);
  }
  if (expectedIdlText != undefined && text !== expectedIdlText) {
    throw new CheckError(`${where}: schema data differs from the --idl file (${schema.data.byteLength} bytes vs ${Buffer.byteLength(expectedIdlText)})`);
  }
  let definitions;
  try {
    definitions = parseIDL(text);
  } catch (error) {
    throw new CheckError(`${where}: @lichtblick/omgidl-parser rejects the IDL: ${String(error.message).slice(0, 500)}`);
  }
  const structs = new Map();
  const modules = new Map();
  for (const def of definitions) {
    if (def.aggregatedKind === "struct" || def.aggregatedKind === "union") structs.set(def.name, def);
    else if (def.aggregatedKind === "module") modules.set(def.name, def);
  }
  const root = structs.get(schema.name);
  if (root == undefined || root.aggregatedKind !== "struct") {
    throw new CheckError(`${where}: the IDL has no struct named "${schema.name}" (schema name must be the fully scoped root type, e.g. swarm::msg::PositionEstimates); structs: ${[...structs.keys()].join(", ")}`);
  }

  // enum scoped name -> Map(value -> enumerator name), from the parser's own constants
  const enums = new Map();
  const probeText = stripComments(text).replace(/\benum\s+([A-Za-z_][A-Za-z0-9_]*)\s*\{[^{}]*\}/g,
    (_, name) => `struct ${name} { unsigned long ${ENUM_PROBE_MEMBER}; }`);
  const memberEnum = new Map(); // "struct::member" -> enum scoped name
  if (probeText !== stripComments(text)) {
    let probe;
    try {
      probe = parseIDL(probeText);
    } catch (error) {
      throw new CheckError(`${where}: cannot tell enum members apart (the parser rejects the IDL with enums as structs: ${String(error.message).slice(0, 300)})`);
    }
    const probeStructs = new Map(probe.filter((d) => d.aggregatedKind === "struct" || d.aggregatedKind === "union").map((d) => [d.name, d]));
    for (const [name, def] of probeStructs) {
      const isEnum = def.aggregatedKind === "struct" && def.definitions.length === 1 && def.definitions[0].name === ENUM_PROBE_MEMBER;
      if (!isEnum) continue;
      const constants = modules.get(name);
      if (constants == undefined || structs.has(name)) throw new CheckError(`${where}: enum probe found ${name}, the IDL has no such enum`);
      enums.set(name, new Map(constants.definitions.filter((c) => c.isConstant === true).map((c) => [c.value, c.name])));
    }
    for (const [name, def] of structs) {
      const other = probeStructs.get(name);
      const disagree = (why) => new CheckError(`${where}: enum probe disagrees with the parser on ${name}: ${why}`);
      if (other == undefined) throw disagree("missing");
      if (def.aggregatedKind !== "struct") continue;
      if (other.definitions.length !== def.definitions.length) throw disagree("member count");
      def.definitions.forEach((field, i) => {
        const twin = other.definitions[i];
        if (twin.name !== field.name || Boolean(twin.isArray) !== Boolean(field.isArray)) throw disagree(`member ${i}`);
        if (twin.isComplex === true && enums.has(twin.type)) {
          if (field.type !== "uint32" || field.isComplex === true) throw disagree(`member ${field.name} is ${field.type}`);
          memberEnum.set(`${name}::${field.name}`, twin.type);
        } else if (twin.type !== field.type) {
          throw disagree(`member ${field.name}: ${twin.type} vs ${field.type}`);
        }
      });
    }
  }

  let reader, writer;
  try {
    reader = new MessageReader(schema.name, definitions);
    writer = new MessageWriter(schema.name, definitions, { kind: 1 /* CDR_LE */ });
  } catch (error) {
    throw new CheckError(`${where}: cannot build a CDR reader: ${error.message}`);
  }
  return { schema, root, structs, enums, memberEnum, reader, writer };
}

/** Decodes one message. Requires plain little-endian CDR (XCDR1, header 00 01) fully consumed. */
function decodeMessage(compiled, data, where) {
  if (data.byteLength < 4) throw new CheckError(`${where}: ${data.byteLength} bytes, too short for a CDR encapsulation header`);
  if (data[0] !== 0x00 || data[1] !== 0x01) {
    throw new CheckError(`${where}: encapsulation header ${hex(data.subarray(0, 4))}, expected 00 01 xx xx (plain CDR, little endian)`);
  }
  let value;
  try {
    value = compiled.reader.readMessage(data);
  } catch (error) {
    throw new CheckError(`${where}: CDR decode as ${compiled.schema.name} failed: ${error.message}`);
  }
  // MessageReader does not say how much it read: the size of the same value re-encoded does.
  // Fast DDS may pad the payload to a multiple of 4.
  let size;
  try {
    size = compiled.writer.calculateByteSize(value);
  } catch (error) {
    throw new CheckError(`${where}: cannot size the decoded value: ${error.message}`);
  }
  if (size > data.byteLength || data.byteLength - size > 3) {
    throw new CheckError(`${where}: payload is ${data.byteLength} bytes but the decoded ${compiled.schema.name} takes ${size} (wrong type or encoding?)`);
  }
  return value;
}

function hex(bytes) {
  return [...bytes].map((b) => b.toString(16).padStart(2, "0")).join(" ");
}

// ---------------------------------------------------------------------------------------------
// Sample comparison (JSONL from swarmctl vs decoded CDR), driven by the IDL types

const INT_TYPES = new Set(["int8", "uint8", "int16", "uint16", "int32", "uint32", "char", "byte", "octet"]);
const BIGINT_TYPES = new Set(["int64", "uint64"]);
const FLOAT_TYPES = new Set(["float32", "float64"]);
const INTEGER_TEXT = /^-?(0|[1-9]\d*)$/;

function describe(json) {
  if (json === null) return "null";
  if (isLosslessNumber(json)) return json.value;
  if (Array.isArray(json)) return `array[${json.length}]`;
  if (typeof json === "object") return "object";
  return JSON.stringify(json);
}

function describeDecoded(v) {
  if (typeof v === "bigint") return `${v}n`;
  if (ArrayBuffer.isView(v) || Array.isArray(v)) return `array[${v.length}]`;
  if (v !== null && typeof v === "object") return "object";
  return String(v);
}

function isPlainObject(v) {
  return v !== null && typeof v === "object" && !Array.isArray(v) && !isLosslessNumber(v) && !ArrayBuffer.isView(v);
}

function compareStruct(compiled, structName, expected, actual, path, fail) {
  const def = compiled.structs.get(structName);
  if (def == undefined) return fail(path, `unknown type ${structName}`);
  if (def.aggregatedKind !== "struct") return fail(path, `${structName} is a union: not supported by this checker`);
  if (!isPlainObject(expected)) return fail(path, `expected object (${structName}) in JSONL, found ${describe(expected)}`);
  const fields = def.definitions.filter((f) => f.isConstant !== true);
  const names = new Set(fields.map((f) => f.name));
  for (const key of Object.keys(expected)) {
    if (!names.has(key)) fail(`${path}.${key}`, `present in JSONL, not a member of ${structName}`);
  }
  for (const key of Object.keys(actual)) {
    if (!names.has(key)) fail(`${path}.${key}`, `decoded, not a member of ${structName}`);
  }
  for (const field of fields) {
    const fpath = `${path}.${field.name}`;
    if (!Object.prototype.hasOwnProperty.call(expected, field.name)) {
      fail(fpath, `missing in JSONL (decoded ${describeDecoded(actual[field.name])})`);
      continue;
    }
    if (!Object.prototype.hasOwnProperty.call(actual, field.name)) {
      fail(fpath, `missing in decoded message`);
      continue;
    }
    const enumName = compiled.memberEnum.get(`${structName}::${field.name}`);
    const dims = field.isArray === true ? (field.arrayLengths ?? [undefined]) : [];
    compareDims(compiled, field, enumName, dims, 0, expected[field.name], actual[field.name], fpath, fail);
  }
}

function compareDims(compiled, field, enumName, dims, depth, expected, actual, path, fail) {
  if (depth === dims.length) return compareScalar(compiled, field, enumName, expected, actual, path, fail);
  if (!Array.isArray(expected)) return fail(path, `expected array in JSONL, found ${describe(expected)}`);
  if (!(Array.isArray(actual) || ArrayBuffer.isView(actual))) return fail(path, `decoded value is not an array`);
  if (expected.length !== actual.length) {
    return fail(path, `length ${expected.length} in JSONL, ${actual.length} decoded`);
  }
  if (dims[depth] != undefined && actual.length !== dims[depth]) fail(path, `fixed array of ${dims[depth]} decoded with ${actual.length}`);
  if (depth === 0 && field.arrayUpperBound != undefined && actual.length > field.arrayUpperBound) {
    fail(path, `length ${actual.length} exceeds the IDL bound ${field.arrayUpperBound}`);
  }
  for (let i = 0; i < actual.length; i++) {
    compareDims(compiled, field, enumName, dims, depth + 1, expected[i], actual[i], `${path}[${i}]`, fail);
  }
}

function compareScalar(compiled, field, enumName, expected, actual, path, fail) {
  if (field.isComplex === true) return compareStruct(compiled, field.type, expected, actual, path, fail);
  if (enumName != undefined) {
    const name = compiled.enums.get(enumName)?.get(actual);
    if (name == undefined) return fail(path, `decoded ${actual} is no enumerator of ${enumName}`);
    if (expected !== name) return fail(path, `JSONL ${describe(expected)}, decoded ${name} (${actual})`);
    return;
  }
  const type = field.type;
  if (type === "bool") {
    if (typeof expected !== "boolean") return fail(path, `expected true/false in JSONL, found ${describe(expected)}`);
    if (expected !== actual) fail(path, `JSONL ${expected}, decoded ${actual}`);
  } else if (type === "string") {
    if (typeof expected !== "string") return fail(path, `expected string in JSONL, found ${describe(expected)}`);
    if (expected !== actual) fail(path, `JSONL ${JSON.stringify(expected)}, decoded ${JSON.stringify(actual)}`);
  } else if (BIGINT_TYPES.has(type)) {
    if (!isLosslessNumber(expected) || !INTEGER_TEXT.test(expected.value)) return fail(path, `expected an integer in JSONL, found ${describe(expected)}`);
    if (typeof actual !== "bigint") return fail(path, `decoded ${type} is not a BigInt (${typeof actual})`);
    if (BigInt(expected.value) !== actual) fail(path, `JSONL ${expected.value}, decoded ${actual}`);
  } else if (INT_TYPES.has(type)) {
    if (!isLosslessNumber(expected) || !INTEGER_TEXT.test(expected.value)) return fail(path, `expected an integer in JSONL, found ${describe(expected)}`);
    if (Number(expected.value) !== actual) fail(path, `JSONL ${expected.value}, decoded ${actual}`);
  } else if (FLOAT_TYPES.has(type)) {
    if (!Number.isFinite(actual)) {
      if (expected !== null) fail(path, `decoded ${actual}, JSONL ${describe(expected)} (NaN and infinities must be null)`);
      return;
    }
    if (!isLosslessNumber(expected)) return fail(path, `expected a number in JSONL, found ${describe(expected)} (decoded ${actual})`);
    const parsed = type === "float32" ? Math.fround(Number(expected.value)) : Number(expected.value);
    if (parsed !== actual) fail(path, `JSONL ${expected.value}, decoded ${actual}`);
  } else {
    fail(path, `type ${type} not supported by this checker`);
  }
}

// ---------------------------------------------------------------------------------------------
// Samples file

const SAMPLE_KEYS = ["log_time", "publish_time", "topic", "sequence", "sample"];

async function* readSamples(path) {
  const lines = createInterface({ input: createReadStream(path, { encoding: "utf8" }), crlfDelay: Infinity });
  let lineNo = 0;
  for await (const line of lines) {
    lineNo += 1;
    if (line.trim() === "") continue;
    let value;
    try {
      value = parseLosslessJson(line, null, {
        onDuplicateKey: ({ key }) => { throw new Error(`duplicate key "${key}"`); },
      });
    } catch (error) {
      throw new CheckError(`${path}:${lineNo}: not JSON: ${error.message}`);
    }
    if (!isPlainObject(value)) throw new CheckError(`${path}:${lineNo}: not a JSON object`);
    for (const key of SAMPLE_KEYS) {
      if (!(key in value)) throw new CheckError(`${path}:${lineNo}: missing "${key}"`);
    }
    for (const key of Object.keys(value)) {
      if (!SAMPLE_KEYS.includes(key)) throw new CheckError(`${path}:${lineNo}: unexpected key "${key}"`);
    }
    for (const key of ["log_time", "publish_time", "sequence"]) {
      if (!isLosslessNumber(value[key]) || !INTEGER_TEXT.test(value[key].value)) {
        throw new CheckError(`${path}:${lineNo}: "${key}" must be an integer, found ${describe(value[key])}`);
      }
    }
    if (typeof value.topic !== "string") throw new CheckError(`${path}:${lineNo}: "topic" must be a string`);
    yield {
      lineNo,
      logTime: BigInt(value.log_time.value),
      publishTime: BigInt(value.publish_time.value),
      sequence: BigInt(value.sequence.value),
      topic: value.topic,
      sample: value.sample,
    };
  }
}

/** Groups consecutive items of an async iterator that share a log time. */
async function* groupByLogTime(iterable) {
  let group = [];
  for await (const item of iterable) {
    if (group.length > 0 && item.logTime !== group[0].logTime) {
      yield group;
      group = [];
    }
    group.push(item);
  }
  if (group.length > 0) yield group;
}

// ---------------------------------------------------------------------------------------------
// Files

async function openReadable(path) {
  const handle = await open(path, "r");
  const { size } = await handle.stat();
  return {
    handle,
    size: BigInt(size),
    readable: {
      size: async () => BigInt(size),
      read: async (offset, length) => {
        if (offset < 0n || length < 0n || offset + length > BigInt(size)) {
          throw new Error(`read of ${length} bytes at ${offset} is outside the file (${size} bytes)`);
        }
        if (length > BigInt(Number.MAX_SAFE_INTEGER)) throw new Error(`read of ${length} bytes is too large`);
        const buffer = new Uint8Array(Number(length));
        let done = 0;
        while (done < buffer.byteLength) {
          const { bytesRead } = await handle.read(buffer, done, buffer.byteLength - done, Number(offset) + done);
          if (bytesRead === 0) throw new Error(`unexpected end of file at ${Number(offset) + done}`);
          done += bytesRead;
        }
        return buffer;
      },
    },
  };
}

async function crcOfRange(handle, end) {
  let crc = crc32Init();
  const buffer = new Uint8Array(CRC_PIECE);
  let position = 0;
  while (position < end) {
    const want = Math.min(CRC_PIECE, end - position);
    const { bytesRead } = await handle.read(buffer, 0, want, position);
    if (bytesRead === 0) throw new CheckError(`unexpected end of file at ${position} computing the data section CRC`);
    crc = crc32Update(crc, buffer.subarray(0, bytesRead));
    position += bytesRead;
  }
  return crc32Final(crc);
}

function crcHex(value) {
  return `0x${(value >>> 0).toString(16).padStart(8, "0")}`;
}

// ---------------------------------------------------------------------------------------------
// Indexed mode

async function checkIndexed(opts, expectedIdlText) {
  const decompressHandlers = await loadDecompressHandlers();
  const { handle, readable } = await openReadable(opts.file);
  try {
    let reader;
    try {
      reader = await McapIndexedReader.Initialize({ readable, decompressHandlers });
    } catch (error) {
      throw new CheckError(`McapIndexedReader.Initialize failed (magic, header, footer, summary or summary CRC): ${error.message}`);
    }
    const summary = new Failures();
    if (reader.footer.summaryCrc === 0) summary.add("footer summary_crc is 0 (no summary CRC written)");
    if (reader.schemasById.size === 0) summary.add("summary has no Schema records");
    if (reader.channelsById.size === 0) summary.add("summary has no Channel records");
    if (reader.statistics == undefined) summary.add("summary has no Statistics record");
    const stats = reader.statistics;
    if (stats != undefined && stats.messageCount > 0n && reader.chunkIndexes.length === 0) {
      summary.add(`statistics count ${stats.messageCount} messages but the summary has no ChunkIndex records`);
    }
    if (stats != undefined) {
      if (stats.schemaCount !== reader.schemasById.size) summary.add(`statistics.schemaCount ${stats.schemaCount}, summary has ${reader.schemasById.size} schemas`);
      if (stats.channelCount !== reader.channelsById.size) summary.add(`statistics.channelCount ${stats.channelCount}, summary has ${reader.channelsById.size} channels`);
      if (stats.chunkCount !== reader.chunkIndexes.length) summary.add(`statistics.chunkCount ${stats.chunkCount}, summary has ${reader.chunkIndexes.length} chunk indexes`);
    }
    for (const channel of reader.channelsById.values()) {
      if (channel.messageEncoding !== "cdr") summary.add(`channel ${channel.id} "${channel.topic}": message encoding "${channel.messageEncoding}", expected "cdr"`);
      if (channel.schemaId === 0) summary.add(`channel ${channel.id} "${channel.topic}": no schema (schema_id 0)`);
      else if (!reader.schemasById.has(channel.schemaId)) summary.add(`channel ${channel.id} "${channel.topic}": schema ${channel.schemaId} not in the summary`);
    }

    // Data section CRC, computed here over [0, DataEnd).
    const dataEnd = Number(reader.dataEndOffset);
    const fileCrc = reader.dataSectionCrc; // undefined when the file says 0
    const ourCrc = await crcOfRange(handle, dataEnd);
    if (fileCrc == undefined) summary.add(`DataEnd data_section_crc is 0 (computed ${crcHex(ourCrc)} over bytes [0, ${dataEnd}))`);
    else if (fileCrc !== ourCrc) summary.add(`data section CRC ${crcHex(ourCrc)} over bytes [0, ${dataEnd}) differs from DataEnd's ${crcHex(fileCrc)}`);

    // Each chunk must carry a CRC of its records (readMessages validates it only when non-zero).
    for (const [i, chunkIndex] of reader.chunkIndexes.entries()) {
      const crcOffset = chunkIndex.chunkStartOffset + 1n + 8n + 8n + 8n + 8n; // opcode, length, start, end, size
      const bytes = await readable.read(crcOffset, 4n);
      const crc = new DataView(bytes.buffer, bytes.byteOffset, 4).getUint32(0, true);
      if (crc === 0) summary.add(`chunk ${i} at offset ${chunkIndex.chunkStartOffset}: uncompressed_crc is 0`);
    }
    summary.throwIfAny("summary");

    // Messages, in the reader's log-time order, against the samples file.
    const compiledBySchema = new Map();
    const compiledFor = (channel) => {
      let compiled = compiledBySchema.get(channel.schemaId);
      if (compiled == undefined) {
        compiled = compileSchema(reader.schemasById.get(channel.schemaId), expectedIdlText);
        compiledBySchema.set(channel.schemaId, compiled);
      }
      return compiled;
    };
    const mismatches = new Failures();
    const fileTopics = {};
    const sampleTopics = {};
    const perChannel = new Map();
    let index = 0;
    let minTime, maxTime;

    async function* messages() {
      try {
        for await (const message of reader.readMessages({ validateCrcs: true })) {
          const channel = reader.channelsById.get(message.channelId);
          if (channel == undefined) throw new CheckError(`message ${index}: channel ${message.channelId} not in the summary`);
          const i = index++;
          fileTopics[channel.topic] = (fileTopics[channel.topic] ?? 0) + 1;
          perChannel.set(channel.id, (perChannel.get(channel.id) ?? 0n) + 1n);
          if (minTime == undefined || message.logTime < minTime) minTime = message.logTime;
          if (maxTime == undefined || message.logTime > maxTime) maxTime = message.logTime;
          yield { index: i, message, channel, logTime: message.logTime };
        }
      } catch (error) {
        if (error instanceof CheckError) throw error;
        throw new CheckError(`readMessages failed after ${index} messages (chunk CRC, decompression or indexes): ${error.message}`);
      }
    }
    async function* samples() {
      for await (const sample of readSamples(opts.samples)) {
        sampleTopics[sample.topic] = (sampleTopics[sample.topic] ?? 0) + 1;
        yield sample;
      }
    }

    const compareOne = (item, sample) => {
      const { index: i, message, channel } = item;
      const where = `message ${i} (${channel.topic}, seq ${message.sequence}, JSONL line ${sample.lineNo})`;
      const fail = (path, text) => mismatches.add(`${where} ${path}: ${text}`);
      if (sample.topic !== channel.topic) fail("topic", `JSONL "${sample.topic}", file "${channel.topic}"`);
      if (sample.sequence !== BigInt(message.sequence)) fail("sequence", `JSONL ${sample.sequence}, file ${message.sequence}`);
      if (sample.logTime !== message.logTime) fail("log_time", `JSONL ${sample.logTime}, file ${message.logTime}`);
      if (sample.publishTime !== message.publishTime) fail("publish_time", `JSONL ${sample.publishTime}, file ${message.publishTime}`);
      const compiled = compiledFor(channel);
      let decoded;
      try {
        decoded = decodeMessage(compiled, message.data, `message ${i} (${channel.topic}, seq ${message.sequence})`);
      } catch (error) {
        if (!(error instanceof CheckError)) throw error;
        return mismatches.add(error.message);
      }
      compareStruct(compiled, compiled.schema.name, sample.sample, decoded, "sample", fail);
    };

    // Walk both sides one log time at a time; inside a log time, pair by (topic, sequence) and then
    // by order, so ties the reader may order differently from swarmctl do not matter.
    const fileGroups = groupByLogTime(messages());
    const sampleGroups = groupByLogTime(samples());
    let fileGroup = (await fileGroups.next()).value;
    let sampleGroup = (await sampleGroups.next()).value;
    while (fileGroup != undefined || sampleGroup != undefined) {
      if (fileGroup != undefined && sampleGroup != undefined && fileGroup[0].logTime === sampleGroup[0].logTime) {
        const pending = new Map();
        for (const sample of sampleGroup) {
          const key = `${sample.topic}\u0000${sample.sequence}`;
          if (!pending.has(key)) pending.set(key, []);
          pending.get(key).push(sample);
        }
        const unmatched = [];
        for (const item of fileGroup) {
          const queue = pending.get(`${item.channel.topic}\u0000${item.message.sequence}`);
          if (queue != undefined && queue.length > 0) compareOne(item, queue.shift());
          else unmatched.push(item);
        }
        const leftover = [...pending.values()].flat().sort((a, b) => a.lineNo - b.lineNo);
        for (const item of unmatched) {
          const sample = leftover.shift();
          if (sample != undefined) compareOne(item, sample);
          else mismatches.add(`message ${item.index} (${item.channel.topic}, seq ${item.message.sequence}, log_time ${item.logTime}): in the file, no JSONL line for it`);
        }
        for (const sample of leftover) {
          mismatches.add(`JSONL line ${sample.lineNo} (${sample.topic}, seq ${sample.sequence}, log_time ${sample.logTime}): no message in the file for it`);
        }
        fileGroup = (await fileGroups.next()).value;
        sampleGroup = (await sampleGroups.next()).value;
      } else if (sampleGroup == undefined || (fileGroup != undefined && fileGroup[0].logTime < sampleGroup[0].logTime)) {
        for (const item of fileGroup) {
          mismatches.add(`message ${item.index} (${item.channel.topic}, seq ${item.message.sequence}, log_time ${item.logTime}): in the file, no JSONL line with that log_time`);
        }
        fileGroup = (await fileGroups.next()).value;
      } else {
        for (const sample of sampleGroup) {
          mismatches.add(`JSONL line ${sample.lineNo} (${sample.topic}, seq ${sample.sequence}, log_time ${sample.logTime}): no message in the file with that log_time`);
        }
        sampleGroup = (await sampleGroups.next()).value;
      }
    }

    const total = index;
    const sampleTotal = Object.values(sampleTopics).reduce((a, b) => a + b, 0);
    const counts = new Failures();
    if (total !== sampleTotal) counts.add(`the file has ${total} messages, the JSONL ${sampleTotal} lines`);
    for (const topic of new Set([...Object.keys(fileTopics), ...Object.keys(sampleTopics)])) {
      if ((fileTopics[topic] ?? 0) !== (sampleTopics[topic] ?? 0)) counts.add(`topic ${topic}: ${fileTopics[topic] ?? 0} messages in the file, ${sampleTopics[topic] ?? 0} in the JSONL`);
    }
    if (stats.messageCount !== BigInt(total)) counts.add(`statistics.messageCount ${stats.messageCount}, read ${total}`);
    for (const channel of reader.channelsById.values()) {
      const stated = stats.channelMessageCounts.get(channel.id) ?? 0n;
      const read = perChannel.get(channel.id) ?? 0n;
      if (stated !== read) counts.add(`statistics.channelMessageCounts[${channel.id} "${channel.topic}"] ${stated}, read ${read}`);
    }
    for (const id of stats.channelMessageCounts.keys()) {
      if (!reader.channelsById.has(id)) counts.add(`statistics.channelMessageCounts names channel ${id}, not in the summary`);
    }
    if (total > 0) {
      if (stats.messageStartTime !== minTime) counts.add(`statistics.messageStartTime ${stats.messageStartTime}, earliest log_time read ${minTime}`);
      if (stats.messageEndTime !== maxTime) counts.add(`statistics.messageEndTime ${stats.messageEndTime}, latest log_time read ${maxTime}`);
    }
    if (opts.minMessages != undefined && total < opts.minMessages) counts.add(`read ${total} messages, fewer than --min-messages ${opts.minMessages}`);

    if (!mismatches.ok || !counts.ok) {
      const parts = [];
      if (!counts.ok) parts.push(`counts: ${counts.count} problem(s)\n  ${counts.lines.join("\n  ")}`);
      if (!mismatches.ok) {
        const more = mismatches.count > mismatches.lines.length ? `\n  ... and ${mismatches.count - mismatches.lines.length} more` : "";
        parts.push(`samples: ${mismatches.count} mismatch(es)\n  ${mismatches.lines.join("\n  ")}${more}`);
      }
      throw new CheckError(parts.join("\n"));
    }
    return { messages: total, chunks: reader.chunkIndexes.length, topics: sortedObject(fileTopics), data_section_crc: "ok" };
  } finally {
    await handle.close();
  }
}

function sortedObject(object) {
  return Object.fromEntries(Object.entries(object).sort(([a], [b]) => (a < b ? -1 : a > b ? 1 : 0)));
}

// ---------------------------------------------------------------------------------------------
// Stream mode

async function checkStream(opts, expectedIdlText) {
  const decompressHandlers = await loadDecompressHandlers();
  // includeChunks: the reader yields a Chunk record only once the whole chunk has arrived (and then
  // the chunk's own records), so counting them counts the complete chunks.
  const reader = new McapStreamReader({ includeChunks: true, validateCrcs: true, decompressHandlers });
  const schemas = new Map();
  const channels = new Map();
  const compiledBySchema = new Map();
  const topics = {};
  let messages = 0;
  let chunks = 0;
  let records = 0;
  let offset = 0;

  const handle = await open(opts.file, "r");
  try {
    const buffer = new Uint8Array(STREAM_PIECE);
    for (;;) {
      const { bytesRead } = await handle.read(buffer, 0, STREAM_PIECE, offset);
      if (bytesRead === 0) break;
      offset += bytesRead;
      if (reader.done()) throw new CheckError(`bytes after the footer and closing magic (at ${offset - bytesRead})`);
      try {
        reader.append(buffer.slice(0, bytesRead));
      } catch (error) {
        throw new CheckError(`McapStreamReader.append failed at file offset ${offset}: ${error.message}`);
      }
      for (;;) {
        let record;
        try {
          record = reader.nextRecord();
        } catch (error) {
          throw new CheckError(`McapStreamReader.nextRecord failed after ${records} records (${messages} messages, ${chunks} chunks; file read up to ${offset}): ${error.message}`);
        }
        if (record == undefined) break;
        records += 1;
        if (records === 1 && record.type !== "Header") throw new CheckError(`first record is ${record.type}, expected Header`);
        switch (record.type) {
          case "Chunk":
            chunks += 1;
            break;
          case "Schema": {
            const existing = schemas.get(record.id);
            if (existing != undefined && (existing.name !== record.name || existing.encoding !== record.encoding || Buffer.compare(existing.data, record.data) !== 0)) {
              throw new CheckError(`schema ${record.id} is written twice with different contents`);
            }
            schemas.set(record.id, record);
            break;
          }
          case "Channel":
            if (record.messageEncoding !== "cdr") throw new CheckError(`channel ${record.id} "${record.topic}": message encoding "${record.messageEncoding}", expected "cdr"`);
            if (record.schemaId === 0) throw new CheckError(`channel ${record.id} "${record.topic}" has no schema (schema_id 0)`);
            if (!schemas.has(record.schemaId)) throw new CheckError(`channel ${record.id} "${record.topic}" comes before its schema ${record.schemaId}`);
            channels.set(record.id, record);
            break;
          case "Message": {
            const channel = channels.get(record.channelId);
            let compiled = compiledBySchema.get(channel.schemaId);
            if (compiled == undefined) {
              compiled = compileSchema(schemas.get(channel.schemaId), expectedIdlText);
              compiledBySchema.set(channel.schemaId, compiled);
            }
            decodeMessage(compiled, record.data, `message ${messages} (${channel.topic}, seq ${record.sequence})`);
            topics[channel.topic] = (topics[channel.topic] ?? 0) + 1;
            messages += 1;
            break;
          }
          default:
            break;
        }
      }
    }
  } finally {
    await handle.close();
  }
  if (records === 0) throw new CheckError("no complete record in the file (not MCAP, or cut inside the header)");
  if (opts.minMessages != undefined && messages < opts.minMessages) {
    throw new CheckError(`read ${messages} messages in ${chunks} complete chunks, fewer than --min-messages ${opts.minMessages}`);
  }
  return { messages, complete_chunks: chunks, done: reader.done(), topics: sortedObject(topics), trailing_bytes: reader.bytesRemaining() };
}

// ---------------------------------------------------------------------------------------------

async function main() {
  let opts;
  try {
    opts = parseArgs(process.argv.slice(2));
    await requireFile(opts.file, "--file");
    if (opts.samples != undefined) await requireFile(opts.samples, "--samples");
    if (opts.idl != undefined) await requireFile(opts.idl, "--idl");
  } catch (error) {
    if (!(error instanceof UsageError)) throw error;
    if (error.message) process.stderr.write(`check_recording: ${error.message}\n`);
    process.stderr.write(`${USAGE}\n`);
    return 2;
  }
  try {
    const idlText = opts.idl != undefined ? await readFile(opts.idl, "utf8") : undefined;
    const result = opts.stream ? await checkStream(opts, idlText) : await checkIndexed(opts, idlText);
    process.stdout.write(`${JSON.stringify(result)}\n`);
    return 0;
  } catch (error) {
    if (error instanceof CheckError) {
      process.stderr.write(`check_recording: ${opts.file}: FAILED\n${error.message}\n`);
    } else {
      process.stderr.write(`check_recording: ${opts.file}: FAILED (unexpected error)\n${error?.stack ?? error}\n`);
    }
    return 1;
  }
}

process.exitCode = await main();
