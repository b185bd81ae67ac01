//! The state machine of one watched run, free of the browser so it is tested natively: the
//! autopilot at the wheel from tick 0, each tick stepped by the same `ai_trial::AiRun` as
//! the headless `controller::ai_trial::run` (input → log → step → won? → observe → mode count;
//! the NaN guard ends the run), so a watched run and a headless one of the same world and
//! seed are the same trial. On top: pause, single steps, speeds (simulated ticks per
//! 60 Hz clock tick, so time is always simulated) and a human taking over the keys.

use swarm_core::controller::ai_trial::{AiOutcome, AiRun, AiTrial};
use swarm_core::controller::autopilot::Autopilot;
use swarm_core::controller::hybrid::Decision;
use swarm_core::games;
use swarm_core::input::ControlInput;
use swarm_core::record::TrialRecord;
use swarm_core::sim::Simulation;

use swarm_core::watch_protocol::Speed;

use super::world::{Prepared, RecordKey};
use crate::clock::{self, FixedStep, Ticked};

/// Who gives the input.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Driver {
    Ai,
    /// The keys; the autopilot still observes every tick, so its timers (stuck window, PF
    /// latch, regions) continue and it can take the swarm back at any moment.
    Human,
}

pub struct Watch {
    run: AiRun,
    key: RecordKey,
    preset: &'static str,
    custom: bool,
    paused: bool,
    /// The page is hidden: nothing runs, apart from (and whatever) the viewer's pause.
    hidden: bool,
    speed: Speed,
    /// The speed to go back to when the human hands back (they steer at 1x).
    speed_before_takeover: Option<Speed>,
    driver: Driver,
    took_over: bool,
    clock: FixedStep,
}

impl Watch {
    /// A run of a prepared world; `None` if the autopilot cannot drive its scene.
    pub fn new(prepared: Prepared) -> Result<Self, String> {
        let Prepared {
            preset,
            scene,
            config,
            key,
            custom,
            timeout_ticks,
        } = prepared;
        let pilot = Autopilot::for_scene(&scene, config)
            .ok_or_else(|| format!("the automatic controller cannot drive {}", key.game))?;
        Ok(Self {
            run: AiRun::new(scene, pilot, key.seed, timeout_ticks),
            key,
            preset,
            custom,
            paused: false,
            hidden: false,
            speed: Speed::X1,
            speed_before_takeover: None,
            driver: Driver::Ai,
            took_over: false,
            clock: FixedStep::new(),
        })
    }

    pub fn sim(&self) -> &Simulation {
        self.run.sim()
    }

    pub fn pilot(&self) -> &Autopilot {
        self.run.pilot()
    }

    pub fn decision(&self) -> Option<&Decision> {
        self.run.pilot().decision()
    }

    pub fn key(&self) -> &RecordKey {
        &self.key
    }

    /// The controller preset's name.
    pub fn preset(&self) -> &'static str {
        self.preset
    }

    pub fn outcome(&self) -> Option<AiOutcome> {
        self.run.outcome()
    }

    pub fn is_finished(&self) -> bool {
        self.run.outcome().is_some()
    }

    pub fn is_paused(&self) -> bool {
        self.paused
    }

    /// Simulated ticks per clock tick.
    pub fn speed(&self) -> u32 {
        self.speed.ticks()
    }

    pub fn driver(&self) -> Driver {
        self.driver
    }

    pub fn took_over(&self) -> bool {
        self.took_over
    }

    pub fn is_custom(&self) -> bool {
        self.custom
    }

    pub fn timeout_ticks(&self) -> u32 {
        self.run.timeout_ticks()
    }

    /// One animation frame: the clock's ticks times the speed, with `keys()` sampled once
    /// per tick (used only while the human drives). Returns the ticks run.
    pub fn frame(&mut self, now_ms: f64, keys: impl FnMut() -> ControlInput) -> u32 {
        self.frame_within(now_ms, keys, |_| true)
    }

    /// [`Self::frame`] within the frame's time budget (`more(ran)`): at 16x a slow device
    /// runs what fits and draws.
    pub fn frame_within(
        &mut self,
        now_ms: f64,
        keys: impl FnMut() -> ControlInput,
        more: impl FnMut(u32) -> bool,
    ) -> u32 {
        if self.paused || self.hidden || self.is_finished() {
            return 0;
        }
        let n = self.clock.advance(now_ms) * self.speed.ticks();
        clock::forward(self, n, keys, more)
    }

    /// Runs up to `n` ticks, stopping at the end. Returns the ticks run.
    pub fn run_ticks(&mut self, n: u32, keys: impl FnMut() -> ControlInput) -> u32 {
        clock::forward(self, n, keys, |_| true)
    }

    /// One tick while paused (or running); false at the end.
    pub fn step(&mut self, keys: impl FnMut() -> ControlInput) -> bool {
        self.run_ticks(1, keys) == 1
    }

    pub fn toggle_pause(&mut self) {
        if self.paused {
            self.resume();
        } else {
            self.paused = true;
        }
    }

    pub fn resume(&mut self) {
        self.paused = false;
        // A fresh clock: the pause is not owed to the simulation.
        self.clock = FixedStep::new();
    }

    /// The page was hidden or shown again. Hidden, the run stands still; shown, it goes on
    /// with a fresh clock, so the time away is not owed to the simulation (animation frames
    /// stop in a hidden page, and the first one back would otherwise run the clock's
    /// maximum at once).
    pub fn set_hidden(&mut self, hidden: bool) {
        if self.hidden && !hidden {
            self.clock = FixedStep::new();
        }
        self.hidden = hidden;
    }

    /// Sets the speed; whether it changed.
    pub fn set_speed(&mut self, speed: Speed) -> bool {
        if self.driver == Driver::Human {
            // Remembered for the hand-back; the human keeps steering at the new speed.
            self.speed_before_takeover = Some(speed);
        }
        self.speed = speed;
        true
    }

    /// A direction key: the human drives from the next tick on, at 1x (nobody steers at
    /// 16x), and the run is marked as taken over. Resumes a paused run. Returns whether this
    /// call took over.
    pub fn take_over(&mut self) -> bool {
        if self.is_finished() || self.driver == Driver::Human {
            return false;
        }
        self.driver = Driver::Human;
        self.took_over = true;
        self.speed_before_takeover = Some(self.speed);
        self.speed = Speed::X1;
        if self.paused {
            self.resume();
        }
        true
    }

    /// Gives the swarm back to the autopilot at the speed it had.
    pub fn hand_back(&mut self) -> bool {
        if self.driver != Driver::Human {
            return false;
        }
        self.driver = Driver::Ai;
        self.speed = self.speed_before_takeover.take().unwrap_or(Speed::X1);
        true
    }

    /// The run as the headless runner reports it, once finished.
    pub fn ai_trial(&self) -> Option<AiTrial> {
        self.run.trial()
    }

    /// The game record of the finished run (delivered is won, else abandoned).
    pub fn record(&self) -> Option<TrialRecord> {
        let game = games::find(self.key.game)?;
        let key = &self.key;
        Some(
            self.ai_trial()?
                .to_record(game, Some(key.variant), key.parameter.clone(), key.seed),
        )
    }

    /// Why the finished run is not stored, or `None` if it is to be.
    pub fn not_stored_reason(&self) -> Option<&'static str> {
        if self.custom {
            Some("custom world")
        } else if self.took_over {
            Some("a human took over")
        } else {
            None
        }
    }
}

impl Ticked for Watch {
    fn ticking(&self) -> bool {
        !self.is_finished()
    }

    /// One tick of the shared stepper, with the keys when the human drives (sampled every
    /// tick all the same).
    fn tick(&mut self, human: ControlInput) {
        self.run.step((self.driver == Driver::Human).then_some(human));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::clock::TICK_MS;
    use crate::watch::world::{WatchSettings, World};
    use swarm_core::controller::ai_trial;
    use swarm_core::input::Keys;
    use swarm_core::record::{replay, Outcome};

    fn watch(settings: WatchSettings) -> Watch {
        Watch::new(settings.prepare().unwrap()).unwrap()
    }

    fn idle() -> ControlInput {
        ControlInput::default()
    }

    #[test]
    fn a_watched_run_is_the_headless_trial() {
        let settings = WatchSettings {
            seed: 3,
            ..WatchSettings::default()
        };
        let prepared = settings.prepare().unwrap();
        let pilot = Autopilot::for_scene(&prepared.scene, prepared.config.clone()).unwrap();
        let headless = ai_trial::run(prepared.scene.clone(), pilot, 3, prepared.timeout_ticks);

        let mut w = Watch::new(prepared).unwrap();
        // Frames at 16x with a jittery clock, a pause and single steps in between.
        w.set_speed(Speed::X16);
        let mut now = 0.0;
        let mut frames = 0;
        while !w.is_finished() {
            now += TICK_MS * if frames % 3 == 0 { 2.0 } else { 1.0 };
            w.frame(now, idle);
            frames += 1;
            if frames == 50 {
                w.toggle_pause();
                assert_eq!(w.frame(now + 100.0, idle), 0, "nothing runs while paused");
                assert!(w.step(idle));
                assert!(w.step(idle));
                w.toggle_pause();
            }
        }
        assert_eq!(
            w.ai_trial(),
            Some(headless.clone()),
            "same ticks, modes, input, outcome and final state"
        );
        assert_eq!(headless.outcome, AiOutcome::Delivered, "seed 3 is delivered");
        let record = w.record().unwrap();
        assert_eq!(record.outcome, Outcome::Won);
        record.validate().expect("the record is a valid journal-maze trial");
        let replayed = replay(&record).unwrap();
        assert_eq!((replayed.outcome, replayed.ticks), (Outcome::Won, headless.ticks));
        assert_eq!(replayed.final_hash, w.sim().state_hash());
        assert_eq!(w.not_stored_reason(), None);
        assert!(!w.step(idle), "no step after the end");
    }

    #[test]
    fn a_hidden_page_stands_still_and_owes_nothing_when_back() {
        let mut w = watch(WatchSettings::default());
        assert_eq!(w.frame(0.0, idle), 1);
        assert_eq!(w.frame(TICK_MS, idle), 1);
        w.set_hidden(true);
        assert_eq!(w.frame(2.0 * TICK_MS, idle), 0, "nothing runs while hidden");
        assert!(!w.is_paused(), "the viewer's pause is not touched");
        w.set_hidden(false);
        assert_eq!(
            w.frame(60_000.0, idle),
            1,
            "a fresh clock: no backlog after a minute away"
        );
        assert_eq!(w.frame(60_000.0 + TICK_MS, idle), 1);
        assert_eq!(w.sim().tick(), 4);
    }

    #[test]
    fn speeds_multiply_the_clock() {
        let mut w = watch(WatchSettings::default());
        assert_eq!(w.frame(0.0, idle), 1, "the first frame runs one clock tick");
        assert_eq!(w.frame(TICK_MS, idle), 1);
        assert!(w.set_speed(Speed::X4));
        assert_eq!(w.frame(2.0 * TICK_MS, idle), 4);
        assert!(w.set_speed(Speed::X16));
        assert_eq!(w.frame(4.0 * TICK_MS, idle), 32, "two clock ticks at 16x");
        assert_eq!(w.speed(), 16);
        assert_eq!(w.sim().tick(), 38);
    }

    #[test]
    fn a_pause_stops_time_and_resuming_does_not_catch_up() {
        let mut w = watch(WatchSettings::default());
        w.frame(0.0, idle);
        w.toggle_pause();
        assert!(w.is_paused());
        assert_eq!(w.frame(5_000.0, idle), 0);
        assert!(w.step(idle));
        assert_eq!(w.sim().tick(), 2);
        w.toggle_pause();
        assert_eq!(w.frame(10_000.0, idle), 1, "a fresh clock after the pause");
        assert_eq!(w.frame(10_000.0 + TICK_MS, idle), 1);
    }

    #[test]
    fn a_human_takes_over_at_1x_the_keys_steer_and_the_autopilot_keeps_observing() {
        let mut w = watch(WatchSettings::default());
        w.set_speed(Speed::X16);
        w.run_ticks(30, idle);
        w.toggle_pause();
        assert!(w.take_over());
        assert!(!w.take_over(), "once");
        assert_eq!((w.driver(), w.speed(), w.is_paused()), (Driver::Human, 1, false));
        let before = w.decision().copied().unwrap();
        w.run_ticks(20, || ControlInput::keys(Keys::UP));
        assert_eq!(
            w.run.input().iter().last(),
            Some(ControlInput::keys(Keys::UP)),
            "the keys are the input"
        );
        assert_ne!(
            w.decision().copied().unwrap(),
            before,
            "the autopilot observed every tick"
        );
        assert!(w.hand_back());
        assert_eq!((w.driver(), w.speed()), (Driver::Ai, 16));
        w.run_ticks(1, || ControlInput::keys(Keys::UP));
        assert!(
            w.run.input().iter().last().unwrap().force.is_some(),
            "the autopilot steers again"
        );
        assert!(w.took_over());
        assert_eq!(w.not_stored_reason(), Some("a human took over"));
        assert!(!w.hand_back());
    }

    #[test]
    fn the_timeout_ends_the_run_as_abandoned() {
        let mut prepared = WatchSettings {
            world: World::from_name("varying-number").unwrap(),
            robots: Some(20),
            ..WatchSettings::default()
        }
        .prepare()
        .unwrap();
        prepared.timeout_ticks = 40;
        let mut w = Watch::new(prepared).unwrap();
        assert_eq!(w.run_ticks(100, idle), 40);
        assert_eq!(w.outcome(), Some(AiOutcome::Timeout));
        assert_eq!(w.record().unwrap().outcome, Outcome::Abandoned);
        assert_eq!(w.record().unwrap().completion_ticks, 40);
    }

    #[test]
    fn a_custom_world_is_not_stored() {
        let w = watch(WatchSettings {
            robots: Some(50),
            ..WatchSettings::default()
        });
        assert_eq!(w.not_stored_reason(), Some("custom world"));
        assert!(w.record().is_none(), "no record before the end");
    }
}
