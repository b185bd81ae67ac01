//! 200 honest trial records made the way the browser makes them, for the test that what the
//! wasm build plays verifies natively (`tests/honest_trials.rs`,
//! `tests/fixtures/honest-wasm-trials.json`).
//!
//! Each player trial is one of the six games, round-robin over the games, then over their
//! variants and parameter levels, on a seed derived from its index. A deterministic
//! pseudo-random player (integer arithmetic only, so every target makes the same choices)
//! holds a key combination, or presses, drags and releases the pointer in the mouse games,
//! for a random number of ticks, and rests between; in "Robot positioning" the player
//! mostly steers the first robot toward its goal, so the one-robot trials are often won.
//! The trial is stepped and ended by the core's `TrialRun` under people's rules, as the
//! client's `Trial` steps it (client/src/trial.rs): won on the tick the win test fires,
//! abandoned at the game's length limit, paused after ten simulated seconds without input.
//! A pause ends with the player back (the next tick has input) or, once the player has
//! left, in an abandoned trial whose log ends with exactly those ten idle seconds: the
//! client submits a record at no other moment. Completion ticks are the simulation's tick
//! at the end, as in `Trial::record`.
//!
//! Every 25th trial is one of the automatic controller's (`controller::ai_trial`) on the
//! journal maze, set up as `/watch` sets it up (`client/src/watch/world.rs`) but with a
//! short timeout, so the direct-force input path is covered: abandoned at its timeout.
//!
//! Trials are short, so that verifying all 200 takes seconds: a player leaves after at most
//! [`MAX_ACTIVE_TICKS`] of play, less in the scenes with many bodies (the ten idle seconds
//! that follow cost as much to simulate as play), except the two [`MARATHON_ROUNDS`] of
//! "Robot positioning" with two robots, played to the 15-minute limit.

use swarm_core::controller::ai_trial;
use swarm_core::controller::autopilot::Autopilot;
use swarm_core::controller::config::Preset;
use swarm_core::game::{GameDefinition, InputModel, ParameterDomain, ParameterValue};
use swarm_core::games::{self, journal_maze, robot_positioning};
use swarm_core::input::{ControlInput, Keys, Pointer};
use swarm_core::record::TrialRecord;
use swarm_core::rng::MAX_SEED;
use swarm_core::sim::Simulation;
use swarm_core::trial_run::{End, State, TrialRules, TrialRun, IDLE_TICKS_BEFORE_PAUSE};

/// How many records [`honest_trials`] makes.
pub const TRIALS: usize = 200;
/// Every `AI_EVERY`-th record (index ≡ AI_EVERY − 1) is an automatic controller's.
pub const AI_EVERY: usize = 25;
/// Most ticks a player plays before leaving (the trial then ends after the idle pause).
pub const MAX_ACTIVE_TICKS: u32 = 900;
/// The rounds of "Robot positioning" whose player never stops until the game's 15-minute
/// limit, with [`MARATHON_ROBOTS`] robots (the level these rounds have anyway): 54,000
/// ticks, cheap with two robots, and two goals are not reached by chance.
pub const MARATHON_ROUNDS: [usize; 2] = [7, 20];
pub const MARATHON_ROBOTS: u32 = 2;
/// Timeouts of the automatic controller's short trials: from `AI_MIN_TICKS` up.
const AI_MIN_TICKS: u32 = 240;
const AI_SPREAD_TICKS: u32 = 240;

/// The honest records, in order: the same on every target.
pub fn honest_trials() -> Vec<TrialRecord> {
    let player_games = games::all();
    let mut played = 0usize;
    (0..TRIALS)
        .map(|index| {
            let mut rng = PlayerRng::new(index as u64);
            let seed = rng.next() & MAX_SEED;
            if index % AI_EVERY == AI_EVERY - 1 {
                ai_record(index / AI_EVERY, seed, &mut rng)
            } else {
                let game = player_games[played % player_games.len()];
                let round = played / player_games.len();
                played += 1;
                player_record(game, round, seed, &mut rng)
            }
        })
        .collect()
}

/// The `round`-th trial of `game`: its variants in turn, and its parameter levels spread
/// over the domain, a choice's every level in turn, an integer domain's by a golden-ratio
/// sequence squared (every part of the domain comes up, the low end most: the cheap end of
/// "Varying number", the winnable one of "Robot positioning").
fn player_record(game: &'static GameDefinition, round: usize, seed: u64, rng: &mut PlayerRng) -> TrialRecord {
    let variant = game.variants[round % game.variants.len()];
    let levels = game.domain.levels();
    let level = match game.domain {
        ParameterDomain::Choice(_) => round % levels.len(),
        ParameterDomain::Integer { .. } => {
            let u = u64::from((round as u32).wrapping_mul(0x9E37_79B9));
            ((((u * u) >> 32) * levels.len() as u64) >> 32) as usize
        }
    };
    let marathon = game.name == robot_positioning::GAME.name && MARATHON_ROUNDS.contains(&round);
    let parameter = if marathon {
        ParameterValue::Integer(MARATHON_ROBOTS)
    } else {
        levels[level].clone()
    };
    let sim = Simulation::for_trial(game, &parameter, Some(variant), seed).expect("a level of the domain");
    let mut player = Player::new(game, &sim, marathon, PlayerRng(rng.next()));
    // A heavy scene is played for less long, so the 200 trials verify in seconds.
    let bodies = (sim.scene().robots.len() + sim.scene().workpieces.len()) as u32;
    let active_ticks = if marathon {
        game.max_ticks
    } else {
        rng.between(30, (MAX_ACTIVE_TICKS * 40 / bodies.max(40)).max(60))
    };
    let mut run = TrialRun::new(sim, TrialRules::for_people(game));
    let end = loop {
        let input = if run.tick() < active_ticks {
            player.input(run.sim())
        } else {
            ControlInput::default()
        };
        match run.step(input) {
            State::Running => {}
            State::Ended(end) => break end,
            // Left: the pause runs out and the client abandons the trial.
            State::IdlePaused if run.tick() >= active_ticks => {
                run.leave();
                break End::Inactivity;
            }
            // Back: the key (or press) that ends the pause is the next tick's input.
            State::IdlePaused => {
                run.resume();
                player.resume();
            }
        }
    };
    let outcome = end.outcome();
    let (sim, log) = run.into_parts();
    TrialRecord {
        game: game.name.to_owned(),
        // The client always sends the variant it resolved.
        variant: Some(variant.to_owned()),
        parameter,
        seed,
        input: log,
        outcome,
        completion_ticks: sim.tick(),
        end_reason: None,
    }
}

/// The records as the fixture file holds them: one JSON record a line.
pub fn to_fixture(records: &[TrialRecord]) -> String {
    records
        .iter()
        .map(|r| serde_json::to_string(r).expect("a record serialises") + "\n")
        .collect()
}

/// The automatic controller on the journal maze, its presets, noise levels and shapes in
/// turn, stopped at a short timeout.
fn ai_record(round: usize, seed: u64, rng: &mut PlayerRng) -> TrialRecord {
    const NOISE: [u32; 4] = [journal_maze::DEFAULT_NOISE, 0, 15, 25];
    let game = &journal_maze::GAME;
    // The paper's five only: the fixture was recorded before ours existed.
    let preset = Preset::PAPER[round % Preset::PAPER.len()];
    let variant = game.variants[round % game.variants.len()];
    let parameter = ParameterValue::Integer(NOISE[round % NOISE.len()]);
    let scene = game
        .scene(&parameter, Some(variant), seed)
        .expect("a journal-maze world");
    let pilot = Autopilot::for_scene(&scene, preset.config()).expect("the journal maze is an S-maze");
    let timeout = AI_MIN_TICKS + rng.below(AI_SPREAD_TICKS);
    ai_trial::run(scene, pilot, seed, timeout).to_record(game, Some(variant), parameter, seed)
}

/// SplitMix64: the player's dice, integers only.
#[derive(Clone, Debug)]
struct PlayerRng(u64);

impl PlayerRng {
    fn new(index: u64) -> Self {
        Self(index.wrapping_mul(0xA076_1D64_78BD_642F) ^ 0x5357_4152_4D21)
    }

    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in 0..n (n ≥ 1), by multiply-shift of the high 32 bits.
    fn below(&mut self, n: u32) -> u32 {
        (((self.next() >> 32) * u64::from(n)) >> 32) as u32
    }

    /// Uniform in lo..=hi.
    fn between(&mut self, lo: u32, hi: u32) -> u32 {
        lo + self.below(hi - lo + 1)
    }

    /// True with probability `percent` / 100.
    fn chance(&mut self, percent: u32) -> bool {
        self.below(100) < percent
    }
}

/// Key combinations a player holds, common ones repeated: single keys, diagonals, now and
/// then two opposite keys or three keys at once.
const KEY_CHOICES: [u8; 16] = [
    Keys::LEFT,
    Keys::RIGHT,
    Keys::UP,
    Keys::DOWN,
    Keys::LEFT,
    Keys::RIGHT,
    Keys::UP,
    Keys::DOWN,
    Keys::UP | Keys::LEFT,
    Keys::UP | Keys::RIGHT,
    Keys::DOWN | Keys::LEFT,
    Keys::DOWN | Keys::RIGHT,
    Keys::LEFT | Keys::RIGHT,
    Keys::UP | Keys::DOWN,
    Keys::UP | Keys::LEFT | Keys::RIGHT,
    Keys::ALL,
];

/// What the player does with their hands.
#[derive(Clone, Copy, Debug)]
enum Hands {
    Keys(u8),
    /// Pointer held at `to` (or on its way there from `from`, one step a tick, for a drag).
    Pointer {
        from: Pointer,
        to: Pointer,
        steps: u32,
    },
    Idle,
}

/// The pseudo-random player of one trial.
struct Player {
    rng: PlayerRng,
    mouse: bool,
    /// Steers the first robot toward the first goal most of the time ("Robot positioning").
    seeker: bool,
    /// Never rests long enough for the pause.
    tireless: bool,
    hands: Hands,
    /// Ticks left of the current action, and how many of them have passed.
    left: u32,
    done: u32,
    /// Where the pointer was last held (a drag starts there).
    last_pointer: Pointer,
    /// The next input must not be idle (the first one, and the one that ends a pause).
    must_act: bool,
}

impl Player {
    /// A seeker in "Robot positioning", unless it is to play to the limit (`tireless`).
    fn new(game: &GameDefinition, sim: &Simulation, tireless: bool, rng: PlayerRng) -> Self {
        Self {
            mouse: matches!(sim.scene().input, InputModel::Mouse { .. }),
            seeker: game.name == robot_positioning::GAME.name && !tireless,
            tireless,
            rng,
            hands: Hands::Idle,
            left: 0,
            done: 0,
            last_pointer: Pointer(1000, 1000),
            must_act: true,
        }
    }

    fn resume(&mut self) {
        self.left = 0;
        self.must_act = true;
    }

    /// This tick's input.
    fn input(&mut self, sim: &Simulation) -> ControlInput {
        if self.left == 0 {
            self.choose(sim);
        }
        self.left -= 1;
        self.done += 1;
        match self.hands {
            Hands::Keys(k) => ControlInput::keys(k),
            Hands::Idle => ControlInput::default(),
            Hands::Pointer { from, to, steps } => {
                let lerp = |a: u16, b: u16| {
                    let t = self.done.min(steps) as i32;
                    (i32::from(a) + (i32::from(b) - i32::from(a)) * t / steps.max(1) as i32) as u16
                };
                let at = Pointer(lerp(from.0, to.0), lerp(from.1, to.1));
                self.last_pointer = at;
                ControlInput {
                    pointer: Some(at),
                    ..ControlInput::default()
                }
            }
        }
    }

    /// The next action and how long it lasts.
    fn choose(&mut self, sim: &Simulation) {
        self.done = 0;
        // A player steering toward a goal rests and strays less.
        let (rest_percent, seek_percent) = if self.seeker { (5, 95) } else { (15, 0) };
        let rest = !self.must_act && self.rng.chance(rest_percent);
        self.must_act = false;
        if rest {
            self.hands = Hands::Idle;
            // Now and then long enough for the pause (10 s) to interrupt it.
            self.left = if self.rng.chance(25) && !self.tireless {
                IDLE_TICKS_BEFORE_PAUSE + 60
            } else {
                self.rng.between(10, 300)
            };
            return;
        }
        if self.mouse {
            let to = Pointer(
                self.rng.below(Pointer::MAX as u32 + 1) as u16,
                self.rng.below(Pointer::MAX as u32 + 1) as u16,
            );
            // A press somewhere new, or now and then a drag from where the pointer was.
            let from = if self.rng.chance(70) { to } else { self.last_pointer };
            let steps = self.rng.between(5, 30);
            self.hands = Hands::Pointer { from, to, steps };
            self.left = self.rng.between(5, 180);
        } else if let Some(keys) = self
            .rng
            .chance(seek_percent)
            .then(|| toward_goal(sim))
            .filter(|k| *k != 0)
        {
            self.hands = Hands::Keys(keys);
            self.left = self.rng.between(2, 12);
        } else {
            self.hands = Hands::Keys(KEY_CHOICES[self.rng.below(KEY_CHOICES.len() as u32) as usize]);
            self.left = self.rng.between(5, 180);
        }
    }
}

/// Keys that move the first robot toward the first goal (a 0.05 dead band per axis, as the
/// fixture's one-robot planner, since removed); none when it is there.
fn toward_goal(sim: &Simulation) -> u8 {
    let d = sim.scene().goals[0].position - sim.robot_position(0);
    let mut keys = 0;
    if d.x.abs() > 0.05 {
        keys |= if d.x > 0.0 { Keys::RIGHT } else { Keys::LEFT };
    }
    if d.y.abs() > 0.05 {
        keys |= if d.y > 0.0 { Keys::DOWN } else { Keys::UP };
    }
    keys
}
