// The SwarmControl core for Node: the wasm build of swarm-core (node/src/lib.rs, bound by
// wasm-bindgen --target nodejs into pkg/) with plain JavaScript values around it. Every
// rule and replay is the core's own: a replay here is the server's answer bit for bit.
'use strict';

const fs = require('node:fs');
const path = require('node:path');
const core = require('./pkg/swarmcontrol_node.js');

class Experiment {
  constructor(game) {
    this.game = game;
    Object.assign(this, JSON.parse(game.describeJson()));
  }

  get name() { return this.game.name; }
  get version() { return this.game.version; }

  /** The verifier's answer on a record (an object as the API and downloads give it). */
  replay(record, controller) {
    return JSON.parse(this.game.verifyJson(JSON.stringify(record), controller ?? undefined));
  }

  /** The bare replay of a record's log (no rule but the win test): outcome, ticks, final_hash. */
  replayLog(record) {
    return JSON.parse(this.game.replayLogJson(JSON.stringify(record)));
  }

  /** A trial of one level and seed, stepped tick by tick (no idle pause; the time limit ends it). */
  trial(level, seed, variant) {
    return new Trial(new core.Trial(this.game, JSON.stringify(level), seed, variant ?? undefined));
  }
}

class Trial {
  constructor(inner) { this.inner = inner; }
  /** One tick with held keys (left 1, right 2, up 4, down 8); the state after it. */
  keys(bits) { return this.inner.stepKeys(bits); }
  /** One tick with the pointer pressed at (x, y), world units; `pressed` false releases it. */
  pointer(x, y, pressed = true) { return this.inner.stepPointer(x, y, pressed); }
  /** One tick with a control vector in full-force units. */
  force(ux, uy) { return this.inner.stepForce(ux, uy); }
  get tick() { return this.inner.tick; }
  get state() { return this.inner.state; }
  /** Robot positions as a Float32Array, x y per robot. */
  robots() { return this.inner.robots(); }
  stateHash() { return this.inner.stateHash(); }
  /** The trial as a record the server verifies. */
  record() { return JSON.parse(this.inner.recordJson()); }
}

/** A built-in game by name, or an experiment file by path, checked as the server checks it. */
function load(nameOrPath) {
  try {
    return new Experiment(core.builtinGame(nameOrPath));
  } catch (notBuiltIn) {
    if (!fs.existsSync(nameOrPath)) throw notBuiltIn;
  }
  const text = fs.readFileSync(nameOrPath, 'utf8');
  try {
    return new Experiment(core.fileGame(path.basename(nameOrPath, '.json'), text));
  } catch (e) {
    throw new Error(`${nameOrPath}: ${e.message}`);
  }
}

module.exports = { load, Experiment, Trial };
