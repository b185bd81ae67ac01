// Our core (swarm-core on rapier2d 0.36 with enhanced-determinism) built to wasm with
// client/src/bench_physics.rs, for Node (wasm-bindgen --target nodejs). The scene is built
// inside wasm by the same Rust function that exported it; one call per tick steps the whole
// tick (keyboard model, force and noise on every robot, the physics step, the win test), so
// no particle crosses the boundary. variant: "simd" (+simd128, what the site ships) or
// "scalar" (no simd128).
import { createRequire } from 'node:module';
import { fileURLToPath } from 'node:url';
import path from 'node:path';

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../../..');

export function packagePath(variant) {
  return path.join(ROOT, 'target/bench-physics', `pkg-${variant}`, 'swarm_client.js');
}

export async function create(scene, variant) {
  const { PhysicsBench } = createRequire(import.meta.url)(packagePath(variant));
  const bench = new PhysicsBench(scene.n);
  return {
    settings: `swarm-core, rapier2d 0.36.1 enhanced-determinism, wasm32 ${variant === 'simd' ? '+simd128' : 'without simd128'}: one PhysicsWorld::step per tick, rapier's defaults (4 solver iterations, 1 internal PGS iteration, allowed linear error 0.005, prediction distance 0.02, × length unit ${+scene.length_unit.toFixed(4)}), no CCD, sleep off, damping 12 / 60/11`,
    tick() {
      bench.step(1);
    },
    /** Steps `ticks` ticks in one call; returns the milliseconds wasm measured. */
    steps(ticks) {
      return bench.step(ticks);
    },
    hash() {
      return bench.state_hash();
    },
    summary() {
      return Array.from(bench.summary());
    },
  };
}
