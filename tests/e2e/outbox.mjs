// Submissions that survive faults, in a real browser against the real server:
//
//  1. Two trials are started in two tabs, then the server is killed (SIGKILL) and both are
//     finished: each page must say the trial is kept on this device, and localStorage must
//     hold both, each under its own key, with the exact submission body.
//  2. Both tabs are closed (no timer of theirs can send anything), the server is restarted on
//     the same port and database, and a new page is opened: its page-load flush must deliver
//     both, and the queue must be empty.
//  3. The same body sent again (a duplicate) gets 200 and the stored receipt.
//  4. Lost acknowledgement: a third trial's first submission reaches the server and is
//     stored, but its answer is cut off (Playwright's route: fetch, then abort), so the page
//     keeps it and retries on the same page: the retry gets 200 and the page shows it saved,
//     with the end screen.
//  5. The server's own download of this participant's trials (status=all) lists each of the
//     three exactly once, and GET /api/trials/{id} shows each.
//
// It starts the server binary itself (target/debug/swarmcontrol, or $SWARMCONTROL_BIN) on a
// temporary SQLite file (tests/e2e/lib/server.mjs), uses Debian's Chromium
// (/usr/bin/chromium, or $CHROMIUM), saves screenshots to tests/e2e/screenshots/, and exits
// non-zero with a message on any failure, stopping the server in every case. Any uncaught
// page error, console error or Content-Security-Policy violation fails the step it happened
// in, but for the failed requests to the server it killed. The server is restarted on the
// port it first got, so the page's origin, and with it localStorage and the cookie, stay.
// About 7 seconds.
//   (cd tests/e2e && npm ci) && node tests/e2e/outbox.mjs
import fs from 'node:fs';
import path from 'node:path';
import {
  check,
  checkClean,
  chromiumPath,
  launchBrowser,
  repo,
  shots,
  state,
  tempDir,
  waitForPhase,
  watchPage,
} from './lib/harness.mjs';
import { binary, startServer } from './lib/server.mjs';

const tmp = tempDir('outbox');
const PREFIX = 'swarmcontrol.outbox.v1.';
const GAME = 'robot-positioning';
const started = Date.now();

let server = null;
let browser = null;

function fail(message) {
  throw new Error(message);
}

// The same database file every time, so a restarted server has every stored trial.
async function serve(port) {
  server = await startServer({ database: path.join(tmp, 't.db'), port, listenTimeoutMs: 20000 });
  return server.addr;
}

async function killServer() {
  const child = server;
  server = null;
  if (child) await child.kill();
}

// A port below Linux's ephemeral range (32768 and up), which the test restarts the server on:
// no outgoing connection (one of the tabs' retries to the dead server, say) can be handed it
// meanwhile, as it could a port the kernel chose. A port taken now is tried again.
async function serveOnOwnPort() {
  for (let attempt = 1; ; attempt++) {
    try {
      return await serve(20000 + Math.floor(Math.random() * 12000));
    } catch (e) {
      if (attempt >= 20) throw e;
    }
  }
}

// Restarts on the same port (the page's origin, so its localStorage and cookies, must stay);
// the old socket may take a moment to be free.
async function restartServer(port) {
  for (let attempt = 1; ; attempt++) {
    try {
      return await serve(port);
    } catch (e) {
      if (attempt >= 10) throw e;
      await new Promise((r) => setTimeout(r, 300));
    }
  }
}

// What the pages may log while the server is down or an answer is cut off: the failed
// requests and the outbox saying it will try again. Anything else fails the test.
const EXPECTED_CONSOLE = [/ERR_CONNECTION_REFUSED/, /ERR_CONNECTION_RESET/, /Failed to fetch/];

async function watched(context) {
  const page = await context.newPage();
  await watchPage(page, { allowConsole: (text) => EXPECTED_CONSOLE.some((re) => re.test(text)) });
  return page;
}

async function openTrial(context, base) {
  const page = await watched(context);
  await page.goto(`${base}/play/${GAME}?clock=manual`);
  const s = await waitForPhase(page, ['overview'], 15000, 'starting a trial');
  check(/^[0-9a-f-]{36}$/.test(s.trial_id), `no trial id in ${JSON.stringify(s)}`);
  return { page, id: s.trial_id };
}

// Holds an arrow key until the game's length limit ends the trial (15 simulated minutes, in
// under a second of manual-clock ticks): the trial is abandoned, and recorded like any other.
async function finishTrial(page) {
  await page.bringToFront();
  await page.keyboard.down('ArrowUp');
  for (let i = 0; i < 20; i++) {
    const ran = await page.evaluate(() => window.swarmControl.advance(6000));
    if (ran < 6000) break;
  }
  const s = await state(page);
  check(s.outcome === 'abandoned' || s.outcome === 'won', `the trial did not finish: ${JSON.stringify(s)}`);
  // Released only now: the key starts nothing on a finished trial.
  await page.keyboard.up('ArrowUp');
}

const outboxKeys = (page) =>
  page.evaluate((prefix) => Object.keys(localStorage).filter((k) => k.startsWith(prefix)).sort(), PREFIX);

async function main() {
  check(fs.existsSync(binary), `no server binary at ${binary} (cargo build -p swarm-server)`);
  check(fs.existsSync(chromiumPath), `no Chromium at ${chromiumPath} (apt-get install chromium)`);
  check(fs.existsSync(path.join(repo, 'static/pkg/swarm_client_bg.wasm')), 'no wasm bundle in static/pkg (build_wasm_bundle)');
  fs.mkdirSync(shots, { recursive: true });

  const addr = await serveOnOwnPort();
  const port = server.port;
  const base = `http://${addr}`;
  browser = await launchBrowser(['--disable-quic']);
  const context = await browser.newContext({ viewport: { width: 900, height: 900 } });
  const consent = await watched(context);
  await consent.goto(`${base}/consent?next=/`);
  await consent.getByRole('button', { name: /accept/i }).click();
  await consent.waitForURL(`${base}/`);
  checkClean(consent, 'on the consent page');
  await consent.close();

  // 1. Two trials started, the server killed, both finished: kept on the device.
  const a = await openTrial(context, base);
  const b = await openTrial(context, base);
  await killServer();
  const queued = [a, b];
  for (const { page } of queued) {
    await finishTrial(page);
    const s = await waitForPhase(page, ['queued'], 15000, 'finishing a trial with the server down');
    check(s.queued && s.queued.on_device === true, `the trial is not kept on the device: ${JSON.stringify(s.queued)}`);
    const status = await page.locator('#game-status').textContent();
    check(
      status.includes('It is kept on this device and will be sent when the server is reachable.'),
      `the page does not say the trial is kept: ${JSON.stringify(status)}`,
    );
  }
  for (const { page } of queued) checkClean(page, 'while the server was down');
  await a.page.bringToFront();
  await a.page.screenshot({ path: path.join(shots, 'outbox-queued.png'), fullPage: true });
  const keys = await outboxKeys(a.page);
  const wanted = queued.map((t) => PREFIX + t.id).sort();
  check(JSON.stringify(keys) === JSON.stringify(wanted), `localStorage holds ${JSON.stringify(keys)}, not ${JSON.stringify(wanted)}`);
  const entries = await a.page.evaluate((keys) => keys.map((k) => JSON.parse(localStorage.getItem(k))), keys);
  const bodies = {};
  for (const e of entries) {
    const body = JSON.parse(e.body);
    check(body.trial_id === e.trial_id && body.record && body.record.game === GAME, `a queued body is not the trial's submission: ${e.body.slice(0, 200)}`);
    check(e.attempts >= 1, `a queued trial counts no failed attempt: ${JSON.stringify({ ...e, body: undefined })}`);
    bodies[e.trial_id] = e.body;
  }
  console.log(`queued while the server was down: ${entries.length} (attempts so far: ${entries.map((e) => e.attempts).join(', ')})`);

  // 2. Tabs closed, the server back on the same port and database, a new page delivers.
  for (const { page } of queued) await page.close();
  check((await restartServer(port)) === addr, 'the server came back on another address');
  const c = await openTrial(context, base);
  try {
    await c.page.waitForFunction((prefix) => !Object.keys(localStorage).some((k) => k.startsWith(prefix)), PREFIX, { timeout: 15000, polling: 100 });
  } catch {
    fail(`the new page did not deliver the queue within 15 s; localStorage still holds ${JSON.stringify(await outboxKeys(c.page))}`);
  }
  for (const { id } of queued) {
    const r = await c.page.request.get(`${base}/api/trials/${id}`);
    check(r.status() === 200, `GET /api/trials/${id} answered ${r.status()} after the flush`);
    const trial = await r.json();
    check(trial.id === id && trial.game === GAME, `the stored trial is not the queued one: ${JSON.stringify(trial).slice(0, 200)}`);
  }
  console.log(`delivered by the next page load: ${queued.length}`);

  // 3. A duplicate: the same body again is answered 200 with the stored receipt.
  const duplicate = await c.page.evaluate(async (body) => {
    const r = await fetch('/api/trials', { method: 'POST', headers: { 'Content-Type': 'application/json' }, body });
    return { status: r.status, body: await r.json() };
  }, bodies[a.id]);
  check(duplicate.status === 200 && duplicate.body.id === a.id, `the same body again got ${JSON.stringify(duplicate)}, not 200 with the receipt`);

  // 4. Lost acknowledgement: stored, answer cut off, retried on the same page. The retry is
  // held until the test has seen the page keep the trial, so that seeing it does not race
  // the page's retry timer.
  let cut = null;
  const answers = [];
  let releaseRetry;
  const retryReleased = new Promise((resolve) => {
    releaseRetry = resolve;
  });
  await c.page.route('**/api/trials', async (route) => {
    if (route.request().method() === 'POST' && cut === null) {
      const response = await route.fetch();
      cut = response.status();
      await route.abort('connectionreset');
    } else {
      await retryReleased;
      await route.continue();
    }
  });
  c.page.on('response', (r) => {
    if (r.request().method() === 'POST' && new URL(r.url()).pathname === '/api/trials') answers.push(r.status());
  });
  await finishTrial(c.page);
  const kept = await waitForPhase(c.page, ['queued', 'saved'], 15000, 'the lost acknowledgement');
  check(cut === 201, `the first submission of the third trial was answered ${cut}, not 201 (stored)`);
  check(kept.phase === 'queued', `the page did not keep the trial whose answer was lost: ${kept.phase}`);
  releaseRetry();
  const saved = await waitForPhase(c.page, ['saved'], 15000, 'the retry after a lost acknowledgement');
  check(saved.saved_id === c.id, `saved as ${saved.saved_id}, not ${c.id}`);
  check(JSON.stringify(answers) === '[200]', `the retry was answered ${JSON.stringify(answers)}, not [200] (already stored)`);
  await c.page.waitForSelector('#end-screen:not([hidden])', { timeout: 10000 });
  check((await outboxKeys(c.page)).length === 0, 'localStorage still holds a trial after the retry was acknowledged');
  await c.page.screenshot({ path: path.join(shots, 'outbox-saved-after-retry.png'), fullPage: true });
  checkClean(c.page, 'while delivering the queue and retrying');
  console.log('lost acknowledgement: stored (201), answer cut off, retried on the page (200), saved');

  // 5. Each trial stored exactly once, by the server's own download of this participant's
  // trials (every status).
  const download = await c.page.request.get(`${base}/results/${GAME}/trials.jsonl?mine=true&status=all`);
  check(download.status() === 200, `the download answered ${download.status()}`);
  const rows = (await download.text()).split('\n').filter((l) => l.trim()).map((l) => JSON.parse(l));
  const ids = [a.id, b.id, c.id];
  const counts = Object.fromEntries(ids.map((id) => [id, rows.filter((r) => r.trial_id === id).length]));
  check(ids.every((id) => counts[id] === 1), `not each trial once in the database: ${JSON.stringify(counts)}`);
  check(rows.length === ids.length, `this participant has ${rows.length} stored trials of ${GAME}, not ${ids.length}`);
  const duplicates = rows.length - new Set(rows.map((r) => r.trial_id)).size;

  const seconds = ((Date.now() - started) / 1000).toFixed(1);
  console.log(
    `outbox test passed in ${seconds} s: ${queued.length + 1} trials kept (${queued.length} with the server down, 1 with its answer lost), ` +
      `${rows.length} delivered, ${duplicates} duplicates; screenshots in ${path.relative(repo, shots)}/`,
  );
}

// However the process ends, the server it started ends with it (lib/server.mjs).
let failed = false;
const watchdog = setTimeout(() => {
  console.error('outbox test FAILED: it took longer than 120 s');
  killServer().finally(() => process.exit(1));
}, 120000);
try {
  await main();
} catch (e) {
  failed = true;
  console.error(`outbox test FAILED: ${e.message}`);
  if (server) console.error(`the server's last log lines:\n${server.log().split('\n').slice(-15).join('\n')}`);
} finally {
  clearTimeout(watchdog);
  if (browser) await browser.close().catch(() => {});
  await killServer().catch(() => {});
  fs.rmSync(tmp, { recursive: true, force: true });
}
process.exit(failed ? 1 : 0);
