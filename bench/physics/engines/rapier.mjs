// rapier's official JavaScript bindings (@dimforge/rapier2d-compat, -deterministic-compat,
// -simd-compat): the exported scene with each package's default integration parameters
// (printed in the results), world.step() once per tick, no sleeping. Damping as ours:
// c' = c/(1 − dt·c), 12 for robots and 60/11 for the hexagon. Forces are set per robot per
// tick through the bindings (resetForces + addForce, as our core does on its side).
import { makeForces, summarise } from '../common.mjs';

export const PACKAGES = {
  compat: '@dimforge/rapier2d-compat',
  deterministic: '@dimforge/rapier2d-deterministic-compat',
  simd: '@dimforge/rapier2d-simd-compat',
};

export async function create(scene, variant) {
  const R = (await import(PACKAGES[variant])).default;
  // The 0.19 package warns about the argument form of its own init(); keep stderr clean.
  const warn = console.warn;
  console.warn = () => {};
  await R.init();
  console.warn = warn;

  const world = new R.World({ x: 0, y: 0 });
  world.timestep = scene.dt;
  const ip = world.integrationParameters;
  // Contact margins scaled to the robots, as our core scales them (length_unit < 1 only
  // beyond the games' 500 robots).
  ip.lengthUnit = scene.length_unit;
  const material = scene.material;
  const withMaterial = (desc) => desc.setFriction(material.friction).setRestitution(material.restitution);

  const walls = world.createRigidBody(R.RigidBodyDesc.fixed());
  for (const w of scene.walls) world.createCollider(withMaterial(R.ColliderDesc.cuboid(w.hx, w.hy).setTranslation(w.x, w.y)), walls);

  const r = scene.robots;
  const robots = [];
  for (let i = 0; i < scene.n; i++) {
    const body = world.createRigidBody(
      R.RigidBodyDesc.dynamic()
        .setTranslation(r.positions[2 * i], r.positions[2 * i + 1])
        .setLinearDamping(r.damping.implicit)
        .setAngularDamping(r.damping.implicit)
        .setCanSleep(false),
    );
    world.createCollider(withMaterial(R.ColliderDesc.ball(r.radius).setDensity(r.density)), body);
    robots.push(body);
  }

  const h = scene.hexagon;
  const hexagon = world.createRigidBody(
    R.RigidBodyDesc.dynamic()
      .setTranslation(h.x, h.y)
      .setRotation(h.angle)
      .setLinearDamping(h.damping.implicit)
      .setAngularDamping(h.damping.implicit)
      .setCanSleep(false),
  );
  world.createCollider(withMaterial(R.ColliderDesc.convexHull(new Float32Array(h.vertices)).setDensity(h.density)), hexagon);

  const forces = makeForces(scene);
  const f = { x: 0, y: 0 };
  const push = (body, fx, fy) => {
    f.x = fx;
    f.y = fy;
    body.resetForces(false);
    body.addForce(f, true);
  };
  const settings = [
    `version ${R.version()}: world.step(), dt 1/60`,
    `${ip.numSolverIterations} solver iterations, ${ip.numInternalPgsIterations} internal PGS iteration`,
    `allowed linear error ${+ip.normalizedAllowedLinearError.toFixed(4)}, prediction distance ${+ip.normalizedPredictionDistance.toFixed(4)} (× length unit ${+ip.lengthUnit.toFixed(4)})`,
    ip.minIslandSize === undefined ? null : `min island size ${ip.minIslandSize}`,
    'no CCD, sleep off, damping 12 / 60/11 (v *= 1/(1 + dt·c))',
  ].filter(Boolean).join('; ');
  return {
    settings,
    tick(t) {
      forces.apply(t, robots, push);
      world.step();
    },
    summary() {
      const p = hexagon.translation();
      return summarise(
        robots.map((b) => {
          const q = b.translation();
          return [q.x, q.y];
        }),
        { x: p.x, y: p.y, angle: hexagon.rotation() },
      );
    },
  };
}
