//! The swarm in the four visualisation modes (spec §3): every robot (full state), the hull
//! of the robot centres, a disc at the mean, or the mean and its covariance ellipse. The
//! statistics come from swarm-core; only the drawing is here.

use std::f64::consts::TAU;

use swarm_core::sim::Simulation;
use swarm_core::swarm_stats::{convex_hull, Moments, ELLIPSE_SIGMA_SCALE};
use swarm_core::visualization::Visualization;
use swarm_core::Vec2;

use super::{px, Draw, Renderer};

const ROBOT_FILL: &str = "blue";
const ROBOT_EDGE: &str = "rgb(50,50,255)";
/// A robot on a goal (robot positioning), a robot carrying food (foraging).
const ROBOT_MARKED: &str = "lightblue";
/// The food square drawn inside a carrier.
const CARRIED_FOOD: &str = "lightgreen";
/// Hull, mean marker and ellipse of the summary modes.
const SWARM_SUMMARY: &str = "lightblue";
const MEAN_RADIUS_PX: f64 = 15.0;

impl Renderer {
    /// The robots as the scene's visualisation shows them; `on_goal` marks robots to draw
    /// light blue (robot positioning).
    pub(super) fn draw_swarm(&self, sim: &Simulation, on_goal: Option<&[bool]>) -> Draw {
        let scene = sim.scene();
        if scene.visualization == Visualization::FullState {
            let marked = |i: usize| on_goal.is_some_and(|g| g[i]) || sim.is_carrying(i);
            self.draw_robots(sim, marked)?;
            return self.draw_carried_food(sim);
        }
        // The summary modes: positions and moments once per frame, shared by what is drawn.
        let points = self.points();
        let Some(moments) = Moments::of(&points) else {
            return Ok(());
        };
        match scene.visualization {
            Visualization::ConvexHull => self.draw_hull(&points),
            Visualization::Mean => self.draw_mean(&moments),
            Visualization::MeanVariance => {
                self.draw_ellipse(&moments)?;
                self.draw_mean(&moments)
            }
            Visualization::FullState => unreachable!("drawn above"),
        }
    }

    /// The whole swarm as two paths (plain and marked robots): one fill and one stroke
    /// however many robots there are (per-robot fill calls cost more than the physics at
    /// N = 500).
    fn draw_robots(&self, sim: &Simulation, marked: impl Fn(usize) -> bool) -> Draw {
        let ctx = &self.ctx;
        ctx.set_stroke_style_str(ROBOT_EDGE);
        ctx.set_line_width(2.0);
        for (fill, wanted) in [(ROBOT_FILL, false), (ROBOT_MARKED, true)] {
            ctx.set_fill_style_str(fill);
            ctx.begin_path();
            for (i, xy) in self.positions.chunks_exact(2).enumerate() {
                if marked(i) != wanted {
                    continue;
                }
                let (x, y, r) = (px(xy[0]), px(xy[1]), px(sim.robot_radius(i)));
                // moveTo the arc's start so the path has no connecting line between robots.
                ctx.move_to(x + r, y);
                ctx.arc(x, y, r, 0.0, TAU)?;
            }
            ctx.fill();
            ctx.stroke();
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

    fn points(&self) -> Vec<Vec2> {
        self.positions
            .chunks_exact(2)
            .map(|xy| Vec2::new(xy[0], xy[1]))
            .collect()
    }

    /// Convex-hull mode: the closed hull of the robot centres, no robots (spec §3).
    fn draw_hull(&self, points: &[Vec2]) -> Draw {
        let ctx = &self.ctx;
        let hull = convex_hull(points);
        ctx.set_stroke_style_str(SWARM_SUMMARY);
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
    fn draw_ellipse(&self, m: &Moments) -> Draw {
        let e = m.ellipse(ELLIPSE_SIGMA_SCALE);
        let ctx = &self.ctx;
        ctx.set_stroke_style_str(SWARM_SUMMARY);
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
