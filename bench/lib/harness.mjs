// What the browser benchmarks share: the real server started on a free port with a
// temporary database (the browser tests' tests/e2e/lib/server.mjs), Debian's Chromium
// through playwright-core (installed in tests/e2e), and the statistics.
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { createRequire } from 'node:module';

import { repo, startServer as startRealServer } from '../../tests/e2e/lib/server.mjs';
import { CHROMIUM_ARGS as TEST_ARGS, chromiumPath } from '../../tests/e2e/lib/harness.mjs';

export { repo };
const require = createRequire(path.join(repo, 'tests/e2e/package.json'));
export const { chromium } = require('playwright-core');

// The browser tests' Chromium and flags, headless and without QUIC (the emulated links
// throttle TCP).
export { chromiumPath };
export const CHROMIUM_ARGS = [...TEST_ARGS, '--headless', '--disable-quic'];

// The browser tests' desktop window and phone (390 × 844 CSS px at 3×, touch), as the
// benchmarks' `--device`s.
export { VIEWPORTS as DEVICES } from '../../tests/e2e/lib/harness.mjs';

// Gives consent over HTTP in `context`'s cookie jar, so a page load after it is the first
// of ours (nothing of the site cached yet).
export async function giveConsent(context, base) {
  await context.request.get(`${base}/consent`);
  const answer = await context.request.post(`${base}/consent`, { form: { next: '/healthz' }, maxRedirects: 0 });
  if (answer.status() !== 303 && answer.status() !== 302) throw new Error(`consent answered ${answer.status()}`);
}

// Starts `swarmcontrol serve` (tests/e2e/lib/server.mjs) on 127.0.0.1, a free port and a
// temporary database; resolves to { base, stop }, stop also removing the database.
export async function startServer() {
  const tmp = fs.mkdtempSync(path.join(os.tmpdir(), 'swarmcontrol-bench-'));
  const server = await startRealServer({
    database: path.join(tmp, 'bench.db'),
    staticDir: process.env.BENCH_STATIC_DIR || path.join(repo, 'static'),
    listenTimeoutMs: 20000,
  });
  const stop = async () => {
    await server.stop();
    fs.rmSync(tmp, { recursive: true, force: true });
  };
  return { base: server.base, stop };
}

export function launchBrowser() {
  return chromium.launch({ executablePath: chromiumPath, args: CHROMIUM_ARGS, headless: true });
}

// Nearest rank: the smallest sample with at least q of the samples at or below it.
export function quantile(samples, q) {
  const sorted = Float64Array.from(samples).sort();
  if (sorted.length === 0) return NaN;
  return sorted[Math.min(sorted.length - 1, Math.max(0, Math.ceil(q * sorted.length) - 1))];
}

export const median = (samples) => quantile(samples, 0.5);

export const ms = (x, digits = 2) => (Number.isFinite(x) ? x.toFixed(digits) : '–');

// The machine and browser, for the results' notes.
export async function environment(browser) {
  const cpus = os.cpus();
  return {
    date: new Date().toISOString().slice(0, 10),
    chromium: browser.version(),
    cpu: `${cpus.length} × ${cpus[0]?.model ?? 'unknown CPU'}`,
    node: process.version,
  };
}
