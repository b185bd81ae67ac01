// box2dweb 2.1 (the engine the original SwarmControl.net ran): the exported scene, stepped as
// the original stepped it, world.Step(1/60, 10, 10) then world.ClearForces(). Damping in
// Box2DWeb's own units (v *= 1 − dt·c: 10 for robots, 5 for the hexagon), no sleeping.
import Box2D from 'box2dweb';
import { makeForces, summarise } from '../common.mjs';

// The npm package leaves out the last lines of Box2dWeb-2.1.a.3.js, which run the static
// initialisers (shape type numbers, settings, …) queued in Box2D.postDefs; run them once.
if (Box2D.postDefs) {
  for (const define of Box2D.postDefs) define();
  delete Box2D.postDefs;
}

const { b2Vec2 } = Box2D.Common.Math;
const { b2World, b2BodyDef, b2Body, b2FixtureDef } = Box2D.Dynamics;
const { b2CircleShape, b2PolygonShape } = Box2D.Collision.Shapes;

export const VELOCITY_ITERATIONS = 10;
export const POSITION_ITERATIONS = 10;

function fixture(shape, density, material) {
  const fd = new b2FixtureDef();
  fd.shape = shape;
  fd.density = density;
  fd.friction = material.friction;
  fd.restitution = material.restitution;
  return fd;
}

/**
 * Box2DWeb's length tolerances times `unit`, as planck's lengthUnitsPerMeter scales them and
 * as our core scales rapier's margins (1 up to the games' 500 robots). The settings are
 * globals read at each use; every run is a fresh process.
 */
function scaleLengthTolerances(unit) {
  const s = Box2D.Common.b2Settings;
  for (const k of ['b2_linearSlop', 'b2_polygonRadius', 'b2_aabbExtension', 'b2_toiSlop', 'b2_velocityThreshold', 'b2_maxLinearCorrection', 'b2_maxTranslation']) {
    s[k] *= unit;
  }
  s.b2_maxTranslationSquared = s.b2_maxTranslation * s.b2_maxTranslation;
}

export async function create(scene) {
  scaleLengthTolerances(scene.length_unit);
  const world = new b2World(new b2Vec2(0, 0), false /* doSleep */);
  const material = scene.material;

  const wallDef = new b2BodyDef();
  wallDef.type = b2Body.b2_staticBody;
  const walls = world.CreateBody(wallDef);
  for (const w of scene.walls) {
    const box = new b2PolygonShape();
    box.SetAsOrientedBox(w.hx, w.hy, new b2Vec2(w.x, w.y), 0);
    walls.CreateFixture(fixture(box, 1, material));
  }

  const r = scene.robots;
  const robots = [];
  for (let i = 0; i < scene.n; i++) {
    const bd = new b2BodyDef();
    bd.type = b2Body.b2_dynamicBody;
    bd.position.Set(r.positions[2 * i], r.positions[2 * i + 1]);
    bd.linearDamping = r.damping.box2d;
    bd.angularDamping = r.damping.box2d;
    bd.allowSleep = false;
    const body = world.CreateBody(bd);
    body.CreateFixture(fixture(new b2CircleShape(r.radius), r.density, material));
    robots.push(body);
  }

  const h = scene.hexagon;
  const hd = new b2BodyDef();
  hd.type = b2Body.b2_dynamicBody;
  hd.position.Set(h.x, h.y);
  hd.angle = h.angle;
  hd.linearDamping = h.damping.box2d;
  hd.angularDamping = h.damping.box2d;
  hd.allowSleep = false;
  const hexagon = world.CreateBody(hd);
  const vertices = [];
  for (let k = 0; k < h.vertices.length; k += 2) vertices.push(new b2Vec2(h.vertices[k], h.vertices[k + 1]));
  const hexShape = new b2PolygonShape();
  hexShape.SetAsArray(vertices, vertices.length);
  hexagon.CreateFixture(fixture(hexShape, h.density, material));

  const forces = makeForces(scene);
  // One vector reused for every ApplyForce (Box2DWeb copies its components); the original
  // made a new one per robot per frame, which only adds garbage.
  const f = new b2Vec2(0, 0);
  const push = (body, fx, fy) => {
    f.x = fx;
    f.y = fy;
    body.ApplyForce(f, body.GetWorldCenter());
  };
  return {
    settings: `Step(1/60, ${VELOCITY_ITERATIONS}, ${POSITION_ITERATIONS}) + ClearForces(); warm starting and continuous physics on (defaults); length tolerances × ${+scene.length_unit.toFixed(4)}; sleep off; damping 10 / 5 (v *= 1 − dt·c)`,
    tick(t) {
      forces.apply(t, robots, push);
      world.Step(scene.dt, VELOCITY_ITERATIONS, POSITION_ITERATIONS);
      world.ClearForces();
    },
    summary() {
      const p = hexagon.GetPosition();
      return summarise(
        robots.map((b) => [b.GetPosition().x, b.GetPosition().y]),
        { x: p.x, y: p.y, angle: hexagon.GetAngle() },
      );
    },
  };
}
