//! Control input: what the player does in one tick, the keyboard model that turns held keys
//! into one global control vector, and the run-length-encoded log of a whole trial.

use serde::{Deserialize, Serialize};

use crate::Vec2;

/// Held direction keys as a bit set (arrows and WASD map onto the same four bits).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(transparent)]
pub struct Keys(pub u8);

impl Keys {
    pub const LEFT: u8 = 1;
    pub const RIGHT: u8 = 2;
    pub const UP: u8 = 4;
    pub const DOWN: u8 = 8;
    /// Every bit a key set may carry; anything above is malformed input.
    pub const ALL: u8 = 15;

    pub fn none() -> Self {
        Self(0)
    }

    pub fn held(self, bit: u8) -> bool {
        self.0 & bit != 0
    }

    pub fn is_valid(self) -> bool {
        self.0 & !Self::ALL == 0
    }
}

/// Where the mouse button or finger is held, in hundredths of a world unit (0..=2000 on the
/// 20 × 20 field). Quantised so the log is compact, exact in JSON and the same on every
/// target: 0.01 units is a third of a pixel on the 600 px canvas.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Pointer(pub u16, pub u16);

impl Pointer {
    /// Largest coordinate: the far edge of the field.
    pub const MAX: u16 = 2000;

    /// The pointer at a world position, clamped to the field.
    pub fn at(world: Vec2) -> Self {
        let q = |v: f32| (v * 100.0).round().clamp(0.0, Self::MAX as f32) as u16;
        Self(q(world.x), q(world.y))
    }

    pub fn world(self) -> Vec2 {
        Vec2::new(self.0 as f32 / 100.0, self.1 as f32 / 100.0)
    }

    pub fn is_valid(self) -> bool {
        self.0 <= Self::MAX && self.1 <= Self::MAX
    }
}

/// A control vector given directly, as the automatic controller gives it, in ten-thousandths
/// of the robots' full force (10000 is what a held key gives at the end of its ramp).
/// Quantised for the same reasons as [`Pointer`]: exact in JSON, the same on every target.
/// The original applied the controller's force unclamped (|u| up to ≈ 1.4 of the push
/// force, docs/original.md C2.6), so it may exceed 1, up to [`Force::MAX`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Force(pub i32, pub i32);

impl Force {
    /// Units per full force.
    pub const UNIT: f32 = 10_000.0;
    /// Largest magnitude of a component: four times the full force.
    pub const MAX: i32 = 40_000;

    /// The quantised control vector nearest `u` (in full-force units), clamped per
    /// component to ±[`Force::MAX`]; NaN gives 0.
    pub fn of(u: Vec2) -> Self {
        let q = |v: f32| {
            let limit = Self::MAX as f32;
            if v.is_nan() {
                0
            } else {
                (v * Self::UNIT).round().clamp(-limit, limit) as i32
            }
        };
        Self(q(u.x), q(u.y))
    }

    pub fn vector(self) -> Vec2 {
        Vec2::new(self.0 as f32 / Self::UNIT, self.1 as f32 / Self::UNIT)
    }

    pub fn is_valid(self) -> bool {
        self.0.abs() <= Self::MAX && self.1.abs() <= Self::MAX
    }
}

/// Everything a player can do in one tick. Keyboard games use only `keys`; the pointer
/// (mouse or touch, for the mouse games) is `None` unless pressed; `force`, when present,
/// is the control vector itself and replaces what the keys or the pointer would give (the
/// automatic controller; the keys still advance the keyboard model's ramps, so a human who
/// takes over mid-trial ramps up from the tick their key went down).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ControlInput {
    pub keys: Keys,
    pub pointer: Option<Pointer>,
    pub force: Option<Force>,
}

impl ControlInput {
    pub fn keys(bits: u8) -> Self {
        Self {
            keys: Keys(bits),
            ..Self::default()
        }
    }

    pub fn pointer(at: Vec2) -> Self {
        Self {
            pointer: Some(Pointer::at(at)),
            ..Self::default()
        }
    }

    /// The control vector `u` (full-force units), quantised.
    pub fn force(u: Vec2) -> Self {
        Self {
            force: Some(Force::of(u)),
            ..Self::default()
        }
    }
}

/// The keyboard model of the original (docs/original.md P1.2): every held direction ramps linearly
/// from zero to full force over `ramp_ticks`, timed from the tick its key went down; pressing a
/// direction while its opposite is held makes the newer one win; a diagonal is normalised so it is
/// no faster than a straight push. The output is the control vector with |u| ≤ 1, +y down (the up
/// key gives −y).
#[derive(Clone, Debug)]
pub struct KeyboardModel {
    ramp_ticks: u32,
    tick: u32,
    /// Tick at which each direction (LEFT, RIGHT, UP, DOWN) went down, while it is held.
    pressed_at: [Option<u32>; 4],
}

impl KeyboardModel {
    /// `ramp_ticks == 0` means no ramp: full force from the first tick a key is held.
    pub fn new(ramp_ticks: u32) -> Self {
        Self {
            ramp_ticks,
            tick: 0,
            pressed_at: [None; 4],
        }
    }

    /// Advances one tick with the keys held during it, and returns the control vector.
    pub fn control(&mut self, keys: Keys) -> Vec2 {
        const BITS: [u8; 4] = [Keys::LEFT, Keys::RIGHT, Keys::UP, Keys::DOWN];
        for (slot, bit) in self.pressed_at.iter_mut().zip(BITS) {
            *slot = match (keys.held(bit), *slot) {
                (true, Some(t)) => Some(t),
                (true, None) => Some(self.tick),
                (false, _) => None,
            };
        }
        let [l, r, u, d] = self.pressed_at;
        let x = self.axis(l, r);
        let y = self.axis(u, d);
        self.tick += 1;
        let v = Vec2::new(x, y);
        let len2 = v.length_squared();
        // Diagonal normalisation of the original: normalizer = min(1, 1/|F|).
        if len2 > 1.0 {
            v / libm::sqrtf(len2)
        } else {
            v
        }
    }

    /// One axis: −ramp(negative key) or +ramp(positive key); if both are held, the more
    /// recently pressed one wins (the original cleared the opposite key on a press).
    fn axis(&self, negative: Option<u32>, positive: Option<u32>) -> f32 {
        match (negative, positive) {
            (Some(n), Some(p)) if n > p => -self.ramp(n),
            (Some(n), Some(p)) if p > n => self.ramp(p),
            (Some(_), Some(_)) => 0.0,
            (Some(n), None) => -self.ramp(n),
            (None, Some(p)) => self.ramp(p),
            (None, None) => 0.0,
        }
    }

    fn ramp(&self, since: u32) -> f32 {
        if self.ramp_ticks == 0 {
            return 1.0;
        }
        let held = self.tick - since + 1;
        (held as f32 / self.ramp_ticks as f32).min(1.0)
    }
}

/// One run of identical inputs: `n` consecutive ticks with keys `k` and, in the mouse
/// games, the pointer held at `p` (absent while the button is up); `u` is a control vector
/// given directly (the automatic controller's trials).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InputRun {
    pub n: u32,
    pub k: Keys,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub p: Option<Pointer>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub u: Option<Force>,
}

impl InputRun {
    /// A run of keys only.
    pub fn keys(n: u32, k: u8) -> Self {
        Self {
            n,
            k: Keys(k),
            p: None,
            u: None,
        }
    }

    pub fn input(&self) -> ControlInput {
        ControlInput {
            keys: self.k,
            pointer: self.p,
            force: self.u,
        }
    }
}

/// The input of a whole trial, one entry per simulated tick from the first input on,
/// run-length encoded: `[{"n":30,"k":4},{"n":12,"k":6}]` is 30 ticks of up, then 12 of
/// up+right; `{"n":5,"k":0,"p":[1000,930]}` is 5 ticks with the pointer held at (10, 9.3);
/// `{"n":1,"k":0,"u":[8000,-6000]}` is one tick of the control vector (0.8, −0.6).
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(transparent)]
pub struct InputLog {
    runs: Vec<InputRun>,
}

impl InputLog {
    pub fn new() -> Self {
        Self::default()
    }

    /// Appends one tick of input, extending the last run when it is the same.
    pub fn push(&mut self, input: ControlInput) {
        match self.runs.last_mut() {
            Some(run) if run.input() == input => run.n += 1,
            _ => self.runs.push(InputRun {
                n: 1,
                k: input.keys,
                p: input.pointer,
                u: input.force,
            }),
        }
    }

    /// Builds a log from runs as given (for tests and scripted players).
    pub fn from_runs(runs: Vec<InputRun>) -> Self {
        Self { runs }
    }

    pub fn runs(&self) -> &[InputRun] {
        &self.runs
    }

    /// Total number of ticks the log covers (saturating, so a hostile log cannot overflow).
    pub fn ticks(&self) -> u64 {
        self.runs.iter().map(|r| u64::from(r.n)).sum()
    }

    /// The inputs tick by tick.
    pub fn iter(&self) -> impl Iterator<Item = ControlInput> + '_ {
        self.runs
            .iter()
            .flat_map(|r| std::iter::repeat_n(r.input(), r.n as usize))
    }

    /// The log's first `ticks` ticks (all of it if it is shorter): a trial cut short.
    pub fn first(&self, ticks: u64) -> Self {
        let mut left = ticks;
        let runs = self
            .runs
            .iter()
            .map_while(|r| {
                let n = u64::from(r.n).min(left) as u32;
                left -= u64::from(n);
                (n > 0).then_some(InputRun { n, ..*r })
            })
            .collect();
        Self { runs }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_log_cut_short_keeps_its_first_ticks() {
        let log = InputLog::from_runs(vec![InputRun::keys(10, 1), InputRun::keys(5, 2)]);
        assert_eq!(log.first(12).runs(), [InputRun::keys(10, 1), InputRun::keys(2, 2)]);
        assert_eq!(log.first(10).runs(), [InputRun::keys(10, 1)]);
        assert_eq!(log.first(99), log);
        assert_eq!(log.first(0).ticks(), 0);
    }

    const EPS: f32 = 1e-6;

    fn keys(bits: u8) -> Keys {
        Keys(bits)
    }

    #[test]
    fn ramp_rises_linearly_to_full_force_then_stays() {
        let mut m = KeyboardModel::new(12);
        for i in 1..=12 {
            let u = m.control(keys(Keys::RIGHT));
            assert!((u.x - i as f32 / 12.0).abs() < EPS, "tick {i}: {}", u.x);
            assert_eq!(u.y, 0.0);
        }
        for _ in 0..5 {
            assert!((m.control(keys(Keys::RIGHT)).x - 1.0).abs() < EPS);
        }
    }

    #[test]
    fn releasing_a_key_restarts_its_ramp() {
        let mut m = KeyboardModel::new(10);
        for _ in 0..20 {
            m.control(keys(Keys::UP));
        }
        assert_eq!(m.control(Keys::none()), Vec2::ZERO);
        assert!((m.control(keys(Keys::UP)).y + 0.1).abs() < EPS);
    }

    #[test]
    fn no_ramp_gives_full_force_at_once_and_up_is_negative_y() {
        let mut m = KeyboardModel::new(0);
        assert_eq!(m.control(keys(Keys::UP)), Vec2::new(0.0, -1.0));
        assert_eq!(m.control(keys(Keys::LEFT)), Vec2::new(-1.0, 0.0));
    }

    #[test]
    fn diagonal_is_normalised_not_faster() {
        let mut m = KeyboardModel::new(0);
        let u = m.control(keys(Keys::UP | Keys::RIGHT));
        assert!((u.length() - 1.0).abs() < EPS);
        assert!((u.x - std::f32::consts::FRAC_1_SQRT_2).abs() < EPS);
        assert!(u.y < 0.0);
    }

    #[test]
    fn partial_ramp_diagonal_is_not_inflated() {
        // Two keys a quarter of the way up their ramps: |u| = 0.25·√2 < 1, left as it is.
        let mut m = KeyboardModel::new(4);
        let u = m.control(keys(Keys::DOWN | Keys::LEFT));
        assert!((u.x + 0.25).abs() < EPS && (u.y - 0.25).abs() < EPS);
    }

    #[test]
    fn newer_of_two_opposite_keys_wins() {
        let mut m = KeyboardModel::new(0);
        m.control(keys(Keys::LEFT));
        assert_eq!(m.control(keys(Keys::LEFT | Keys::RIGHT)).x, 1.0);
        let mut m = KeyboardModel::new(0);
        assert_eq!(
            m.control(keys(Keys::LEFT | Keys::RIGHT)).x,
            0.0,
            "pressed together: no winner"
        );
    }

    #[test]
    fn log_run_length_encodes_and_expands_back() {
        let mut log = InputLog::new();
        let seq = [0u8, 0, 4, 4, 4, 6, 0];
        for k in seq {
            log.push(ControlInput::keys(k));
        }
        assert_eq!(log.runs().len(), 4);
        assert_eq!(log.ticks(), 7);
        let back: Vec<u8> = log.iter().map(|i| i.keys.0).collect();
        assert_eq!(back, seq);
    }

    #[test]
    fn log_json_shape_is_compact_and_strict() {
        let log = InputLog::from_runs(vec![InputRun::keys(30, 4)]);
        assert_eq!(serde_json::to_string(&log).unwrap(), r#"[{"n":30,"k":4}]"#);
        assert!(serde_json::from_str::<InputLog>(r#"[{"n":1,"k":4,"x":1}]"#).is_err());
        assert!(serde_json::from_str::<InputLog>(r#"[{"n":-1,"k":4}]"#).is_err());
        assert!(serde_json::from_str::<InputLog>(r#"[{"n":1,"k":0,"p":[1,2,3]}]"#).is_err());
    }

    #[test]
    fn pointer_runs_carry_the_held_position_and_break_on_a_move() {
        let mut log = InputLog::new();
        let at = |x, y| ControlInput::pointer(Vec2::new(x, y));
        for input in [
            at(10.0, 9.3),
            at(10.0, 9.3),
            at(10.004, 9.3),
            at(10.5, 9.3),
            ControlInput::default(),
        ] {
            log.push(input);
        }
        // 10.004 rounds to the same hundredth as 10.0: one run of three.
        assert_eq!(
            serde_json::to_string(&log).unwrap(),
            r#"[{"n":3,"k":0,"p":[1000,930]},{"n":1,"k":0,"p":[1050,930]},{"n":1,"k":0}]"#
        );
        let back: InputLog = serde_json::from_str(&serde_json::to_string(&log).unwrap()).unwrap();
        assert_eq!(back, log);
        assert_eq!(
            back.iter().nth(3).unwrap().pointer.unwrap().world(),
            Vec2::new(10.5, 9.3)
        );
    }

    #[test]
    fn force_runs_round_trip_and_quantise_exactly() {
        let mut log = InputLog::new();
        log.push(ControlInput::force(Vec2::new(0.8, -0.6)));
        log.push(ControlInput::force(Vec2::new(0.800_01, -0.6)));
        log.push(ControlInput::keys(Keys::UP));
        let json = serde_json::to_string(&log).unwrap();
        assert_eq!(json, r#"[{"n":2,"k":0,"u":[8000,-6000]},{"n":1,"k":4}]"#);
        let back: InputLog = serde_json::from_str(&json).unwrap();
        assert_eq!(back, log);
        assert_eq!(
            back.iter().next().unwrap().force.unwrap().vector(),
            Vec2::new(0.8, -0.6)
        );
    }

    #[test]
    fn force_clamps_and_nan_is_zero() {
        assert_eq!(Force::of(Vec2::new(9.0, -9.0)), Force(Force::MAX, -Force::MAX));
        assert_eq!(Force::of(Vec2::new(f32::NAN, 1.0)), Force(0, 10_000));
        assert!(!Force(Force::MAX + 1, 0).is_valid());
        assert!(Force(-Force::MAX, Force::MAX).is_valid());
    }

    #[test]
    fn pointer_clamps_to_the_field() {
        assert_eq!(Pointer::at(Vec2::new(-3.0, 25.0)), Pointer(0, 2000));
        assert!(!Pointer(2001, 0).is_valid());
    }
}
