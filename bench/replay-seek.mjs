// Issue 32: how fast the replay page seeks and plays, on a desktop core and at 4x CPU
// throttling (a low-end phone, DevTools' Emulation.setCPUThrottlingRate) at phone size.
// The stored trial is /watch's journal-maze run (VI+PF+OR, seed 1: 100 robots, 3,111 ticks,
// played here on the manual clock and stored as an AI trial). Measured in the page: the
// time from navigation to the first frame; a seek from the start to the end (the first
// time: every tick simulated, snapshots taken); seeks back to ticks in the middle (from a
// snapshot, at most 300 ticks); the frames and ticks per second playing at 1x and 16x.
//
//   source scripts/lib/toolchain.sh && build_wasm_bundle && cargo build -p swarm-server
//   node bench/replay-seek.mjs [--rates 1,4]
//
// Prints a Markdown table (docs/performance.md, "The replay page").
import { DEVICES, environment, launchBrowser, median, ms, startServer } from './lib/harness.mjs';

const args = process.argv.slice(2);
const i = args.indexOf('--rates');
const rates = (i >= 0 ? args[i + 1] : '1,4').split(',').map(Number);

const server = await startServer();
const browser = await launchBrowser();
const ready = (page) =>
  page.waitForFunction(() => window.swarmControl && window.swarmControl.state().last_tick !== undefined, null, { timeout: 60000 });
try {
  // The stored trial: /watch's run, played out on the manual clock and saved.
  const setup = await browser.newPage();
  await setup.goto(`${server.base}/watch?clock=manual&seed=1`);
  await setup.waitForFunction(() => window.swarmControl && window.swarmControl.state().phase === 'running', null, { timeout: 60000 });
  await setup.evaluate(() => window.swarmControl.advance(100000));
  await setup.waitForFunction(() => window.swarmControl.state().phase === 'saved', null, { timeout: 60000 });
  const id = (await setup.evaluate(() => window.swarmControl.state())).saved_id;
  await setup.close();

  const rows = [];
  for (const rate of rates) {
    const phone = rate > 1;
    const context = await browser.newContext(
      phone ? DEVICES.phone : DEVICES.desktop,
    );
    const page = await context.newPage();
    const errors = [];
    page.on('pageerror', (e) => errors.push(e.message));
    const cdp = await context.newCDPSession(page);
    await cdp.send('Emulation.setCPUThrottlingRate', { rate });
    const t0 = Date.now();
    await page.goto(`${server.base}/trials/${id}/replay`);
    await ready(page);
    const firstFrame = await page.evaluate(() => performance.getEntriesByName('swarmcontrol:first-frame')[0]?.startTime ?? NaN);
    const loaded = Date.now() - t0;
    // Seeks through the scrub bar, timed in the page from the input event until the seek is
    // done (it goes on a frame's budget at a time), with the longest frame meanwhile.
    const seek = (tick) =>
      page.evaluate(
        (tick) =>
          new Promise((resolve) => {
            const bar = document.getElementById('replay-scrub');
            const t = performance.now();
            let last = t;
            let longest = 0;
            bar.value = String(tick);
            bar.dispatchEvent(new Event('input'));
            const frame = () => {
              const now = performance.now();
              longest = Math.max(longest, now - last);
              last = now;
              const s = window.swarmControl.state();
              if (s.seeking === null && s.tick === tick) resolve({ ms: now - t, longest });
              else requestAnimationFrame(frame);
            };
            requestAnimationFrame(frame);
          }),
        tick,
      );
    const last = (await page.evaluate(() => window.swarmControl.state())).last_tick;
    const toEnd = await seek(last);
    const back = [];
    for (const t of [1555, 1234, 2999, 601, 2100, 1800, 10]) back.push((await seek(t)).ms);
    const playing = async (speed) => {
      await seek(0);
      await page.selectOption('#replay-speed', String(speed));
      await page.locator('[data-replay="play"]').click();
      const s = await page.evaluate(
        () =>
          new Promise((resolve) => {
            const frames = [];
            const t0 = performance.now();
            const tick0 = window.swarmControl.state().tick;
            const step = (now) => {
              frames.push(now);
              if (now - t0 < 3000) requestAnimationFrame(step);
              else resolve({ frames: frames.length, seconds: (now - t0) / 1000, ticks: window.swarmControl.state().tick - tick0 });
            };
            requestAnimationFrame(step);
          }),
      );
      await page.locator('[data-replay="play"]').click();
      return `${(s.frames / s.seconds).toFixed(1)} fps, ${(s.ticks / s.seconds).toFixed(0)} ticks/s`;
    };
    const at1 = await playing(1);
    const at16 = await playing(16);
    if (errors.length) throw new Error(`page errors: ${errors.join('; ')}`);
    rows.push(
      `| ${phone ? 'phone 390×844 @3' : 'desktop 1280×800'} | ${rate}x | ${ms(firstFrame, 0)} ms (${loaded} ms to ready) | ${ms(toEnd.ms, 0)} ms (longest frame ${ms(toEnd.longest, 0)} ms) | ${ms(median(back), 1)} ms (max ${ms(Math.max(...back), 1)}) | ${at1} | ${at16} |`,
    );
    await context.close();
  }
  console.log(`Replay of a journal-maze trial (100 robots, 3,111 ticks); ${JSON.stringify(await environment(browser))}\n`);
  console.log('| device | CPU | first frame | seek start → end (first) | seek back (median of 7) | playing 1× | playing 16× |');
  console.log('|---|---|---|---|---|---|---|');
  for (const r of rows) console.log(r);
} finally {
  await browser.close();
  await server.stop();
}
