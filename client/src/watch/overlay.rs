//! What the overlays of `/watch` draw, as geometry in world units (+y down, the renderer's
//! [`Marks`]), computed from the autopilot's planner and its last decision; the renderer
//! only strokes it. Pure, so the numbers are tested natively.

use swarm_core::controller::autopilot::Autopilot;
use swarm_core::controller::hybrid::{Decision, DecisionMode};
use swarm_core::controller::world::PUSH_FORCE;
use swarm_core::watch_protocol::Overlay;
use swarm_core::Vec2;

use crate::render::controller::{Arrow, Ellipse, Marks};

/// Cells of the planner's grid per side (its 1 × 1 cells over the 20 × 20 field).
pub const GRID_CELLS: u32 = 20;
/// Half-length of a policy arrow, world units (fits a cell with room between arrows).
const POLICY_HALF_LENGTH: f32 = 0.35;
/// Length of the control arrow per unit of the robots' full force.
pub const CONTROL_UNITS_PER_FORCE: f32 = 2.0;

/// Which overlays are on (each a checkbox on the page).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Toggles {
    /// The planner's direction per cell.
    pub policy: bool,
    /// The outlier-rejection region in use.
    pub region: bool,
    /// Mean, variance ellipse and the hysteresis thresholds.
    pub statistics: bool,
    /// Attractive point, repulsion radius and the corner aimed at.
    pub field: bool,
    /// The control vector and the mode.
    pub control: bool,
}

impl Toggles {
    pub const ALL_ON: Self = Self {
        policy: true,
        region: true,
        statistics: true,
        field: true,
        control: true,
    };

    /// Turns `overlay` on or off.
    pub fn set(&mut self, overlay: Overlay, on: bool) {
        let slot = match overlay {
            Overlay::Policy => &mut self.policy,
            Overlay::Region => &mut self.region,
            Overlay::Statistics => &mut self.statistics,
            Overlay::Field => &mut self.field,
            Overlay::Control => &mut self.control,
        };
        *slot = on;
    }
}

/// The policy arrows of the whole grid, one per cell with a direction (none in walls or
/// at the goal), centred on the cell. They never change during a run: computed once.
pub fn policy_arrows(pilot: &Autopilot) -> Vec<Arrow> {
    let mut arrows = Vec::new();
    for i in 0..GRID_CELLS {
        for j in 0..GRID_CELLS {
            let centre = Vec2::new(i as f32 + 0.5, j as f32 + 0.5);
            let d = pilot.planner().forward_at(centre);
            if d.length_squared() > 0.0 && d.is_finite() {
                let half = d.normalize() * POLICY_HALF_LENGTH;
                arrows.push(Arrow {
                    from: centre - half,
                    to: centre + half,
                });
            }
        }
    }
    arrows
}

/// The marks of a decision; `object` is the object's centre (for the repulsion circle).
pub fn marks(pilot: &Autopilot, decision: &Decision, object: Vec2, on: Toggles) -> Marks {
    let config = pilot.config();
    let mut m = Marks::default();
    if decision.failed {
        return m;
    }
    if on.region {
        m.region = decision.region.and_then(|r| config.layout.world_rect(r));
    }
    if on.statistics {
        let circle = |r2: f32| {
            let r = r2.max(0.0).sqrt();
            Ellipse {
                center: decision.mean,
                rx: r,
                ry: r,
            }
        };
        m.mean = Some(decision.mean);
        m.variance = Some(Ellipse {
            center: decision.mean,
            rx: decision.var_x.max(0.0).sqrt(),
            ry: decision.var_y.max(0.0).sqrt(),
        });
        m.band_max = Some(circle(decision.band.max));
        m.band_min = Some(circle(decision.band.min));
    }
    if on.field {
        m.attractive = decision.attractive;
        m.repulsion = decision.repulsion.then_some(Ellipse {
            center: object,
            rx: config.rho0,
            ry: config.rho0,
        });
        // The code's sixth corner is a dummy far off the field.
        m.corner = decision
            .corner
            .and_then(|k| config.layout.corners.get(k).copied())
            .filter(|c| (0.0..=20.0).contains(&c.x) && (0.0..=20.0).contains(&c.y));
    }
    if on.control {
        m.control = Some(Arrow {
            from: decision.mean,
            to: decision.mean + given(pilot, decision) * CONTROL_UNITS_PER_FORCE,
        });
    }
    m
}

/// The input the swarm is given, in units of full force: the look-ahead's push while one is
/// in force (the lookahead preset), else the decision's u. The arrow shows what moves the
/// robots, not what the controller would have done.
fn given(pilot: &Autopilot, decision: &Decision) -> Vec2 {
    pilot.push().unwrap_or(decision.u / PUSH_FORCE)
}

/// The mode as the page names it.
pub fn mode_name(mode: DecisionMode) -> &'static str {
    match mode {
        DecisionMode::Push => "Push",
        DecisionMode::Variance => "Gather (variance)",
        DecisionMode::Regather => "Re-gather",
        DecisionMode::Stuck => "Stuck",
        DecisionMode::Failed => "Failed",
    }
}

/// The test hook's name of a mode.
pub fn mode_id(mode: DecisionMode) -> &'static str {
    match mode {
        DecisionMode::Push => "push",
        DecisionMode::Variance => "variance",
        DecisionMode::Regather => "regather",
        DecisionMode::Stuck => "stuck",
        DecisionMode::Failed => "failed",
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::watch::world::WatchSettings;
    use swarm_core::controller::hysteresis::{Band, Region};
    use swarm_core::sim::Simulation;

    fn pilot() -> (Autopilot, Simulation) {
        let p = WatchSettings::default().prepare().unwrap();
        let pilot = Autopilot::for_scene(&p.scene, p.config.clone()).unwrap();
        (pilot, Simulation::new(p.scene, 1))
    }

    fn decision() -> Decision {
        Decision {
            u: Vec2::new(10.0, -5.0),
            mode: DecisionMode::Push,
            failed: false,
            goal: Vec2::new(5.0, 15.0),
            corner: Some(2),
            region: Some(Region::Main(0)),
            most_robots: Some(Region::Main(0)),
            count: 100,
            mean: Vec2::new(4.0, 17.0),
            var_x: 4.0,
            var_y: 1.0,
            band: Band { max: 13.5, min: 7.5 },
            stuck: false,
            forward: Vec2::new(1.0, 0.0),
            attractive: Some(Vec2::new(5.5, 15.5)),
            repulsion: true,
        }
    }

    #[test]
    fn policy_arrows_follow_the_planner_per_cell() {
        let (pilot, _) = pilot();
        let arrows = policy_arrows(&pilot);
        assert!(arrows.len() > 150 && arrows.len() < 400, "{} cells", arrows.len());
        for a in &arrows {
            let centre = (a.from + a.to) / 2.0;
            assert!((centre.x.fract() - 0.5).abs() < 1e-5 && (centre.y.fract() - 0.5).abs() < 1e-5);
            assert!(((a.to - a.from).length() - 2.0 * POLICY_HALF_LENGTH).abs() < 1e-5);
            let d = pilot.planner().forward_at(centre).normalize();
            assert!((a.to - a.from).normalize().dot(d) > 0.9999);
        }
        // The start corridor (bottom) leads right, toward the opening on the right.
        let start = arrows
            .iter()
            .find(|a| ((a.from + a.to) / 2.0 - Vec2::new(7.5, 17.5)).length() < 1e-4)
            .expect("a cell of the bottom corridor has an arrow");
        assert!(start.to.x > start.from.x);
    }

    #[test]
    fn marks_are_the_decisions_geometry() {
        let (pilot, _) = pilot();
        let d = decision();
        let object = Vec2::new(7.0, 15.5);
        let m = marks(&pilot, &d, object, Toggles::ALL_ON);
        assert_eq!(m.region, pilot.config().layout.world_rect(Region::Main(0)));
        assert_eq!(m.region, Some((Vec2::new(1.0, 13.0), Vec2::new(20.0, 20.0))));
        assert_eq!(m.mean, Some(d.mean));
        assert_eq!(
            m.variance,
            Some(Ellipse {
                center: d.mean,
                rx: 2.0,
                ry: 1.0
            })
        );
        let band_max = m.band_max.unwrap();
        assert!((band_max.rx - 13.5f32.sqrt()).abs() < 1e-6 && band_max.rx == band_max.ry);
        assert!((m.band_min.unwrap().rx - 7.5f32.sqrt()).abs() < 1e-6);
        assert_eq!(m.attractive, d.attractive);
        assert_eq!(
            m.repulsion,
            Some(Ellipse {
                center: object,
                rx: 3.0,
                ry: 3.0
            })
        );
        assert_eq!(m.corner, Some(pilot.config().layout.corners[2]));
        let control = m.control.unwrap();
        assert_eq!(control.from, d.mean);
        assert!(
            (control.to - (d.mean + Vec2::new(2.0, -1.0))).length() < 1e-6,
            "u / 10 × 2 units"
        );
    }

    #[test]
    fn toggles_and_modes_hide_what_does_not_apply() {
        let (pilot, _) = pilot();
        let object = Vec2::new(7.0, 15.5);
        let none = Toggles {
            policy: false,
            region: false,
            statistics: false,
            field: false,
            control: false,
        };
        assert_eq!(marks(&pilot, &decision(), object, none), Marks::default());
        let mut on = none;
        on.set(Overlay::Field, true);
        assert!(on.field && !on.policy);
        let far = Decision {
            corner: Some(5),
            repulsion: false,
            attractive: None,
            ..decision()
        };
        let m = marks(&pilot, &far, object, on);
        assert_eq!(
            (m.corner, m.repulsion, m.attractive),
            (None, None, None),
            "the dummy corner is off the field"
        );
        let failed = Decision {
            failed: true,
            mode: DecisionMode::Failed,
            ..decision()
        };
        assert_eq!(marks(&pilot, &failed, object, Toggles::ALL_ON), Marks::default());
        assert_eq!(mode_name(DecisionMode::Variance), "Gather (variance)");
        assert_eq!(mode_id(DecisionMode::Regather), "regather");
    }

    /// Under the lookahead preset, while a push is in force the control arrow is the push
    /// (full force, 2 units long), not the controller's u it replaces.
    #[test]
    fn the_control_arrow_is_the_lookaheads_push_while_one_is_in_force() {
        let settings = WatchSettings {
            preset: swarm_core::controller::config::Preset::Lookahead,
            seed: 8,
            ..WatchSettings::default()
        };
        let p = settings.prepare().unwrap();
        let mut pilot = Autopilot::for_scene(&p.scene, p.config.clone()).unwrap();
        let mut sim = Simulation::new(p.scene, settings.seed);
        let push = (0..6000).find_map(|_| {
            sim.step(pilot.input());
            pilot.observe(&sim);
            pilot.push()
        });
        let push = push.expect("the look-ahead pushes on seed 8 within 100 s");
        let d = *pilot.decision().unwrap();
        assert_ne!(d.u / PUSH_FORCE, push, "the push replaces the controller's u");
        let arrow = marks(&pilot, &d, sim.workpiece_pose(0).0, Toggles::ALL_ON)
            .control
            .unwrap();
        // Drawn from the swarm's mean to a point beside it: a diagonal push loses a few bits
        // in the subtraction.
        let drawn = arrow.to - arrow.from;
        assert!(
            (drawn - push * CONTROL_UNITS_PER_FORCE).length() < 1e-5,
            "{drawn} for {push}"
        );
    }

    #[test]
    fn a_real_decision_has_marks_inside_the_field() {
        let (mut pilot, mut sim) = pilot();
        for _ in 0..120 {
            let input = pilot.input();
            sim.step(input);
            pilot.observe(&sim);
        }
        let d = *pilot.decision().unwrap();
        let m = marks(&pilot, &d, sim.workpiece_pose(0).0, Toggles::ALL_ON);
        let inside = |p: Vec2| (0.0..=20.0).contains(&p.x) && (0.0..=20.0).contains(&p.y);
        assert!(inside(m.mean.unwrap()) && m.region.is_some());
        assert!(m.variance.unwrap().rx > 0.0);
    }
}
