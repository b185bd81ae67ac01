//! The `lookahead` preset's addition to the controller: where the object stalls, is pushed
//! back, or the controller's own next 2 s would push it back (the guard), the core
//! planner's machinery decides instead of the state machine alone. Every `period_ticks` it
//! simulates, on clones of the real simulation, the controller's next `horizon_ticks`; if
//! triggered, also each of eight full-force pushes held for `hold_ticks` and then handed
//! back to the controller, and gives the push that ends `margin` lower on the planner's
//! progress measure (the object's geodesic distance to the goal, plus the swarm's distance
//! from behind it) until the next check, capped so a local minimum cannot hold the swarm.
//! The controller observes every tick meanwhile, as under a human's takeover. Clones carry
//! the noise stream, so this is the planner's "full knowledge of the simulation":
//! deterministic, no clock, no threads (docs/controller.md, "The lookahead preset").

use crate::input::ControlInput;
use crate::planner::grid::{DistanceField, Free};
use crate::planner::progress::Progress;
use crate::sim::Simulation;
use crate::Vec2;

/// What the look-ahead simulates at the wheel of a clone: the autopilot without it (a trait
/// here, so this file need not import the autopilot that holds it).
pub trait Pilot: Clone {
    /// The next tick's input.
    fn input(&self) -> ControlInput;
    /// Reads the simulation after a tick and decides.
    fn observe(&mut self, sim: &Simulation);
}

/// When the look-ahead acts and how far it looks.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LookaheadConfig {
    /// A stall: the object's geodesic distance has not come `progress_m` below its best of
    /// the trial for this many ticks...
    pub stall_ticks: u32,
    pub progress_m: f32,
    /// ... or it lies this far above that best (pushed back).
    pub regress_m: f32,
    /// The guard: the controller's own next `horizon_ticks` would take the object this much
    /// further from the goal (0: no guard).
    pub guard_m: f32,
    /// Ticks between decisions (the guard's check included).
    pub period_ticks: u32,
    /// How long a candidate push is held before the controller takes it on.
    pub hold_ticks: u32,
    /// Ticks each candidate is simulated.
    pub horizon_ticks: u32,
    /// A push must end this much lower on the measure than the controller's own rollout.
    pub margin: f32,
    /// Pushes in a row at most this long, then this long with the controller alone (a greedy
    /// look-ahead can hold the swarm in a local minimum forever).
    pub episode_ticks: u32,
    pub cooldown_ticks: u32,
}

impl LookaheadConfig {
    /// The preset's values (docs/controller.md says how they were chosen).
    pub const PRESET: Self = Self {
        stall_ticks: 300,
        progress_m: 0.5,
        regress_m: 1.0,
        guard_m: 0.5,
        period_ticks: 60,
        hold_ticks: 60,
        horizon_ticks: 120,
        margin: 0.3,
        episode_ticks: 300,
        cooldown_ticks: 300,
    };
}

const D: f32 = std::f32::consts::FRAC_1_SQRT_2;
/// The candidate pushes, in the fixed order ties are broken in (after the controller).
const PUSHES: [Vec2; 8] = [
    Vec2::new(1.0, 0.0),
    Vec2::new(D, D),
    Vec2::new(0.0, 1.0),
    Vec2::new(-D, D),
    Vec2::new(-1.0, 0.0),
    Vec2::new(-D, -D),
    Vec2::new(0.0, -1.0),
    Vec2::new(D, -D),
];

/// The look-ahead's state within one trial.
#[derive(Clone, Debug)]
pub struct Lookahead {
    config: LookaheadConfig,
    /// Built from the first simulation observed (the scene's walls and goal).
    measure: Option<Measure>,
    /// The best object distance so far and the tick it was last bettered by `progress_m`.
    best: f32,
    best_tick: u32,
    /// The push in force, and the tick of the next decision.
    push: Option<Vec2>,
    next_decision: u32,
    /// The first tick of the current run of pushes, and the end of a cool-down.
    episode_start: Option<u32>,
    cooldown_until: u32,
    /// Simulated ticks spent looking ahead (the compute figure) and pushes chosen.
    simulated: u64,
    pushes: u32,
}

#[derive(Clone, Debug)]
struct Measure {
    progress: Progress,
    object: DistanceField,
}

impl Lookahead {
    pub fn new(config: LookaheadConfig) -> Self {
        Self {
            config,
            measure: None,
            best: f32::INFINITY,
            best_tick: 0,
            push: None,
            next_decision: 0,
            episode_start: None,
            cooldown_until: 0,
            simulated: 0,
            pushes: 0,
        }
    }

    /// The push to give instead of the controller's u, if one is in force.
    pub fn push(&self) -> Option<Vec2> {
        self.push
    }

    /// Simulated look-ahead ticks so far and the pushes chosen.
    pub fn cost(&self) -> (u64, u32) {
        (self.simulated, self.pushes)
    }

    /// After the tick `sim` just ran and `pilot` (the controller without this look-ahead)
    /// observed it: track the object's progress and, every `period_ticks`, decide whether
    /// a push replaces the controller until the next decision.
    pub fn after_tick(&mut self, sim: &Simulation, pilot: &impl Pilot) {
        let c = self.config;
        let measure = self.measure.get_or_insert_with(|| Measure::of(sim));
        let d = measure.object.at(sim.workpiece_pose(0).0);
        let tick = sim.tick();
        if d < self.best - c.progress_m || self.best == f32::INFINITY {
            self.best = d;
            self.best_tick = tick;
            self.episode_start = None;
        }
        if tick < self.next_decision {
            return;
        }
        self.next_decision = tick + c.period_ticks;
        self.push = None;
        if tick < self.cooldown_until {
            return;
        }
        let stalled = tick.saturating_sub(self.best_tick) >= c.stall_ticks || d > self.best + c.regress_m;
        if !stalled && c.guard_m <= 0.0 {
            return;
        }
        let run = |push| {
            let (cost, at) = rollout(sim, pilot, push, &c);
            (
                measure.progress.cost(&at).min(cost),
                measure.object.at(at.workpiece_pose(0).0),
            )
        };
        let (own, own_d) = run(None);
        self.simulated += u64::from(c.horizon_ticks);
        if !stalled && own_d <= d + c.guard_m {
            self.episode_start = None;
            return;
        }
        let mut best = (own - c.margin, None);
        for p in PUSHES {
            let (cost, _) = run(Some(p));
            if cost < best.0 {
                best = (cost, Some(p));
            }
        }
        self.simulated += u64::from(c.horizon_ticks) * PUSHES.len() as u64;
        if best.1.is_none() {
            self.episode_start = None;
            return;
        }
        let start = *self.episode_start.get_or_insert(tick);
        if tick - start >= c.episode_ticks {
            self.episode_start = None;
            self.cooldown_until = tick + c.cooldown_ticks;
            return;
        }
        self.pushes += 1;
        self.push = best.1;
    }
}

/// `horizon_ticks` of `push` (if any) held for `hold_ticks` and the controller after it, on a
/// clone: the simulation at the end, and a score below any measure if it won (the earlier,
/// the lower).
fn rollout(sim: &Simulation, pilot: &impl Pilot, push: Option<Vec2>, c: &LookaheadConfig) -> (f32, Simulation) {
    let mut sim = sim.clone();
    let mut pilot = pilot.clone();
    for t in 0..c.horizon_ticks {
        let input = match push {
            Some(p) if t < c.hold_ticks => ControlInput::force(p),
            _ => pilot.input(),
        };
        sim.step(input);
        if sim.is_won() {
            return (-1e6 + t as f32, sim);
        }
        pilot.observe(&sim);
    }
    (f32::INFINITY, sim)
}

impl Measure {
    fn of(sim: &Simulation) -> Self {
        let scene = sim.scene();
        let reach = scene.workpieces.first().map_or(0.3, |w| w.shape.reach());
        let goal = scene.goals.first().map_or(Vec2::new(10.0, 10.0), |g| g.position);
        Self {
            progress: Progress::of(scene),
            object: DistanceField::to(goal, &Free::of(scene, 0.5 * reach)),
        }
    }
}
