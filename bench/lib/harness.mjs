// What the browser benchmarks share: the real server started on a free port with a
// temporary database (as tests/e2e/outbox.mjs does), Debian's Chromium through
// playwright-core (installed in tests/e2e), and the statistics.
import { spawn } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { createRequire } from 'node:module';
import { fileURLToPath } from 'node:url';

export const repo = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
const require = createRequire(path.join(repo, 'tests/e2e/package.json'));
export const { chromium } = require('playwright-core');

export const binary = process.env.SWARMCONTROL_BIN || path.join(repo, 'target/debug/swarmcontrol');
export const chromiumPath = process.env.CHROMIUM || '/usr/bin/chromium';
export const CHROMIUM_ARGS = [
  '--headless',
  '--no-sandbox',
  '--disable-gpu',
  '--disable-background-networking',
  '--disable-component-update',
  '--disable-sync',
  '--no-first-run',
  '--disable-quic',
];

// Starts `swarmcontrol serve` on 127.0.0.1 and a free port; resolves to { base, stop }.
export async function startServer() {
  const tmp = fs.mkdtempSync(path.join(os.tmpdir(), 'swarmcontrol-bench-'));
  const child = spawn(
    binary,
    [
      'serve',
      '--addr', '127.0.0.1:0',
      '--database-url', `sqlite://${tmp}/bench.db`,
      '--static-dir', process.env.BENCH_STATIC_DIR || path.join(repo, 'static'),
      '--rate-limit-address', '0',
      '--rate-limit-participant', '0',
    ],
    { stdio: ['ignore', 'pipe', 'pipe'] },
  );
  let log = '';
  child.stderr.on('data', (d) => {
    log = (log + d).slice(-4000);
  });
  const addr = await new Promise((resolve, reject) => {
    let out = '';
    const timer = setTimeout(() => reject(new Error(`the server printed no "listening" line within 20 s\n${log}`)), 20000);
    child.stdout.on('data', (d) => {
      out += d;
      const m = out.match(/SwarmControl listening on http:\/\/([^/\s]+)\//);
      if (m) {
        clearTimeout(timer);
        resolve(m[1]);
      }
    });
    child.on('error', (e) => reject(new Error(`cannot run ${binary}: ${e.message}`)));
    child.on('exit', (code, signal) => {
      clearTimeout(timer);
      reject(new Error(`the server exited (${signal || code}) before listening\n${log}`));
    });
  });
  const stop = async () => {
    if (child.exitCode === null && child.signalCode === null) {
      const exited = new Promise((resolve) => child.once('exit', resolve));
      child.kill('SIGTERM');
      await exited;
    }
    fs.rmSync(tmp, { recursive: true, force: true });
  };
  return { base: `http://${addr}`, stop };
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
