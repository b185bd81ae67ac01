//! The automatic controller with only a keyboard player's hands: each tick the autopilot
//! decides its control vector u as it does for its own trials, and the arrow keys are held
//! whose control vector (the scene's keyboard model, ramps included) comes closest to it.
//! The log is then keys only, a trial a person at the keyboard could have played, so a
//! browser test can replay it through real key events, and its record is an ordinary
//! keyboard trial (no `u` runs).
//!
//! Closest is judged on the model's real output this tick, not on the keys' final
//! direction: a key just pressed gives 1/ramp of its force, so holding a diagonal a few
//! ticks and then one arrow again (or nothing) averages to the directions and magnitudes in
//! between. No second controller: the decisions are [`Autopilot`]'s.
//!
//! [`KeyboardPilot`] is the autopilot with its hands, cloneable so a search can try other
//! keys from the same moment; [`run`] plays one trial with it. On the "Varying number" maze a
//! single run often stalls where the hexagon barely fits (the controller was tuned on the
//! journal maze); the browser tests' tool, `swarm_tests::keyboard_search`, gets it past those.

use std::fmt;

use crate::game::{GameDefinition, GameError, InputModel, ParameterValue, Scene};
use crate::input::{ControlInput, KeyboardModel, Keys};
use crate::sim::Simulation;
use crate::trial_run::{End, State, TrialRules, TrialRun};
use crate::Vec2;

use super::ai_trial::{AiOutcome, AiTrial};
use super::autopilot::Autopilot;
use super::config::ControllerConfig;
use super::hybrid::DecisionMode;
use super::world::PUSH_FORCE;

/// The key sets worth holding: none, the four arrows, the four diagonals. Opposite arrows
/// together cancel or let the newer one win, which one of these already gives.
pub(crate) const CHOICES: [u8; 9] = [
    0,
    Keys::LEFT,
    Keys::RIGHT,
    Keys::UP,
    Keys::DOWN,
    Keys::UP | Keys::LEFT,
    Keys::UP | Keys::RIGHT,
    Keys::DOWN | Keys::LEFT,
    Keys::DOWN | Keys::RIGHT,
];

/// The hands on the keys: a copy of the simulation's keyboard model, fed the same keys, so
/// each candidate's output this tick is known before it is pressed.
#[derive(Clone, Debug)]
pub struct KeyboardHands {
    model: KeyboardModel,
    held: Keys,
}

impl KeyboardHands {
    pub fn new(ramp_ticks: u32) -> Self {
        Self {
            model: KeyboardModel::new(ramp_ticks),
            held: Keys::none(),
        }
    }

    /// Hands for `scene`'s keyboard; `None` when the scene is not played with keys.
    pub fn for_scene(scene: &Scene) -> Option<Self> {
        match scene.input {
            InputModel::Keyboard { ramp_ticks } => Some(Self::new(ramp_ticks)),
            InputModel::Mouse { .. } => None,
        }
    }

    /// The keys to hold this tick for the wanted control vector `want` (full-force units),
    /// and the model advanced by them. `want` is first cut to length 1, all a keyboard
    /// gives, so a longer u asks for its direction at full force. Ties go to the keys
    /// already held (no needless key events), then to the earlier choice (none first).
    pub fn press(&mut self, want: Vec2) -> Keys {
        let target = clamp_length(want, 1.0);
        let mut best: Option<(f32, Keys, KeyboardModel)> = None;
        let held_first = std::iter::once(self.held.0).chain(CHOICES.into_iter().filter(|k| *k != self.held.0));
        for bits in held_first {
            let mut model = self.model.clone();
            let error = (model.control(Keys(bits)) - target).length_squared();
            if best.as_ref().is_none_or(|(e, _, _)| error < *e) {
                best = Some((error, Keys(bits), model));
            }
        }
        let (_, keys, model) = best.expect("there are choices");
        self.model = model;
        self.held = keys;
        keys
    }

    /// Holds `keys` chosen by someone else this tick, so the copy of the model stays the
    /// simulation's.
    pub fn hold(&mut self, keys: Keys) {
        self.model.control(keys);
        self.held = keys;
    }
}

/// `v` shortened to at most `max` (libm's square root: deterministic on every target).
fn clamp_length(v: Vec2, max: f32) -> Vec2 {
    let len = libm::sqrtf(v.length_squared());
    if len > max {
        v * (max / len)
    } else {
        v
    }
}

/// The autopilot with keyboard hands: what a trial of it carries from tick to tick, and what
/// a search clones to try another way from the same moment.
#[derive(Clone, Debug)]
pub struct KeyboardPilot {
    pilot: Autopilot,
    hands: KeyboardHands,
}

impl KeyboardPilot {
    pub fn new(pilot: Autopilot, hands: KeyboardHands) -> Self {
        Self { pilot, hands }
    }

    /// The autopilot of [`Autopilot::for_scene`] on `scene`'s keyboard; `None` unless the
    /// scene is an S-maze played with keys.
    pub fn for_scene(scene: &Scene, config: ControllerConfig) -> Option<Self> {
        Some(Self::new(
            Autopilot::for_scene(scene, config)?,
            KeyboardHands::for_scene(scene)?,
        ))
    }

    /// The keys for this tick: the nearest to the last decision's u (nothing before the
    /// first decision; [`run`] has it decide on the start before the first tick, as a person
    /// looks before pressing, because a trial on the page starts with its first key).
    pub fn keys(&mut self) -> Keys {
        let want = self.pilot.decision().map_or(Vec2::ZERO, |d| d.u / PUSH_FORCE);
        self.hands.press(want)
    }

    /// Holds `keys` this tick instead (a search's detour); the autopilot keeps observing.
    pub fn hold(&mut self, keys: Keys) {
        self.hands.hold(keys);
    }

    /// Reads the simulation after a tick and decides; the decision's mode.
    pub fn observe(&mut self, sim: &Simulation) -> DecisionMode {
        self.pilot.observe(sim).mode
    }

    pub fn autopilot(&self) -> &Autopilot {
        &self.pilot
    }
}

/// A trial of `pilot` on `scene` with noise seed `seed`, until the win, the controller's NaN
/// guard (it has no u to aim for: `Failed`) or `timeout_ticks`, each tick the core's
/// [`TrialRun`] under the controller's rules. The tick order is
/// [`super::ai_trial::AiRun`]'s: input, log, step, win test, observe, so the keys follow the
/// decision of the tick before, the controller's usual latency; the first tick's keys follow
/// a decision on the start, so the log begins with a key as a trial on the page does.
pub fn run(scene: Scene, mut pilot: KeyboardPilot, seed: u64, timeout_ticks: u32) -> AiTrial {
    let mut run = TrialRun::new(Simulation::new(scene, seed), TrialRules::for_controller(timeout_ticks));
    let mut mode_ticks = [0u32; 4];
    pilot.observe(run.sim());
    let outcome = loop {
        if run.end() == Some(End::TimeLimit) {
            break AiOutcome::Timeout;
        }
        let state = run.step(ControlInput::keys(pilot.keys().0));
        if state == State::Ended(End::Won) {
            break AiOutcome::Delivered;
        }
        match pilot.observe(run.sim()) {
            DecisionMode::Push => mode_ticks[0] += 1,
            DecisionMode::Variance => mode_ticks[1] += 1,
            DecisionMode::Regather => mode_ticks[2] += 1,
            DecisionMode::Stuck => mode_ticks[3] += 1,
            DecisionMode::Failed => {
                run.stop();
                break AiOutcome::Failed;
            }
        }
    };
    let [push_ticks, variance_ticks, regather_ticks, stuck_ticks] = mode_ticks;
    AiTrial {
        outcome,
        ticks: run.tick(),
        push_ticks,
        variance_ticks,
        regather_ticks,
        stuck_ticks,
        input: run.log().clone(),
        final_hash: run.sim().state_hash(),
    }
}

/// Why a keyboard trial of a game could not start.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum PlayError {
    Game(GameError),
    /// The game is not an S-maze with an object (the autopilot has nothing to plan on) or
    /// is not played with keys.
    NoAutopilot(&'static str),
}

impl fmt::Display for PlayError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Game(e) => e.fmt(f),
            Self::NoAutopilot(game) => write!(
                f,
                "{game} is not an S-maze played with the arrow keys; the keyboard autopilot cannot play it"
            ),
        }
    }
}

impl std::error::Error for PlayError {}

/// The scene of `game` with this variant, parameter and seed (the world a record of them
/// rebuilds) and the keyboard autopilot on it, driven by the controller `config` (its world
/// settings are not used: the game's scene is the world).
pub fn for_game(
    game: &GameDefinition,
    variant: Option<&str>,
    parameter: &ParameterValue,
    seed: u64,
    config: ControllerConfig,
) -> Result<(Scene, KeyboardPilot), PlayError> {
    let scene = game.scene(parameter, variant, seed).map_err(PlayError::Game)?;
    let pilot = KeyboardPilot::for_scene(&scene, config).ok_or(PlayError::NoAutopilot(game.name))?;
    Ok((scene, pilot))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_steady_wish_holds_its_keys_without_chattering() {
        let mut hands = KeyboardHands::new(12);
        let right: Vec<u8> = (0..30).map(|_| hands.press(Vec2::new(1.3, 0.0)).0).collect();
        assert!(right.iter().all(|k| *k == Keys::RIGHT), "{right:?}");
        let mut hands = KeyboardHands::new(12);
        let diagonal = Vec2::new(-1.0, 1.0);
        assert!((0..30).all(|_| hands.press(diagonal).0 == Keys::DOWN | Keys::LEFT));
    }

    #[test]
    fn nothing_is_pressed_for_a_wish_near_zero() {
        let mut hands = KeyboardHands::new(12);
        assert_eq!(hands.press(Vec2::new(0.01, -0.02)), Keys::none());
        assert_eq!(hands.press(Vec2::ZERO), Keys::none());
    }

    #[test]
    fn an_in_between_direction_averages_out_over_the_ramp() {
        // 15° below +x: neither an arrow nor a diagonal; the mean of the model's output over
        // a second must point close to it.
        let want = Vec2::new(0.966, 0.259);
        let mut hands = KeyboardHands::new(12);
        let mut mirror = KeyboardModel::new(12);
        let mut sum = Vec2::ZERO;
        for _ in 0..60 {
            sum += mirror.control(hands.press(want));
        }
        let mean = sum / 60.0;
        let angle = libm::atan2f(mean.y, mean.x).to_degrees();
        assert!((angle - 15.0).abs() < 4.0, "mean {mean:?}, {angle}°");
        assert!(mean.length() > 0.7, "mostly at full force: {mean:?}");
    }
}
