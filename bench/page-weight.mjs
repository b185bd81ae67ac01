// Issue 7, benchmark 6: page weight and the first frame.
//
//  1. The bundles as built (build_wasm_bundle: static/pkg, the play pages', and
//     static/watch-pkg, /watch's): each file raw and as the .gz
//     and .br the server sends (ServeDir's precompressed files), and, with --wasm-opt, the
//     play module after `wasm-opt -O3` and `-Oz` (Debian's binaryen), compressed the same way
//     (gzip -9 and brotli -q 11 through Node's zlib, which the files are not made with, so
//     their sizes may differ from the .gz/.br by a few hundred bytes).
//  2. The time from navigation start to the first drawn frame (the client's
//     performance.mark("swarmcontrol:first-frame")) of /play/varying-number, after consent,
//     and of /watch, on localhost with a cold cache (a fresh browser context per load, the
//     consent given over HTTP so no page of ours is cached before), RUNS loads of each:
//     median and slowest, and what the page fetched (bytes on the wire for the wasm).
//
//   source scripts/lib/toolchain.sh && build_wasm_bundle && cargo build -p swarm-server
//   node bench/page-weight.mjs [--runs 5] [--wasm-opt] [--json out.json]
//                              [--link slow] [--device desktop|phone] [--repeat [window]]
//
// --link slow loads over DevTools' network emulation of a slow mobile link (1.6 Mbit/s
// down, 0.75 up, 150 ms latency: Lighthouse's "slow 4G"), the link of issue 22; --device
// phone in a 390 × 844 viewport at devicePixelRatio 3, with touch. --repeat times a second
// visit instead: each load opens the page, waits for its first frame, and loads it again in
// the same tab, as the end screen's "Play again" does (`--repeat window`: closes it and
// opens it in a new window of the same browser context, which adds the new window's
// renderer process); the HTTP cache is kept, the second visit is timed, and the table says
// which static files that visit still fetched over the network (transferSize above 0: a
// download, or a revalidation answered 304) rather than from the browser's cache.
//
// bench/browser.sh builds what it needs and runs this and bench/browser-frames.mjs.
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import zlib from 'node:zlib';
import { DEVICES, environment, giveConsent, launchBrowser, median, ms, repo, startServer } from './lib/harness.mjs';

const args = process.argv.slice(2);
const option = (name, fallback) => {
  const i = args.indexOf(`--${name}`);
  return i >= 0 && i + 1 < args.length ? args[i + 1] : fallback;
};
const runs = Number(option('runs', '5'));
const withWasmOpt = args.includes('--wasm-opt');
const jsonOut = option('json', null);
const link = option('link', 'local');
const device = option('device', 'desktop');
// null, 'tab' (--repeat) or 'window' (--repeat window).
const repeat = args.includes('--repeat') ? (option('repeat', 'tab') === 'window' ? 'window' : 'tab') : null;
const LINKS = {
  local: null,
  slow: { offline: false, latency: 150, downloadThroughput: (1.6e6 / 8) | 0, uploadThroughput: (0.75e6 / 8) | 0 },
};
if (!(link in LINKS) || !(device in DEVICES)) throw new Error(`--link is local or slow, --device desktop or phone`);
const staticDir = process.env.BENCH_STATIC_DIR || path.join(repo, 'static');
const BUNDLES = ['pkg', 'watch-pkg'];
const pkg = path.join(staticDir, 'pkg');
const WASM = 'swarm_client_bg.wasm';
const TARGET_COMPRESSED = 500 * 1000;
// Issue 7's target on localhost, issue 22's over the slow link.
const TARGET_FIRST_FRAME_MS = { local: 1000, slow: 3000 };
const kb = (bytes) => (Number.isFinite(bytes) ? `${(bytes / 1000).toFixed(1)} KB` : '–');

const gzip = (bytes) => zlib.gzipSync(bytes, { level: 9 }).length;
const brotli = (bytes) =>
  zlib.brotliCompressSync(bytes, {
    params: {
      [zlib.constants.BROTLI_PARAM_QUALITY]: 11,
      [zlib.constants.BROTLI_PARAM_LGWIN]: 24,
      [zlib.constants.BROTLI_PARAM_SIZE_HINT]: bytes.length,
    },
  }).length;
const size = (file) => (fs.existsSync(file) ? fs.statSync(file).size : NaN);

// 1. The files as served.
function bundleFiles(bundle) {
  const dir = path.join(staticDir, bundle);
  const files = [];
  const walk = (dir) => {
    for (const entry of fs.readdirSync(dir, { withFileTypes: true })) {
      const full = path.join(dir, entry.name);
      if (entry.isDirectory()) walk(full);
      else if (!/\.(br|gz)$/.test(entry.name)) files.push(full);
    }
  };
  walk(dir);
  return files.sort().map((file) => ({
    file: path.relative(staticDir, file),
    raw: size(file),
    gz: size(`${file}.gz`),
    br: size(`${file}.br`),
  }));
}

function wasmOptVariants() {
  const wasm = fs.readFileSync(path.join(pkg, WASM));
  const rows = [{ variant: 'as built (wasm-bindgen, no wasm-opt)', raw: wasm.length, gz: gzip(wasm), br: brotli(wasm) }];
  // The features rustc's wasm32 target enables by default; binaryen must be told of them.
  const features = ['bulk-memory', 'sign-ext', 'nontrapping-float-to-int', 'mutable-globals', 'reference-types', 'multivalue'];
  const tmp = fs.mkdtempSync(path.join(os.tmpdir(), 'swarmcontrol-wasm-opt-'));
  try {
    for (const level of ['-O3', '-Oz']) {
      const out = path.join(tmp, `out${level}.wasm`);
      const started = Date.now();
      execFileSync('wasm-opt', [level, ...features.map((f) => `--enable-${f}`), path.join(pkg, WASM), '-o', out], { stdio: 'ignore' });
      const bytes = fs.readFileSync(out);
      rows.push({ variant: `wasm-opt ${level} (${((Date.now() - started) / 1000).toFixed(0)} s)`, raw: bytes.length, gz: gzip(bytes), br: brotli(bytes) });
    }
  } finally {
    fs.rmSync(tmp, { recursive: true, force: true });
  }
  return rows;
}

// 2. First frames.
async function firstFrame(browser, base, pagePath) {
  const context = await browser.newContext(DEVICES[device]);
  try {
    if (pagePath.startsWith('/play/')) {
      // Consent over HTTP (the context's cookie jar), so the page load is the first of ours.
      await giveConsent(context, base);
    }
    const errors = [];
    const open = async () => {
      const page = await context.newPage();
      page.on('pageerror', (e) => errors.push(e.message));
      if (LINKS[link]) {
        const cdp = await context.newCDPSession(page);
        await cdp.send('Network.enable');
        await cdp.send('Network.emulateNetworkConditions', LINKS[link]);
      }
      return page;
    };
    const load = async (page) => {
      await page.goto(`${base}${pagePath}`);
      try {
        await page.waitForFunction(() => performance.getEntriesByName('swarmcontrol:first-frame').length > 0, null, { timeout: 60000, polling: 20 });
      } catch {
        throw new Error(`${pagePath}: no first frame within 60 s (${errors.join('; ') || 'no page error'})`);
      }
    };
    let page = await open();
    await load(page);
    if (repeat === 'window') {
      await page.close();
      page = await open();
      await load(page);
    } else if (repeat === 'tab') {
      await load(page); // "Play again": the page again, in its own tab
    }
    return await page.evaluate((wasm) => {
      const nav = performance.getEntriesByType('navigation')[0];
      const module = performance.getEntriesByType('resource').find((r) => r.name.endsWith(`/${wasm}`));
      // The play page's still of its trial's start scene, behind the field until the client draws.
      const still = performance.getEntriesByType('resource').find((r) => r.name.includes('/preview/'));
      const mark = (name) => performance.getEntriesByName(name)[0]?.startTime ?? NaN;
      const trial = performance.getEntriesByType('resource').find((r) => r.name.endsWith('/api/trials/start'));
      return {
        firstFrame: mark('swarmcontrol:first-frame'),
        // The timeline: the page's last byte, the trial's request sent and answered, the module ready.
        pageEnd: nav.responseEnd,
        trialSent: trial ? trial.startTime : NaN,
        trialAnswered: trial ? trial.responseEnd : NaN,
        moduleReady: mark('swarmcontrol:module-ready'),
        domContentLoaded: nav.domContentLoadedEventEnd,
        stillEnd: still ? still.responseEnd : NaN,
        wasmResponseEnd: module ? module.responseEnd : NaN,
        wasmTransfer: module ? module.transferSize : NaN,
        wasmEncoded: module ? module.encodedBodySize : NaN,
        wasmDecoded: module ? module.decodedBodySize : NaN,
        resources: performance.getEntriesByType('resource').length + 1,
        wasmRequests: performance.getEntriesByType('resource').filter((r) => r.name.endsWith(`/${wasm}`)).length,
        bytes: performance.getEntriesByType('resource').reduce((sum, r) => sum + r.transferSize, nav.transferSize),
        // The static files fetched over the network (not from the browser's cache).
        fetched: performance
          .getEntriesByType('resource')
          .filter((r) => r.transferSize > 0 && new URL(r.name).pathname.startsWith('/static/'))
          .map((r) => new URL(r.name).pathname.replace(/^\/static\/h\/[0-9a-f]+\//, '/static/')),
      };
    }, WASM);
  } finally {
    await context.close();
  }
}

const files = BUNDLES.flatMap(bundleFiles);
const variants = withWasmOpt ? wasmOptVariants() : null;
const server = await startServer();
const browser = await launchBrowser();
try {
  const env = await environment(browser);
  const loads = {};
  for (const pagePath of ['/play/varying-number', '/watch']) {
    loads[pagePath] = [];
    await firstFrame(browser, server.base, pagePath); // the server's first answer of each page is not timed
    for (let i = 0; i < runs; i++) loads[pagePath].push(await firstFrame(browser, server.base, pagePath));
  }

  console.log(`\nPage weight, ${env.date} (static/pkg and static/watch-pkg as built; the server sends the .br to browsers that accept brotli):\n`);
  console.log('| file | raw | gzip -9 (.gz) | brotli -q 11 (.br) |');
  console.log('|---|---:|---:|---:|');
  for (const f of files) console.log(`| ${f.file} | ${kb(f.raw)} | ${kb(f.gz)} | ${kb(f.br)} |`);
  const total = files.reduce((t, f) => ({ raw: t.raw + f.raw, br: t.br + (Number.isFinite(f.br) ? f.br : f.raw) }), { raw: 0, br: 0 });
  console.log(`| all | ${kb(total.raw)} | | ${kb(total.br)} |`);
  if (variants) {
    console.log('\nThe module with and without wasm-opt (binaryen), compressed by Node\'s zlib:\n');
    console.log('| module | raw | gzip -9 | brotli -q 11 |');
    console.log('|---|---:|---:|---:|');
    for (const v of variants) console.log(`| ${v.variant} | ${kb(v.raw)} | ${kb(v.gz)} | ${kb(v.br)} |`);
  }
  const over = link === 'slow' ? 'over the slow link (1.6 Mbit/s, 150 ms)' : 'localhost';
  const cache = {
    tab: 'repeat visit (the page loaded again in its tab, as "Play again" does)',
    window: 'repeat visit in a new window (the second load in a context, its cache kept)',
  }[repeat] ?? 'cold cache (fresh context)';
  console.log(`\nFirst frame, ${over}, ${device}, ${cache}, ${runs} loads each, Chromium ${env.chromium} headless, ${env.cpu}; ms from navigation start:\n`);
  console.log('| page | first frame median | slowest | DOMContentLoaded median | start scene still received (median) | wasm fetched (median) | wasm on the wire | wasm requests | requests | bytes on the wire |');
  console.log('|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|');
  for (const [pagePath, rows] of Object.entries(loads)) {
    const pick = (k) => rows.map((r) => r[k]);
    console.log(
      `| ${pagePath} | ${ms(median(pick('firstFrame')), 0)} | ${ms(Math.max(...pick('firstFrame')), 0)} | ${ms(median(pick('domContentLoaded')), 0)} | ${ms(median(pick('stillEnd')), 0)} | ${ms(median(pick('wasmResponseEnd')), 0)} | ${kb(rows[0].wasmEncoded)} of ${kb(rows[0].wasmDecoded)} | ${rows[0].wasmRequests} | ${rows[0].resources} | ${kb(rows[0].bytes)} |`,
    );
  }
  console.log('\nWhere the time goes (medians, ms from navigation start): the page\'s last byte, the trial\'s request sent and answered (the play page only), the module ready to start (`swarmcontrol:module-ready`), the first frame:\n');
  console.log('| page | page received | trial asked | trial answered | module ready | first frame |');
  console.log('|---|---:|---:|---:|---:|---:|');
  for (const [pagePath, rows] of Object.entries(loads)) {
    const at = (k) => ms(median(rows.map((r) => r[k])), 0);
    console.log(`| ${pagePath} | ${at('pageEnd')} | ${at('trialSent')} | ${at('trialAnswered')} | ${at('moduleReady')} | ${at('firstFrame')} |`);
  }
  if (repeat) {
    console.log('\nStatic files the repeat visit fetched over the network (first load of each page; hashed names shown unhashed):\n');
    for (const [pagePath, rows] of Object.entries(loads)) {
      const fetched = rows[0].fetched;
      console.log(`- ${pagePath}: ${fetched.length ? `${fetched.length}: ${fetched.join(', ')}` : 'none'}`);
    }
  }
  console.log('\nTargets:');
  for (const bundle of BUNDLES) {
    const wasmBr = files.find((f) => f.file === `${bundle}/${WASM}`)?.br;
    console.log(`- compressed wasm of ${bundle} ${kb(wasmBr)} (brotli, as served) against ${kb(TARGET_COMPRESSED)}: ${wasmBr < TARGET_COMPRESSED ? 'met' : 'missed'}`);
  }
  for (const [pagePath, rows] of Object.entries(loads)) {
    const slowest = Math.max(...rows.map((r) => r.firstFrame));
    // Issue 34's for a repeat visit, whatever the link.
    const target = repeat ? 500 : TARGET_FIRST_FRAME_MS[link];
    console.log(`- first frame of ${pagePath}: slowest of ${runs} ${ms(slowest, 0)} ms against ${target} ms: ${slowest < target ? 'met' : 'missed'}`);
  }
  if (jsonOut) fs.writeFileSync(jsonOut, JSON.stringify({ env, files, variants, loads }, null, 1));
} finally {
  await browser.close();
  await server.stop();
}
