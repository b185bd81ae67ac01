//! The `lookahead` preset's addition to the controller: where the object stalls, is pushed
//! back, or the controller's own next 4 s would push it back (the guard), the core
//! planner's machinery decides instead of the state machine alone. Every `period_ticks` it
//! simulates, on clones of the real simulation, the controller's next `horizon_ticks`; if
//! triggered, also each of eight full-force pushes held for `hold_ticks` and then handed
//! back to the controller, and gives the push that ends `margin` lower on the planner's
//! progress measure (the object's geodesic distance to the goal, plus the swarm's distance
//! from behind it) until the next check, capped so a local minimum cannot hold the swarm.
//! The controller observes every tick meanwhile, as under a human's takeover. Clones carry
//! the noise stream, so this is the planner's "full knowledge of the simulation":
//! deterministic, no clock, no threads. Each decision's simulations are spread over the
//! ticks before it (`Job`), so no tick carries them all (docs/controller.md, "The lookahead
//! preset").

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
        stall_ticks: 120,
        progress_m: 0.5,
        regress_m: 1.0,
        guard_m: 0.5,
        period_ticks: 60,
        hold_ticks: 60,
        horizon_ticks: 240,
        margin: 0.3,
        episode_ticks: 300,
        cooldown_ticks: 300,
    };
}

impl LookaheadConfig {
    /// Whether the object's distance `d` betters the trial's `best` (by `progress_m`, or
    /// as the first distance seen).
    fn betters(&self, d: f32, best: f32) -> bool {
        d < best - self.progress_m || best == f32::INFINITY
    }

    /// Whether a decision at `tick`, the object at distance `d`, is a stall or a push back,
    /// given the best distance and the tick it was reached.
    fn stalled(&self, tick: u32, d: f32, (best, best_tick): (f32, u32)) -> bool {
        tick.saturating_sub(best_tick) >= self.stall_ticks || d > best + self.regress_m
    }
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

/// The look-ahead's state within one trial; `P` is the pilot it simulates (the autopilot).
#[derive(Clone, Debug)]
pub struct Lookahead<P> {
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
    /// The next decision's simulations, worked on a share at each tick before it (see `Job`).
    job: Option<Job<P>>,
    /// Simulated ticks spent looking ahead (the compute figure) and pushes chosen.
    simulated: u64,
    pushes: u32,
}

#[derive(Clone, Debug)]
struct Measure {
    progress: Progress,
    object: DistanceField,
}

impl<P: Pilot> Lookahead<P> {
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
            job: None,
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
    pub fn after_tick(&mut self, sim: &Simulation, pilot: &P) {
        let c = self.config;
        let measure = self.measure.get_or_insert_with(|| Measure::of(sim));
        let d = measure.object.at(sim.workpiece_pose(0).0);
        let tick = sim.tick();
        if c.betters(d, self.best) {
            self.best = d;
            self.best_tick = tick;
            self.episode_start = None;
        }
        if tick < self.next_decision {
            if let Some(job) = &mut self.job {
                self.simulated += job.work(job_share(&c), measure, &c);
            }
            return;
        }
        let job = self.job.take();
        self.decide(sim, pilot, d, job);
        self.next_decision = tick + c.period_ticks;
        // The next decision's simulations start now, from a clone of this tick, and are
        // spread over the ticks until it: the same decision, without a long tick.
        if self.next_decision >= self.cooldown_until {
            self.job = Some(Job::new(
                sim,
                pilot,
                self.push,
                self.next_decision,
                (self.best, self.best_tick),
            ));
        }
    }

    /// The decision at this tick: the controller's own rollout and, if triggered, the
    /// pushes', from `job` if it simulated exactly this tick's state, else simulated now.
    fn decide(&mut self, sim: &Simulation, pilot: &P, d: f32, job: Option<Job<P>>) {
        let c = self.config;
        let tick = sim.tick();
        self.push = None;
        if tick < self.cooldown_until {
            return;
        }
        let stalled = c.stalled(tick, d, (self.best, self.best_tick));
        if !stalled && c.guard_m <= 0.0 {
            return;
        }
        let measure = self.measure.as_ref().expect("set by after_tick");
        let mut job = match job {
            Some(job) if job.foresaw(sim) => job,
            _ => Job::new(sim, pilot, None, tick, (self.best, self.best_tick)),
        };
        self.simulated += job.finish(stalled, measure, &c);
        let (own_d, best) = (job.own_d, job.chosen);
        if !stalled && own_d <= d + c.guard_m {
            self.episode_start = None;
            return;
        }
        let Some(best) = best else {
            self.episode_start = None;
            return;
        };
        let start = *self.episode_start.get_or_insert(tick);
        if tick - start >= c.episode_ticks {
            self.episode_start = None;
            self.cooldown_until = tick + c.cooldown_ticks;
            return;
        }
        self.pushes += 1;
        self.push = Some(best);
    }
}

/// Simulated ticks a job may take at each tick before its decision: its most (the ticks to
/// the decision, then the controller's and the eight pushes' rollouts) over the ticks it has.
fn job_share(c: &LookaheadConfig) -> u32 {
    let most = c.period_ticks + c.horizon_ticks * (1 + PUSHES.len() as u32);
    most.div_ceil(c.period_ticks.saturating_sub(1).max(1))
}

/// One decision's simulations, begun at the decision before it. The simulation is
/// deterministic and the input until the decision is known (the push in force, else the
/// controller's), so a clone played to the decision's tick is exactly the state there, and
/// the rollouts from it are the ones a decision simulated all at once would run. A human
/// taking over on `/watch` changes the input: the state then differs, and the decision
/// simulates afresh (`foresaw`).
#[derive(Clone)]
struct Job<P> {
    /// Played forward to `at`, then the state every rollout starts from.
    sim: Simulation,
    pilot: P,
    push: Option<Vec2>,
    at: u32,
    /// The progress record as the ticks to `at` leave it: whether the decision is a stall.
    best: (f32, u32),
    /// The rollout under way: none yet, the controller's own, then pushes 0..8.
    rollout: Option<Rollout<P>>,
    next: usize,
    own_d: f32,
    /// The best so far: the controller's own less the margin, or a push under it.
    best_cost: f32,
    chosen: Option<Vec2>,
    /// Whether the pushes are to be simulated (known once the controller's rollout is).
    pushes: Option<bool>,
}

#[derive(Clone)]
struct Rollout<P> {
    sim: Simulation,
    pilot: P,
    push: Option<Vec2>,
    t: u32,
    won: Option<f32>,
}

impl<P> Job<P> {
    /// Whether every rollout the decision needs has run: the pushes', or only the
    /// controller's when they are not needed.
    fn done(&self) -> bool {
        self.next > PUSHES.len() || self.pushes == Some(false)
    }
}

/// A simulation has no `Debug`; what a job has done is its decision's tick and its stage.
impl<P> std::fmt::Debug for Job<P> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Job")
            .field("at", &self.at)
            .field("next", &self.next)
            .field("done", &self.done())
            .finish()
    }
}

impl<P: Pilot> Job<P> {
    fn new(sim: &Simulation, pilot: &P, push: Option<Vec2>, at: u32, best: (f32, u32)) -> Self {
        Self {
            sim: sim.clone(),
            pilot: pilot.clone(),
            push,
            at,
            best,
            rollout: None,
            next: 0,
            own_d: f32::INFINITY,
            best_cost: f32::INFINITY,
            chosen: None,
            pushes: None,
        }
    }

    /// Whether this job simulated from exactly `sim`'s state.
    fn foresaw(&self, sim: &Simulation) -> bool {
        self.sim.tick() == sim.tick() && self.sim.state_hash() == sim.state_hash()
    }

    /// Everything left, with the decision's own `stalled`; the look-ahead ticks it took.
    fn finish(&mut self, stalled: bool, measure: &Measure, c: &LookaheadConfig) -> u64 {
        let mut spent = self.work(u32::MAX, measure, c);
        if stalled && self.pushes == Some(false) {
            self.pushes = Some(true);
            spent += self.work(u32::MAX, measure, c);
        }
        spent
    }

    /// Up to `budget` simulated ticks of the work left; the ticks it took (the compute
    /// figure: the ticks played to the decision, and every rollout's `horizon_ticks`).
    fn work(&mut self, mut budget: u32, measure: &Measure, c: &LookaheadConfig) -> u64 {
        let mut spent = 0;
        while budget > 0 && !self.done() {
            if self.sim.tick() < self.at {
                let input = self.push.map_or_else(|| self.pilot.input(), ControlInput::force);
                self.sim.step(input);
                self.pilot.observe(&self.sim);
                let d = measure.object.at(self.sim.workpiece_pose(0).0);
                if c.betters(d, self.best.0) {
                    self.best = (d, self.sim.tick());
                }
                budget -= 1;
                spent += 1;
                continue;
            }
            let rollout = self.rollout.get_or_insert_with(|| Rollout {
                sim: self.sim.clone(),
                pilot: self.pilot.clone(),
                push: if self.next == 0 {
                    None
                } else {
                    Some(PUSHES[self.next - 1])
                },
                t: 0,
                won: None,
            });
            let ran = rollout.run(budget, c);
            budget -= ran;
            if rollout.t < c.horizon_ticks && rollout.won.is_none() {
                continue;
            }
            let rollout = self.rollout.take().expect("just run");
            spent += u64::from(c.horizon_ticks);
            let cost = rollout.won.unwrap_or(f32::INFINITY);
            let cost = measure.progress.cost(&rollout.sim).min(cost);
            if self.next == 0 {
                self.own_d = measure.object.at(rollout.sim.workpiece_pose(0).0);
                self.best_cost = cost - c.margin;
                let d = measure.object.at(self.sim.workpiece_pose(0).0);
                self.pushes = Some(c.stalled(self.at, d, self.best) || self.own_d > d + c.guard_m);
            } else if cost < self.best_cost {
                self.best_cost = cost;
                self.chosen = Some(PUSHES[self.next - 1]);
            }
            self.next += 1;
        }
        spent
    }
}

impl<P: Pilot> Rollout<P> {
    /// Up to `budget` more ticks of `horizon_ticks` of `push` (if any) held for `hold_ticks`
    /// and the controller after it; a win scores below any measure (the earlier, the lower).
    /// The ticks run.
    fn run(&mut self, budget: u32, c: &LookaheadConfig) -> u32 {
        let mut ran = 0;
        while ran < budget && self.t < c.horizon_ticks && self.won.is_none() {
            let input = match self.push {
                Some(p) if self.t < c.hold_ticks => ControlInput::force(p),
                _ => self.pilot.input(),
            };
            self.sim.step(input);
            if self.sim.is_won() {
                self.won = Some(-1e6 + self.t as f32);
            } else {
                self.pilot.observe(&self.sim);
            }
            self.t += 1;
            ran += 1;
        }
        ran
    }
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::controller::config::Preset;
    use crate::controller::world::scene_for;

    /// A pilot that always steers one way.
    #[derive(Clone)]
    struct Steady(Vec2);

    impl Pilot for Steady {
        fn input(&self) -> ControlInput {
            ControlInput::force(self.0)
        }
        fn observe(&mut self, _: &Simulation) {}
    }

    /// A job's clone played to its decision is the real state there when the real trial
    /// was given the input the job assumed, and is not when another input steered it (a
    /// human's takeover), so that decision simulates afresh.
    #[test]
    fn a_job_foresees_the_decisions_state_only_under_the_input_it_assumed() {
        let c = LookaheadConfig::PRESET;
        let sim = Simulation::new(scene_for(&Preset::Lookahead.config()), 3);
        let measure = Measure::of(&sim);
        let pilot = Steady(Vec2::new(1.0, 0.0));
        let at = sim.tick() + c.period_ticks;
        let played = |input: Vec2| {
            let mut real = sim.clone();
            while real.tick() < at {
                real.step(ControlInput::force(input));
            }
            real
        };
        let mut job = Job::new(&sim, &pilot, None, at, (f32::INFINITY, 0));
        job.work(c.period_ticks, &measure, &c);
        assert!(job.foresaw(&played(Vec2::new(1.0, 0.0))));
        assert!(!job.foresaw(&played(Vec2::new(0.0, 1.0))));
        // A push in force is what the job plays to the decision, whatever the pilot says.
        let mut pushed = Job::new(&sim, &pilot, Some(Vec2::new(0.0, 1.0)), at, (f32::INFINITY, 0));
        pushed.work(c.period_ticks, &measure, &c);
        assert!(pushed.foresaw(&played(Vec2::new(0.0, 1.0))));
    }
}
