// Issue 7, benchmark 1: the physics step of the "Varying number" scene in every engine, in
// interleaved runs (for each n, round after round: every engine once, each in a fresh
// process, our native build too), median ms per tick and its ratio to our simd128 wasm
// build. Prints Markdown tables and writes everything as JSON. bench/physics.sh runs it
// after exporting the scenes and building the wasm and native programs:
//
//   node run.mjs [--scenes DIR] [--out results.json] [--n 100,500,2000,10000] [--rounds 3]
//       [--ticks 2000=1000,10000=200] [--rounds-at 10000=1] [--engines box2dweb,planck,…]
//
// --ticks N=T runs the first T ticks of the schedule instead of the scene's 3,000 at that
// n, for every engine alike, so the ratios always compare the same ticks.
import { spawnSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { median } from './common.mjs';

const HERE = path.dirname(fileURLToPath(import.meta.url));
const OURS = 'ours:simd';
const NATIVE = path.join(HERE, '../../target/release/examples/bench_physics');
const ENGINES = [
  'box2dweb',
  'planck',
  'rapier:compat',
  'rapier:deterministic',
  'rapier:simd',
  'ours:scalar',
  OURS,
  'native',
];
const LABELS = {
  box2dweb: 'box2dweb 2.1.0',
  planck: 'planck 1.5.0',
  'rapier:compat': '@dimforge/rapier2d-compat 0.21.0',
  'rapier:deterministic': '@dimforge/rapier2d-deterministic-compat 0.20.0',
  'rapier:simd': '@dimforge/rapier2d-simd-compat 0.19.3',
  'ours:scalar': 'ours, wasm (no simd128)',
  'ours:simd': 'ours, wasm +simd128',
  'ours:hwsqrt': 'ours, wasm +simd128 with the sqrt instruction (hw-sqrt-experiment.sh)',
  native: 'ours, native (x86_64)',
};

function options(argv) {
  const get = (flag, fallback) => {
    const i = argv.indexOf(flag);
    return i < 0 ? fallback : argv[i + 1];
  };
  const perN = (text) =>
    Object.fromEntries(
      (text ?? '')
        .split(',')
        .filter(Boolean)
        .map((kv) => kv.split('=').map(Number)),
    );
  return {
    scenes: get('--scenes', path.join(HERE, '../../target/bench-physics/scenes')),
    out: get('--out', path.join(HERE, '../../target/bench-physics/results.json')),
    ns: get('--n', '100,500,2000,10000').split(',').map(Number),
    rounds: Number(get('--rounds', 3)),
    ticksAt: perN(get('--ticks', '')),
    roundsAt: perN(get('--rounds-at', '')),
    engines: get('--engines', ENGINES.join(',')).split(','),
  };
}

/** Our core natively (tests/examples/bench_physics.rs), one run, interleaved like the rest. */
function runNative(n, ticks) {
  const dir = mkdtempSync(path.join(tmpdir(), 'bench-physics-'));
  const json = path.join(dir, 'native.json');
  const child = spawnSync(NATIVE, ['--n', String(n), '--ticks', String(ticks), '--rounds', '1', '--json', json], {
    encoding: 'utf8',
  });
  if (child.status !== 0) throw new Error(`native run failed:\n${child.stderr}`);
  const [r] = JSON.parse(readFileSync(json, 'utf8'));
  rmSync(dir, { recursive: true });
  return {
    ...r,
    engine: 'native',
    settings: 'swarm-core natively (x86_64, release, LTO): the same Rust step as the wasm builds',
  };
}

function runOnce(engine, scenePath, ticks) {
  if (engine === 'native') return runNative(JSON.parse(readFileSync(scenePath, 'utf8')).n, ticks);
  const child = spawnSync(process.execPath, [path.join(HERE, 'run-one.mjs'), engine, scenePath, String(ticks)], {
    encoding: 'utf8',
    maxBuffer: 1 << 24,
  });
  if (child.status !== 0) throw new Error(`${engine} on ${scenePath} failed:\n${child.stderr}`);
  return JSON.parse(child.stdout.trim().split('\n').pop());
}

const fmt = (ms) => (ms >= 100 ? ms.toFixed(0) : ms >= 10 ? ms.toFixed(1) : ms >= 1 ? ms.toFixed(2) : ms.toFixed(3));

const opt = options(process.argv.slice(2));
const results = {
  date: new Date().toISOString(),
  node: process.version,
  rounds: opt.rounds,
  engines: opt.engines,
  n: {},
};

for (const n of opt.ns) {
  const scenePath = path.join(opt.scenes, `n${n}.json`);
  const scene = JSON.parse(readFileSync(scenePath, 'utf8'));
  const ticks = opt.ticksAt[n] ?? scene.ticks;
  const rounds = opt.roundsAt[n] ?? opt.rounds;
  const runs = Object.fromEntries(opt.engines.map((e) => [e, []]));
  for (let round = 0; round < rounds; round++) {
    for (const engine of opt.engines) {
      const r = runOnce(engine, scenePath, ticks);
      runs[engine].push(r);
      process.stderr.write(
        `n = ${n}, round ${round + 1}/${rounds}: ${engine.padEnd(22)} ${fmt(r.median_ms).padStart(7)} ms/tick (mean ${fmt(r.mean_ms)})\n`,
      );
    }
  }
  const entry = { ticks, rounds, engines: {} };
  for (const engine of opt.engines) {
    const rs = runs[engine];
    entry.engines[engine] = {
      median_ms: median(rs.map((r) => r.median_ms)),
      round_medians_ms: rs.map((r) => r.median_ms),
      mean_ms: rs.reduce((s, r) => s + r.mean_ms, 0) / rs.length,
      settings: rs[0].settings,
      allocations_per_tick: rs[0].allocations_per_tick,
      hash: rs[0].hash,
      summary: rs[0].summary,
    };
  }
  results.n[n] = entry;
}

// Ratios to ours (simd128 wasm) and the table.
const ours = (n) => results.n[n].engines[OURS]?.median_ms;
const rows = [...opt.engines.filter((e) => e !== OURS && e !== 'native'), OURS, 'native'];
const lines = [];
const header = opt.ns.map((n) => {
  const e = results.n[n];
  const note = e.ticks !== 3000 || e.rounds !== opt.rounds
    ? ` (${e.ticks} ticks, ${e.rounds} round${e.rounds > 1 ? 's' : ''})` : '';
  return `n = ${n.toLocaleString('en')}${note}`;
});
lines.push(`| engine | ${header.join(' | ')} |`);
lines.push(`|---|${opt.ns.map(() => '---:').join('|')}|`);
for (const engine of rows) {
  const cells = opt.ns.map((n) => {
    const r = results.n[n].engines[engine];
    if (!r) return '–';
    const base = ours(n);
    r.ratio_to_ours = base ? r.median_ms / base : null;
    return engine === OURS ? `**${fmt(r.median_ms)}**` : `${fmt(r.median_ms)} (${r.ratio_to_ours.toFixed(2)}×)`;
  });
  if (cells.every((c) => c === '–')) continue;
  const label = LABELS[engine] ?? engine;
  lines.push(`| ${engine === OURS ? `**${label}**` : label} | ${cells.join(' | ')} |`);
}
lines.push('');
lines.push('Median ms per tick (the median over a run\'s ticks, then over the runs); in brackets, that time divided by ours (wasm +simd128): above 1 is slower than ours.');

// Determinism: the wasm builds' final-state hashes against the native one.
lines.push('');
lines.push(`| n | ticks | native hash | ${opt.engines.filter((e) => e.startsWith('ours')).map((e) => `${LABELS[e]} hash`).join(' | ')} |`);
lines.push(`|---|---|---|${opt.engines.filter((e) => e.startsWith('ours')).map(() => '---').join('|')}|`);
let identical = true;
for (const n of opt.ns) {
  const e = results.n[n];
  const nat = e.engines.native?.hash ?? '(no native run)';
  const cells = opt.engines
    .filter((x) => x.startsWith('ours'))
    .map((x) => {
      const same = e.engines[x].hash === nat;
      identical &&= same;
      return `${e.engines[x].hash} ${same ? '(identical)' : '(DIFFERS)'}`;
    });
  lines.push(`| ${n} | ${e.ticks} | ${nat} | ${cells.join(' | ')} |`);
}
results.wasm_hashes_identical_to_native = identical;

// End states: the engines ran the same scene (swarm mean, hexagon pose after the run).
lines.push('');
lines.push(`End state at n = ${opt.ns[1] ?? opt.ns[0]} (swarm mean x, y; hexagon x, y, angle):`);
lines.push('');
const nShow = opt.ns[1] ?? opt.ns[0];
for (const engine of rows) {
  const r = results.n[nShow].engines[engine];
  if (r) lines.push(`- ${LABELS[engine] ?? engine}: ${r.summary.map((x) => x.toFixed(2)).join(', ')}`);
}

// The targets of issue 7 (at n = 500; our wasm against our native build at every n).
const at = (n, engine) => results.n[n]?.engines[engine]?.median_ms;
const targets = [];
if (results.n[500]) {
  const check = (what, value, ok) => Number.isFinite(value) && targets.push({ what, value, met: ok(value) });
  check('box2dweb ÷ ours at n = 500 ≥ 5', at(500, 'box2dweb') / at(500, OURS), (v) => v >= 5);
  check('planck ÷ ours at n = 500 ≥ 10', at(500, 'planck') / at(500, OURS), (v) => v >= 10);
  check('rapier deterministic ÷ ours at n = 500 ≥ 1', at(500, 'rapier:deterministic') / at(500, OURS), (v) => v >= 1);
  check('ours ÷ rapier simd at n = 500 ≤ 1.25', at(500, OURS) / at(500, 'rapier:simd'), (v) => v <= 1.25);
}
for (const n of opt.ns) {
  if (at(n, 'native')) targets.push({ what: `ours ÷ native at n = ${n} ≤ 1.5`, value: at(n, OURS) / at(n, 'native'), met: at(n, OURS) / at(n, 'native') <= 1.5 });
}
targets.push({ what: 'wasm final-state hashes identical to native', value: identical ? 1 : 0, met: identical });
results.targets = targets;
lines.push('');
lines.push('| target | measured | met |');
lines.push('|---|---:|---|');
for (const t of targets) lines.push(`| ${t.what} | ${t.what.startsWith('wasm') ? (t.met ? 'yes' : 'no') : `${t.value.toFixed(2)}×`} | ${t.met ? 'met' : '**missed**'} |`);

lines.push('');
lines.push('Settings:');
lines.push('');
for (const e of opt.engines) lines.push(`- ${LABELS[e] ?? e}: ${results.n[opt.ns[0]].engines[e].settings}`);

const table = lines.join('\n');
results.table = table;
writeFileSync(opt.out, JSON.stringify(results, null, 2));
console.log(table);
if (!identical) {
  console.error('A wasm build does not reproduce the native final-state hash.');
  process.exitCode = 1;
}
