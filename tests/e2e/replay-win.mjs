// Replays a known winning input log in the real page through real input events (keys, and
// mouse presses and moves for the mouse games), tick-exactly (the page's manual-clock test
// mode), then checks the page says the trial was won.
//
// Varying number has no randomness in its layout, so its record is replayed in a recorded
// trial at /play (a new participant each time until the server assigns the record's N: a
// participant's level is held until won, so reloading would not change it) and must end saved.
// The other games lay out or shake their robots from the seed, which the server draws, so
// their records are replayed in the sandbox, which takes the record's parameter and seed.
//   (cd tests/e2e && npm install)
//   node tests/e2e/replay-win.mjs http://127.0.0.1:8080 tests/fixtures/won-varying-number-n30.json
// It prints the final state and saves a screenshot to /tmp/swarmcontrol-won-<game>.png.
import { chromium } from 'playwright-core';
import fs from 'fs';

const base = process.argv[2];
const record = JSON.parse(fs.readFileSync(process.argv[3]));
const browser = await chromium.launch({
  executablePath: '/usr/bin/chromium',
  args: ['--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-component-update', '--disable-sync', '--no-first-run'],
});
/** A new participant (a new browser context) who has accepted the consent. */
async function participant() {
  const context = await browser.newContext({ viewport: { width: 1000, height: 1000 } });
  const page = await context.newPage();
  page.on('pageerror', (e) => console.log('pageerror:', e.message));
  await page.goto(base + '/consent?next=/');
  await page.getByRole('button', { name: /accept/i }).click();
  return { context, page };
}
let { context, page } = await participant();
const state = () => page.evaluate(() => window.swarmControl.state());
const overview = () => page.waitForFunction(() => window.swarmControl && window.swarmControl.state().phase === 'overview');

const recorded = record.game === 'varying-number';
if (recorded) {
  let participants = 0;
  for (;;) {
    participants++;
    await page.goto(`${base}/play/${record.game}?clock=manual`);
    await overview();
    if ((await state()).parameter === record.parameter) break;
    await context.close();
    ({ context, page } = await participant());
  }
  console.log('participants until N =', record.parameter, ':', participants);
} else {
  const parameter = encodeURIComponent(String(record.parameter));
  await page.goto(`${base}/sandbox/${record.game}?parameter=${parameter}&seed=${record.seed}&clock=manual`);
  await overview();
}

const canvas = await page.locator('#game-canvas').boundingBox();
// Hundredths of a world unit → CSS pixels on the page (the field is 20 units wide).
const at = (p) => [canvas.x + (p[0] / 100) * (canvas.width / 20), canvas.y + (p[1] / 100) * (canvas.height / 20)];
const keyName = { 1: 'ArrowLeft', 2: 'ArrowRight', 4: 'ArrowUp', 8: 'ArrowDown' };
let held = 0;
let pressed = false;
for (const run of record.input) {
  for (const bit of [1, 2, 4, 8]) {
    if ((run.k & bit) && !(held & bit)) await page.keyboard.down(keyName[bit]);
    if (!(run.k & bit) && (held & bit)) await page.keyboard.up(keyName[bit]);
  }
  held = run.k;
  if (run.p) {
    await page.mouse.move(...at(run.p));
    if (!pressed) await page.mouse.down();
    pressed = true;
  } else if (pressed) {
    await page.mouse.up();
    pressed = false;
  }
  const s = await state();
  if (run.p && JSON.stringify(s.pointer_held) !== JSON.stringify(run.p)) {
    throw new Error(`the page holds the pointer at ${JSON.stringify(s.pointer_held)}, the record at ${JSON.stringify(run.p)}`);
  }
  const ran = await page.evaluate((n) => window.swarmControl.advance(n), run.n);
  if (ran < run.n) break;
}
const finished = recorded ? ['saved', 'error'] : ['finished'];
try {
  await page.waitForFunction((phases) => phases.includes(window.swarmControl.state().phase), finished, { timeout: 20000 });
} catch (e) {
  await page.screenshot({ path: `/tmp/swarmcontrol-won-${record.game}.png` });
  console.log('the trial did not finish; the page is at', JSON.stringify(await state()));
  throw e;
}
const s = await state();
// Released only now: on a finished trial a click on the field plays again.
for (const bit of [1, 2, 4, 8]) if (held & bit) await page.keyboard.up(keyName[bit]);
if (pressed) await page.mouse.up();
console.log(JSON.stringify({ game: record.game, phase: s.phase, outcome: s.outcome, tick: s.tick, expected_ticks: record.completion_ticks, saved_id: s.saved_id }));
await page.screenshot({ path: `/tmp/swarmcontrol-won-${record.game}.png` });
await browser.close();
if (s.outcome !== 'won' || s.tick !== record.completion_ticks) process.exit(1);
