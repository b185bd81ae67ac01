// What every JavaScript harness shares: the per-tick robot forces of the exported scene
// (control vector × per-robot force, plus the Brownian noise) and the statistics.

/** mulberry32: a small, fast, seeded PRNG, uniform in [0, 1). */
export function mulberry32(seed) {
  let a = seed >>> 0;
  return function next() {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

/**
 * The forces of tick `t` for every robot: the scene's control vector for that tick times
 * the per-robot force, plus per robot a noise force of magnitude U[0, max] in a direction
 * U[0, 2π) (the scene's noise law; our core draws the same distribution from its own
 * seeded stream). `apply(t, bodies, push)` calls `push(body, fx, fy)` for every robot.
 */
export function makeForces(scene) {
  const control = scene.input.control;
  const force = scene.robots.force;
  const noiseMax = scene.noise.max_force;
  const random = mulberry32(scene.seed);
  const TAU = 2 * Math.PI;
  return {
    apply(t, bodies, push) {
      const ux = (control[2 * t] ?? 0) * force;
      const uy = (control[2 * t + 1] ?? 0) * force;
      for (let i = 0; i < bodies.length; i++) {
        const m = noiseMax * random();
        const a = TAU * random();
        push(bodies[i], ux + m * Math.cos(a), uy + m * Math.sin(a));
      }
    },
  };
}

export function median(values) {
  const v = Float64Array.from(values).sort();
  const k = v.length >> 1;
  return v.length % 2 ? v[k] : (v[k - 1] + v[k]) / 2;
}

export function mean(values) {
  let s = 0;
  for (const x of values) s += x;
  return s / values.length;
}

/** Swarm mean x, y and the hexagon's x, y, angle: to see that the engines ran the same scene. */
export function summarise(positions, hexagon) {
  let sx = 0;
  let sy = 0;
  for (const [x, y] of positions) {
    sx += x;
    sy += y;
  }
  const n = Math.max(positions.length, 1);
  return [sx / n, sy / n, hexagon.x, hexagon.y, hexagon.angle];
}
