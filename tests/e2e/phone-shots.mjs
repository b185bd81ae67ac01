// Development aid: the phone screenshots in docs/screenshots/, as a player sees the window
// at 390 × 844, devicePixelRatio 3, touch: a game while it runs, /watch after a human took
// over by touch, and a results page at its ANOVA table. Against a fresh server with the
// 2013 data imported (so the results have something to show).
//   (source scripts/lib/toolchain.sh && build_wasm_bundle) && cargo build -p swarm-server
//   node tests/e2e/phone-shots.mjs
import fs from 'node:fs';
import path from 'node:path';
import { VIEWPORTS, launchBrowser, repo, startServer, tempDir, waitForPhase } from './lib/harness.mjs';

const out = path.join(repo, 'docs/screenshots');
const dir = tempDir('phone-shots');
const legacy = path.join(repo, 'datasets/swarmcontrol-2013/show_results1014.csv');
const server = await startServer(dir, ['--import-legacy', legacy]);
const browser = await launchBrowser();
const save = (page, name) => page.screenshot({ path: path.join(out, `${name}.png`) });
try {
  fs.mkdirSync(out, { recursive: true });
  const context = await browser.newContext(VIEWPORTS.phone);
  const page = await context.newPage();
  await page.goto(`${server.base}/consent?next=/`);
  await page.getByRole('button', { name: /accept/i }).click();

  // A game: the sandbox's 200 robots, two seconds after the right arrow was held.
  await page.goto(`${server.base}/sandbox/varying-number?parameter=200&clock=manual`);
  await waitForPhase(page, ['overview'], 30000, 'the sandbox');
  const right = page.locator('[data-arrow="right"]');
  await right.dispatchEvent('pointerdown', { pointerId: 1, pointerType: 'touch' });
  await page.evaluate(() => window.swarmControl.advance(120));
  await right.dispatchEvent('pointerup', { pointerId: 1, pointerType: 'touch' });
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
  await save(page, 'phone-game');

  // /watch: the controller's run 15 s in, then taken over with an arrow.
  await page.goto(`${server.base}/watch?clock=manual`);
  await waitForPhase(page, ['running'], 30000, '/watch');
  await page.evaluate(() => window.swarmControl.advance(900));
  await page.locator('[data-arrow="up"]').tap();
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
  await save(page, 'phone-watch');

  // A results page at its ANOVA table.
  await page.goto(`${server.base}/results/varying-number`);
  await page.locator('table.anova').scrollIntoViewIfNeeded();
  await save(page, 'phone-results');
  console.log(`screenshots in ${path.relative(repo, out)}/`);
} finally {
  await browser.close();
  await server.stop();
  fs.rmSync(dir, { recursive: true, force: true });
}
