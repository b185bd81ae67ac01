//! A scripted player for the S-maze games. It reads what a person sees (where the hexagon
//! and the swarm are) and holds arrow keys, a phase at a time. The trick, which people find
//! too: keep the hexagon sliding along a ceiling or a wall, so robots cannot slip past it on
//! that side, and lift it through each opening from below.
//!
//! It is not the paper's controller (that is the automatic controller). Status: it carries
//! the hexagon along the bottom corridor and into the right-hand opening for most N, but does
//! not yet win; the replay fixtures use it because its logs make the swarm hit walls and the
//! hexagon. `cargo run --release -p swarm-tests --example drive_maze -- N` shows where it
//! gets, with SVG snapshots (`SNAP=600,1200`).

use swarm_core::input::Keys;
use swarm_core::sim::Simulation;
use swarm_core::Vec2;

/// What the hexagon and the swarm look like this tick, and how long the phase has lasted.
#[derive(Clone, Copy, Debug)]
pub struct View {
    pub object: Vec2,
    pub swarm_mean: Vec2,
    pub ticks_in_phase: u32,
}

/// One phase: hold `keys` until `done`. If `lost` holds (the swarm has slipped past the
/// hexagon), hold `regroup` instead until `lost` no longer holds and the swarm is back
/// behind (`regrouped`).
struct Phase {
    name: &'static str,
    keys: u8,
    done: fn(&View) -> bool,
    lost: fn(&View) -> bool,
    regroup: u8,
    regrouped: fn(&View) -> bool,
}

fn never(_: &View) -> bool {
    false
}

/// The swarm has gone ahead of the hexagon to its right / left.
fn ahead_right(v: &View) -> bool {
    v.swarm_mean.x > v.object.x + 1.0
}
fn ahead_left(v: &View) -> bool {
    v.swarm_mean.x < v.object.x - 1.0
}
fn behind_left(v: &View) -> bool {
    v.swarm_mean.x < v.object.x - 1.0 || v.ticks_in_phase > 300
}
fn behind_right(v: &View) -> bool {
    v.swarm_mean.x > v.object.x + 1.0 || v.ticks_in_phase > 300
}

/// A phase that never needs regrouping.
const fn plain(name: &'static str, keys: u8, done: fn(&View) -> bool) -> Phase {
    Phase {
        name,
        keys,
        done,
        lost: never,
        regroup: 0,
        regrouped: never,
    }
}

const L: u8 = Keys::LEFT;
const R: u8 = Keys::RIGHT;
const U: u8 = Keys::UP;
const D: u8 = Keys::DOWN;

/// The way through the maze. Bottom corridor y ∈ [13.53, 19.6], opening on the right
/// (x > 15); middle y ∈ [6.86, 13.13], opening on the left (x < 5); top y ∈ [0.4, 6.46].
const PHASES: [Phase; 9] = [
    // The swarm starts level with the hexagon's top; take it down to the floor first.
    plain("gather low", D, |v| {
        v.swarm_mean.y > v.object.y + 1.0 || v.ticks_in_phase > 240
    }),
    // Along the floor into the hexagon's lower-left face, which lifts it to the ceiling.
    plain("lift to ceiling", R, |v| v.object.y < 15.6 || v.ticks_in_phase > 900),
    // Along the bottom corridor's ceiling to the right wall.
    Phase {
        name: "slide right",
        keys: U | R,
        done: |v| v.object.x > 16.9,
        lost: ahead_right,
        regroup: D | L,
        regrouped: behind_left,
    },
    // Under the hexagon.
    plain("under right", D | R, |v| {
        v.swarm_mean.y > v.object.y + 1.0 || v.ticks_in_phase > 240
    }),
    // Up the right-hand opening into the middle corridor.
    plain("up right opening", U, |v| v.object.y < 11.0),
    // Along the middle corridor's ceiling to the left wall.
    Phase {
        name: "slide left",
        keys: U | L,
        done: |v| v.object.x < 2.9,
        lost: ahead_left,
        regroup: D | R,
        regrouped: behind_right,
    },
    plain("under left", D | L, |v| {
        v.swarm_mean.y > v.object.y + 1.0 || v.ticks_in_phase > 240
    }),
    // Up the left-hand opening into the top corridor.
    plain("up left opening", U, |v| v.object.y < 4.2),
    // Along the top corridor's ceiling into the goal.
    Phase {
        name: "slide home",
        keys: U | R,
        done: never,
        lost: ahead_right,
        regroup: D | L,
        regrouped: behind_left,
    },
];

#[derive(Clone, Debug, Default)]
pub struct MazeDriver {
    phase: usize,
    ticks_in_phase: u32,
    regrouping: bool,
}

impl MazeDriver {
    /// Keys to hold this tick.
    pub fn keys(&mut self, object: Vec2, swarm_mean: Vec2) -> Keys {
        self.ticks_in_phase += 1;
        let view = |ticks_in_phase| View {
            object,
            swarm_mean,
            ticks_in_phase,
        };
        if self.regrouping {
            let phase = &PHASES[self.phase];
            if (phase.regrouped)(&view(self.ticks_in_phase)) {
                self.regrouping = false;
                self.ticks_in_phase = 0;
            } else {
                return Keys(phase.regroup);
            }
        }
        while (PHASES[self.phase].done)(&view(self.ticks_in_phase)) {
            self.phase += 1;
            self.ticks_in_phase = 0;
        }
        let phase = &PHASES[self.phase];
        if (phase.lost)(&view(self.ticks_in_phase)) {
            self.regrouping = true;
            self.ticks_in_phase = 0;
            return Keys(phase.regroup);
        }
        Keys(phase.keys)
    }

    /// Name of the current phase, for logs.
    pub fn phase(&self) -> &'static str {
        if self.regrouping {
            "regroup"
        } else {
            PHASES[self.phase].name
        }
    }
}

/// The mean of the robots' centres.
pub fn swarm_mean(sim: &Simulation) -> Vec2 {
    sim.swarm_moments().expect("a maze game has robots").mean
}
