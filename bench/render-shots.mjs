// The game's own pages drawn by a renderer, to compare two renderers (issue 7: the robots'
// drawing was made faster and must show the same picture). For each view, the sandbox of
// "Varying number" with 500 robots in manual-clock mode, the right arrow held for 120 ticks
// (tick-exact, so two bundles draw the same simulation state), then the canvas saved as PNG.
//
//   node bench/render-shots.mjs shoot OUT_DIR        (BENCH_STATIC_DIR=... for another bundle)
//   node bench/render-shots.mjs compare DIR_A DIR_B  (pixels that differ, and by how much)
import fs from 'node:fs';
import path from 'node:path';
import { launchBrowser, startServer } from './lib/harness.mjs';

const VIEWS = ['full-state', 'convex-hull', 'mean', 'mean-variance'];
const [mode, a, b] = process.argv.slice(2);

async function shoot(outDir) {
  fs.mkdirSync(outDir, { recursive: true });
  const server = await startServer();
  const browser = await launchBrowser();
  try {
    for (const view of VIEWS) {
      const page = await browser.newPage({ viewport: { width: 1280, height: 900 } });
      await page.goto(`${server.base}/sandbox/varying-number?parameter=500&view=${view}&seed=1&clock=manual`);
      await page.waitForFunction(() => window.swarmControl && window.swarmControl.state().phase === 'overview', null, { timeout: 20000 });
      await page.locator('#game-canvas').focus();
      await page.keyboard.down('ArrowRight');
      await page.evaluate(() => window.swarmControl.advance(120));
      await page.keyboard.up('ArrowRight');
      // Two frames, so the page has drawn the state after the last tick.
      await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
      const state = await page.evaluate(() => window.swarmControl.state());
      const png = await page.evaluate(() => document.getElementById('game-canvas').toDataURL('image/png'));
      fs.writeFileSync(path.join(outDir, `${view}.png`), Buffer.from(png.split(',')[1], 'base64'));
      console.log(`${view}: tick ${state.tick}, phase ${state.phase}`);
      await page.close();
    }
  } finally {
    await browser.close();
    await server.stop();
  }
}

async function compare(dirA, dirB) {
  const browser = await launchBrowser();
  try {
    const page = await browser.newPage();
    for (const view of VIEWS) {
      const load = (dir) => `data:image/png;base64,${fs.readFileSync(path.join(dir, `${view}.png`)).toString('base64')}`;
      const diff = await page.evaluate(async ([x, y]) => {
        const pixels = async (src) => {
          const img = new Image();
          img.src = src;
          await img.decode();
          const c = document.createElement('canvas');
          c.width = img.width;
          c.height = img.height;
          const ctx = c.getContext('2d');
          ctx.drawImage(img, 0, 0);
          return ctx.getImageData(0, 0, c.width, c.height).data;
        };
        const [p, q] = [await pixels(x), await pixels(y)];
        let differing = 0;
        let over16 = 0;
        let worst = 0;
        for (let i = 0; i < p.length; i += 4) {
          const d = Math.max(Math.abs(p[i] - q[i]), Math.abs(p[i + 1] - q[i + 1]), Math.abs(p[i + 2] - q[i + 2]));
          if (d > 0) differing += 1;
          if (d > 16) over16 += 1;
          worst = Math.max(worst, d);
        }
        return { pixels: p.length / 4, differing, over16, worst };
      }, [load(dirA), load(dirB)]);
      console.log(`${view}: ${diff.differing} of ${diff.pixels} pixels differ (${diff.over16} by more than 16 of 255), largest difference ${diff.worst}`);
    }
  } finally {
    await browser.close();
  }
}

if (mode === 'shoot' && a) await shoot(a);
else if (mode === 'compare' && a && b) await compare(a, b);
else {
  console.error('usage: node bench/render-shots.mjs shoot OUT_DIR | compare DIR_A DIR_B');
  process.exit(2);
}
