// Where a throttled frame's time goes: a DevTools trace of one game page while its input is
// held, summarised per thread as the share of wall time each thread was busy and its
// largest top-level tasks (docs/performance.md, "Frames at a phone's pixel ratio").
//
//   node bench/phone-trace.mjs [--page /sandbox/varying-number?parameter=500] [--rate 4]
//                              [--device phone|desktop] [--density D] [--settle 6] [--seconds 4] [--out trace.json]
import fs from 'node:fs';
import { DEVICES, giveConsent, launchBrowser, startServer } from './lib/harness.mjs';

const args = process.argv.slice(2);
const option = (name, fallback) => {
  const i = args.indexOf(`--${name}`);
  return i >= 0 && i + 1 < args.length ? args[i + 1] : fallback;
};
const path = option('page', '/sandbox/varying-number?parameter=500');
const rate = Number(option('rate', '4'));
const device = option('device', 'phone');
const startDensity = option('density', null);
const settle = Number(option('settle', '6'));
const seconds = Number(option('seconds', '4'));
const out = option('out', null);
const CATEGORIES = ['devtools.timeline', 'disabled-by-default-devtools.timeline', 'viz', 'cc', 'gpu', 'blink'];

/// Per thread: the share of wall time inside any top-level task, and the names with the
/// most self time (an event's duration less its children's), the work itself rather than
/// the RunTask around it.
function summarise(events, wallUs) {
  const names = new Map();
  for (const e of events) {
    if (e.ph === 'M' && e.name === 'thread_name') names.set(`${e.pid}:${e.tid}`, e.args.name);
  }
  const byThread = new Map();
  for (const e of events) {
    if (e.ph !== 'X' || !e.dur) continue;
    const key = `${e.pid}:${e.tid}`;
    if (!byThread.has(key)) byThread.set(key, []);
    byThread.get(key).push(e);
  }
  const rows = [];
  for (const [key, list] of byThread) {
    list.sort((a, b) => a.ts - b.ts || b.dur - a.dur);
    const own = new Map();
    const stack = [];
    let busy = 0;
    const close = (e) => own.set(e.name, (own.get(e.name) ?? 0) + e.self);
    for (const e of list) {
      while (stack.length && stack[stack.length - 1].ts + stack[stack.length - 1].dur <= e.ts) close(stack.pop());
      e.self = e.dur;
      if (stack.length) stack[stack.length - 1].self -= e.dur;
      else busy += e.dur;
      stack.push(e);
    }
    while (stack.length) close(stack.pop());
    const top = [...own].sort((a, b) => b[1] - a[1]).slice(0, 5);
    rows.push({ thread: names.get(key) ?? key, busy: busy / wallUs, top: top.map(([n, d]) => `${n} ${((100 * d) / wallUs).toFixed(0)} %`) });
  }
  return rows.filter((r) => r.busy > 0.02).sort((a, b) => b.busy - a.busy);
}

const server = await startServer();
const browser = await launchBrowser();
try {
  const context = await browser.newContext(DEVICES[device]);
  // --density D: start where an earlier trial of the visit left the density governor.
  if (startDensity) await context.addInitScript((d) => sessionStorage.setItem('swarmcontrol.density', d), startDensity);
  await giveConsent(context, server.base);
  const page = await context.newPage();
  const cdp = await context.newCDPSession(page);
  await page.goto(`${server.base}${path}`);
  const watch = path.startsWith('/watch');
  await page.waitForFunction(
    (w) => window.swarmControl && (w ? ['running'] : ['overview']).includes(window.swarmControl.state().phase),
    watch,
    { timeout: 60000 },
  );
  await cdp.send('Emulation.setCPUThrottlingRate', { rate });
  if (!watch) {
    await page.locator('#game-canvas').focus();
    await page.keyboard.down('ArrowRight');
  }
  await page.waitForTimeout(settle * 1000);
  await browser.startTracing(page, { categories: CATEGORIES });
  const t0 = await page.evaluate(() => [performance.now(), window.swarmControl.state().tick]);
  await page.waitForTimeout(seconds * 1000);
  const t1 = await page.evaluate(() => [performance.now(), window.swarmControl.state().tick]);
  const trace = await browser.stopTracing();
  if (out) fs.writeFileSync(out, trace);
  const { traceEvents } = JSON.parse(trace.toString());
  const density = await page.evaluate(() => document.querySelector('#game-canvas')?.dataset.density ?? devicePixelRatio);
  const wall = (t1[0] - t0[0]) / 1000;
  console.log(`${path}, ${device}, ${rate}x, density ${density}: ${((t1[1] - t0[1]) / wall).toFixed(1)} ticks a second over ${wall.toFixed(1)} s\n`);
  console.log('| thread | busy | most self time (share of wall time) |');
  console.log('|---|---:|---|');
  for (const r of summarise(traceEvents, wall * 1e6)) {
    console.log(`| ${r.thread} | ${(100 * r.busy).toFixed(0)} % | ${r.top.join(', ')} |`);
  }
  await context.close();
} finally {
  await browser.close();
  await server.stop();
}
