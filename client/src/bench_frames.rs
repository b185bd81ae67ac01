//! Issue 7's browser frame benchmark ("Frames in a real browser", `docs/performance.md`):
//! the "Varying number" scene with any number of robots (beyond the game's 1–500 too), in
//! any of the four views, stepped one tick per frame with a fixed key held and drawn by the
//! game's own [`Renderer`], each frame timed inside wasm with `performance.now()`.
//!
//! * [`scene`]: the game's scene builder for any N (radius 2/√N, the start grid, 80·r² per
//!   robot), shown in a chosen view.
//! * [`js::FrameBench`]: what `static/js/bench-frames.js` (the page
//!   `/static/bench/frames.html`, linked from nowhere) calls once per animation frame; the
//!   samples stay in wasm until the page asks for them, so no particle and no sample crosses
//!   the JS/wasm boundary during the run.
//!
//! `js` exists with the `bench` feature only: the bench bundle (`static/bench/pkg/`), not
//! the site's.

use swarm_core::game::Scene;
use swarm_core::games::varying_number;
use swarm_core::input::{ControlInput, Keys};
use swarm_core::visualization::Visualization;

/// Seed of the scene's layout stream (the start grid draws nothing from it).
pub const SEED: u64 = 1;

/// The key held on every tick: the swarm drives right along the bottom corridor into the
/// hexagon and the wall beyond it, so the contacts grow as the run goes on.
pub const KEYS: u8 = Keys::RIGHT;

/// The "Varying number" scene with `n` robots (the experiment's constant-total-force
/// variant), built by the game's own function for any `n`, shown in `view`.
pub fn scene(n: u32, view: Visualization) -> Scene {
    let mut scene = varying_number::scene_with(n, varying_number::CONSTANT_TOTAL_FORCE);
    scene.visualization = view;
    scene
}

/// The input of every benchmark tick.
pub fn input() -> ControlInput {
    ControlInput::keys(KEYS)
}

/// The browser-facing wrapper (wasm, `bench` feature only).
#[cfg(all(feature = "bench", target_arch = "wasm32"))]
pub mod js {
    use swarm_core::sim::Simulation;
    use swarm_core::visualization::Visualization;
    use wasm_bindgen::prelude::*;
    use wasm_bindgen::JsCast;
    use web_sys::HtmlCanvasElement;

    use crate::page::dom::context_2d;
    use crate::render::Renderer;

    #[wasm_bindgen]
    extern "C" {
        #[wasm_bindgen(js_namespace = performance, js_name = now)]
        fn performance_now() -> f64;

        /// The canvas context again, for the one call web-sys's bindings here lack.
        type RasterContext;
        /// Reading a pixel back makes the browser rasterise every drawing command recorded
        /// so far, now: without it Chromium records the commands and rasterises them later,
        /// outside the time measured.
        #[wasm_bindgen(method, js_name = getImageData)]
        fn get_image_data(this: &RasterContext, x: f64, y: f64, w: f64, h: f64) -> JsValue;
    }

    /// `new FrameBench(canvas, robots, view)`, then `frame()` once per animation frame;
    /// `reset()` after the warm-up; `total_ms()`, `sim_ms()`, `draw_ms()` and `raster_ms()`
    /// return one sample per frame since the reset.
    #[wasm_bindgen]
    pub struct FrameBench {
        sim: Simulation,
        renderer: Renderer,
        ctx: RasterContext,
        sim_ms: Vec<f64>,
        draw_ms: Vec<f64>,
        raster_ms: Vec<f64>,
    }

    #[wasm_bindgen]
    impl FrameBench {
        /// `view` is a mode's name in the data (`full-state`, `convex-hull`, `mean`,
        /// `mean-variance`); `capacity` the frames to keep room for (no allocation while
        /// the run lasts).
        #[wasm_bindgen(constructor)]
        pub fn new(canvas: HtmlCanvasElement, robots: u32, view: &str, capacity: usize) -> Result<FrameBench, JsValue> {
            crate::install_panic_hook();
            let view = Visualization::from_name(view)
                .ok_or_else(|| js_sys::Error::new(&format!("there is no view {view:?}")))?;
            if robots == 0 {
                return Err(js_sys::Error::new("a benchmark needs at least one robot").into());
            }
            let ctx = context_2d(&canvas).map_err(|e| js_sys::Error::new(&e))?;
            let raster: RasterContext = ctx.clone().unchecked_into();
            Ok(Self {
                sim: Simulation::new(super::scene(robots, view), super::SEED),
                renderer: Renderer::new(ctx, canvas.width(), canvas.height()),
                ctx: raster,
                sim_ms: Vec::with_capacity(capacity),
                draw_ms: Vec::with_capacity(capacity),
                raster_ms: Vec::with_capacity(capacity),
            })
        }

        /// One frame as the game runs it: a tick with the fixed key, then the scene and the
        /// timer drawn (what the game draws while a trial runs), then the drawing
        /// rasterised. Returns the frame's milliseconds.
        pub fn frame(&mut self) -> Result<f64, JsValue> {
            let t0 = performance_now();
            self.sim.step(super::input());
            let t1 = performance_now();
            self.renderer.draw_scene(&self.sim)?;
            self.renderer.draw_timer(self.sim.tick())?;
            let t2 = performance_now();
            self.ctx.get_image_data(0.0, 0.0, 1.0, 1.0);
            let t3 = performance_now();
            self.sim_ms.push(t1 - t0);
            self.draw_ms.push(t2 - t1);
            self.raster_ms.push(t3 - t2);
            Ok(t3 - t0)
        }

        /// Forgets the samples so far (the warm-up's).
        pub fn reset(&mut self) {
            self.sim_ms.clear();
            self.draw_ms.clear();
            self.raster_ms.clear();
        }

        pub fn robots(&self) -> usize {
            self.sim.robot_count()
        }

        pub fn tick(&self) -> u32 {
            self.sim.tick()
        }

        /// The physics tick of each frame.
        pub fn sim_ms(&self) -> Vec<f64> {
            self.sim_ms.clone()
        }

        /// Issuing the drawing commands of each frame.
        pub fn draw_ms(&self) -> Vec<f64> {
            self.draw_ms.clone()
        }

        /// Rasterising them (the forced read-back of one pixel).
        pub fn raster_ms(&self) -> Vec<f64> {
            self.raster_ms.clone()
        }

        /// The whole frame: simulation, drawing and rasterising.
        pub fn total_ms(&self) -> Vec<f64> {
            self.sim_ms
                .iter()
                .zip(&self.draw_ms)
                .zip(&self.raster_ms)
                .map(|((s, d), r)| s + d + r)
                .collect()
        }
    }
}

#[cfg(test)]
mod tests {
    use swarm_core::sim::Simulation;

    use super::*;

    #[test]
    fn any_number_of_robots_in_any_view_starts_in_the_bottom_corridor() {
        for n in [500, 5000] {
            for view in Visualization::ALL {
                let scene = scene(n, view);
                assert_eq!(scene.visualization, view);
                assert_eq!(scene.robots.len(), n as usize);
                let r = varying_number::radius(n);
                let force = varying_number::robot_force(r, varying_number::CONSTANT_TOTAL_FORCE);
                for robot in &scene.robots {
                    assert_eq!((robot.radius, robot.max_force), (r, force));
                    assert!(robot.position.x - r >= 0.4 && robot.position.x + r <= 8.0, "n = {n}");
                    assert!(robot.position.y - r >= 13.5 && robot.position.y + r <= 19.6, "n = {n}");
                }
            }
        }
    }

    #[test]
    fn the_fixed_key_drives_the_swarm_right() {
        let mut sim = Simulation::new(scene(500, Visualization::FullState), SEED);
        let before = sim.swarm_moments().unwrap().mean;
        for _ in 0..60 {
            sim.step(input());
        }
        let after = sim.swarm_moments().unwrap().mean;
        assert!(after.x > before.x + 0.5, "{before:?} -> {after:?}");
        assert!((after.y - before.y).abs() < 0.2, "{before:?} -> {after:?}");
    }
}
