#!/usr/bin/env node
// Decodes a LAZ file with laz-perf (npm, an implementation independent of Lucent's) for
// Lucent's cross-checks and speed benchmark.
//
//   node decode.js IN.laz --las OUT.las      a LAS laid out like the references in
//                                            shared/data/laz_samples (see SOURCE.txt)
//   node decode.js IN.laz --records OUT.bin  the decoded point records only
//   node decode.js IN.laz --bench RUNS       decodes RUNS times into memory and prints
//                                            one JSON line of timings
//
// The LAS layout: the header unchanged except offset to point data, number of VLRs, the
// point format's compression bits and, for LAS 1.4, the EVLR start and count (zeroed);
// then the VLRs minus LASzip's ("laszip encoded"/22204) and COPC's (user "copc"); then
// the records in file order. Exits 1 with a one-line message on any failure.
'use strict';
const fs = require('fs');

const started = process.hrtime.bigint();
const seconds = (from, to) => Number(to - from) / 1e9;

function fail(message) {
  process.stderr.write(`lazperf: ${message}\n`);
  process.exit(1);
}

function vlrsToKeep(file) {
  const headerSize = file.readUInt16LE(94);
  const vlrCount = file.readUInt32LE(100);
  const kept = [];
  let at = headerSize;
  for (let i = 0; i < vlrCount; ++i) {
    if (at + 54 > file.length) fail(`VLR ${i} runs past the end of the file`);
    const user = file.toString('latin1', at + 2, at + 18).replace(/\0.*$/s, '');
    const record = file.readUInt16LE(at + 18);
    const length = 54 + file.readUInt16LE(at + 20);
    const laszip = user === 'laszip encoded' && record === 22204;
    if (!laszip && user !== 'copc') kept.push(file.subarray(at, at + length));
    at += length;
  }
  return { headerSize, kept };
}

function referenceHeader(file, headerSize, keptVlrs) {
  const header = Buffer.from(file.subarray(0, headerSize));
  const vlrBytes = keptVlrs.reduce((n, v) => n + v.length, 0);
  header.writeUInt32LE(headerSize + vlrBytes, 96);
  header.writeUInt32LE(keptVlrs.length, 100);
  header[104] &= 0x3f;
  const minor = header[25];
  if (minor >= 4 && headerSize >= 247) {
    header.writeBigUInt64LE(0n, 235);
    header.writeUInt32LE(0, 243);
  }
  return header;
}

async function main() {
  const [input, mode, target] = process.argv.slice(2);
  if (!input || !['--las', '--records', '--bench'].includes(mode) || !target)
    fail('usage: decode.js IN.laz (--las OUT.las | --records OUT.bin | --bench RUNS)');
  let file;
  try {
    file = fs.readFileSync(input);
  } catch (e) {
    fail(`${input}: cannot read (${e.code || e.message})`);
  }
  if (file.length < 227 || file.toString('latin1', 0, 4) !== 'LASF') fail(`${input}: not a LAS/LAZ file`);

  const { create } = require('laz-perf');
  const lazPerf = await create();
  const loaded = process.hrtime.bigint();

  const input_ = lazPerf._malloc(file.length);
  lazPerf.HEAPU8.set(file, input_);
  const laszip = new lazPerf.LASZip();
  try {
    laszip.open(input_, file.length);
  } catch (e) {
    fail(`${input}: laz-perf cannot open it (${e.message || e})`);
  }
  const count = laszip.getCount();
  const length = laszip.getPointLength();
  const opened = process.hrtime.bigint();

  if (mode === '--bench') {
    // All records decoded into one buffer in the module's memory: no copy per point.
    const runs = Number(target);
    const out = lazPerf._malloc(count * length);
    if (!out) fail(`${input}: cannot allocate ${count * length} bytes in the WASM heap`);
    const times = [], cpu = [];
    for (let r = 0; r < runs; ++r) {
      const reader = r === 0 ? laszip : new lazPerf.LASZip();
      if (r > 0) reader.open(input_, file.length);
      const t0 = process.hrtime.bigint(), c0 = process.cpuUsage();
      for (let i = 0; i < count; ++i) reader.getPoint(out + i * length);
      times.push(seconds(t0, process.hrtime.bigint()));
      const c = process.cpuUsage(c0);  // the process's CPU time (node's helper threads included)
      cpu.push((c.user + c.system) / 1e6);
      reader.delete();
    }
    const checksum = lazPerf.HEAPU8.subarray(out, out + count * length).reduce((a, b) => (a + b) >>> 0, 0);
    process.stdout.write(JSON.stringify({ points: count, record: length, startup_s: seconds(started, loaded),
                                          open_s: seconds(loaded, opened), decode_s: times, cpu_s: cpu, checksum }) + '\n');
    return;
  }

  // Decode in blocks so a large file never needs all its records in the WASM heap.
  const block = 65536;
  const scratch = lazPerf._malloc(block * length);
  const fd = fs.openSync(target + '.part', 'w');
  if (mode === '--las') {
    const { headerSize, kept } = vlrsToKeep(file);
    fs.writeSync(fd, referenceHeader(file, headerSize, kept));
    for (const v of kept) fs.writeSync(fd, v);
  }
  try {
    for (let done = 0; done < count; done += block) {
      const n = Math.min(block, count - done);
      for (let i = 0; i < n; ++i) laszip.getPoint(scratch + i * length);
      fs.writeSync(fd, lazPerf.HEAPU8.subarray(scratch, scratch + n * length));
    }
  } catch (e) {
    fs.closeSync(fd);
    fs.unlinkSync(target + '.part');
    fail(`${input}: laz-perf failed while decoding (${e.message || e})`);
  }
  fs.closeSync(fd);
  fs.renameSync(target + '.part', target);
  laszip.delete();
}

main().catch((e) => fail(e.message || String(e)));
