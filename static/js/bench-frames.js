// The frame benchmark page (/static/bench/frames.html, linked from nowhere): runs the
// client's FrameBench (client/src/bench_frames.rs, in the bench bundle static/bench/pkg that
// build_bench_bundle makes) once per animation frame, a warm-up first,
// and publishes the samples as window.swarmControlBench.result for bench/browser-frames.mjs.
// Every frame's simulation, drawing and rasterising are timed inside wasm; this file keeps
// the intervals between animation frames only.

const status = document.getElementById("bench-status");
const canvas = document.getElementById("bench-canvas");
const params = new URLSearchParams(location.search);
const number = (name, fallback) => {
  const value = Number(params.get(name) ?? fallback);
  return Number.isFinite(value) && value >= 0 ? Math.floor(value) : fallback;
};
const settings = {
  robots: number("robots", 500),
  view: params.get("view") || "full-state",
  frames: number("frames", 600),
  warmup: number("warmup", 120),
};

const bench = (window.swarmControlBench = { settings, result: null, error: null });

function quantile(sorted, q) {
  // Nearest rank: the smallest sample with at least q of the samples at or below it.
  if (sorted.length === 0) return NaN;
  return sorted[Math.min(sorted.length - 1, Math.max(0, Math.ceil(q * sorted.length) - 1))];
}

function summary(samples) {
  const sorted = Float64Array.from(samples).sort();
  return {
    n: sorted.length,
    median: quantile(sorted, 0.5),
    p99: quantile(sorted, 0.99),
    max: sorted[sorted.length - 1],
  };
}

function run(frameBench) {
  return new Promise((resolve, reject) => {
    const intervals = new Float64Array(settings.frames);
    let done = 0;
    let warm = 0;
    let last = null;
    function frame(now) {
      try {
        if (warm < settings.warmup) {
          frameBench.frame();
          warm += 1;
          if (warm === settings.warmup) frameBench.reset();
        } else {
          if (last !== null && done > 0) intervals[done - 1] = now - last;
          frameBench.frame();
          done += 1;
        }
        last = now;
        if (done < settings.frames) {
          requestAnimationFrame(frame);
        } else {
          resolve(intervals.subarray(0, Math.max(0, done - 1)));
        }
      } catch (error) {
        reject(error);
      }
    }
    requestAnimationFrame(frame);
  });
}

try {
  const client = await import("/static/bench/pkg/swarm_client.js");
  await client.default();
  status.textContent = `Running ${settings.robots} robots, ${settings.view}: ${settings.warmup} frames of warm-up, then ${settings.frames}…`;
  const frameBench = new client.FrameBench(canvas, settings.robots, settings.view, settings.frames);
  const intervals = await run(frameBench);
  const samples = {
    total: Array.from(frameBench.total_ms()),
    sim: Array.from(frameBench.sim_ms()),
    draw: Array.from(frameBench.draw_ms()),
    raster: Array.from(frameBench.raster_ms()),
    raf_interval: Array.from(intervals),
  };
  const stats = Object.fromEntries(Object.entries(samples).map(([k, v]) => [k, summary(v)]));
  bench.result = { settings, robots: frameBench.robots(), tick: frameBench.tick(), devicePixelRatio, samples, stats };
  const ms = (x) => x.toFixed(2);
  status.textContent = Object.entries(stats)
    .map(([k, s]) => `${k.padEnd(12)} median ${ms(s.median)} ms, p99 ${ms(s.p99)} ms, max ${ms(s.max)} ms`)
    .join("\n");
} catch (error) {
  bench.error = error instanceof Error ? error.message : String(error);
  status.textContent = `The benchmark failed: ${bench.error}`;
  console.error("SwarmControl: the frame benchmark failed", error);
}
