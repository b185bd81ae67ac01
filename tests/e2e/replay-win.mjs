// Replays a known winning input log in the real page through real keyboard events,
// tick-exactly (the page's manual-clock test mode), reloading until the server assigns the
// record's N, then waits for the trial to be saved. A manual end-to-end check of the win path:
//   (cd tests/e2e && npm install)
//   node tests/e2e/replay-win.mjs http://127.0.0.1:8080 tests/fixtures/won-varying-number-n30.json
// It prints the final state and saves a screenshot to /tmp/swarmcontrol-won.png.
import { chromium } from 'playwright-core';
import fs from 'fs';
const base = process.argv[2];
const record = JSON.parse(fs.readFileSync(process.argv[3]));
const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', args: ['--no-sandbox','--disable-gpu','--disable-background-networking','--disable-component-update','--disable-sync','--no-first-run'] });
const page = await browser.newPage({ viewport: { width: 1000, height: 900 } });
await page.goto(base + '/consent?next=/');
await page.getByRole('button', { name: /accept/i }).click();
const state = () => page.evaluate(() => window.swarmControl.state());
let loads = 0;
for (;;) {
  loads++;
  await page.goto(base + '/play/varying-number?clock=manual');
  await page.waitForFunction(() => window.swarmControl && window.swarmControl.state().phase === 'overview');
  if ((await state()).parameter === record.parameter) break;
}
console.log('page loads until N =', record.parameter, ':', loads);
const keyName = { 1: 'ArrowLeft', 2: 'ArrowRight', 4: 'ArrowUp', 8: 'ArrowDown' };
let held = 0;
for (const run of record.input) {
  for (const bit of [1, 2, 4, 8]) {
    if ((run.k & bit) && !(held & bit)) await page.keyboard.down(keyName[bit]);
    if (!(run.k & bit) && (held & bit)) await page.keyboard.up(keyName[bit]);
  }
  held = run.k;
  const ran = await page.evaluate((n) => window.swarmControl.advance(n), run.n);
  if (ran < run.n) break;
}
for (const bit of [1, 2, 4, 8]) if (held & bit) await page.keyboard.up(keyName[bit]);
await page.waitForFunction(() => ['saved', 'error'].includes(window.swarmControl.state().phase), null, { timeout: 20000 });
const s = await state();
console.log(JSON.stringify({ phase: s.phase, outcome: s.outcome, tick: s.tick, saved_id: s.saved_id, object: s.object }));
await page.screenshot({ path: '/tmp/swarmcontrol-won.png' });
await browser.close();
