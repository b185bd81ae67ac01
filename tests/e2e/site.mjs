// What a person does on the site, in headless Chromium against the real server on 127.0.0.1
// with a fresh database (the 2013 data imported, the repository's experiments/ loaded), at
// desktop size (1280×800) and phone size (390×844 at 3×, touch). Each step saves
// screenshots to tests/e2e/screenshots/; a failure says what it expected on the page, and
// the run exits non-zero. The steps:
//
//  1. A first visit: an HttpOnly participant cookie is set; the consent appears before a
//     game; after accepting, the game, and the landing lists every experiment.
//  2. The play page's trial is asked for while its module downloads (the module held back
//     here): the start's answer and the still of its start scene arrive first, and the
//     client then runs that very trial.
//  3. "Varying number" played with real key events until a win: the page's test hook gives
//     the assigned N and seed, the keyboard autopilot (tests/examples/keyboard_win.rs) plans
//     a winning key log for them natively, and the page plays it through `keydown`/`keyup`,
//     tick-exactly (`?clock=manual`); then the end screen with the time (the number shown
//     must be the trial's ticks / 60 within half its last digit: the test compares what it
//     means, not how JavaScript and Rust round a tie), and the trial stored and verified on
//     the server. Before it, the instructions: the arrow keys on a desktop, the on-screen
//     arrows (shown) on a phone; and a reload during the overview gives a new trial at the
//     same N (held levels). An N the autopilot cannot win (it wins about 17 in 20) is left
//     unplayed and a new participant (a new browser context) tried, at most 40: a reload
//     would give the same N.
//     Then its replay, by the end screen's "Watch your replay" (tests/e2e/lib/replay.mjs):
//     played to its end it wins at the trial's tick with the server's final-state hash; the
//     scrub bar seeks to a tick whose state equals a fresh replay's to that tick; the views
//     switch without changing the state; on a phone the field and the controls are in view.
//  4. A trial left by a reload and one left by following a link are stored as abandoned,
//     `left`, with the ticks played, and verified (the one left by a link delivered while
//     the next page, which runs no client, is open: by the keepalive request); the level
//     stays.
//  5. A trial played in real time carries the browser's frame report into the download; the
//     manual-clock ones carry none.
//  6. A mouse game ("Varying control", attractive) won with real pointer events: a won
//     record of the fixtures replayed in the sandbox, which takes its parameter and seed.
//  7. /watch: the automatic controller pushes the hexagon to the goal. On the phone, /watch
//     by touch: its field and on-screen arrows in view together, touch targets of at least
//     44 px, a tapped arrow takes the swarm over and "Hand back" gives it back. On the
//     desktop, a control-law lab run (the hybrid) steps with its overlays, and over a slow
//     link (1.6 Mbit/s, 150 ms, no cache) the load bar shows a true percentage. On the
//     desktop the run is replayed, with the controller racing beside it (delivering at the
//     same tick, being the same trial), and a rejected trial's replay is its sender's only
//     (anyone else gets 404).
//  8. An experiment loaded from a file: its card and preview on the landing page, and its
//     sandbox plays. On the desktop, a 2017 game (predator) is played on its recorded page
//     to its end, and its share saved is verified and shown.
//  9. The results page of an experiment shows its ANOVA table (F, p; on the phone the p
//     column ends within the screen), its plots at a readable size, and exemplar replays
//     whose link opens a replay.
// 10. On the desktop, last: /my-data reached from the footer shows the participant's id and
//     trials, the withdrawal is confirmed and says what it deleted, and the landing is then
//     a fresh visitor's (a new id, no stars, consent asked again).
//
// Any uncaught page error, console error or Content-Security-Policy violation fails the
// step it happened in.
//
// With `--database-url URL` (a fresh PostgreSQL database; scripts/test makes one) the
// server runs on that store, and `--pass store` runs the steps that touch it most (the
// first visit, the keyboard win verified, the results page) at desktop size only: the
// second store's pass.
//
// Uses the server binary target/debug/swarmcontrol and target/debug/examples/keyboard_win
// (both built by `cargo test --workspace --no-run`; $SWARMCONTROL_BIN, $KEYBOARD_WIN), and
// Debian's Chromium (/usr/bin/chromium, or $CHROMIUM). About 75 s with the fixed seeds
// (`--seeds-from`, below); with `--seeds-from random` 2–6 minutes, most of it the two
// "Varying number" wins (the autopilot's plan, up to a minute natively at large N, and some
// 6,000–13,000 ticks played in the page and replayed by the debug server).
//   (cd tests/e2e && npm ci) && node tests/e2e/site.mjs
import { execFile } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { promisify } from 'node:util';
import {
  Failure,
  VIEWPORTS,
  check,
  checkClean,
  launchBrowser,
  playInput,
  repo,
  sameSeconds,
  screenshot,
  shots,
  startServer,
  state,
  tempDir,
  waitForPhase,
  watchPage,
} from './lib/harness.mjs';
import { controlsInView, openReplay, raceDelivers, rejectedTrial, replayMatches } from './lib/replay.mjs';

const EXPERIMENTS = [
  'varying-number',
  'varying-visualization',
  'varying-noise',
  'varying-control',
  'robot-positioning',
  'foraging',
  // From the repository's experiments/ folder, which the server is started with, in the
  // order of their file names.
  'assembly-and-delivery',
  'assembly',
  'block-pushing-by-number',
  'peg-in-hole',
  'predator',
  'puzzle',
];
const keyboardWin = process.env.KEYBOARD_WIN || path.join(repo, 'target/debug/examples/keyboard_win');
const legacyExport = path.join(repo, 'datasets/swarmcontrol-2013/show_results1014.csv');

const args = process.argv.slice(2);
const option = (name) => {
  const i = args.indexOf(name);
  return i >= 0 ? args[i + 1] : null;
};
const databaseUrl = option('--database-url');
// The debug server's drawn seeds in order from this one (SWARMCONTROL_TEST_SEEDS_FROM,
// docs/testing.md): every run is assigned the same levels and layouts, so its path and its
// time are not chance. From 34 the desktop's visitor is assigned N = 30 and the phone's
// N = 38, both won by the autopilot at the first participant. `--seeds-from random` draws
// them as a deployment does (any N, and a new participant when a level cannot be won).
const seedsFrom = option('--seeds-from') ?? '34';
const seedEnv = seedsFrom === 'random' ? {} : { SWARMCONTROL_TEST_SEEDS_FROM: seedsFrom };
const storePass = option('--pass') === 'store';
const store = databaseUrl ? databaseUrl.split(':')[0] : 'sqlite';
// The store pass's screenshots beside the first pass's, not over them.
const shot = (page, name) => screenshot(page, storePass ? `${store}-${name}` : name);

const dir = tempDir('e2e');
const started = Date.now();
let server = null;
let browser = null;
const passed = [];

/** Runs a step on `visit`'s page; it fails on what the page reported as wrong meanwhile. */
async function step(name, visit, run) {
  const t0 = Date.now();
  await run();
  checkClean(visit.page, `during "${name}"`);
  passed.push(`${name} (${((Date.now() - t0) / 1000).toFixed(1)} s)`);
  console.log(`ok: ${name}`);
}

/** A new browser context (its own cookies: a new visitor) at a viewport. */
async function visitor(kind) {
  const context = await browser.newContext(VIEWPORTS[kind]);
  const page = await context.newPage();
  await watchPage(page);
  return { context, page };
}

async function accept(page) {
  const button = page.getByRole('button', { name: /accept/i });
  check(await button.isVisible(), `expected the consent form's Accept button at ${page.url()}`);
  await Promise.all([page.waitForNavigation(), button.click()]);
}

async function firstVisit({ context, page }, kind) {
  await page.goto(`${server.base}/`);
  const cookie = (await context.cookies()).find((c) => c.name === 'participant');
  check(cookie && /^[0-9a-f-]{36}$/.test(cookie.value), `expected a participant cookie after the first visit, got ${JSON.stringify(await context.cookies())}`);
  check(cookie.httpOnly, 'expected the participant cookie to be HttpOnly');
  await shot(page, `${kind}-landing-first-visit`);
  // Choosing a game before consenting shows the consent.
  await Promise.all([page.waitForNavigation(), page.locator('a[href="/play/varying-number"]').first().click()]);
  check(new URL(page.url()).pathname === '/consent', `expected the consent page before the first game, got ${page.url()}`);
  check(await page.locator('section.consent').isVisible(), 'expected the consent text (section.consent) to be visible');
  await shot(page, `${kind}-consent`);
  await accept(page);
  check(new URL(page.url()).pathname === '/play/varying-number', `expected to land on the game after accepting, got ${page.url()}`);
  check((await context.cookies()).find((c) => c.name === 'participant')?.value === cookie.value, 'expected the same participant after consent');
  // The server's still pictures show before the wasm has arrived (held back here), and the
  // live previews cover them once it has.
  let releaseWasm;
  const held = new Promise((resolve) => (releaseWasm = resolve));
  await page.route('**/*.wasm', async (route) => {
    await held;
    await route.continue();
  });
  await page.goto(`${server.base}/`);
  await page.waitForFunction(
    () => {
      const stills = [...document.querySelectorAll('img.preview-still')];
      return stills.length > 0 && stills.every((img) => img.complete && img.naturalWidth > 0);
    },
    null,
    { timeout: 10000 },
  );
  check(await page.locator('canvas[data-preview][data-drawn]').count() === 0, 'expected no live preview before the wasm arrives');
  await shot(page, `${kind}-landing-stills`);
  releaseWasm();
  await page.waitForFunction(() => [...document.querySelectorAll('canvas[data-preview]')].every((c) => c.hasAttribute('data-drawn')), null, {
    timeout: 30000,
  });
  await page.unroute('**/*.wasm');
  const listed = await page.locator('.game-list .game-card h3 a').evaluateAll((links) => links.map((a) => a.getAttribute('href')));
  check(
    JSON.stringify(listed) === JSON.stringify(EXPERIMENTS.map((g) => `/play/${g}`)),
    `expected the landing to list every experiment, ${EXPERIMENTS.join(', ')}; it lists ${listed.join(', ')}`,
  );
  await shot(page, `${kind}-landing`);
}

// The field and the on-screen arrows on screen together, as the page scrolled them at its
// start (the test does not scroll). Within a pixel: the page scrolls the least that shows
// the arrows, which may end a fraction of a pixel past the edge after layout rounding.
async function fieldAndArrowsInView(page, where) {
  const viewport = page.viewportSize();
  const field = await page.locator('#game-canvas').boundingBox();
  const pad = await page.locator('.touch-arrows').boundingBox();
  check(
    field && pad && field.y >= -1 && pad.y + pad.height <= viewport.height + 1,
    `expected the field and the arrows on screen together ${where} at ${viewport.width}×${viewport.height}, they span ${field && field.y.toFixed(1)}–${pad && (pad.y + pad.height).toFixed(1)} px`,
  );
}

// The play page asks for its trial while the module downloads (held back here): the
// server's answer and the still of its start scene arrive before the module, and the
// client then runs that very trial.
async function trialBesideModule({ page }) {
  let releaseWasm;
  const held = new Promise((resolve) => (releaseWasm = resolve));
  let moduleAsked = false;
  await page.route('**/*.wasm', async (route) => {
    moduleAsked = true;
    await held;
    await route.continue();
  });
  const answered = page.waitForResponse((r) => r.url().endsWith('/api/trials/start') && r.request().method() === 'POST', { timeout: 20000 });
  const pictured = page.waitForResponse((r) => r.url().includes('/preview/varying-number?'), { timeout: 20000 });
  await page.goto(`${server.base}/play/varying-number?clock=manual`);
  const answer = await answered;
  check(answer.status() === 201, `expected the trial to be started while the module loads, the server answered ${answer.status()}`);
  check(moduleAsked, 'expected the module to be on its way while the trial was asked for');
  const trial = await answer.json();
  // Its start scene shows behind the field before the module has arrived.
  const still = await pictured;
  const url = new URL(still.url());
  check(
    still.status() === 200 && url.searchParams.get('parameter') === String(trial.parameter) && url.searchParams.get('seed') === String(trial.seed),
    `expected the still of the trial's start scene (N = ${trial.parameter}, seed ${trial.seed}), got ${still.status()} for ${still.url()}`,
  );
  check(
    (await page.locator('#game-canvas').evaluate((c) => getComputedStyle(c).backgroundImage)).includes('/preview/varying-number?'),
    'expected the still behind the field while the module loads',
  );
  releaseWasm();
  const s = await waitForPhase(page, ['overview'], 20000, 'the trial starting once the module arrived');
  await page.unroute('**/*.wasm');
  check(s.trial_id === trial.trial_id, `expected the client to run the trial the page asked for (${trial.trial_id}), it runs ${s.trial_id}`);
}

// A key pressed while the module loads (held back here) is not lost: the page says the key
// will start the game, and the trial starts with it once the module is there. On the
// sandbox, whose trials are never recorded, so the visitor's first trials stay the ones the
// later steps play.
async function earlyKey({ page }) {
  let releaseWasm;
  const held = new Promise((resolve) => (releaseWasm = resolve));
  await page.route('**/*.wasm', async (route) => {
    await held;
    await route.continue();
  });
  await page.goto(`${server.base}/sandbox/varying-number?parameter=20&clock=manual`);
  await page.waitForFunction(() => /Loading/.test(document.getElementById('game-status')?.textContent ?? ''), null, { timeout: 10000 });
  await page.locator('#game-canvas').focus();
  await page.keyboard.down('ArrowRight');
  const note = await page.locator('#game-status').textContent();
  check(/Your key starts it/.test(note), `expected the loading status to say the key starts the game, it says ${JSON.stringify(note)}`);
  releaseWasm();
  await waitForPhase(page, ['running'], 20000, 'the key pressed while loading to start the trial once the module arrived');
  await page.unroute('**/*.wasm');
  // Still held: the manual clock's ticks steer with it, to the right.
  const [ran, before, after] = await page.evaluate(() => {
    const before = window.swarmControl.state().swarm_mean;
    const ran = window.swarmControl.advance(60);
    return [ran, before, window.swarmControl.state().swarm_mean];
  });
  await page.keyboard.up('ArrowRight');
  check(ran === 60 && after[0] > before[0], `expected 60 ticks moving the swarm right with the early key held, ran ${ran} from ${before} to ${after}`);
}

// /watch on a touch screen: the field and the on-screen arrows in view together, touch
// targets of at least 44 px, a press takes the swarm over and "Hand back" gives it back.
async function watchByTouch({ page }, kind) {
  await page.goto(`${server.base}/watch?clock=manual`);
  await waitForPhase(page, ['running'], 30000, 'opening /watch on a touch screen');
  await fieldAndArrowsInView(page, 'on /watch');
  // Every target a finger needs here: the arrows, the run's buttons, the settings' fields,
  // the overlays' checkboxes (their labels) and the site's navigation.
  const small = await page.evaluate(() =>
    [...document.querySelectorAll('[data-arrow], button, select, input:not([type="checkbox"]), label:has(> input[type="checkbox"]), .site-nav a')]
      .filter((e) => e.offsetParent)
      .map((e) => ({ what: `${e.tagName.toLowerCase()} "${(e.textContent || e.name || '').trim().slice(0, 30)}"`, box: e.getBoundingClientRect() }))
      .filter(({ box }) => box.width < 44 || box.height < 44)
      .map(({ what, box }) => `${what} ${Math.round(box.width)}×${Math.round(box.height)}`),
  );
  check(small.length === 0, `expected touch targets of at least 44 × 44 px on /watch, these are smaller: ${small.join('; ')}`);
  const handBack = page.locator('[data-watch="hand-back"]');
  check(await handBack.isDisabled(), 'expected "Hand back" to be off while the controller steers');
  // The tap's events are the browser's to dispatch: wait (briefly) for the page to take them.
  const driverBecomes = async (driver, what) => {
    const took = await page
      .waitForFunction((d) => window.swarmControl.state().driver === d, driver, { timeout: 5000, polling: 20 })
      .then(() => true, () => false);
    check(took, `expected ${what}, the driver is ${(await state(page)).driver}`);
  };
  await page.locator('[data-arrow="right"]').tap();
  await driverBecomes('human', 'an arrow to take the swarm over');
  check(await handBack.isEnabled(), 'expected "Hand back" to be on once a human steers');
  await page.screenshot({ path: path.join(shots, `${kind}-watch-touch.png`) });
  await handBack.tap();
  await driverBecomes('ai', '"Hand back" to give the swarm back to the controller');
}

async function waitForVerdict(page, id) {
  const t0 = Date.now();
  for (;;) {
    const response = await page.request.get(`${server.base}/api/trials/${id}`);
    check(response.ok(), `expected GET /api/trials/${id} to answer 200, got ${response.status()}`);
    const trial = await response.json();
    if (trial.status !== 'pending') return trial;
    check(Date.now() - t0 < 60000, `expected trial ${id} to be verified within 60 s; still pending`);
    await new Promise((r) => setTimeout(r, 200));
  }
}

/**
 * The keyboard autopilot's winning key log for the trial the page was assigned, or null
 * when it cannot win that N and seed (it exits 1 saying why). Run asynchronously, so a
 * signal still ends this process (and its server) while it plans.
 */
async function plannedWin(s) {
  const args = ['--game', s.game, '--variant', s.variant, '--parameter', JSON.stringify(s.parameter), '--seed', String(s.seed)];
  try {
    const { stdout } = await promisify(execFile)(keyboardWin, args, { encoding: 'utf8', maxBuffer: 1 << 26 });
    return JSON.parse(stdout);
  } catch (e) {
    if (e.code === 1) {
      console.log(`   the autopilot cannot win N = ${s.parameter}, seed ${s.seed}: ${String(e.stderr).trim().split('\n').pop()}`);
      return null;
    }
    throw e;
  }
}

/**
 * A touch screen gets the on-screen arrows under the field and instructions naming them; a
 * desktop neither. The phone's screenshot of them is of the window, not the full page: a
 * full-page capture re-lays the page out without the touch emulation, so the arrows (shown
 * for `pointer: coarse`) are missing from it.
 */
async function onScreenArrows(page, kind) {
  const arrows = page.locator('.touch-arrows');
  const status = await page.locator('#game-status').innerText();
  if (kind === 'phone') {
    check(await arrows.isVisible(), 'expected the on-screen arrows (.touch-arrows) under the field on a touch screen');
    await fieldAndArrowsInView(page, 'on the play page');
    check(/arrows below the field/.test(status), `expected the instructions to name the on-screen arrows on a touch screen; #game-status says: ${status}`);
    await arrows.scrollIntoViewIfNeeded();
    await page.screenshot({ path: path.join(shots, `${kind}-play-touch-arrows.png`) });
  } else {
    check(!(await arrows.isVisible()), 'expected no on-screen arrows on a desktop');
    check(/arrow keys/.test(status), `expected the instructions to name the arrow keys on a desktop; #game-status says: ${status}`);
  }
}

/** A new visitor who has accepted the consent: a new participant, with levels of its own. */
async function consentedVisitor(kind) {
  const visit = await visitor(kind);
  await visit.page.goto(`${server.base}/consent?next=/`);
  await accept(visit.page);
  return visit;
}

async function winVaryingNumber(visit, kind) {
  // The server assigns N, and holds it for the participant until a trial at it is won (or
  // reaches the time limit): reloading gives the same N. So a trial the autopilot cannot
  // plan is left in its overview (no trial yet, nothing stored) and a new participant, in a
  // new browser context, gets a new assignment.
  let s = null;
  let record = null;
  let page = visit.page;
  const others = [];
  for (let attempt = 1; !record; attempt++) {
    check(attempt <= 40, 'expected the keyboard autopilot to find a win within 40 assignments (it wins about 17 in 20)');
    if (attempt > 1) {
      const other = await consentedVisitor(kind);
      others.push(other);
      page = other.page;
    }
    await page.goto(`${server.base}/play/varying-number?clock=manual`);
    s = await waitForPhase(page, ['overview'], 20000, 'starting a trial of Varying number');
    if (attempt === 1) {
      await shot(page, `${kind}-play-overview`);
      await onScreenArrows(page, kind);
      await page.reload();
      const again = await waitForPhase(page, ['overview'], 20000, 'loading the game again');
      check(
        JSON.stringify(again.parameter) === JSON.stringify(s.parameter) && again.trial_id !== s.trial_id,
        `expected a reload to give a new trial at the same level (N = ${s.parameter}), got N = ${again.parameter}`,
      );
      s = again;
    }
    record = await plannedWin(s);
  }
  check(record.outcome === 'won', `expected the keyboard autopilot to win N = ${s.parameter}, seed ${s.seed}`);
  check(record.input.every((run) => !run.p), 'expected a keys-only input log');
  await page.locator('#game-canvas').focus();
  const release = await playInput(page, record.input);
  const end = await waitForPhase(page, ['saved', 'queued', 'error'], 30000, 'finishing the won trial');
  await release();
  check(end.phase === 'saved', `expected the won trial to be saved, the page says ${JSON.stringify({ phase: end.phase, error: end.error, queued: end.queued })}`);
  check(end.outcome === 'won' && end.tick === record.completion_ticks, `expected a win at tick ${record.completion_ticks}, the page has ${end.outcome} at ${end.tick}`);
  const endScreen = page.locator('#end-screen');
  await endScreen.waitFor({ state: 'visible', timeout: 10000 }).catch(() => {
    throw new Failure('expected the end screen (#end-screen) to appear after the win');
  });
  const endText = await endScreen.innerText();
  const shown = endText.match(/You finished in ([0-9.]+) seconds/);
  check(
    shown && sameSeconds(shown[1], record.completion_ticks),
    `expected the end screen to show the time of ${record.completion_ticks} ticks (${record.completion_ticks / 60} s); it says: ${endText.slice(0, 300)}`,
  );
  await shot(page, `${kind}-play-won-end-screen`);
  const trial = await waitForVerdict(page, end.saved_id);
  check(trial.status === 'verified', `expected the server to verify the trial, it says ${JSON.stringify(trial)}`);
  check(trial.outcome === 'won' && trial.completion_ticks === record.completion_ticks, `expected the stored trial to be the win, got ${JSON.stringify(trial)}`);
  // The verified win earns its participant a star on the landing (a page beside the end
  // screen, which stays for the replay).
  const landing = await page.context().newPage();
  await landing.goto(`${server.base}/`);
  check(
    (await landing.locator(`.game-card:has(a[href="/play/varying-number"]) .star.filled`).count()) === 1,
    'expected the verified win to fill one star of Varying number on the landing',
  );
  await landing.close();
  // The winner's page stays open for its replay and withdrawal (won.page; won.winner, another
  // participant's context, is closed after it).
  const winner = others.find((o) => o.page === page) || null;
  for (const other of others) {
    checkClean(other.page, 'while looking for a level the autopilot can win');
    if (other !== winner) await other.context.close();
  }
  return { n: s.parameter, seed: s.seed, ticks: record.completion_ticks, participants: others.length + 1, id: end.saved_id, page, winner };
}

/** Whether the trial `id` is stored (its sender may read it) within `ms`. */
async function storedWithin(page, id, ms) {
  for (const t0 = Date.now(); Date.now() - t0 < ms; await new Promise((r) => setTimeout(r, 100))) {
    if ((await page.request.get(`${server.base}/api/trials/${id}`)).ok()) return true;
  }
  return false;
}

/**
 * A trial left while it runs is recorded: played a few seconds (the manual clock), then
 * the page reloaded, then, in the trial the reload started, a link to another page
 * followed. Each left trial is stored as abandoned with the reason "left" and verified,
 * with the ticks played; the level stays the participant's.
 */
async function leftTrials({ page }) {
  const left = [];
  for (const leave of ['reload', 'navigate']) {
    await page.goto(`${server.base}/play/varying-number?clock=manual`);
    await waitForPhase(page, ['overview'], 20000, 'starting a trial of Varying number');
    await page.locator('#game-canvas').focus();
    await page.keyboard.down('ArrowRight');
    await page.evaluate(() => window.swarmControl.advance(150));
    await page.keyboard.up('ArrowRight');
    const s = await state(page);
    check(s.phase === 'running' && s.tick >= 150, `expected a running trial after 150 ticks, the page says ${JSON.stringify({ phase: s.phase, tick: s.tick })}`);
    if (leave === 'reload') await page.reload();
    else {
      await Promise.all([page.waitForNavigation(), page.locator('a[href="/results"]').first().click()]);
      // The results page runs no client, so only the request sent as the game's page went
      // away (fetch with keepalive) can have delivered this one.
      check(await storedWithin(page, s.trial_id, 10000), `expected the trial left by a link to be delivered as its page went away`);
    }
    left.push(s);
  }
  // The next page load sends what the keepalive request may not have.
  await page.goto(`${server.base}/play/varying-number?clock=manual`);
  const next = await waitForPhase(page, ['overview'], 20000, 'starting a trial after leaving two');
  for (const s of left) {
    check(await storedWithin(page, s.trial_id, 10000), `expected the left trial ${s.trial_id} to be stored`);
    const trial = await waitForVerdict(page, s.trial_id);
    check(
      trial.status === 'verified' && trial.outcome === 'abandoned' && trial.end_reason === 'left' && trial.completion_ticks === s.tick,
      `expected the left trial stored as abandoned (left) after ${s.tick} ticks and verified, got ${JSON.stringify({ ...trial, input: undefined })}`,
    );
  }
  check(
    left.every((s) => JSON.stringify(s.parameter) === JSON.stringify(next.parameter)),
    `expected leaving to keep the level: N = ${left.map((s) => s.parameter).join(', ')}, then ${next.parameter}`,
  );
}

/**
 * A trial played in real time (the frame clock, not the manual one) carries the page's
 * own report of how it ran: left by a reload, it is in the download with its ticks and
 * frames per wall second; the manual-clock trials before it, which ran no frames, have none.
 */
async function frameReport({ page }) {
  await page.goto(`${server.base}/play/varying-number`);
  await waitForPhase(page, ['overview'], 20000, 'starting a real-time trial of Varying number');
  await page.locator('#game-canvas').focus();
  await page.keyboard.down('ArrowRight');
  await page.waitForFunction(() => window.swarmControl.state().tick >= 90, null, { timeout: 20000 });
  await page.keyboard.up('ArrowRight');
  const live = await state(page);
  await page.reload();
  await waitForPhase(page, ['overview'], 20000, 'starting a trial after leaving a real-time one');
  check(await storedWithin(page, live.trial_id, 10000), `expected the real-time trial ${live.trial_id} to be stored`);
  const download = await page.request.get(`${server.base}/results/varying-number/trials.jsonl?status=all&mine=true`);
  const rows = (await download.text()).trim().split('\n').map((l) => JSON.parse(l));
  const row = rows.find((r) => r.trial_id === live.trial_id);
  check(
    row && row.client_ticks_per_second > 0 && row.client_ticks_per_second <= 61 && row.client_frames_per_second > 0,
    `expected the download to show the browser's report of ticks and frames per second, got ${JSON.stringify(row && { ...row, input_log: undefined })}`,
  );
  const manual = rows.filter((r) => r.trial_id !== live.trial_id && r.end_reason === 'left');
  check(
    manual.length > 0 && manual.every((r) => r.client_ticks_per_second === null && r.client_frames_per_second === null),
    `expected the manual-clock trials to carry no report, got ${JSON.stringify(manual.map((r) => r.client_ticks_per_second))}`,
  );
  console.log(`   real time: ${row.client_ticks_per_second} ticks and ${row.client_frames_per_second} frames per wall second`);
}

async function mouseGame({ page }, kind) {
  const record = JSON.parse(fs.readFileSync(path.join(repo, 'tests/fixtures/won-varying-control-attractive.json'), 'utf8'));
  check(record.input.some((run) => run.p), 'expected the fixture to use the pointer');
  await page.goto(`${server.base}/sandbox/varying-control?parameter=${encodeURIComponent(record.parameter)}&seed=${record.seed}&clock=manual`);
  await waitForPhase(page, ['overview'], 20000, 'opening the Varying control sandbox');
  const release = await playInput(page, record.input);
  const end = await waitForPhase(page, ['finished'], 30000, 'finishing the mouse game');
  check(end.outcome === 'won' && end.tick === record.completion_ticks, `expected the pointer to win at tick ${record.completion_ticks}, the page has ${end.outcome} at tick ${end.tick}`);
  await shot(page, `${kind}-mouse-game-won`);
  // Released only now: the release ends a click, and a click on a finished sandbox field
  // plays again (a new page load), which the next step must not race.
  await Promise.all([page.waitForNavigation({ timeout: 5000 }).catch(() => {}), release()]);
}

async function watchTheAi({ page }, kind) {
  await page.goto(`${server.base}/watch?clock=manual`);
  await waitForPhase(page, ['running', 'paused'], 30000, 'opening /watch');
  await shot(page, `${kind}-watch-start`);
  for (let i = 0; i < 200; i++) {
    const s = await state(page);
    if (!['running', 'paused'].includes(s.phase)) break;
    await page.evaluate(() => window.swarmControl.advance(600));
  }
  const end = await waitForPhase(page, ['saved', 'finished', 'queued', 'error'], 30000, 'the controller finishing its run');
  // The controller's worlds end "delivered" when the object reaches the goal.
  check(['won', 'delivered'].includes(end.outcome), `expected the automatic controller to deliver the object on /watch, it ended ${end.outcome} at tick ${end.tick}`);
  check(end.driver === 'ai', `expected the controller, not a human, to have driven: ${end.driver}`);
  await shot(page, `${kind}-watch-won`);
  return end;
}

/**
 * The won trial's replay, reached by the end screen's link: the win at its tick with the
 * server's final-state hash, a seek by the scrub bar equal to a fresh replay, the views;
 * on a phone the field and the controls in view together.
 */
async function replayOfWin(kind, won) {
  const page = won.page;
  const link = page.locator('#end-screen').getByRole('link', { name: /Watch your replay/ });
  check(await link.count() === 1, 'expected the end screen to link to the replay ("Watch your replay")');
  await Promise.all([page.waitForNavigation(), link.click()]);
  const url = new URL(page.url());
  check(url.pathname === `/trials/${won.id}/replay`, `expected the link to open /trials/${won.id}/replay, got ${url.pathname}`);
  await openReplay(page, page.url());
  if (kind === 'phone') await controlsInView(page);
  await shot(page, `${kind}-replay-start`);
  await openReplay(page, `${server.base}${url.pathname}?clock=manual`);
  await replayMatches(page, { ticks: won.ticks, end: 'won' });
  await shot(page, `${kind}-replay-scrubbed`);
  checkClean(page, 'watching the replay');
}

/** The automatic controller's stored run replayed, and the controller racing beside it. */
async function replayOfAi({ page }, kind, run) {
  check(run.saved_id, `expected /watch's run to be stored: ${JSON.stringify(run)}`);
  const stored = await waitForVerdict(page, run.saved_id);
  check(stored.status === 'verified', `expected /watch's run to be verified: ${JSON.stringify(stored)}`);
  await openReplay(page, `${server.base}/trials/${run.saved_id}/replay?clock=manual`);
  await replayMatches(page, { ticks: run.tick, end: 'won' });
  await raceDelivers(page, run.tick);
  await shot(page, `${kind}-replay-race`);
}

/** A rejected trial's replay: its sender sees it, saying so; anyone else is told there is none. */
async function rejectedReplay({ page }) {
  const sender = await consentedVisitor('desktop');
  const id = await rejectedTrial(sender.page, server.base);
  const own = await openReplay(sender.page, `${server.base}/trials/${id}/replay`);
  const notice = await sender.page.locator('.notice').innerText();
  check(own.last_tick === 120 && /Only you can watch this replay: the server rejected the game/.test(notice), `expected the sender to watch their rejected trial, told it is theirs alone; the page says: ${notice}`);
  checkClean(sender.page, 'watching a rejected trial');
  await sender.context.close();
  // Asked for outside the page: a 404 document would log the browser's console error.
  const other = await page.request.get(`${server.base}/trials/${id}/replay`);
  const said = await other.text();
  check(other.status() === 404 && /there is no replay of trial/.test(said), `expected anyone else to get 404 for a rejected trial's replay, got ${other.status()}: ${said.slice(0, 200)}`);
}

// Over a slow link (1.6 Mbit/s, 150 ms, no cache) the load bar shows a true percentage of
// the compressed bundle's size: the server says the module's decompressed size, which is
// what the page's stream counts.
async function loadBar({ context }) {
  const page = await context.newPage();
  await watchPage(page);
  const cdp = await context.newCDPSession(page);
  await cdp.send('Network.enable');
  await cdp.send('Network.setCacheDisabled', { cacheDisabled: true });
  await cdp.send('Network.emulateNetworkConditions', {
    offline: false,
    latency: 150,
    downloadThroughput: 1.6e6 / 8,
    uploadThroughput: 0.75e6 / 8,
  });
  await page.goto(`${server.base}/sandbox/varying-number?clock=manual`);
  const seen = [];
  for (let i = 0; i < 400 && !seen.some((t) => /^([1-9]|[1-9][0-9]) % of 0\.[0-9] MB$/.test(t)); i++) {
    const text = await page.locator('#game-loading span').textContent({ timeout: 100 }).catch(() => null);
    if (text && !seen.includes(text)) seen.push(text);
    if ((await state(page).catch(() => null))?.phase) break;
    await page.waitForTimeout(25);
  }
  check(
    seen.some((t) => /^([1-9]|[1-9][0-9]) % of 0\.[0-9] MB$/.test(t)),
    `expected the load bar to show a percentage of the bundle's compressed size (under 1 MB) while it downloads, it showed ${JSON.stringify(seen)}`,
  );
  await waitForPhase(page, ['overview'], 60000, 'the sandbox starting after the slow download');
  checkClean(page, 'loading over a slow link');
  await page.close();
}

// A run of the control-law lab on /watch: the hybrid law steers the swarm in the open box,
// its overlays drawn; Step pauses and runs one tick.
async function watchTheLab({ page }, kind) {
  await page.goto(`${server.base}/watch?world=lab-hybrid-coded&seed=2&clock=manual`);
  await waitForPhase(page, ['running'], 30000, 'opening the lab run on /watch');
  await page.evaluate(() => window.swarmControl.advance(600));
  const s = await state(page);
  check(s.lab === 'lab-hybrid-coded' && s.tick === 600 && s.robots === 100, `expected the hybrid lab run at tick 600 with 100 robots: ${JSON.stringify(s)}`);
  const tracking = s.goal[0] === 7.5 && s.goal[1] === 10;
  const gathering = s.goal[0] === 0 && s.flags[0];
  check(tracking || gathering, `expected the goal (7.5, 10) while tracking or x = 0 while gathering: ${JSON.stringify(s)}`);
  check(JSON.stringify(s.band) === '[4,2]', `expected the coded thresholds σ²max 4, σ²min 2: ${JSON.stringify(s.band)}`);
  check(s.mean[0] > 0.2 && s.mean[0] < 19.8 && s.var[0] > 0, `expected a swarm inside the box: ${JSON.stringify(s)}`);
  await shot(page, `${kind}-watch-lab`);
  await page.locator('[data-watch="step"]').click();
  const stepped = await state(page);
  check(stepped.tick === 601 && stepped.phase === 'paused', `expected Step to pause and run one tick: ${JSON.stringify({ tick: stepped.tick, phase: stepped.phase })}`);
  // Watching again keeps the speed chosen: the page keeps it in its address.
  await page.locator('[data-watch="speed-4"]').click();
  check(new URL(page.url()).searchParams.get('speed') === '4', `expected the address to keep the speed 4: ${page.url()}`);
  await Promise.all([page.waitForNavigation({ timeout: 10000 }), page.locator('[data-watch="restart"]').click()]);
  const again = await waitForPhase(page, ['running'], 30000, 'watching the lab run again');
  check(again.tick === 0 && again.speed === 4, `expected the run watched again from tick 0 at 4x: ${JSON.stringify({ tick: again.tick, speed: again.speed })}`);
}

// An experiment the server loaded from a file (experiments/, no Rust of its own): its card
// and preview on the landing page, and its sandbox plays from the definition the page hands
// the client.
async function fileExperiment({ page }, kind) {
  await page.goto(`${server.base}/`);
  const card = page.locator('canvas[data-preview="block-pushing-by-number"]');
  check(await card.count() === 1, 'expected the landing page to preview the file experiment block-pushing-by-number');
  await page.goto(`${server.base}/sandbox/block-pushing-by-number?parameter=4&seed=1&clock=manual`);
  await waitForPhase(page, ['overview'], 20000, 'opening the file experiment\'s sandbox');
  await page.keyboard.down('ArrowDown');
  await page.evaluate(() => window.swarmControl.advance(120));
  await page.keyboard.up('ArrowDown');
  const s = await state(page);
  check(s.phase === 'running' && s.tick >= 100, `expected the file experiment to run under the keys: ${JSON.stringify({ phase: s.phase, tick: s.tick })}`);
  await shot(page, `${kind}-file-experiment`);
}

// A 2017 game played to its end on its recorded page: predator, whose pursuer hunts on its
// own and whose result is the share of robots saved (found by the server's replay), not a
// time. The pointer is held where the assigned controller drives robots home (at home for
// attractive, across the field from it for repulsive, toward it from the centre for global)
// until no robot is left or the three minutes are up.
async function predatorGame({ page }, kind) {
  await page.goto(`${server.base}/play/predator?clock=manual`);
  const s = await waitForPhase(page, ['overview'], 20000, 'starting a trial of Predator');
  const canvas = await page.locator('#game-canvas').boundingBox();
  const [x, y] = { attractive: [3.4, 16.5], repulsive: [17, 3], global: [1, 19] }[s.parameter] || [3.4, 16.5];
  await page.mouse.move(canvas.x + canvas.width * (x / 20), canvas.y + canvas.height * (y / 20));
  await page.mouse.down();
  for (let i = 0; i < 12; i++) {
    const s = await state(page);
    if (s.phase !== 'overview' && s.phase !== 'running') break;
    await page.evaluate(() => window.swarmControl.advance(1200));
  }
  const end = await waitForPhase(page, ['saved', 'queued', 'error'], 30000, 'finishing the predator game');
  check(end.phase === 'saved', `expected the predator game to be saved, the page says ${JSON.stringify({ phase: end.phase, error: end.error })}`);
  check(end.tick <= 180 * 60, `expected the game to end by its time limit, it ran ${end.tick} ticks`);
  const trial = await waitForVerdict(page, end.saved_id);
  check(
    trial.status === 'verified' && typeof trial.score === 'number' && trial.score >= 0 && trial.score <= 100,
    `expected the server to verify the predator game and find its share saved, it says ${JSON.stringify({ ...trial, input: undefined })}`,
  );
  const endScreen = page.locator('#end-screen');
  let text = '';
  for (const t0 = Date.now(); Date.now() - t0 < 40000; await new Promise((r) => setTimeout(r, 250))) {
    text = await endScreen.innerText().catch(() => '');
    if (/You saved [0-9.]+ % of the robots/.test(text)) break;
  }
  const shown = text.match(/You saved ([0-9.]+) % of the robots/);
  check(
    shown && Math.abs(Number(shown[1]) - trial.score) <= 0.05,
    `expected the end screen to show the share saved, ${trial.score} %; it says: ${text.slice(0, 300)}`,
  );
  console.log(`   ${trial.parameter}: ${trial.score} % saved in ${trial.completion_ticks} ticks (${trial.outcome}${trial.end_reason ? `, ${trial.end_reason}` : ''})`);
  await shot(page, `${kind}-predator-end-screen`);
  // Released only now: a click on a finished field plays again (a new page load).
  await Promise.all([page.waitForNavigation({ timeout: 5000 }).catch(() => {}), page.mouse.up()]);
}

async function resultsPage({ page }, kind) {
  await page.goto(`${server.base}/results/varying-number`);
  const anova = page.locator('table.anova');
  check(await anova.isVisible(), 'expected the ANOVA table (table.anova) on /results/varying-number');
  const caption = await anova.locator('caption').innerText();
  check(/One-way ANOVA/.test(caption), `expected the ANOVA table's caption "One-way ANOVA", got ${caption}`);
  const text = await anova.innerText();
  check(/\bF\b/.test(text) && /\bp\b/.test(text), `expected F and p in the ANOVA table: ${text.slice(0, 300)}`);
  // On a phone too, the F and p columns are on the screen, not scrolled off its edge.
  const width = page.viewportSize().width;
  const lastColumn = await anova.locator('tr').first().locator('th, td').last().boundingBox();
  check(lastColumn && lastColumn.x + lastColumn.width <= width, `expected the ANOVA table's last column (p) within the ${width} px screen, it ends at ${lastColumn && Math.round(lastColumn.x + lastColumn.width)} px`);
  // On a desktop the attrition table fits the text column: its last column is not hidden
  // behind the sideways scroll (a phone may scroll it).
  if (kind === 'desktop') {
    const fits = await page.locator('table.attrition').evaluate((t) => [t.scrollWidth, t.parentElement.clientWidth]);
    check(fits[0] <= fits[1], `expected the attrition table (${fits[0]} px) within its ${fits[1]} px column`);
  }
  const plots = await page.locator('svg.results-plot').count();
  check(plots >= 2, `expected the results plots (svg.results-plot), found ${plots}`);
  for (const plot of await page.locator('svg.results-plot').all()) {
    const box = await plot.boundingBox();
    check(box && box.width > 100 && box.height > 100, `expected every plot to be drawn at a readable size, one is ${JSON.stringify(box)}`);
  }
  // Exemplar replays: the winning trial played here is one of them; its link opens a replay.
  const exemplar = page.locator('section.exemplars a[href*="/replay"]').first();
  check(await exemplar.count() === 1, 'expected the results page to link exemplar replays (section.exemplars)');
  const href = await exemplar.getAttribute('href');
  const replay = await page.request.get(`${server.base}${href}`);
  check(replay.ok() && /id="replay-trial"/.test(await replay.text()), `expected the exemplar ${href} to open a replay, got ${replay.status()}`);
  await shot(page, `${kind}-results`);
}

/**
 * /my-data from the footer: the participant's id and trials; the withdrawal confirmed by its
 * checkbox; afterwards the cookies are cleared and the landing is a fresh visitor's (a new
 * id, no stars, consent asked before a game). Last of the desktop steps: it deletes the
 * trials of the participant it is given, the one who won Varying number (the visitor, or
 * another when the autopilot could not win the visitor's level). Never a participant who
 * only saw overviews: they have no trials to list, and on the store pass no other step
 * gives the visitor any.
 */
async function withdrawal({ context, page }, kind) {
  const participant = async () => (await context.cookies()).find((c) => c.name === 'participant')?.value;
  await page.goto(`${server.base}/`);
  const before = await participant();
  check(await page.locator('.star.filled').count() > 0, 'expected the stars of the wins before the withdrawal');
  await Promise.all([page.waitForNavigation(), page.locator('footer a[href="/my-data"]').click()]);
  check(new URL(page.url()).pathname === '/my-data', `expected the footer's link to reach /my-data, got ${page.url()}`);
  const text = await page.locator('section.my-data').innerText();
  check(text.includes(before), `expected /my-data to show the participant's id ${before}`);
  const rows = await page.locator('table.my-trials tbody tr').count();
  check(rows > 0, 'expected the trials played on /my-data');
  await shot(page, `${kind}-my-data`);
  await page.getByLabel('I understand this cannot be undone').check();
  await Promise.all([page.waitForNavigation(), page.getByRole('button', { name: 'Withdraw and delete my data' }).click()]);
  const said = await page.locator('main').innerText();
  // The table lists their games and the automatic controller's runs they started.
  const deleted = (what) => Number((said.match(new RegExp(`(\\d+) ${what}`)) || [0, 0])[1]);
  check(
    /Your data is deleted/.test(said) && deleted('games? you played') > 0 && deleted('games? you played') + deleted('runs? of the automatic controller') === rows,
    `expected the withdrawal to say it deleted the ${rows} trials /my-data listed: ${said}`,
  );
  const left = (await context.cookies()).map((c) => c.name);
  check(!left.includes('participant') && !left.includes('consent'), `expected the cookies cleared, still there: ${left.join(', ')}`);
  await shot(page, `${kind}-withdrawn`);
  await page.goto(`${server.base}/`);
  const after = await participant();
  check(after && after !== before, `expected a new participant on the landing after the withdrawal, got ${after}`);
  check(await page.locator('.star.filled').count() === 0, 'expected no stars for a fresh visitor');
  await Promise.all([page.waitForNavigation(), page.locator('a[href="/play/varying-number"]').first().click()]);
  check(new URL(page.url()).pathname === '/consent', `expected consent to be asked again, got ${page.url()}`);
}

try {
  check(fs.existsSync(keyboardWin), `expected the keyboard autopilot at ${keyboardWin}: cargo test --workspace --no-run builds it`);
  server = await startServer(dir, ['--import-legacy', legacyExport, '--experiments', path.join(repo, 'experiments')], databaseUrl, seedEnv);
  browser = await launchBrowser();
  for (const kind of storePass ? ['desktop'] : ['desktop', 'phone']) {
    const visit = await visitor(kind);
    const on = `${kind}${storePass ? `, on ${store}` : ''}`;
    let won = null;
    await step(`${on}: first visit, consent, the landing lists every experiment`, visit, () => firstVisit(visit, kind));
    await step(`${on}: the trial is asked for, and its start scene shown, while the module downloads`, visit, () => trialBesideModule(visit));
    await step(`${on}: a key pressed while the module loads starts the trial`, visit, () => earlyKey(visit));
    await step(`${on}: Varying number won with key events, saved and verified`, visit, async () => {
      won = await winVaryingNumber(visit, kind);
      console.log(`   N = ${won.n}, seed ${won.seed}, won in ${won.ticks} ticks (participants tried: ${won.participants})`);
    });
    await step(`${on}: the won trial's replay from the end screen: the win at its tick and hash, a scrub, the views`, visit, () => replayOfWin(kind, won));
    if (!storePass) {
      await step(`${on}: a trial left by a reload and one left by a link are stored as left`, visit, () => leftTrials(visit));
      await step(`${on}: a real-time trial's download carries the browser's frame report`, visit, () => frameReport(visit));
      await step(`${on}: a mouse game won with pointer events`, visit, () => mouseGame(visit, kind));
      let run = null;
      await step(`${on}: /watch, the automatic controller wins`, visit, async () => {
        run = await watchTheAi(visit, kind);
      });
      if (kind === 'desktop') {
        await step(`${on}: /watch's run replayed, the controller racing beside it`, visit, () => replayOfAi(visit, kind, run));
        await step(`${on}: a rejected trial's replay is its sender's alone`, visit, () => rejectedReplay(visit));
      }
      if (kind === 'phone') {
        await step(`${on}: /watch by touch, an arrow takes over and "Hand back" returns`, visit, () => watchByTouch(visit, kind));
      }
      if (kind === 'desktop') {
        await step(`${on}: /watch, a control-law lab run with its overlays`, visit, () => watchTheLab(visit, kind));
        await step(`${on}: over a slow link the load bar shows a true percentage`, visit, () => loadBar(visit));
      }
      await step(`${on}: an experiment loaded from a file plays`, visit, () => fileExperiment(visit, kind));
      if (kind === 'desktop') {
        await step(`${on}: a 2017 game (predator) played to its end, its share saved verified`, visit, () => predatorGame(visit, kind));
      }
    }
    await step(`${on}: the results page shows its ANOVA and plots`, visit, () => resultsPage(visit, kind));
    if (kind === 'desktop') {
      await step(`${on}: /my-data from the footer, the withdrawal confirmed, then a fresh visitor`, visit, () => withdrawal(won.winner ?? visit, kind));
    }
    if (won.winner) {
      checkClean(won.winner.page, "on the winner's pages (the replay, the withdrawal)");
      await won.winner.context.close();
    }
    await visit.context.close();
  }
  console.log(`All ${passed.length} browser steps passed on ${store} in ${((Date.now() - started) / 1000).toFixed(1)} s; screenshots in tests/e2e/screenshots/`);
} catch (e) {
  // The failure last: a CI log that keeps only its tail still shows it.
  if (server) console.error(`server log (tail):\n${server.log().slice(-1500)}`);
  console.error(`FAILED after: ${passed.join('; ') || 'nothing'}`);
  console.error(e instanceof Failure ? e.message : e);
  process.exitCode = 1;
} finally {
  if (browser) await browser.close();
  if (server) await server.stop();
  fs.rmSync(dir, { recursive: true, force: true });
}
