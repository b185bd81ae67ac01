// node node/example.mjs: replay a won record by the verifier, then play the same trial
// tick by tick and check that it wins on the same tick with the same final state.
import { createRequire } from 'node:module';
import { readFileSync } from 'node:fs';
const { load } = createRequire(import.meta.url)('./index.js');

const record = JSON.parse(readFileSync(new URL('../tests/fixtures/won-varying-number-n30.json', import.meta.url)));
const game = load('varying-number');
const verdict = game.replay(record);
console.log(`${game.name}: ${verdict.verdict}, ${verdict.outcome} after ${verdict.completion_ticks} ticks, hash ${verdict.final_hash}`);

const trial = game.trial(record.parameter, record.seed);
for (const run of record.input) {
  for (let i = 0; i < run.n && trial.state === 'running'; i++) trial.keys(run.k);
}
console.log(`stepped: ${trial.state} at tick ${trial.tick}, hash ${trial.stateHash()}`);
if (trial.stateHash() !== verdict.final_hash) process.exit(1);
