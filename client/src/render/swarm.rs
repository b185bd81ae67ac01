//! The swarm in the four visualisation modes (docs/original.md P3): every robot (full state), the hull
//! of the robot centres, a disc at the mean, or the mean and its covariance ellipse. The
//! statistics come from swarm-core; only the drawing is here.

use std::f64::consts::TAU;

use swarm_core::sim::Simulation;
use swarm_core::swarm_stats::{convex_hull, Moments, ELLIPSE_SIGMA_SCALE};
use swarm_core::visualization::Visualization;
use swarm_core::Vec2;

use wasm_bindgen::prelude::*;
use web_sys::CanvasRenderingContext2d;

use super::{px, Draw, Renderer};

pub(super) use swarm_core::look::{ROBOT_EDGE, ROBOT_FILL};
/// A robot on a goal (robot positioning), a robot carrying food (foraging).
pub(super) const ROBOT_MARKED: &str = "lightblue";
/// The food square drawn inside a carrier: the free food's own green. The original's
/// light green inside the light-blue carrier is invisible to tritanopes (CIEDE2000 8).
pub(super) const CARRIED_FOOD: &str = "green";
/// The mean marker's fill, edged with [`ROBOT_FILL`] (the original's).
pub(super) const SWARM_SUMMARY: &str = "lightblue";
/// The hull and the ellipse, 4 px lines that are all the player sees of the swarm in those
/// views. The original's light blue has 1.3:1 contrast on the #EEEEEE field (ΔE 10 for
/// protanopes); this mid blue has 3.3:1, what WCAG asks of graphics, and stays apart from
/// the green object for every vision (see `colour_check`).
pub(super) const SWARM_OUTLINE: &str = "#2f80ed";
const MEAN_RADIUS_PX: f64 = 15.0;
/// Half the width of a robot's edge (a 2 px line centred on its outline).
const EDGE_HALF_PX: f64 = swarm_core::look::LINE_PX / 2.0;

impl Renderer {
    /// The robots as the scene's visualisation shows them; `on_goal` marks robots to draw
    /// light blue (robot positioning).
    pub(super) fn draw_swarm(&mut self, sim: &Simulation, on_goal: Option<&[bool]>) -> Draw {
        let view = self.view.unwrap_or(sim.scene().visualization);
        if view == Visualization::FullState {
            let marked = |i: usize| on_goal.is_some_and(|g| g[i]) || sim.is_carrying(i);
            self.draw_robots(sim, marked)?;
            return self.draw_carried_food(sim);
        }
        // The summary modes: positions and moments once per frame, shared by what is drawn.
        self.points.clear();
        let centres = self
            .positions
            .chunks_exact(2)
            .enumerate()
            .filter(|(i, _)| sim.robot_present(*i))
            .map(|(_, xy)| Vec2::new(xy[0], xy[1]));
        self.points.extend(centres);
        let points = &self.points;
        let Some(moments) = Moments::of(points) else {
            return Ok(());
        };
        match view {
            Visualization::ConvexHull => self.draw_hull(points),
            Visualization::Mean => self.draw_mean(&moments),
            Visualization::MeanVariance => {
                self.draw_ellipse(&moments)?;
                self.draw_mean(&moments)
            }
            Visualization::FullState => unreachable!("drawn above"),
        }
    }

    /// The whole swarm, plain robots first, then marked ones: each a disc of its colour
    /// with a 2 px edge of [`ROBOT_EDGE`] centred on its outline, as the original's fill
    /// and stroke drew it, robot after robot. [`draw_discs`] stamps a sprite of that picture
    /// per robot (the edge colour out to r + 1 px, the robot's colour inside r − 1 px: no
    /// stroke, which Skia outlines into a path first); robots under 1 px are all edge. One
    /// call per colour however many robots there are, from a buffer of wasm memory, so no
    /// robot costs a call across the JS/wasm boundary.
    fn draw_robots(&mut self, sim: &Simulation, marked: impl Fn(usize) -> bool) -> Draw {
        let Self {
            ctx, positions, discs, ..
        } = self;
        for (fill, wanted) in [(ROBOT_FILL, false), (ROBOT_MARKED, true)] {
            discs.clear();
            for (i, xy) in positions.chunks_exact(2).enumerate() {
                // Robots saved or caught have left the field (predator).
                if marked(i) == wanted && sim.robot_present(i) {
                    discs.extend_from_slice(&[px(xy[0]), px(xy[1]), px(sim.robot_radius(i))]);
                }
            }
            if !discs.is_empty() {
                draw_discs(ctx, ROBOT_EDGE, fill, EDGE_HALF_PX, discs)?;
            }
        }
        Ok(())
    }

    /// Foraging: a light-green square inside every carrier.
    fn draw_carried_food(&self, sim: &Simulation) -> Draw {
        let Some(carriers) = sim.scene().carriers else {
            return Ok(());
        };
        let ctx = &self.ctx;
        ctx.set_fill_style_str(CARRIED_FOOD);
        for (i, xy) in self.positions.chunks_exact(2).enumerate() {
            if sim.is_carrying(i) {
                // Half the carrier's radius, a square that fits inside the disc.
                let half = px(sim.robot_radius(i) / carriers.growth) * 0.7;
                ctx.fill_rect(px(xy[0]) - half, px(xy[1]) - half, 2.0 * half, 2.0 * half);
            }
        }
        Ok(())
    }

    /// Convex-hull mode: the closed hull of the robot centres, no robots (docs/original.md P3; the
    /// original drew it light blue, see [`SWARM_OUTLINE`]).
    fn draw_hull(&self, points: &[Vec2]) -> Draw {
        let ctx = &self.ctx;
        let hull = convex_hull(points);
        ctx.set_stroke_style_str(SWARM_OUTLINE);
        ctx.set_line_width(4.0);
        ctx.begin_path();
        for (i, p) in hull.iter().enumerate() {
            if i == 0 {
                ctx.move_to(px(p.x), px(p.y));
            } else {
                ctx.line_to(px(p.x), px(p.y));
            }
        }
        ctx.close_path();
        ctx.stroke();
        Ok(())
    }

    /// Mean mode: a 15 px disc at the swarm's mean.
    fn draw_mean(&self, m: &Moments) -> Draw {
        let ctx = &self.ctx;
        ctx.set_fill_style_str(SWARM_SUMMARY);
        ctx.set_stroke_style_str(ROBOT_FILL);
        ctx.set_line_width(2.0);
        ctx.begin_path();
        ctx.arc(px(m.mean.x), px(m.mean.y), MEAN_RADIUS_PX, 0.0, TAU)?;
        ctx.fill();
        ctx.stroke();
        Ok(())
    }

    /// Mean + variance mode: the covariance ellipse, semi-axes ELLIPSE_SIGMA_SCALE·σ.
    pub(super) fn draw_ellipse(&self, m: &Moments) -> Draw {
        let e = m.ellipse(ELLIPSE_SIGMA_SCALE);
        let ctx = &self.ctx;
        ctx.set_stroke_style_str(SWARM_OUTLINE);
        ctx.set_line_width(4.0);
        ctx.begin_path();
        ctx.ellipse(
            px(e.center.x),
            px(e.center.y),
            px(e.semi_major),
            px(e.semi_minor),
            f64::from(e.angle),
            0.0,
            TAU,
        )?;
        ctx.stroke();
        Ok(())
    }
}

// The loop over the robots runs in JavaScript, on a view of wasm memory: one call across the
// JS/wasm boundary per colour instead of several per robot. Each robot is a copy of a sprite
// (its edge and fill rasterised once, anti-aliased, at its size in device pixels) placed on
// whole device pixels: Chromium records and rasterises one small bitmap copy in far less
// time than the two circle paths it replaces (docs/performance.md, "Cheaper frames"). Each
// size has four sprites, drawn a half pixel apart in x and y, so a robot sits at most a
// quarter of a device pixel from its true place (whole pixels alone showed a faint grid in
// the start's lattice). Sprites are kept per colour and size (quarter device pixels); the
// cache is dropped whole if foraging's growing carriers ever fill it. Where the transform
// is not a plain scale, or there is no OffscreenCanvas, the paths are filled as before.
// wasm-bindgen writes this module to the bundle's snippets/, of our origin (no eval, so
// the CSP admits it).
#[wasm_bindgen(inline_js = r#"
const sprites = new Map();
function disc(g, x, y, r) {
  g.moveTo(x + r, y);
  g.arc(x, y, r, 0, 2 * Math.PI);
}
// The four half-pixel phases of one robot: its images, centred (c + ½·(k & 1), c + ½·(k >> 1)).
function sprite(edge, fill, r, e) {
  const key = `${edge} ${fill} ${r} ${e}`;
  let s = sprites.get(key);
  if (s === undefined) {
    if (sprites.size >= 128) sprites.clear();
    const c = Math.ceil(r + e) + 1;
    const images = [0, 1, 2, 3].map((k) => {
      const canvas = new OffscreenCanvas(2 * c + 1, 2 * c + 1);
      const g = canvas.getContext('2d');
      const x = c + (k & 1) / 2, y = c + (k >> 1) / 2;
      g.fillStyle = edge;
      g.beginPath();
      disc(g, x, y, r + e);
      g.fill();
      if (r > e) {
        g.fillStyle = fill;
        g.beginPath();
        disc(g, x, y, r - e);
        g.fill();
      }
      return canvas.transferToImageBitmap();
    });
    s = { images, c };
    sprites.set(key, s);
  }
  return s;
}
function paths(ctx, edge, fill, e, discs) {
  for (const [colour, grow] of [[edge, e], [fill, -e]]) {
    ctx.fillStyle = colour;
    ctx.beginPath();
    for (let i = 0; i < discs.length; i += 3) {
      const r = discs[i + 2] + grow;
      if (r > 0) disc(ctx, discs[i], discs[i + 1], r);
    }
    ctx.fill();
  }
}
export function draw_discs(ctx, edge, fill, e, discs) {
  const m = ctx.getTransform();
  if (typeof OffscreenCanvas !== 'function' || m.b !== 0 || m.c !== 0 || m.a !== m.d) {
    paths(ctx, edge, fill, e, discs);
    return;
  }
  const q = (v) => Math.round(v * m.a * 4) / 4;
  const ed = q(e);
  ctx.save();
  ctx.setTransform(1, 0, 0, 1, 0, 0);
  let r = NaN, s = null;
  for (let i = 0; i < discs.length; i += 3) {
    if (discs[i + 2] !== r) {
      r = discs[i + 2];
      s = sprite(edge, fill, q(r), ed);
    }
    // The centre in device pixels to the nearest half pixel: whole pixels and a phase.
    const x = Math.round(2 * (discs[i] * m.a + m.e)), y = Math.round(2 * (discs[i + 1] * m.d + m.f));
    ctx.drawImage(s.images[(x & 1) | ((y & 1) << 1)], (x >> 1) - s.c, (y >> 1) - s.c);
  }
  ctx.restore();
}
"#)]
extern "C" {
    /// Draws robots `[x, y, r]` (drawing pixels, under the context's transform: a scale
    /// from the field to the backing store), each a disc of `fill` inside an edge of `edge`
    /// from r − e to r + e; robots no bigger than e are all edge.
    #[wasm_bindgen(catch)]
    fn draw_discs(ctx: &CanvasRenderingContext2d, edge: &str, fill: &str, e: f64, discs: &[f64])
        -> Result<(), JsValue>;
}
