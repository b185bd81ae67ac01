//! A persistent keyboard player for the S-maze games, for the browser tests that need a won
//! trial of whatever N the server assigns. The keyboard autopilot
//! (`swarm_core::controller::keyboard`: the paper's controller decides, the nearest arrow keys
//! are held) plays; when the hexagon stops getting closer to the goal it goes back to a
//! moment at or before its best progress and tries a detour there: it holds one key
//! combination for a while, then lets the autopilot play on. The first detour that gets the
//! hexagon clearly further than ever is kept. If none of a stall's detours does, it goes back
//! to the stall before and takes that one's next detour (depth first), within a budget of
//! simulated ticks. The result is one line of key presses from tick 0, a trial a person at
//! the keyboard could have played; only the search behind it branched.
//!
//! Why detours: the controller was tuned on the journal maze with 100 small robots. Here the
//! hexagon (circumradius 2) nearly fills the 4.6-wide openings, and the controller, planning
//! for a point object, steers into an opening before the hexagon fits under it, or pins the
//! hexagon on the floor where no robot gets below it to lift it. It then waits forever (or
//! cycles with its 1 s potential-field latch). A few seconds of one held key, mostly along
//! the plan's direction or 45° off it, gets it out; which ones, how long and from how far back
//! was measured on 129 stalls over N = 3..100 (`examples/keyboard_sweep.rs` runs the search).
//!
//! One robot (N = 1) is the exception: it is as wide as the hexagon, so once it has lifted the
//! hexagon through the right-hand opening it is right under it, in an opening with no room
//! beside it, and pushes it only up against the ceiling, never left along the middle corridor;
//! the search tries every detour and gives up within seconds. The original's 3,417 maze trials
//! have none with one robot either (some 7 were to be expected).
//!
//! Everything is simulated ticks and a fixed order of tries, so a call's result depends on the
//! game, variant, parameter and seed only.

use std::fmt;
use std::sync::atomic::{AtomicBool, Ordering};

use swarm_core::controller::autopilot::Autopilot;
use swarm_core::controller::bfs::{DistanceMap, OBSTACLE, UNREACHED};
use swarm_core::controller::config::ControllerConfig;
use swarm_core::controller::grid::{Grid, SIZE};
use swarm_core::controller::hybrid::SolvedPlanner;
use swarm_core::controller::keyboard::{KeyboardHands, KeyboardPilot, PlayError};
use swarm_core::game::{GameDefinition, ParameterValue, Scene, Shape};
use swarm_core::input::{ControlInput, InputLog, Keys};
use swarm_core::record::{Outcome, TrialRecord};
use swarm_core::sim::Simulation;
use swarm_core::verify::{verify, PlayedBy, Verdict};
use swarm_core::Vec2;

use swarm_core::trial_run::IDLE_TICKS_BEFORE_PAUSE;

/// How close the hexagon is to the goal: minus the planner grid's breadth-first distance to
/// the goal cell, interpolated between the centres of the free cells around it, so that it
/// grows smoothly as the hexagon moves along the maze (one unit per cell).
pub struct Progress {
    map: DistanceMap,
}

impl Progress {
    /// `None` if the scene has no goal.
    pub fn for_scene(scene: &Scene) -> Option<Self> {
        Grid::for_scene(scene).map(|g| Self {
            map: DistanceMap::solve(&g),
        })
    }

    pub fn at(&self, p: Vec2) -> f32 {
        let (fx, fy) = (p.x - 0.5, p.y - 0.5);
        // floor is exact everywhere (no platform maths involved).
        let (i0, j0) = (fx.floor() as i32, fy.floor() as i32);
        let (tx, ty) = (fx - i0 as f32, fy - j0 as f32);
        let corners = [
            (0, 0, (1.0 - tx) * (1.0 - ty)),
            (1, 0, tx * (1.0 - ty)),
            (0, 1, (1.0 - tx) * ty),
            (1, 1, tx * ty),
        ];
        let (mut sum, mut weight) = (0.0, 0.0);
        for (di, dj, w) in corners {
            let (i, j) = (i0 + di, j0 + dj);
            if !(0..SIZE as i32).contains(&i) || !(0..SIZE as i32).contains(&j) {
                continue;
            }
            let d = self.map.distance((i as usize, j as usize));
            if d != OBSTACLE && d != UNREACHED {
                sum += w * d as f32;
                weight += w;
            }
        }
        if weight > 0.0 {
            -sum / weight
        } else {
            f32::NEG_INFINITY
        }
    }
}

/// One detour: from the checkpoint `back` ticks before the best progress, hold for `hold`
/// ticks the key combination `turn` eighths of a turn (clockwise on the screen) from the
/// planner's direction for the hexagon, then, if `then_hold` is not zero, `then_turn` for
/// `then_hold` ticks, then let the autopilot play.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Detour {
    pub back: u32,
    pub hold: u32,
    pub turn: u8,
    pub then_hold: u32,
    pub then_turn: u8,
}

impl Detour {
    /// Ticks of held keys.
    pub fn held_ticks(&self) -> u32 {
        self.hold + self.then_hold
    }

    /// The turn held `t` ticks into the detour, while keys are held.
    fn turn_at(&self, t: u32) -> Option<u8> {
        if t < self.hold {
            Some(self.turn)
        } else if t < self.held_ticks() {
            Some(self.then_turn)
        } else {
            None
        }
    }
}

const fn d(back: u32, hold: u32, turn: u8) -> Detour {
    Detour {
        back,
        hold,
        turn,
        then_hold: 0,
        then_turn: 0,
    }
}

/// A detour of two held keys: `first` for `hold`, then `then` for `then_hold`.
const fn d2(back: u32, hold: u32, turn: u8, then_hold: u32, then_turn: u8) -> Detour {
    Detour {
        back,
        hold,
        turn,
        then_hold,
        then_turn,
    }
}

/// The detours in the order they are tried: first the few that between them got every one of
/// the 129 measured stalls going (each the one that got most of those the earlier ones did
/// not), then the rest by how many stalls they got going. Holding the plan's direction or the
/// next diagonal (turn 0 or 1) for 2 to 8 s from the best moment is most often enough; the
/// others back up first, or push sideways to lift the hexagon off a floor or out of a corner.
/// The two-key ones are for the swarm split in two around the hexagon, which one key cannot
/// undo (it moves both halves alike): first a quarter turn (the half beside the hexagon goes
/// on through the opening, out of its way, while the other is held against a wall), or back
/// (both regroup behind it), then along the plan.
pub const DETOURS: [Detour; 34] = [
    d(0, 480, 1),
    d(300, 120, 3),
    d(0, 120, 0),
    d(0, 240, 4),
    d(300, 480, 1),
    d(1500, 480, 6),
    d(300, 480, 0),
    d(300, 480, 6),
    d2(0, 240, 2, 480, 0),
    d2(0, 240, 6, 480, 0),
    d2(0, 240, 4, 480, 0),
    d(0, 240, 2),
    d(0, 480, 3),
    d(300, 240, 1),
    d(600, 480, 3),
    d(0, 480, 0),
    d(0, 240, 1),
    d(0, 240, 0),
    d(0, 480, 7),
    d2(300, 240, 2, 480, 0),
    d2(300, 240, 6, 480, 0),
    d2(300, 240, 4, 480, 0),
    d(0, 120, 1),
    d(600, 480, 1),
    d(0, 480, 4),
    d(0, 240, 7),
    d(300, 480, 4),
    d(300, 240, 3),
    d(600, 120, 2),
    d(300, 60, 3),
    // Last, starting over: held from the start, down (the swarm under the hexagon first, as
    // people start), up-right or down-right, the rest of the game is another.
    d(FROM_START, 240, 2),
    d(FROM_START, 480, 2),
    d(FROM_START, 240, 7),
    d(FROM_START, 120, 1),
];

/// A detour's `back` that starts it at the first tick.
pub const FROM_START: u32 = u32::MAX;

/// The key combinations around the compass, clockwise on the screen (+y is down) from +x.
const RING: [u8; 8] = [
    Keys::RIGHT,
    Keys::DOWN | Keys::RIGHT,
    Keys::DOWN,
    Keys::DOWN | Keys::LEFT,
    Keys::LEFT,
    Keys::UP | Keys::LEFT,
    Keys::UP,
    Keys::UP | Keys::RIGHT,
];

/// The keys `turn` eighths of a turn from `direction`, which is snapped to the nearest of the
/// eight by its signs (the planners' directions are those eight, or zero, read as +x).
fn keys_toward(direction: Vec2, turn: u8) -> Keys {
    let sign = |v: f32| (v > 0.0) as i32 - (v < 0.0) as i32;
    let base = match (sign(direction.x), sign(direction.y)) {
        (1, 0) | (0, 0) => 0,
        (1, 1) => 1,
        (0, 1) => 2,
        (-1, 1) => 3,
        (-1, 0) => 4,
        (-1, -1) => 5,
        (0, -1) => 6,
        _ => 7,
    };
    Keys(RING[(base + turn as usize) % RING.len()])
}

/// How long things may take, in simulated ticks.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Limits {
    /// The line has stalled when its best progress has not grown by a quarter cell for this long.
    pub stall_ticks: u32,
    /// After its held keys, a detour has this long to get a cell further than ever.
    pub window_ticks: u32,
    /// Detours tried at one stall before going back to the stall before.
    pub detours_per_stall: usize,
    /// Ticks simulated in all, lines and detours together; the search gives up beyond.
    pub budget_ticks: u64,
    /// The game's limit: the won line must end by then.
    pub max_ticks: u32,
}

impl Limits {
    /// The limits for a game of `max_ticks` with `robots` robots: a budget of about 30 s on
    /// one core of the development machine, where a tick costs about 6 µs with a few robots,
    /// 70 µs with 100 and 0.5 to 0.8 ms with 500 (densely packed, they touch a lot), times
    /// `budget_scale`.
    pub fn for_game(max_ticks: u32, robots: usize, budget_scale: f64) -> Self {
        let budget = 32_000_000.0 / (robots as f64 + 7.0) * budget_scale;
        Self {
            stall_ticks: 900,
            window_ticks: 900,
            detours_per_stall: DETOURS.len(),
            budget_ticks: budget as u64,
            max_ticks,
        }
    }
}

/// What the search found.
#[derive(Clone, Debug)]
pub struct Found {
    /// The won line's input (keys only) and ticks; `None` if it gave up.
    pub won: Option<(InputLog, u32)>,
    /// The furthest the hexagon got on any line (see [`Progress`]), and where that was.
    pub progress: f32,
    pub object: Vec2,
    pub simulated_ticks: u64,
    pub detours_tried: u32,
    /// Detours on the won line.
    pub detours_kept: u32,
    pub gave_up: Option<GaveUp>,
}

/// Why a search ended without a win.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GaveUp {
    /// Every detour of every stall was tried.
    Exhausted,
    /// The budget of simulated ticks ran out.
    Budget,
}

/// A trial in progress: the simulation, the keyboard autopilot and the keys so far.
#[derive(Clone)]
struct Line {
    sim: Simulation,
    pilot: KeyboardPilot,
    input: InputLog,
    detours: u32,
}

impl Line {
    /// One tick with the autopilot's keys, or `held`. Returns whether it won.
    fn step(&mut self, held: Option<Keys>) -> bool {
        let keys = match held {
            Some(k) => {
                self.pilot.hold(k);
                k
            }
            None => self.pilot.keys(),
        };
        let input = ControlInput::keys(keys.0);
        self.input.push(input);
        if self.sim.step(input) {
            return true;
        }
        self.pilot.observe(&self.sim);
        false
    }

    fn object(&self) -> Vec2 {
        self.sim.workpiece_pose(0).0
    }

    /// Whether most robots have got ahead of the hexagon (by more than `AHEAD` cells): then
    /// they are past it, through a gap beside it, and no longer push it; such a line is not
    /// counted as getting further, however far the hexagon is.
    fn swarm_ahead(&self, progress: &Progress, object: f32) -> bool {
        let n = self.sim.robot_count();
        let ahead = (0..n)
            .filter(|&i| progress.at(self.sim.robot_position(i)) > object + AHEAD)
            .count();
        2 * ahead > n
    }

    /// The planner's direction for the hexagon at the last decision.
    fn forward(&self) -> Vec2 {
        self.pilot.autopilot().decision().map_or(Vec2::ZERO, |d| d.forward)
    }
}

/// How many cells beyond the hexagon a robot must be to count as ahead of it.
const AHEAD: f32 = 2.0;

/// Checkpoints are taken this often along a line, so a detour starts at most this much
/// earlier than asked.
const CHECKPOINT_TICKS: u32 = 60;

/// A stall: the line's checkpoints around it, its best progress and when, and the next
/// detour to try.
struct Stall {
    checkpoints: Vec<Line>,
    best: f32,
    best_tick: u32,
    next: usize,
}

/// The running search: its counters, the budget, and the furthest the hexagon got.
struct Search<'a> {
    progress: &'a Progress,
    limits: Limits,
    /// Set when the result is no longer wanted (another plan won): stop as if over budget.
    cancel: &'a AtomicBool,
    simulated: u64,
    tried: u32,
    furthest: (f32, Vec2),
}

impl Search<'_> {
    fn over_budget(&self) -> bool {
        self.simulated >= self.limits.budget_ticks || self.cancel.load(Ordering::Relaxed)
    }

    fn note(&mut self, line: &Line, p: f32) {
        if p > self.furthest.0 {
            self.furthest = (p, line.object());
        }
    }

    /// Plays `line` with the autopilot, keeping checkpoints in `checkpoints` (only as far back
    /// as a detour can reach), until it wins (`true`) or stalls, hits the game's limit or the
    /// budget (`false`). `best` and `best_tick` follow its progress.
    fn follow(&mut self, line: &mut Line, checkpoints: &mut Vec<Line>, best: &mut f32, best_tick: &mut u32) -> bool {
        let reach = DETOURS
            .iter()
            .map(|d| d.back)
            .filter(|b| *b != FROM_START)
            .max()
            .unwrap_or(0)
            + self.limits.stall_ticks
            + CHECKPOINT_TICKS;
        loop {
            if line.sim.tick() >= self.limits.max_ticks || self.over_budget() {
                return false;
            }
            self.simulated += 1;
            if line.step(None) {
                return true;
            }
            let tick = line.sim.tick();
            let p = self.progress.at(line.object());
            if p > *best + 0.25 && !line.swarm_ahead(self.progress, p) {
                *best = p;
                *best_tick = tick;
                self.note(line, p);
            }
            if tick.is_multiple_of(CHECKPOINT_TICKS) {
                // The first one stays for the detours from the start.
                checkpoints.retain(|c| c.sim.tick() == 0 || c.sim.tick() + reach >= tick);
                checkpoints.push(line.clone());
            }
            if tick - *best_tick >= self.limits.stall_ticks {
                return false;
            }
        }
    }

    /// Tries `detour` from the latest checkpoint at or before `best_tick − back`. If it wins
    /// or gets a cell beyond the stall's best: the line it gives and that line's checkpoints
    /// (the stall's up to where the detour left, then its own).
    fn detour(&mut self, stall: &Stall, detour: Detour) -> Option<(Line, Vec<Line>)> {
        let target = stall.best_tick.saturating_sub(detour.back);
        let start = stall
            .checkpoints
            .iter()
            .rev()
            .find(|c| c.sim.tick() <= target)
            .or(stall.checkpoints.first())?;
        let mut line = start.clone();
        line.detours += 1;
        self.tried += 1;
        let forward = line.forward();
        let from = line.sim.tick();
        let mut own = vec![];
        while line.sim.tick() - from < detour.held_ticks() + self.limits.window_ticks {
            if line.sim.tick() >= self.limits.max_ticks || self.over_budget() {
                return None;
            }
            self.simulated += 1;
            let held = detour
                .turn_at(line.sim.tick() - from)
                .map(|turn| keys_toward(forward, turn));
            let won = line.step(held);
            if line.sim.tick().is_multiple_of(CHECKPOINT_TICKS) {
                own.push(line.clone());
            }
            let p = self.progress.at(line.object());
            let further = p > stall.best + 1.0 && !line.swarm_ahead(self.progress, p);
            if further {
                self.note(&line, p);
            }
            if won || further {
                let mut checkpoints: Vec<Line> = stall
                    .checkpoints
                    .iter()
                    .filter(|c| c.sim.tick() <= from)
                    .cloned()
                    .collect();
                checkpoints.extend(own);
                return Some((line, checkpoints));
            }
        }
        None
    }
}

/// Searches for a won line from `start` (a fresh simulation of the trial's scene) with
/// `pilot` at the keys, until it wins, gives up, or `cancel` is set (then it gives up as over
/// budget).
pub fn search(
    start: Simulation,
    pilot: KeyboardPilot,
    progress: &Progress,
    limits: Limits,
    cancel: &AtomicBool,
) -> Found {
    let mut s = Search {
        progress,
        limits,
        cancel,
        simulated: 0,
        tried: 0,
        furthest: (f32::NEG_INFINITY, Vec2::ZERO),
    };
    let mut line = Line {
        sim: start,
        pilot,
        input: InputLog::new(),
        detours: 0,
    };
    // A decision on the start before the first tick: a trial on the page begins with its
    // first key, so the log must not begin with nothing held.
    line.pilot.observe(&line.sim);
    let mut checkpoints = vec![line.clone()];
    let mut best = progress.at(line.object());
    let mut best_tick = 0;
    s.note(&line, best);
    let mut stalls: Vec<Stall> = vec![];
    let won_line = 'search: loop {
        if s.follow(&mut line, &mut checkpoints, &mut best, &mut best_tick) {
            break 'search Some(line);
        }
        if s.over_budget() {
            break 'search None;
        }
        stalls.push(Stall {
            checkpoints: std::mem::take(&mut checkpoints),
            best,
            best_tick,
            next: 0,
        });
        // The next detour of the latest stall that has one left; a stall without any is
        // dropped and the one before it tried again.
        loop {
            let Some(stall) = stalls.last_mut() else {
                break 'search None;
            };
            if stall.next >= limits.detours_per_stall.min(DETOURS.len()) {
                stalls.pop();
                continue;
            }
            let detour = DETOURS[stall.next];
            stall.next += 1;
            let stall = stalls.last().expect("just looked at");
            match s.detour(stall, detour) {
                Some((kept, after)) => {
                    if kept.sim.is_won() {
                        break 'search Some(kept);
                    }
                    checkpoints = after;
                    best = progress.at(kept.object());
                    best_tick = kept.sim.tick();
                    line = kept;
                    break;
                }
                None if s.over_budget() => break 'search None,
                None => {}
            }
        }
    };
    let gave_up = match &won_line {
        Some(_) => None,
        None if s.over_budget() => Some(GaveUp::Budget),
        None => Some(GaveUp::Exhausted),
    };
    Found {
        detours_kept: won_line.as_ref().map_or(0, |l| l.detours),
        won: won_line.map(|l| (l.input, l.sim.tick())),
        progress: s.furthest.0,
        object: s.furthest.1,
        simulated_ticks: s.simulated,
        detours_tried: s.tried,
        gave_up,
    }
}

/// Which plan the autopilot follows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Plan {
    /// The controller's own: value iteration on the maze's cells, for a point object.
    AsCoded,
    /// Value iteration on the maze with the bars lengthened by the hexagon's half width, so the
    /// plan turns into an opening only where the hexagon's centre fits through it; and the
    /// corners below the openings that variance mode packs the swarm into moved in from the
    /// side walls (see [`pilot_for`]).
    ForTheHexagon,
}

/// The keyboard autopilot on `scene` following `plan`; `None` unless the scene is an S-maze
/// played with keys.
pub fn pilot_for(scene: &Scene, config: ControllerConfig, plan: Plan) -> Option<KeyboardPilot> {
    let pilot = KeyboardPilot::for_scene(scene, config)?;
    if plan == Plan::AsCoded {
        return Some(pilot);
    }
    let half_width = scene.workpieces.first().map_or(0.0, |w| shape_half_width(&w.shape));
    let mut planned = scene.clone();
    for wall in &mut planned.walls {
        // The bars (and the frame's top and bottom, which it does not change) are the walls
        // wider than high.
        if wall.half.x > wall.half.y {
            wall.half.x += half_width;
        }
    }
    let mut config = pilot.autopilot().config().clone();
    // The corners the swarm is packed into below the two openings (bottom right, middle left),
    // moved away from the side walls by the hexagon's width: packed into the wall's corner,
    // the swarm slips up between the hexagon and the wall instead of lifting it.
    config.layout.corners[1].x -= 2.0 * half_width;
    config.layout.corners[3].x += 2.0 * half_width;
    let planner = SolvedPlanner::for_scene(&planned, &config)?;
    let hands = KeyboardHands::for_scene(scene)?;
    Some(KeyboardPilot::new(Autopilot::with_planner(config, planner), hands))
}

/// Half the width of a shape at rest (its largest |x|).
fn shape_half_width(shape: &Shape) -> f32 {
    match shape {
        Shape::Circle { radius } => *radius,
        Shape::Rect { half } => half.x,
        Shape::Polygon { vertices } => vertices.iter().map(|v| v.x.abs()).fold(0.0, f32::max),
        Shape::Compound { parts } => parts.iter().flatten().map(|v| v.x.abs()).fold(0.0, f32::max),
    }
}

/// Why [`keyboard_win`] has no won record.
#[derive(Debug)]
pub enum NoWin {
    Play(PlayError),
    /// The search gave up: how far it got.
    NotWon(Found),
    /// The won line did not verify (a bug: the search and the replay disagree).
    NotVerified(String),
    /// The won line is not one the page can play: why (see [`playable_on_the_page`]).
    NotPlayable(String),
}

impl fmt::Display for NoWin {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Play(e) => e.fmt(f),
            Self::NotWon(found) => write!(
                f,
                "no win found ({}): the hexagon got furthest to ({:.2}, {:.2}), {:.1} cells from the goal, \
                 after {} detours and {} simulated ticks",
                match found.gave_up {
                    Some(GaveUp::Budget) => "the budget of simulated ticks ran out",
                    _ => "every detour of every stall was tried",
                },
                found.object.x,
                found.object.y,
                -found.progress,
                found.detours_tried,
                found.simulated_ticks
            ),
            Self::NotVerified(why) => write!(f, "the won log does not verify: {why}"),
            Self::NotPlayable(why) => write!(f, "the won log cannot be played on the page: {why}"),
        }
    }
}

/// A won trial found by [`keyboard_win`]: the record, the search that found it and the plan
/// it followed.
#[derive(Clone, Debug)]
pub struct Win {
    pub record: TrialRecord,
    pub found: Found,
    pub plan: Plan,
    /// Ticks simulated by the searches with the plans before this one, which did not win.
    pub simulated_before: u64,
}

/// A won trial of `game` with this variant, parameter and seed, played with keys only by the
/// persistent keyboard autopilot (the controller `config`), verified by replay. Each plan is
/// searched with the whole budget ([`Limits::for_game`], times `budget_scale`: 1 keeps a
/// call within about 35 s; on 2026-12-14 it won 17 of N = 1, 3, 5, …, 430, 470, 500 with
/// seed 1, not 1, 250 and 430: `keyboard_sweep`; 2 wins more near N = 500 in about a
/// minute), all at once on threads of their own
/// (the machines this runs on have two cores): the controller's runs are chaotic, so a trial
/// that fails with one plan often wins with the other. The first plan in `plans` that wins
/// is taken, whichever finishes first, so the result does not depend on timing; the searches
/// after it are then stopped.
pub fn keyboard_win(
    game: &GameDefinition,
    variant: Option<&str>,
    parameter: &ParameterValue,
    seed: u64,
    config: ControllerConfig,
    plans: &[Plan],
    budget_scale: f64,
) -> Result<Win, NoWin> {
    let scene = game
        .scene(parameter, variant, seed)
        .map_err(|e| NoWin::Play(PlayError::Game(e)))?;
    let no_autopilot = || NoWin::Play(PlayError::NoAutopilot(game.name));
    let progress = Progress::for_scene(&scene).ok_or_else(no_autopilot)?;
    let limits = Limits::for_game(game.max_ticks, scene.robots.len(), budget_scale);
    let pilots: Vec<KeyboardPilot> = plans
        .iter()
        .map(|&plan| pilot_for(&scene, config.clone(), plan))
        .collect::<Option<_>>()
        .ok_or_else(no_autopilot)?;
    let cancel: Vec<AtomicBool> = plans.iter().map(|_| AtomicBool::new(false)).collect();
    let (won, failed) = std::thread::scope(|threads| {
        let searches: Vec<_> = pilots
            .into_iter()
            .zip(&cancel)
            .map(|(pilot, cancel)| {
                let (scene, progress) = (scene.clone(), &progress);
                threads.spawn(move || search(Simulation::new(scene, seed), pilot, progress, limits, cancel))
            })
            .collect();
        let mut failed: Vec<Found> = vec![];
        for (i, handle) in searches.into_iter().enumerate() {
            let found = handle.join().expect("a search does not panic");
            if found.won.is_some() {
                for later in &cancel[i + 1..] {
                    later.store(true, Ordering::Relaxed);
                }
                return (Some((plans[i], found)), failed);
            }
            failed.push(found);
        }
        (None, failed)
    });
    let Some((plan, found)) = won else {
        return Err(failed
            .into_iter()
            .max_by(|a, b| a.progress.total_cmp(&b.progress))
            .map_or_else(no_autopilot, NoWin::NotWon));
    };
    let (input, ticks) = found.won.clone().expect("a won search");
    let record = TrialRecord {
        game: game.name.to_owned(),
        variant: variant.map(str::to_owned),
        parameter: parameter.clone(),
        seed,
        input,
        outcome: Outcome::Won,
        completion_ticks: ticks,
        end_reason: None,
    };
    playable_on_the_page(&record.input).map_err(NoWin::NotPlayable)?;
    match verify(&record, PlayedBy::Person) {
        Ok(Verdict::Verified) => Ok(Win {
            record,
            found,
            plan,
            simulated_before: failed.iter().map(|f| f.simulated_ticks).sum(),
        }),
        Ok(Verdict::Rejected(m)) => Err(NoWin::NotVerified(m.to_string())),
        Err(e) => Err(NoWin::NotVerified(e.to_string())),
    }
}

/// Whether the page's trial would play `input` as it is: the page starts a trial with its
/// first direction key (so the first tick holds one) and pauses after
/// [`IDLE_TICKS_BEFORE_PAUSE`] ticks in a row without input (so no stretch may be as long).
pub fn playable_on_the_page(input: &InputLog) -> Result<(), String> {
    let runs = input.runs();
    if runs.first().is_none_or(|r| r.k.0 == 0) {
        return Err("its first tick holds no key; the page starts a trial with the first key".into());
    }
    let mut idle = 0u64;
    for run in runs {
        idle = if run.k.0 == 0 { idle + u64::from(run.n) } else { 0 };
        if idle >= u64::from(IDLE_TICKS_BEFORE_PAUSE) {
            return Err(format!(
                "{idle} ticks in a row hold no key; the page pauses after {IDLE_TICKS_BEFORE_PAUSE}"
            ));
        }
    }
    Ok(())
}
