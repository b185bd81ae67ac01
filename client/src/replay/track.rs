//! One input log played back with random access: the core's [`LogPlayer`] (the verifier's
//! own replay, one input at a time), a copy of it kept every [`SNAPSHOT_TICKS`] ticks as
//! they are first reached, and the paths of the swarm mean and the object. Seeking back
//! restores the nearest snapshot at or before the tick and plays on from it (at most
//! [`SNAPSHOT_TICKS`] ticks); seeking ahead plays on from wherever is nearest. A snapshot
//! is the whole state, so going on from one gives what playing through gives, bit for bit
//! (the replay page's browser test checks it).

use swarm_core::input::ControlInput;
use swarm_core::sim::Simulation;
use swarm_core::trial_run::{End, LogPlayer, RuleBreach, State, TrialRules, TrialRun};
use swarm_core::Vec2;

/// Ticks between snapshots: 5 simulated seconds, so a seek costs at most 5 s of simulation
/// (well under a frame's budget on a desktop core for most levels) and a 15-minute trial
/// keeps 180 of them.
pub const SNAPSHOT_TICKS: u32 = 300;

/// How the log ended, once the replay has reached its end.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Ending {
    pub end: Result<End, RuleBreach>,
    /// The log's last tick.
    pub tick: u32,
    /// [`Simulation::state_hash`] after the last tick: what the server's replay gave, if the
    /// two agree.
    pub final_hash: u64,
}

#[derive(Clone)]
pub struct Track {
    inputs: Vec<ControlInput>,
    player: LogPlayer,
    /// `snapshots[k]`: the player at tick `k * SNAPSHOT_TICKS`, for every such tick reached.
    snapshots: Vec<LogPlayer>,
    /// The swarm mean and the object's centre at each tick reached (index = tick).
    mean_path: Vec<Vec2>,
    object_path: Vec<Vec2>,
    /// The ticks at which an idle pause opened, as reached, in order.
    pauses: Vec<u32>,
    /// Where the log broke its rules, if it did (the replay stops there).
    breach: Option<RuleBreach>,
    ending: Option<Ending>,
}

impl Track {
    pub fn new(sim: Simulation, rules: TrialRules, inputs: Vec<ControlInput>) -> Self {
        let player = LogPlayer::new(sim, rules);
        let mut track = Self {
            inputs,
            snapshots: vec![player.clone()],
            player,
            mean_path: Vec::new(),
            object_path: Vec::new(),
            pauses: Vec::new(),
            breach: None,
            ending: None,
        };
        track.note_position();
        track
    }

    pub fn run(&self) -> &TrialRun {
        self.player.run()
    }

    pub fn sim(&self) -> &Simulation {
        self.player.run().sim()
    }

    pub fn tick(&self) -> u32 {
        self.run().tick()
    }

    /// The last tick the log reaches (its length, or the breach's tick).
    pub fn last_tick(&self) -> u32 {
        self.breach.map_or(self.inputs.len() as u32, breach_tick)
    }

    pub fn at_end(&self) -> bool {
        self.tick() >= self.last_tick()
    }

    /// The input of the tick just simulated (none at tick 0).
    pub fn input(&self) -> Option<ControlInput> {
        let t = self.tick() as usize;
        (t > 0).then(|| self.inputs[t - 1])
    }

    /// The mean's and the object's paths from tick 0 to now.
    pub fn paths(&self) -> (&[Vec2], &[Vec2]) {
        let n = self.tick() as usize + 1;
        (
            &self.mean_path[..n.min(self.mean_path.len())],
            &self.object_path[..n.min(self.object_path.len())],
        )
    }

    /// Whether an idle pause opened at this very tick.
    pub fn pause_opened_here(&self) -> bool {
        self.run().state() == State::IdlePaused
    }

    /// The ticks where idle pauses opened, among those reached so far.
    pub fn pauses(&self) -> &[u32] {
        &self.pauses
    }

    /// How it ended, once the end has been reached.
    pub fn ending(&self) -> Option<Ending> {
        self.ending
    }

    pub fn breach(&self) -> Option<RuleBreach> {
        self.breach
    }

    /// One tick on; false at the end.
    pub fn step(&mut self) -> bool {
        let t = self.tick();
        if t >= self.last_tick() {
            return false;
        }
        if t.is_multiple_of(SNAPSHOT_TICKS) && self.snapshots.len() as u32 == t / SNAPSHOT_TICKS {
            self.snapshots.push(self.player.clone());
        }
        match self.player.play(self.inputs[t as usize]) {
            Ok(state) => {
                if state == State::IdlePaused && self.pauses.last().is_none_or(|p| *p < t + 1) {
                    self.pauses.push(t + 1);
                }
            }
            Err(breach) => {
                self.breach = Some(breach);
                return false;
            }
        }
        self.note_position();
        if self.tick() == self.inputs.len() as u32 && self.ending.is_none() {
            let mut done = self.player.clone();
            let end = done.finish();
            self.ending = Some(Ending {
                end,
                tick: done.run().tick(),
                final_hash: done.run().sim().state_hash(),
            });
        }
        true
    }

    /// Up to `n` ticks on while `more(ran)` allows another; the number run.
    pub fn forward(&mut self, n: u32, mut more: impl FnMut(u32) -> bool) -> u32 {
        let mut ran = 0;
        while ran < n && more(ran) && self.step() {
            ran += 1;
        }
        ran
    }

    /// To tick `target` (clamped to the log) at once: [`Self::rewind_for`], then the ticks
    /// from there.
    pub fn seek(&mut self, target: u32) {
        let target = self.rewind_for(target);
        while self.tick() < target && self.step() {}
    }

    /// The start of a seek to `target`: back to the nearest snapshot at or before it when
    /// that is nearer than here, or when going back; the target clamped to the log, which
    /// [`Self::step`] then reaches (the page, a frame's budget at a time).
    pub fn rewind_for(&mut self, target: u32) -> u32 {
        let target = target.min(self.last_tick());
        let here = self.tick();
        let k = (target / SNAPSHOT_TICKS).min(self.snapshots.len() as u32 - 1);
        if target < here || k * SNAPSHOT_TICKS > here {
            self.player = self.snapshots[k as usize].clone();
        }
        target
    }

    /// The paths are kept for every tick reached; a tick reached again adds nothing.
    fn note_position(&mut self) {
        let t = self.tick() as usize;
        if self.mean_path.len() != t {
            return;
        }
        let sim = self.sim();
        let object = if sim.scene().workpieces.is_empty() {
            Vec2::ZERO
        } else {
            sim.workpiece_pose(0).0
        };
        let mean = sim.swarm_moments().map_or(object, |m| m.mean);
        self.mean_path.push(mean);
        self.object_path.push(object);
    }
}

fn breach_tick(b: RuleBreach) -> u32 {
    match b {
        RuleBreach::GoesOnAfter { tick, .. }
        | RuleBreach::IdleThroughPause { tick }
        | RuleBreach::EndsWhileRunning { tick } => tick,
    }
}
