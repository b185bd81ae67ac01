// planck.js (the maintained JavaScript port of Box2D): the exported scene with the original's
// iterations, world.step(1/60, 10, 10) (planck clears forces after each step). Planck damps as
// rapier does (v *= 1/(1 + dt·c')), so it takes the damping that gives Box2DWeb's terminal
// speeds, c' = c/(1 − dt·c): 12 for robots, 60/11 for the hexagon. No sleeping.
import * as planck from 'planck';
import { makeForces, summarise } from '../common.mjs';

export const VELOCITY_ITERATIONS = 10;
export const POSITION_ITERATIONS = 10;

export async function create(scene) {
  const { Vec2 } = planck;
  // Every length tolerance (slop, AABB margin, …) scaled to the robots, as our core scales
  // rapier's (1 up to the games' 500 robots). A fresh process per run, so the global is ours.
  planck.Settings.lengthUnitsPerMeter = scene.length_unit;
  const world = new planck.World({ gravity: Vec2(0, 0), allowSleep: false });
  const material = scene.material;
  const fixture = (density) => ({ density, friction: material.friction, restitution: material.restitution });

  const walls = world.createBody();
  for (const w of scene.walls) walls.createFixture(new planck.Box(w.hx, w.hy, Vec2(w.x, w.y), 0), fixture(1));

  const r = scene.robots;
  const robots = [];
  for (let i = 0; i < scene.n; i++) {
    const body = world.createBody({
      type: 'dynamic',
      position: Vec2(r.positions[2 * i], r.positions[2 * i + 1]),
      linearDamping: r.damping.implicit,
      angularDamping: r.damping.implicit,
      allowSleep: false,
    });
    body.createFixture(new planck.Circle(r.radius), fixture(r.density));
    robots.push(body);
  }

  const h = scene.hexagon;
  const hexagon = world.createBody({
    type: 'dynamic',
    position: Vec2(h.x, h.y),
    angle: h.angle,
    linearDamping: h.damping.implicit,
    angularDamping: h.damping.implicit,
    allowSleep: false,
  });
  const vertices = [];
  for (let k = 0; k < h.vertices.length; k += 2) vertices.push(Vec2(h.vertices[k], h.vertices[k + 1]));
  hexagon.createFixture(new planck.Polygon(vertices), fixture(h.density));

  const forces = makeForces(scene);
  const f = Vec2(0, 0);
  const push = (body, fx, fy) => {
    f.x = fx;
    f.y = fy;
    body.applyForceToCenter(f, true);
  };
  return {
    settings: `step(1/60, ${VELOCITY_ITERATIONS}, ${POSITION_ITERATIONS}); warm starting, continuous physics, block solver on (defaults); length tolerances × ${+scene.length_unit.toFixed(4)} (Settings.lengthUnitsPerMeter); sleep off; damping 12 / 60/11 (v *= 1/(1 + dt·c))`,
    tick(t) {
      forces.apply(t, robots, push);
      world.step(scene.dt, VELOCITY_ITERATIONS, POSITION_ITERATIONS);
    },
    summary() {
      const p = hexagon.getPosition();
      return summarise(
        robots.map((b) => [b.getPosition().x, b.getPosition().y]),
        { x: p.x, y: p.y, angle: hexagon.getAngle() },
      );
    },
  };
}
