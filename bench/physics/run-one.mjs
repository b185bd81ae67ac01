// One benchmark run in a fresh Node process: `node run-one.mjs ENGINE SCENE.json [TICKS]`.
// ENGINE is box2dweb, planck, rapier:compat, rapier:deterministic, rapier:simd, ours:simd or
// ours:scalar. Builds the scene (not timed), then times every tick on its own with
// performance.now() (the same clock and the same loop for every engine) and prints one
// line of JSON: median and mean ms per tick, the settings, the end state.
import { readFileSync } from 'node:fs';
import { performance } from 'node:perf_hooks';
import { mean, median } from './common.mjs';

const [spec, scenePath, ticksArg] = process.argv.slice(2);
const [engine, variant] = spec.split(':');
const scene = JSON.parse(readFileSync(scenePath, 'utf8'));
const ticks = Math.min(Number(ticksArg ?? scene.ticks), scene.ticks);

const { create } = await import(`./engines/${engine}.mjs`);
const built = performance.now();
const sim = await create(scene, variant);
const setupMs = performance.now() - built;

const times = new Float64Array(ticks);
const started = performance.now();
for (let t = 0; t < ticks; t++) {
  const t0 = performance.now();
  sim.tick(t);
  times[t] = performance.now() - t0;
}
const totalMs = performance.now() - started;

console.log(
  JSON.stringify({
    engine: spec,
    n: scene.n,
    ticks,
    median_ms: median(times),
    mean_ms: mean(times),
    total_ms: totalMs,
    setup_ms: setupMs,
    settings: sim.settings,
    hash: sim.hash ? sim.hash() : null,
    summary: sim.summary(),
  }),
);
