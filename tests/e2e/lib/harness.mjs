// What the browser tests share: the real server binary on 127.0.0.1 with a fresh SQLite
// file, Debian's Chromium through playwright-core, and failures that say what was expected.
import { chromium } from 'playwright-core';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { repo, startServer as startRealServer } from './server.mjs';

export { binary, repo } from './server.mjs';
export const chromiumPath = process.env.CHROMIUM || '/usr/bin/chromium';
export const shots = path.join(repo, 'tests/e2e/screenshots');

// The omnibox's suggestion popup is a WebUI page that headless Chromium loads in a renderer
// of its own for every new window, which every `newPage()` is: about 0.4 s of CPU beside the
// page under test, on these two cores (docs/testing.md, "The browser tests"). A person's
// browser has its window already; none of our pages needs it.
export const CHROMIUM_ARGS = [
  '--no-sandbox',
  '--disable-gpu',
  '--disable-background-networking',
  '--disable-component-update',
  '--disable-sync',
  '--no-first-run',
  '--disable-features=WebUIOmniboxPopup,WebUIOmniboxFullPopup,WebUIOmniboxAimPopup',
];

/** A desktop window and a phone (iPhone-12-like: 390×844 CSS pixels at 3×, touch). */
export const VIEWPORTS = {
  desktop: { viewport: { width: 1280, height: 800 } },
  phone: { viewport: { width: 390, height: 844 }, deviceScaleFactor: 3, isMobile: true, hasTouch: true },
};

export class Failure extends Error {}

export function check(condition, message) {
  if (!condition) throw new Failure(message);
}

/**
 * Starts the server (`./server.mjs`) on a free port and a fresh SQLite database in `dir` (or
 * on `databaseUrl`, a PostgreSQL database of the caller's); resolves
 * to { base, log(), stop() } once it prints its address. Extra flags go after the defaults;
 * `env` is added to its environment.
 */
export async function startServer(dir, extra = [], databaseUrl = null, env = {}) {
  try {
    return await startRealServer({ database: path.join(dir, 'e2e.db'), databaseUrl, flags: extra, env });
  } catch (e) {
    throw new Failure(e.message);
  }
}

/**
 * What a page reports as wrong, recorded as it happens: uncaught errors, console errors and
 * Content-Security-Policy violations (Chromium logs a violation as a console error; the
 * init script also reports every `securitypolicyviolation` event, which a report-only policy
 * or a blocked inline handler would otherwise leave silent). `allowConsole(text)` says which
 * console errors a test expects (the outbox test's requests to a server it killed).
 * `checkClean(page, where)` fails with the list.
 */
const problemsOf = new WeakMap();
export async function watchPage(page, { allowConsole = () => false } = {}) {
  const problems = [];
  problemsOf.set(page, problems);
  page.on('pageerror', (e) => problems.push(`uncaught error: ${e.message}`));
  page.on('console', (m) => {
    if (m.type() !== 'error') return;
    const text = m.text();
    if (!allowConsole(text)) problems.push(`console error: ${text} (${m.location().url || 'no url'})`);
  });
  await page.addInitScript(() => {
    document.addEventListener('securitypolicyviolation', (e) => {
      console.error(`CSP violation: ${e.violatedDirective} blocked ${e.blockedURI || 'inline'} at ${e.sourceFile}:${e.lineNumber}`);
    });
  });
  return problems;
}

export function checkClean(page, where) {
  const problems = problemsOf.get(page) || [];
  check(problems.length === 0, `expected no page errors ${where}; the page reported:\n  ${problems.join('\n  ')}`);
}

/**
 * The seconds a page shows ("51.7") against a tick count: the same time when it is within
 * half of the last shown digit of ticks / 60. Compares what the number means, not how two
 * languages round a tie (JavaScript's toFixed rounds 129.25 up, Rust's {:.1} to even).
 */
export function sameSeconds(shown, ticks) {
  const digits = (shown.split('.')[1] || '').length;
  return Math.abs(Number(shown) - ticks / 60) <= 0.5 * 10 ** -digits + 1e-9;
}

/** Debian's Chromium, headless, with CHROMIUM_ARGS and `extraArgs`. */
export async function launchBrowser(extraArgs = []) {
  return chromium.launch({ executablePath: chromiumPath, args: [...CHROMIUM_ARGS, ...extraArgs] });
}

export function tempDir(name) {
  return fs.mkdtempSync(path.join(os.tmpdir(), `swarmcontrol-${name}-`));
}

/** The page's test hook: `window.swarmControl.state()`. */
export const state = (page) => page.evaluate(() => window.swarmControl.state());

/** Waits until the page's phase is one of `phases`; fails saying where it is instead. */
export async function waitForPhase(page, phases, timeout, what) {
  try {
    await page.waitForFunction(
      (phases) => window.swarmControl && phases.includes(window.swarmControl.state().phase),
      phases,
      { timeout, polling: 50 },
    );
  } catch {
    const s = await state(page).catch(() => null);
    throw new Failure(
      `${what}: expected the page to reach ${phases.join(' or ')} within ${timeout} ms; it is at ` +
        JSON.stringify(s && { phase: s.phase, tick: s.tick, outcome: s.outcome, error: s.error, queued: s.queued }),
    );
  }
  return state(page);
}

const KEY_NAMES = { 1: 'ArrowLeft', 2: 'ArrowRight', 4: 'ArrowUp', 8: 'ArrowDown' };

/**
 * Plays a record's input log in the page through real input events, tick-exactly (the page
 * must run with `?clock=manual`): arrow keys pressed and released as the log's key bits
 * change, and for pointer runs the mouse moved to the run's point (hundredths of a world
 * unit; the field is 20 units square) and held. Returns what is still held, for the caller
 * to release once the trial has ended (a click on a finished field plays again).
 */
export async function playInput(page, input) {
  const canvas = await page.locator('#game-canvas').boundingBox();
  check(canvas, 'expected the game canvas #game-canvas on the page');
  const at = (p) => [canvas.x + (p[0] / 100) * (canvas.width / 20), canvas.y + (p[1] / 100) * (canvas.height / 20)];
  let held = 0;
  let pressed = false;
  for (const run of input) {
    for (const bit of [1, 2, 4, 8]) {
      if (run.k & bit && !(held & bit)) await page.keyboard.down(KEY_NAMES[bit]);
      if (!(run.k & bit) && held & bit) await page.keyboard.up(KEY_NAMES[bit]);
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
    const ran = await page.evaluate((n) => window.swarmControl.advance(n), run.n);
    if (ran < run.n) break;
  }
  return async () => {
    for (const bit of [1, 2, 4, 8]) if (held & bit) await page.keyboard.up(KEY_NAMES[bit]);
    if (pressed) await page.mouse.up();
  };
}

/** Saves a screenshot under tests/e2e/screenshots/ and returns its path. */
export async function screenshot(page, name) {
  fs.mkdirSync(shots, { recursive: true });
  const file = path.join(shots, `${name}.png`);
  await page.screenshot({ path: file, fullPage: true });
  return file;
}
