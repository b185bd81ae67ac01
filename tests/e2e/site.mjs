// What a person does on the site, in headless Chromium against the real server on 127.0.0.1
// with a fresh database (issue 9). Each step saves screenshots (desktop and phone) to
// tests/e2e/screenshots/; a failure says what it expected on the page, and the run exits
// non-zero. The steps:
//
//  1. A first visit: the participant cookie is set; the consent appears before a game;
//     after accepting, the landing lists every experiment.
//  2. (Not yet here: "Varying number" won with real key events in a recorded trial, which
//     needs a keyboard autopilot that wins any N the server assigns; in progress, issue 9.)
//  3. A mouse game ("Varying control", attractive) played with real pointer events, a won
//     record of the fixtures replayed in the sandbox, which takes its parameter and seed.
//  4. /watch: the automatic controller pushes the hexagon to the goal.
//  5. The results page of an experiment (the original's 2013 data imported at start) shows
//     its ANOVA table and its plots.
//  6. Every page at desktop and phone size.
//
// Uses the server binary target/debug/swarmcontrol (built by `cargo test --workspace
// --no-run`; or $SWARMCONTROL_BIN) and Debian's Chromium (/usr/bin/chromium, or $CHROMIUM).
//   (cd tests/e2e && npm ci) && node tests/e2e/site.mjs
import fs from 'node:fs';
import path from 'node:path';
import {
  Failure,
  VIEWPORTS,
  check,
  launchBrowser,
  playInput,
  repo,
  screenshot,
  startServer,
  state,
  tempDir,
  waitForPhase,
} from './lib/harness.mjs';

const EXPERIMENTS = [
  'varying-number',
  'varying-visualization',
  'varying-noise',
  'varying-control',
  'robot-positioning',
  'foraging',
];
const legacyExport = path.join(repo, 'datasets/swarmcontrol-2013/show_results1014.csv');

const dir = tempDir('e2e');
const started = Date.now();
let server = null;
let browser = null;
const passed = [];

async function step(name, run) {
  const t0 = Date.now();
  await run();
  passed.push(`${name} (${((Date.now() - t0) / 1000).toFixed(1)} s)`);
  console.log(`ok: ${name}`);
}

/** A new browser context (its own cookies: a new visitor) at a viewport. */
async function visitor(kind) {
  const context = await browser.newContext(VIEWPORTS[kind]);
  const page = await context.newPage();
  page.on('pageerror', (e) => console.log(`pageerror (${kind}):`, e.message));
  return { context, page };
}

async function accept(page) {
  const button = page.getByRole('button', { name: /accept/i });
  check(await button.isVisible(), `expected the consent form's Accept button at ${page.url()}`);
  await Promise.all([page.waitForNavigation(), button.click()]);
}

async function firstVisit(kind) {
  const { context, page } = await visitor(kind);
  await page.goto(`${server.base}/`);
  const cookie = (await context.cookies()).find((c) => c.name === 'participant');
  check(cookie && /^[0-9a-f-]{36}$/.test(cookie.value), `expected a participant cookie after the first visit, got ${JSON.stringify(await context.cookies())}`);
  check(cookie.httpOnly, 'expected the participant cookie to be HttpOnly');
  await screenshot(page, `${kind}-landing-first-visit`);
  // Choosing a game before consenting shows the consent.
  await Promise.all([page.waitForNavigation(), page.locator('a[href="/play/varying-number"]').first().click()]);
  check(new URL(page.url()).pathname === '/consent', `expected the consent page before the first game, got ${page.url()}`);
  check(await page.locator('section.consent').isVisible(), 'expected the consent text (section.consent) to be visible');
  await screenshot(page, `${kind}-consent`);
  await accept(page);
  check(new URL(page.url()).pathname === '/play/varying-number', `expected to land on the game after accepting, got ${page.url()}`);
  check((await context.cookies()).find((c) => c.name === 'participant')?.value === cookie.value, 'expected the same participant after consent');
  await page.goto(`${server.base}/`);
  const listed = await page.locator('.game-list .game-card h3 a').evaluateAll((links) => links.map((a) => a.getAttribute('href')));
  check(
    JSON.stringify(listed) === JSON.stringify(EXPERIMENTS.map((g) => `/play/${g}`)),
    `expected the landing to list every experiment, ${EXPERIMENTS.join(', ')}; it lists ${listed.join(', ')}`,
  );
  await screenshot(page, `${kind}-landing`);
  return { context, page };
}

async function mouseGame({ page }, kind) {
  const record = JSON.parse(fs.readFileSync(path.join(repo, 'tests/fixtures/won-varying-control-attractive.json'), 'utf8'));
  check(record.input.some((run) => run.p), 'expected the fixture to use the pointer');
  await page.goto(`${server.base}/sandbox/varying-control?parameter=${encodeURIComponent(record.parameter)}&seed=${record.seed}&clock=manual`);
  await waitForPhase(page, ['overview'], 20000, 'opening the Varying control sandbox');
  const release = await playInput(page, record.input);
  const end = await waitForPhase(page, ['finished'], 30000, 'finishing the mouse game');
  check(end.outcome === 'won' && end.tick === record.completion_ticks, `expected the pointer to win at tick ${record.completion_ticks}, the page has ${end.outcome} at tick ${end.tick}`);
  await screenshot(page, `${kind}-mouse-game-won`);
  // Released only now: the release ends a click, and a click on a finished sandbox field
  // plays again (a new page load), which the next step must not race.
  await Promise.all([page.waitForNavigation({ timeout: 5000 }).catch(() => {}), release()]);
}

async function watchTheAi({ page }, kind) {
  await page.goto(`${server.base}/watch?clock=manual`);
  await waitForPhase(page, ['running', 'paused'], 30000, 'opening /watch');
  await screenshot(page, `${kind}-watch-start`);
  for (let i = 0; i < 200; i++) {
    const s = await state(page);
    if (!['running', 'paused'].includes(s.phase)) break;
    await page.evaluate(() => window.swarmControl.advance(600));
  }
  const end = await waitForPhase(page, ['saved', 'finished', 'queued', 'error'], 30000, 'the controller finishing its run');
  // The controller's worlds end "delivered" when the object reaches the goal.
  check(['won', 'delivered'].includes(end.outcome), `expected the automatic controller to deliver the object on /watch, it ended ${end.outcome} at tick ${end.tick}`);
  check(end.driver === 'ai', `expected the controller, not a human, to have driven: ${end.driver}`);
  await screenshot(page, `${kind}-watch-won`);
}

async function resultsPage({ page }, kind) {
  await page.goto(`${server.base}/results/varying-number`);
  const anova = page.locator('table.anova');
  check(await anova.isVisible(), 'expected the ANOVA table (table.anova) on /results/varying-number');
  const caption = await anova.locator('caption').innerText();
  check(/One-way ANOVA/.test(caption), `expected the ANOVA table's caption "One-way ANOVA", got ${caption}`);
  const text = await anova.innerText();
  check(/\bF\b/.test(text) && /\bp\b/.test(text), `expected F and p in the ANOVA table: ${text.slice(0, 300)}`);
  const plots = await page.locator('svg.results-plot').count();
  check(plots >= 2, `expected the results plots (svg.results-plot), found ${plots}`);
  for (const plot of await page.locator('svg.results-plot').all()) {
    const box = await plot.boundingBox();
    check(box && box.width > 100 && box.height > 100, `expected every plot to be drawn at a readable size, one is ${JSON.stringify(box)}`);
  }
  await screenshot(page, `${kind}-results`);
}

try {
  server = await startServer(dir, ['--import-legacy', legacyExport]);
  browser = await launchBrowser();
  for (const kind of ['desktop', 'phone']) {
    let visit;
    await step(`${kind}: first visit, consent, the landing lists every experiment`, async () => {
      visit = await firstVisit(kind);
    });
    await step(`${kind}: a mouse game won with pointer events`, () => mouseGame(visit, kind));
    await step(`${kind}: /watch, the automatic controller wins`, () => watchTheAi(visit, kind));
    await step(`${kind}: the results page shows its ANOVA and plots`, () => resultsPage(visit, kind));
    await visit.context.close();
  }
  console.log(`All ${passed.length} browser steps passed in ${((Date.now() - started) / 1000).toFixed(1)} s; screenshots in tests/e2e/screenshots/`);
} catch (e) {
  console.error(`FAILED after: ${passed.join('; ') || 'nothing'}`);
  console.error(e instanceof Failure ? e.message : e);
  if (server) console.error(`server log (tail):\n${server.log().slice(-1500)}`);
  process.exitCode = 1;
} finally {
  if (browser) await browser.close();
  if (server) await server.stop();
  fs.rmSync(dir, { recursive: true, force: true });
}
