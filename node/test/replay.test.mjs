// The Node package replays the fixtures to the native build's hashes (the wasm core under
// Node, through the package's own API, as a user of the library calls it), verifies a won
// record and one played tick by tick, and loads a file experiment as the server does.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { createRequire } from 'node:module';
import { readFileSync, writeFileSync, mkdtempSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';

const { load } = createRequire(import.meta.url)('../index.js');
const fixture = (name) => JSON.parse(readFileSync(new URL(`../../tests/fixtures/${name}`, import.meta.url)));

test('every replay fixture replays to its native hash', () => {
  const fixtures = fixture('replays.json');
  assert.ok(fixtures.length >= 3);
  for (const f of fixtures) {
    const r = load(f.record.game).replayLog(f.record);
    assert.deepEqual([r.outcome, r.ticks, r.final_hash], [f.expected_outcome, f.expected_ticks, f.expected_hash], f.name);
  }
});

test('the 2017 fixtures, loaded from their experiment files, win with their native hashes', () => {
  const expected = {
    'peg-in-hole': ['won-peg-in-hole-n40.json', 'bcee94d4d86e4365'],
    assembly: ['won-assembly-noise-0.json', '8920fb2e4e1cd2ac'],
    'assembly-and-delivery': ['won-assembly-and-delivery-density-1000.json', '26ee9d0e6f8e238f'],
    puzzle: ['won-puzzle-size-200.json', 'de517eea19e5991c'],
  };
  for (const [name, [file, hash]] of Object.entries(expected)) {
    const game = load(new URL(`../../experiments/${name}.json`, import.meta.url).pathname);
    const v = game.replay(fixture(file));
    assert.equal(v.verdict, 'verified', `${name}: ${v.reason}`);
    assert.equal(v.final_hash, hash, name);
  }
});

test('a trial stepped key by key wins on the fixture\'s last tick, and its record verifies', () => {
  const record = fixture('won-varying-number-n30.json');
  const game = load('varying-number');
  const trial = game.trial(record.parameter, record.seed);
  for (const run of record.input) {
    for (let i = 0; i < run.n; i++) trial.keys(run.k);
  }
  assert.equal(trial.state, 'won');
  assert.equal(trial.tick, record.completion_ticks);
  assert.equal(trial.robots().length, 2 * 30);
  const v = game.replay(trial.record());
  assert.equal(v.verdict, 'verified');
  assert.equal(v.final_hash, trial.stateHash());
  // One tick short is no win: the verifier rejects the claim.
  const short = { ...record, input: [...record.input.slice(0, -1), { ...record.input.at(-1), n: record.input.at(-1).n - 1 }] };
  assert.equal(game.replay(short).verdict, 'rejected');
});

test('a bad experiment file gives the server\'s message, path first', () => {
  const dir = mkdtempSync(join(tmpdir(), 'swarm-node-'));
  const file = join(dir, 'wrong-name.json');
  writeFileSync(file, readFileSync(new URL('../../experiments/puzzle.json', import.meta.url)));
  assert.throws(() => load(file), { message: `${file}: name: the file of experiment "puzzle" must be called puzzle.json` });
});
