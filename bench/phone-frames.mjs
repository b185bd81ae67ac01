// Issue 22: how each game's heaviest level and /watch play on a slow device. Headless
// Chromium (software rasterising, no GPU) with DevTools' CPU throttling
// (Emulation.setCPUThrottlingRate) at each RATE, the real clock, the game's input held for
// SECONDS (an arrow key, or the mouse button on the field's centre for the mouse games;
// /watch plays by itself): the animation frames' intervals (median, p99, share over 33 ms,
// frames per second) and the simulated ticks per wall second, both measured in the page
// (rAF timestamps, `window.swarmControl.state().tick` against performance.now()).
//
//   source scripts/lib/toolchain.sh && build_wasm_bundle && cargo build -p swarm-server
//   node bench/phone-frames.mjs [--rates 1,4,8,12] [--seconds 10] [--settle 1] [--density D] [--pages varying-number,watch]
//                               [--device desktop|phone] [--json out.json]
//
// Prints a Markdown table (docs/performance.md, "Frames on a slow device"). Beside it goes
// the machine's AI-trial figure (docs/performance.md, "Headless AI trials"), which says how
// fast this machine is next to the one behind the other figures.
import fs from 'node:fs';
import { DEVICES, environment, giveConsent, launchBrowser, median, ms, quantile, startServer } from './lib/harness.mjs';

const args = process.argv.slice(2);
const option = (name, fallback) => {
  const i = args.indexOf(`--${name}`);
  return i >= 0 && i + 1 < args.length ? args[i + 1] : fallback;
};
const rates = option('rates', '1,4,8,12').split(',').map(Number);
const seconds = Number(option('seconds', '10'));
const startDensity = option('density', null);
const settle = Number(option('settle', '1'));
const device = option('device', 'desktop');
const jsonOut = option('json', null);

// Each game's heaviest level: the most robots, the most noise, full state, and the mouse
// games' attractive law (the one that moves the most robots at once).
const PAGES = {
  'varying-number': { path: '/sandbox/varying-number?parameter=500', hold: 'key' },
  'varying-number-100': { path: '/sandbox/varying-number?parameter=100', hold: 'key' },
  'varying-visualization': { path: '/sandbox/varying-visualization?parameter=full-state', hold: 'key' },
  'varying-noise': { path: '/sandbox/varying-noise?parameter=200', hold: 'key' },
  'varying-control': { path: '/sandbox/varying-control?parameter=attractive', hold: 'mouse' },
  'robot-positioning': { path: '/sandbox/robot-positioning?parameter=10', hold: 'key' },
  foraging: { path: '/sandbox/foraging?parameter=attractive', hold: 'mouse' },
  watch: { path: '/watch', hold: 'none' },
  // The lookahead preset: its look-ahead's simulations, spread over the ticks, show in the frames.
  'watch-lookahead': { path: '/watch?preset=lookahead', hold: 'none' },
};
const pages = option('pages', Object.keys(PAGES).join(',')).split(',');
for (const p of pages) if (!PAGES[p]) throw new Error(`unknown page ${p} (${Object.keys(PAGES).join(', ')})`);


async function phaseIs(page, phases, timeout) {
  await page.waitForFunction(
    (wanted) => window.swarmControl && wanted.includes(window.swarmControl.state().phase),
    phases,
    { timeout },
  );
}

// Records every animation frame's timestamp and, at each, the simulation's tick.
async function startRecording(page) {
  await page.evaluate(() => {
    const rec = { frames: [], ticks: [], on: true };
    window.__frameRecord = rec;
    const frame = (t) => {
      if (!rec.on) return;
      rec.frames.push(t);
      rec.ticks.push(window.swarmControl.state().tick);
      requestAnimationFrame(frame);
    };
    requestAnimationFrame(frame);
  });
}

async function stopRecording(page) {
  return page.evaluate(() => {
    const rec = window.__frameRecord;
    rec.on = false;
    // The density the canvas is drawn at by then (client/src/density.rs caps it below the
    // screen's ratio where frames are slow).
    const canvas = document.querySelector('#game-canvas');
    const density = Number(canvas?.dataset.density ?? devicePixelRatio);
    return { frames: rec.frames, ticks: rec.ticks, density };
  });
}

async function measure(browser, base, name, rate) {
  const spec = PAGES[name];
  const context = await browser.newContext(DEVICES[device]);
  // --density D: start where an earlier trial of the visit left the density governor
  // (client/src/density.rs keeps it in sessionStorage), not at the screen's ratio.
  if (startDensity) await context.addInitScript((d) => sessionStorage.setItem('swarmcontrol.density', d), startDensity);
  const errors = [];
  try {
    await giveConsent(context, base);
    const page = await context.newPage();
    page.on('pageerror', (e) => errors.push(String(e)));
    const cdp = await context.newCDPSession(page);
    await page.goto(`${base}${spec.path}`);
    await phaseIs(page, spec.hold === 'none' ? ['running'] : ['overview'], 60000);
    await cdp.send('Emulation.setCPUThrottlingRate', { rate });
    let release = async () => {};
    if (spec.hold === 'key') {
      await page.locator('#game-canvas').focus();
      await page.keyboard.down('ArrowRight');
      release = () => page.keyboard.up('ArrowRight');
    } else if (spec.hold === 'mouse') {
      const box = await page.locator('#game-canvas').boundingBox();
      await page.mouse.move(box.x + box.width * 0.6, box.y + box.height * 0.5);
      await page.mouse.down();
      release = () => page.mouse.up();
    }
    if (spec.hold !== 'none') await phaseIs(page, ['running'], 30000);
    // A second to settle (the first ticks, the JIT; --settle longer for the density
    // governor's steady state), then the measured stretch.
    await page.waitForTimeout(settle * 1000);
    await startRecording(page);
    await page.waitForTimeout(seconds * 1000);
    const { frames, ticks, density } = await stopRecording(page);
    await release();
    await cdp.send('Emulation.setCPUThrottlingRate', { rate: 1 });
    if (errors.length) throw new Error(`${name} at ${rate}x: page errors: ${errors.join('; ')}`);
    const intervals = frames.slice(1).map((t, i) => t - frames[i]);
    const wall = (frames[frames.length - 1] - frames[0]) / 1000;
    return {
      page: name,
      path: spec.path,
      rate,
      frames: intervals.length,
      median: median(intervals),
      p99: quantile(intervals, 0.99),
      longest: Math.max(...intervals),
      over33: intervals.filter((d) => d > 33.4).length / intervals.length,
      fps: intervals.length / wall,
      ticksPerSecond: (ticks[ticks.length - 1] - ticks[0]) / wall,
      density,
    };
  } finally {
    await context.close();
  }
}

const server = await startServer();
const browser = await launchBrowser();
try {
  const env = await environment(browser);
  const results = [];
  for (const name of pages) {
    for (const rate of rates) {
      const r = await measure(browser, server.base, name, rate);
      results.push(r);
      console.error(`${name} ${rate}x: median ${ms(r.median, 1)} ms, ${r.fps.toFixed(1)} fps, ${r.ticksPerSecond.toFixed(1)} ticks/s, density ${r.density}`);
    }
  }
  console.log(`Measured ${env.date}: Chromium ${env.chromium}, ${env.cpu}, ${device}, ${settle} s settled, ${seconds} s measured per run\n`);
  console.log('| page | CPU | frame median (ms) | p99 (ms) | longest (ms) | frames > 33 ms | frames per second | simulated ticks per wall second | density at the end |');
  console.log('|---|---:|---:|---:|---:|---:|---:|---:|---:|');
  for (const r of results) {
    console.log(
      `| \`${r.path}\` | ${r.rate}x | ${ms(r.median, 1)} | ${ms(r.p99, 1)} | ${ms(r.longest, 1)} | ${(100 * r.over33).toFixed(0)} % | ${r.fps.toFixed(1)} | ${r.ticksPerSecond.toFixed(1)} | ${r.density} |`,
    );
  }
  if (jsonOut) fs.writeFileSync(jsonOut, JSON.stringify({ env, device, seconds, results }, null, 2));
} finally {
  await browser.close();
  await server.stop();
}
