//! The state machine of one trial on the page, free of the browser so it is tested natively:
//! overview (nothing simulated) → running ⇄ paused (after 10 simulated seconds without
//! input, or while the page is hidden; nothing simulated) → finished (won, or abandoned: at
//! the game's length limit or after 30 s in the pause) → saved, queued (not acknowledged
//! yet, kept by [`crate::outbox`] and sent again) or refused. A tick of the trial and its
//! rules (the log, the win test, the time limit, the idle pause) are the core's
//! `TrialRun`, the same the server's replay checks the record by, and the phase is read
//! from its state; what is the page's own is here: the overview, the frame clock, the
//! hidden page, the pause's wall-clock countdown, saving.

use serde_json::{json, Value};
use swarm_core::game::{GameDefinition, Measure};
use swarm_core::games;
use swarm_core::input::ControlInput;
use swarm_core::record::{EndReason, Outcome, TrialRecord};
use swarm_core::sim::Simulation;
use swarm_core::trial_protocol::{Started, Submission};
use swarm_core::trial_run::headline::Ending;
use swarm_core::trial_run::{State, TrialRules, TrialRun};
use swarm_core::visualization::Visualization;

use crate::clock::{self, FixedStep, Ticked};
use crate::frame_meter::{FrameMeter, FrameReport};
use crate::outbox::Delivery;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    /// The scene and the instructions are shown; the simulation does not step.
    Overview,
    Running,
    /// The simulation and the timer stop; a direction key resumes. Why: [`PauseReason`].
    Paused,
    Finished(Outcome),
}

pub use swarm_core::trial_run::IDLE_TICKS_BEFORE_PAUSE;
/// Time in the pause before the trial is abandoned (30 s, as RX). Wall-clock time on purpose:
/// nothing is simulated while paused, and the player's absence is a real-world matter.
pub const PAUSE_MS_BEFORE_ABANDON: f64 = swarm_core::trial_run::IDLE_PAUSE_SECONDS as f64 * 1000.0;

/// Why a trial is paused.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PauseReason {
    /// "Are you still there?": no input for IDLE_TICKS_BEFORE_PAUSE ticks;
    /// PAUSE_MS_BEFORE_ABANDON of it (while the page is visible) ends the trial.
    Idle,
    /// The page was hidden (another tab, a minimised window, a locked phone) while the trial
    /// ran. It waits for the player without a countdown: hiding the page is no sign that
    /// they left, and nothing was simulated meanwhile.
    Hidden,
}

/// Where the record of a finished trial is.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Save {
    NotYet,
    Saving,
    /// Saved under this id.
    Saved(String),
    /// Not acknowledged yet (the reason, readable): kept and sent again until it is, on this
    /// device (`localStorage`) or, when the browser stores nothing, in this page only.
    Queued {
        reason: String,
        on_device: bool,
    },
    /// Refused by the server for good (the reason, readable).
    Failed(String),
    /// A sandbox trial: played, never recorded.
    NotRecorded,
}

impl From<&Delivery> for Save {
    /// Where an attempt of the [`crate::outbox`] left the record.
    fn from(delivery: &Delivery) -> Self {
        match delivery {
            Delivery::Stored(receipt) => Save::Saved(receipt.id.clone()),
            Delivery::Queued { reason, on_device } => Save::Queued {
                reason: reason.clone(),
                on_device: *on_device,
            },
            Delivery::Refused(reason) => Save::Failed(reason.clone()),
        }
    }
}

pub struct Trial {
    start: Started,
    /// The resolved variant (the server's, or the game's default if it sent none).
    variant: &'static str,
    /// The simulation, the log, the rules' counters and where the trial is by the rules:
    /// running, in the idle pause or ended (and how).
    run: TrialRun,
    /// The first direction key has been pressed: the overview is over.
    begun: bool,
    /// Paused because the page was hidden while the trial ran (the rules' run goes on
    /// from where it stood when a key resumes it).
    hidden_pause: bool,
    clock: FixedStep,
    save: Save,
    /// When the visible stretch of the pause began (frame time), once a frame has seen it.
    paused_since_ms: Option<f64>,
    /// Pause time from earlier visible stretches: an idle pause's countdown stops while the
    /// page is hidden and goes on from there when it is back.
    paused_before_ms: f64,
    /// The latest frame's time: when the page is hidden, the last moment the player saw it.
    last_frame_ms: f64,
    /// What the game's result measures (a time, or the share saved).
    measure: Measure,
    /// How smoothly the running phase went, for the report sent beside the record.
    meter: FrameMeter,
}

impl Trial {
    /// The trial the server started: looks the game up and builds its simulation.
    pub fn new(start: Started) -> Result<Self, String> {
        let game =
            games::find(&start.game).ok_or_else(|| format!("this page does not know the game {:?}", start.game))?;
        let variant = game.variant(start.variant.as_deref()).map_err(|e| e.to_string())?;
        let sim =
            Simulation::for_trial(game, &start.parameter, Some(variant), start.seed).map_err(|e| e.to_string())?;
        Ok(Self::from_parts(start, game, variant, sim))
    }

    /// A sandbox trial: built here (no server), shown in `view` if given, never recorded.
    pub fn sandbox(start: Started, view: Option<Visualization>) -> Result<Self, String> {
        let game =
            games::find(&start.game).ok_or_else(|| format!("this page does not know the game {:?}", start.game))?;
        let variant = game.variant(start.variant.as_deref()).map_err(|e| e.to_string())?;
        let mut scene = game
            .scene(&start.parameter, Some(variant), start.seed)
            .map_err(|e| e.to_string())?;
        if let Some(view) = view {
            scene.visualization = view;
        }
        let sim = Simulation::new(scene, start.seed);
        let mut trial = Self::from_parts(start, game, variant, sim);
        trial.save = Save::NotRecorded;
        Ok(trial)
    }

    pub fn is_sandbox(&self) -> bool {
        self.save == Save::NotRecorded
    }

    fn from_parts(start: Started, game: &GameDefinition, variant: &'static str, sim: Simulation) -> Self {
        Self {
            start,
            variant,
            run: TrialRun::new(sim, TrialRules::for_people(game)),
            begun: false,
            hidden_pause: false,
            clock: FixedStep::new(),
            save: Save::NotYet,
            paused_since_ms: None,
            paused_before_ms: 0.0,
            last_frame_ms: 0.0,
            measure: game.measure,
            meter: FrameMeter::default(),
        }
    }

    pub fn sim(&self) -> &Simulation {
        self.run.sim()
    }

    /// The phase: the overview until the first key, then the rules' state, in which a
    /// running trial may stand paused because the page was hidden.
    pub fn phase(&self) -> Phase {
        match self.run.state() {
            _ if !self.begun => Phase::Overview,
            State::Ended(end) => Phase::Finished(end.outcome()),
            State::IdlePaused => Phase::Paused,
            State::Running if self.hidden_pause => Phase::Paused,
            State::Running => Phase::Running,
        }
    }

    pub fn save(&self) -> &Save {
        &self.save
    }

    /// The result once the trial has ended in a way that gives one, under its game's
    /// measure (the core's rule: `TrialRun::result`).
    pub fn result(&self) -> Option<(Measure, f64)> {
        self.run.result(self.measure).map(|r| (self.measure, r))
    }

    pub fn max_ticks(&self) -> u32 {
        self.run.rules().time_limit
    }

    /// The first direction key: leaves the overview and starts the clock. Returns whether
    /// this call started the trial.
    pub fn begin(&mut self) -> bool {
        if !matches!(self.phase(), Phase::Overview | Phase::Paused) {
            return false;
        }
        // Also the way out of the pause (the key's tick is the next input: taps are latched).
        self.begun = true;
        self.hidden_pause = false;
        self.run.resume();
        self.paused_since_ms = None;
        self.paused_before_ms = 0.0;
        // A fresh clock: its first frame runs one tick, then frames pay for ticks.
        self.clock = FixedStep::new();
        true
    }

    /// One animation frame at `now_ms`: runs the ticks the clock grants, each with one
    /// `input()` sample. Returns the ticks run (0 outside the running phase).
    pub fn frame(&mut self, now_ms: f64, input: impl FnMut() -> ControlInput) -> u32 {
        self.frame_within(now_ms, input, |_| true)
    }

    /// [`Self::frame`] within the frame's time budget: another tick runs while `more(ran)`
    /// allows; the ticks it cuts are not owed later (the game slows down).
    pub fn frame_within(
        &mut self,
        now_ms: f64,
        input: impl FnMut() -> ControlInput,
        more: impl FnMut(u32) -> bool,
    ) -> u32 {
        self.check_pause(now_ms);
        if !self.ticking() {
            self.meter.stopped();
            return 0;
        }
        let n = self.clock.advance(now_ms);
        let ran = clock::forward(self, n, input, more);
        self.meter.running(now_ms, ran);
        ran
    }

    /// The page's own measure of the running phase's ticks and frames per wall second, sent
    /// beside the record (`None` before two running frames).
    pub fn frame_report(&self) -> Option<FrameReport> {
        self.meter.report()
    }

    /// In the idle pause, the rules' own (not a hidden page's).
    fn idle_paused(&self) -> bool {
        self.begun && self.run.state() == State::IdlePaused
    }

    /// Ends an idle pause that has lasted PAUSE_MS_BEFORE_ABANDON (called every frame,
    /// whatever drives the ticks).
    pub fn check_pause(&mut self, now_ms: f64) {
        self.last_frame_ms = now_ms;
        if !self.idle_paused() {
            return;
        }
        self.paused_since_ms.get_or_insert(now_ms);
        if self.pause_left_ms(now_ms) <= 0.0 {
            self.run.leave();
        }
    }

    /// Milliseconds left before an idle pause ends the trial (0 outside one).
    pub fn pause_left_ms(&self, now_ms: f64) -> f64 {
        if !self.idle_paused() {
            return 0.0;
        }
        let this_stretch = self.paused_since_ms.map_or(0.0, |since| now_ms - since);
        (PAUSE_MS_BEFORE_ABANDON - self.paused_before_ms - this_stretch).max(0.0)
    }

    /// Why the trial is paused (meaningful in [`Phase::Paused`] only).
    pub fn pause_reason(&self) -> PauseReason {
        if self.hidden_pause {
            PauseReason::Hidden
        } else {
            PauseReason::Idle
        }
    }

    /// The page was hidden. Hidden time is neither play nor inactivity: a running trial
    /// pauses (and waits for a key, so the player is not timed while finding their place
    /// again), and an idle pause's countdown stops until the page is back. Animation frames
    /// stop in hidden pages, so without this the first frame back would run the clock's
    /// maximum ticks at once and an idle pause could end at once. Returns whether the trial
    /// changed.
    pub fn page_hidden(&mut self) -> bool {
        match self.phase() {
            Phase::Running => {
                self.hidden_pause = true;
                self.paused_since_ms = None;
                self.paused_before_ms = 0.0;
                true
            }
            Phase::Paused if self.idle_paused() => {
                if let Some(since) = self.paused_since_ms.take() {
                    self.paused_before_ms += (self.last_frame_ms - since).max(0.0);
                }
                false
            }
            _ => false,
        }
    }

    /// Why the trial ended abandoned, as its record states it (none while it runs, or won).
    pub fn abandon_reason(&self) -> Option<EndReason> {
        self.run.end().and_then(|end| end.reason())
    }

    /// The page goes away (closed, reloaded, navigated from) while the trial runs or is
    /// paused: it ends abandoned, for the reason `left`, and its submission is returned to
    /// be sent at once (the first save, as [`Trial::start_saving`]). The overview is no
    /// trial yet, a finished trial is saved already, a sandbox trial is never recorded:
    /// `None`.
    pub fn page_left(&mut self) -> Option<Submission> {
        if !matches!(self.phase(), Phase::Running | Phase::Paused) || self.save == Save::NotRecorded {
            return None;
        }
        self.run.page_left();
        self.start_saving()
    }

    /// Runs up to `n` ticks, stopping early at the end of the trial or its idle pause.
    /// Returns the ticks run.
    pub fn run_ticks(&mut self, n: u32, input: impl FnMut() -> ControlInput) -> u32 {
        clock::forward(self, n, input, |_| true)
    }

    /// The record of the trial, once it is finished.
    pub fn record(&self) -> Option<TrialRecord> {
        let Phase::Finished(outcome) = self.phase() else {
            return None;
        };
        Some(TrialRecord {
            game: self.start.game.clone(),
            variant: Some(self.variant.to_owned()),
            parameter: self.start.parameter.clone(),
            seed: self.start.seed,
            input: self.run.log().clone(),
            outcome,
            completion_ticks: self.run.tick(),
            end_reason: self.abandon_reason(),
        })
    }

    /// How the finished trial ended, for its headline (`None` before its end).
    pub fn ending(&self) -> Option<Ending> {
        let Phase::Finished(outcome) = self.phase() else {
            return None;
        };
        Some(Ending {
            measure: self.measure,
            outcome,
            end_reason: self.abandon_reason(),
            ticks: self.run.tick(),
            time_limit: self.max_ticks(),
            share_saved: self
                .result()
                .filter(|(measure, _)| *measure == Measure::PercentSaved)
                .map(|(_, share)| share),
        })
    }

    /// Marks the trial as being sent and returns its submission (the record under its trial
    /// id, with the page's frame report); `None` if the trial is not finished or a save has
    /// already been started (so it is sent once).
    pub fn start_saving(&mut self) -> Option<Submission> {
        if self.save != Save::NotYet {
            return None;
        }
        let record = self.record()?;
        self.save = Save::Saving;
        Some(Submission {
            trial_id: self.start.trial_id.clone(),
            record,
            diagnostics: self.frame_report(),
        })
    }

    /// The answer to an attempt of the outbox: saved, kept to be sent again, or refused.
    pub fn delivered(&mut self, delivery: &Delivery) {
        self.save = delivery.into();
    }

    /// The phase as the test hook names it.
    pub fn phase_name(&self) -> &'static str {
        match (self.phase(), &self.save) {
            (Phase::Overview, _) => "overview",
            (Phase::Running, _) => "running",
            (Phase::Paused, _) => "paused",
            (Phase::Finished(_), Save::Saved(_)) => "saved",
            (Phase::Finished(_), Save::Queued { .. }) => "queued",
            (Phase::Finished(_), Save::Failed(_)) => "error",
            (Phase::Finished(_), Save::NotRecorded) => "finished",
            (Phase::Finished(outcome), _) => outcome.as_str(),
        }
    }

    /// Mean robot centre in world units.
    pub fn swarm_mean(&self) -> Option<(f32, f32)> {
        self.sim().swarm_moments().map(|m| (m.mean.x, m.mean.y))
    }

    /// Everything an automated test needs to steer and check, in world units (+y down).
    pub fn state_json(&self) -> Value {
        let sim = self.sim();
        let object = (!sim.scene().workpieces.is_empty()).then(|| {
            let (p, angle) = sim.workpiece_pose(0);
            json!([p.x, p.y, angle])
        });
        let goal = sim.scene().goals.first().map(|g| json!([g.position.x, g.position.y]));
        let (saved_id, error) = match &self.save {
            Save::Saved(id) => (Some(id.as_str()), None),
            Save::Failed(message) => (None, Some(message.as_str())),
            _ => (None, None),
        };
        let outcome = match self.phase() {
            Phase::Finished(o) => Some(o.as_str()),
            _ => None,
        };
        let queued = match &self.save {
            Save::Queued { reason, on_device } => json!({"reason": reason, "on_device": on_device}),
            _ => Value::Null,
        };
        let pause_reason = match (self.phase(), self.pause_reason()) {
            (Phase::Paused, PauseReason::Idle) => Some("idle"),
            (Phase::Paused, PauseReason::Hidden) => Some("hidden"),
            _ => None,
        };
        json!({
            "phase": self.phase_name(),
            "pause_reason": pause_reason,
            "tick": sim.tick(),
            "robots": sim.robot_count(),
            "swarm_mean": self.swarm_mean().map(|(x, y)| json!([x, y])),
            "object": object,
            "goal": goal,
            "trial_id": self.start.trial_id,
            "saved_id": saved_id,
            "outcome": outcome,
            "error": error,
            "queued": queued,
            "game": self.start.game,
            "variant": self.variant,
            "parameter": self.start.parameter,
            "seed": self.start.seed,
            "max_ticks": self.max_ticks(),
        })
    }

    /// A shorter length limit, before the first tick (tests of the limit).
    #[cfg(test)]
    fn set_max_ticks(&mut self, max: u32) {
        assert_eq!(self.run.tick(), 0, "the rules are set before the trial runs");
        let rules = TrialRules {
            time_limit: max,
            ..*self.run.rules()
        };
        self.run = TrialRun::new(self.run.sim().clone(), rules);
    }

    /// The record as if the trial were abandoned now (to replay a running trial in tests).
    #[cfg(test)]
    fn record_now(&self) -> TrialRecord {
        TrialRecord {
            game: self.start.game.clone(),
            variant: Some(self.variant.to_owned()),
            parameter: self.start.parameter.clone(),
            seed: self.start.seed,
            input: self.run.log().clone(),
            outcome: Outcome::Abandoned,
            completion_ticks: self.run.tick(),
            end_reason: None,
        }
    }
}

/// A tick of the trial is the rules' own: it runs only while they say the trial runs (and
/// the page shows it: neither the overview nor a hidden page's pause).
impl Ticked for Trial {
    fn ticking(&self) -> bool {
        self.phase() == Phase::Running
    }

    fn tick(&mut self, input: ControlInput) {
        self.run.step(input);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::clock::TICK_MS;
    use swarm_core::game::ParameterValue;
    use swarm_core::games::varying_number;
    use swarm_core::input::Keys;
    use swarm_core::record::replay;
    use swarm_core::trial_protocol::{Receipt, TrialStatus};
    use swarm_core::verify::{verify, PlayedBy, Verdict};

    fn start(n: u32) -> Started {
        Started {
            trial_id: "trial-1".into(),
            game: "varying-number".into(),
            variant: Some("constant-total-force".into()),
            parameter: ParameterValue::Integer(n),
            seed: 123_456_789,
            controller: None,
        }
    }

    fn right() -> ControlInput {
        ControlInput::keys(Keys::RIGHT)
    }

    fn idle() -> ControlInput {
        ControlInput::default()
    }

    #[test]
    fn ten_idle_seconds_pause_and_a_key_resumes() {
        let mut t = Trial::new(start(20)).unwrap();
        t.begin();
        t.run_ticks(30, right);
        // One key tick resets the count: pausing needs 600 idle ticks in a row.
        t.run_ticks(IDLE_TICKS_BEFORE_PAUSE - 1, idle);
        t.run_ticks(1, right);
        t.run_ticks(IDLE_TICKS_BEFORE_PAUSE - 1, idle);
        assert_eq!(t.phase(), Phase::Running);
        assert_eq!(
            t.run_ticks(5, idle),
            1,
            "the 600th idle tick pauses, the rest do not run"
        );
        assert_eq!(t.phase_name(), "paused");
        let paused_at = t.sim().tick();
        assert_eq!(t.frame(1000.0, right), 0, "nothing is simulated while paused");
        assert_eq!(t.frame(20_000.0, right), 0);
        assert_eq!(t.sim().tick(), paused_at);
        assert_eq!(t.pause_left_ms(20_000.0), PAUSE_MS_BEFORE_ABANDON - 19_000.0);
        assert!(t.begin(), "a direction key resumes");
        assert_eq!(t.phase(), Phase::Running);
        assert_eq!(t.frame(20_100.0, right), 1);
        assert_eq!(t.sim().tick(), paused_at + 1);
    }

    #[test]
    fn thirty_seconds_in_the_pause_abandon_the_trial() {
        let mut t = Trial::new(start(20)).unwrap();
        t.begin();
        t.run_ticks(10, right);
        t.run_ticks(IDLE_TICKS_BEFORE_PAUSE, idle);
        assert_eq!(t.phase(), Phase::Paused);
        t.frame(50_000.0, idle);
        t.frame(50_000.0 + PAUSE_MS_BEFORE_ABANDON - 1.0, idle);
        assert_eq!(t.phase(), Phase::Paused);
        t.frame(50_000.0 + PAUSE_MS_BEFORE_ABANDON, idle);
        assert_eq!(t.phase(), Phase::Finished(Outcome::Abandoned));
        assert_eq!(t.abandon_reason(), Some(EndReason::Idle));
        let record = t.record().expect("an abandoned trial is recorded too");
        assert_eq!(record.outcome, Outcome::Abandoned);
        assert_eq!(record.completion_ticks, 10 + IDLE_TICKS_BEFORE_PAUSE);
        assert_eq!(
            replay(&record).unwrap().ticks,
            record.completion_ticks,
            "the pause is not in the log"
        );
        assert_eq!(
            verify(&record, PlayedBy::Person),
            Ok(Verdict::Verified),
            "the server's replay ends it by the same rule"
        );
        assert!(!t.begin(), "no resuming after the end");
    }

    #[test]
    fn a_page_that_goes_away_leaves_its_trial_abandoned_for_the_reason_left() {
        // The overview is no trial yet; a sandbox trial is never recorded.
        assert_eq!(Trial::new(start(20)).unwrap().page_left(), None);
        let mut sandbox = Trial::sandbox(start(20), None).unwrap();
        sandbox.begin();
        sandbox.run_ticks(10, right);
        assert_eq!(sandbox.page_left(), None);
        // Running, and in an idle pause: recorded as it stands, saved once.
        for idle_after in [0, IDLE_TICKS_BEFORE_PAUSE] {
            let mut t = Trial::new(start(20)).unwrap();
            t.begin();
            t.run_ticks(90, right);
            t.run_ticks(idle_after, idle);
            let submission = t.page_left().expect("a running or paused trial is recorded");
            assert_eq!(submission.trial_id, "trial-1");
            let record = submission.record;
            assert_eq!(
                (record.outcome, record.end_reason, record.completion_ticks),
                (Outcome::Abandoned, Some(EndReason::Left), 90 + idle_after)
            );
            assert_eq!(t.phase_name(), "abandoned");
            assert_eq!(t.page_left(), None, "saved once");
            assert_eq!(
                swarm_core::verify::verify_ending(&record, PlayedBy::Person).map(|c| (c.verdict, c.end_reason)),
                Ok((Verdict::Verified, Some(EndReason::Left))),
                "the server takes the browser's word where the log does not contradict it"
            );
        }
        // A finished trial is saved already.
        let mut t = Trial::new(start(20)).unwrap();
        t.begin();
        t.run_ticks(10, right);
        t.run_ticks(IDLE_TICKS_BEFORE_PAUSE, idle);
        t.frame(0.0, idle);
        t.frame(PAUSE_MS_BEFORE_ABANDON, idle);
        assert_eq!(t.record().map(|r| r.end_reason), Some(Some(EndReason::Idle)));
        t.start_saving();
        assert_eq!(t.page_left(), None);
    }

    #[test]
    fn hiding_the_page_pauses_a_running_trial_until_a_key() {
        let mut t = Trial::new(start(20)).unwrap();
        t.begin();
        assert_eq!(t.frame(1000.0, right), 1);
        assert_eq!(t.frame(1000.0 + 2.0 * TICK_MS, right), 2);
        let ticks = t.sim().tick();
        assert!(t.page_hidden(), "a running trial pauses");
        assert_eq!(t.phase_name(), "paused");
        assert_eq!(t.pause_reason(), PauseReason::Hidden);
        assert_eq!(t.state_json()["pause_reason"], "hidden");
        // Back ten minutes later: the first frames simulate nothing (not the clock's
        // backlog), and no countdown ends the trial.
        for now in [601_000.0, 602_000.0, 700_000.0] {
            assert_eq!(t.frame(now, right), 0);
        }
        assert_eq!(t.phase(), Phase::Paused);
        assert_eq!(t.pause_left_ms(700_000.0), 0.0, "no countdown");
        assert_eq!(t.sim().tick(), ticks, "hidden time is not play");
        assert!(t.begin(), "a direction key resumes");
        assert_eq!(t.frame(700_100.0, right), 1, "a fresh clock: one tick, no burst");
        assert_eq!(t.state_json()["pause_reason"], Value::Null);
        let record = t.record_now();
        assert_eq!(replay(&record).unwrap().final_hash, t.sim().state_hash());
    }

    #[test]
    fn hidden_time_does_not_count_toward_an_idle_pause() {
        let mut t = Trial::new(start(20)).unwrap();
        t.begin();
        t.run_ticks(10, right);
        t.run_ticks(IDLE_TICKS_BEFORE_PAUSE, idle);
        assert_eq!(t.pause_reason(), PauseReason::Idle);
        t.frame(10_000.0, idle);
        t.frame(20_000.0, idle); // 10 s of the 30 seen
        assert!(!t.page_hidden(), "still the same pause");
        // Hidden for an hour, then back: 20 s are left, counted from the return.
        t.frame(3_620_000.0, idle);
        assert_eq!(t.phase(), Phase::Paused);
        assert_eq!(t.pause_left_ms(3_620_000.0), 20_000.0);
        t.frame(3_639_999.0, idle);
        assert_eq!(t.phase(), Phase::Paused);
        t.frame(3_640_000.0, idle);
        assert_eq!(t.phase(), Phase::Finished(Outcome::Abandoned));
        assert_eq!(t.abandon_reason(), Some(EndReason::Idle));
    }

    #[test]
    fn hiding_the_page_outside_play_changes_nothing() {
        let mut t = Trial::new(start(20)).unwrap();
        assert!(!t.page_hidden(), "the overview simulates nothing anyway");
        assert_eq!(t.phase(), Phase::Overview);
        t.set_max_ticks(2);
        t.begin();
        t.run_ticks(5, right);
        assert!(!t.page_hidden());
        assert_eq!(t.phase(), Phase::Finished(Outcome::Abandoned));
    }

    #[test]
    fn the_overview_does_not_simulate() {
        let mut t = Trial::new(start(20)).unwrap();
        for i in 0..100 {
            assert_eq!(t.frame(i as f64 * TICK_MS, right), 0);
        }
        assert_eq!(t.sim().tick(), 0);
        assert_eq!(t.phase_name(), "overview");
        assert!(t.record().is_none());
    }

    #[test]
    fn a_frame_over_its_budget_draws_and_the_ticks_it_cut_are_not_owed() {
        // A device that manages one tick per frame (the budget spent after the first):
        // every frame runs one tick, however late it comes, so the game slows down and
        // keeps drawing instead of running ten ticks between pictures.
        let mut t = Trial::new(start(20)).unwrap();
        assert!(t.begin());
        let one_per_frame = |ran: u32| crate::clock::within_budget(ran, if ran == 0 { 0.0 } else { 60.0 });
        assert_eq!(t.frame_within(5000.0, right, one_per_frame), 1);
        for i in 1..=5 {
            let late = 5000.0 + f64::from(i) * 6.0 * TICK_MS;
            assert_eq!(t.frame_within(late, right, one_per_frame), 1, "frame {i}");
        }
        assert_eq!(t.sim().tick(), 6, "slow motion: 6 ticks in 30 ticks' time");
        // Back on a fast frame, only the time since the last frame is owed.
        assert_eq!(t.frame(5000.0 + 32.0 * TICK_MS, right), 2);
        // The report sent beside the record says so: 7 ticks in 32 ticks' wall time.
        let report = t.frame_report().unwrap();
        assert_eq!(
            report.ticks_per_second,
            Some((7.0 / 32.0 * 60.0_f64 * 10.0).round() / 10.0)
        );
        assert_eq!(
            report.frames_per_second,
            Some((6.0 / 32.0 * 60.0_f64 * 10.0).round() / 10.0)
        );
    }

    #[test]
    fn the_frame_report_leaves_the_overview_and_pauses_out() {
        let mut t = Trial::new(start(20)).unwrap();
        assert_eq!(t.frame(0.0, right), 0, "the overview runs nothing");
        assert!(t.begin());
        // Real time: a frame per tick from the first key, 60 ticks a second.
        for i in 0..=60 {
            t.frame(90_000.0 + f64::from(i) * TICK_MS, right);
        }
        assert!(t.page_hidden(), "a hidden page pauses");
        t.frame(91_500.0, right);
        assert_eq!(t.frame_report().unwrap().ticks_per_second, Some(60.0));
        assert_eq!(t.frame_report().unwrap().frames_per_second, Some(60.0));
    }

    #[test]
    fn the_first_key_starts_and_frames_run_logged_ticks() {
        let mut t = Trial::new(start(20)).unwrap();
        assert!(t.begin());
        assert!(!t.begin(), "only once");
        assert_eq!(t.frame(5000.0, right), 1, "first frame after the key runs a tick");
        assert_eq!(t.frame(5000.0 + 3.0 * TICK_MS, right), 3);
        assert_eq!(t.sim().tick(), 4);
        assert_eq!(t.phase_name(), "running");
        let s = t.state_json();
        assert_eq!(s["tick"], 4);
        assert_eq!(s["robots"], 20);
        assert_eq!(s["trial_id"], "trial-1");
        assert!(s["saved_id"].is_null());
        assert!(s["swarm_mean"][0].as_f64().unwrap() > 0.0);
        let goal = &s["goal"];
        assert!((goal[0].as_f64().unwrap() - 17.0).abs() < 1e-6);
        assert!((s["object"][0].as_f64().unwrap() - 10.0).abs() < 0.1);
    }

    #[test]
    fn the_length_limit_abandons_and_the_record_replays_to_the_same_state() {
        let mut t = Trial::new(start(50)).unwrap();
        t.set_max_ticks(90);
        t.begin();
        let mut i = 0u32;
        let mut keys = || {
            i += 1;
            ControlInput::keys(if i < 40 { Keys::RIGHT } else { Keys::UP | Keys::RIGHT })
        };
        t.frame(0.0, &mut keys);
        let mut now = 0.0;
        while t.phase() == Phase::Running {
            now += 4.0 * TICK_MS;
            t.frame(now, &mut keys);
        }
        assert_eq!(t.phase(), Phase::Finished(Outcome::Abandoned));
        assert_eq!(t.phase_name(), "abandoned");
        assert_eq!(t.sim().tick(), 90, "stops exactly at the limit");
        let record = t.record().unwrap();
        assert_eq!(record.completion_ticks, 90);
        assert_eq!(record.input.ticks(), 90);
        assert_eq!(record.variant.as_deref(), Some("constant-total-force"));
        let replayed = replay(&record).unwrap();
        assert_eq!(replayed.outcome, Outcome::Abandoned);
        assert_eq!(replayed.ticks, 90);
        assert_eq!(
            replayed.final_hash,
            t.sim().state_hash(),
            "the log is exactly what was simulated"
        );
    }

    #[test]
    fn a_win_stops_the_trial_and_is_saved_once() {
        // The varying-number scene with the hexagon already in the goal: won on tick 1.
        let game = &varying_number::GAME;
        let mut scene = game.scene(&ParameterValue::Integer(5), None, 1).unwrap();
        scene.workpieces[0].position = scene.goals[0].position;
        let sim = Simulation::new(scene, 1);
        let mut t = Trial::from_parts(start(5), game, game.default_variant(), sim);
        t.begin();
        assert_eq!(t.run_ticks(10, right), 1, "no ticks after the win");
        assert_eq!(t.phase_name(), "won");
        assert_eq!(t.frame(1e6, right), 0);

        let submission = t.start_saving().unwrap();
        assert_eq!(submission.trial_id, "trial-1", "the whole submission, under its trial");
        assert_eq!(Some(&submission.record), t.record().as_ref());
        assert_eq!(submission.record.outcome, Outcome::Won);
        assert_eq!(submission.record.completion_ticks, 1);
        assert_eq!(submission.diagnostics, None, "no running frame was measured");
        assert!(t.start_saving().is_none(), "sent once");
        assert_eq!(t.phase_name(), "won", "still won while saving");
        t.delivered(&Delivery::Stored(Receipt {
            id: "rec-9".into(),
            status: TrialStatus::Pending,
        }));
        assert_eq!(t.phase_name(), "saved");
        assert_eq!(t.state_json()["saved_id"], "rec-9");
        assert_eq!(t.state_json()["outcome"], "won");
    }

    #[test]
    fn the_submission_carries_the_frame_report_and_the_ending_is_told_in_the_cores_words() {
        let mut t = Trial::new(start(20)).unwrap();
        t.set_max_ticks(30);
        assert_eq!(t.ending(), None);
        t.begin();
        let mut now = 0.0;
        while t.phase() == Phase::Running {
            t.frame(now, right);
            now += TICK_MS;
        }
        let submission = t.start_saving().unwrap();
        assert!(submission.diagnostics.is_some());
        assert_eq!(submission.diagnostics, t.frame_report());
        let ending = t.ending().unwrap();
        assert_eq!(
            (ending.outcome, ending.end_reason),
            (Outcome::Abandoned, Some(EndReason::TimeLimit))
        );
        assert_eq!(
            swarm_core::trial_run::headline::headline(&ending),
            "Time is up: the limit is 0.5 seconds."
        );
    }

    /// A trial ended at a two-tick limit, its record handed over for saving.
    fn saving() -> Trial {
        let mut t = Trial::new(start(3)).unwrap();
        t.set_max_ticks(2);
        t.begin();
        t.run_ticks(5, ControlInput::default);
        assert!(t.start_saving().is_some());
        t
    }

    #[test]
    fn an_unanswered_save_is_queued_until_a_retry_is_acknowledged() {
        let mut t = saving();
        t.delivered(&Delivery::Queued {
            reason: "could not reach the server".into(),
            on_device: true,
        });
        assert_eq!(t.phase_name(), "queued");
        let s = t.state_json();
        assert_eq!(s["queued"]["reason"], "could not reach the server");
        assert_eq!(s["queued"]["on_device"], true);
        assert!(s["error"].is_null() && s["saved_id"].is_null());
        assert!(t.start_saving().is_none(), "queued is not sent again by the page loop");
        t.delivered(&Delivery::Stored(Receipt {
            id: "trial-1".into(),
            status: TrialStatus::Pending,
        }));
        assert_eq!(t.phase_name(), "saved");
        assert_eq!(t.state_json()["saved_id"], "trial-1");
        assert!(t.state_json()["queued"].is_null());
    }

    #[test]
    fn a_failed_save_is_the_error_phase_with_the_message() {
        let mut t = saving();
        t.delivered(&Delivery::Refused("trial already submitted".into()));
        assert_eq!(t.phase_name(), "error");
        assert_eq!(t.state_json()["error"], "trial already submitted");
    }

    #[test]
    fn a_sandbox_trial_takes_any_view_and_is_never_sent() {
        let mut t = Trial::sandbox(start(30), Some(Visualization::ConvexHull)).unwrap();
        assert!(t.is_sandbox());
        assert_eq!(t.sim().scene().visualization, Visualization::ConvexHull);
        t.set_max_ticks(3);
        t.begin();
        t.run_ticks(5, right);
        assert_eq!(t.phase(), Phase::Finished(Outcome::Abandoned));
        assert!(t.start_saving().is_none(), "nothing is submitted");
        assert_eq!(t.phase_name(), "finished");
    }

    #[test]
    fn a_held_pointer_is_input_and_keeps_the_game_from_pausing() {
        let mouse = Started {
            trial_id: "t".into(),
            game: "varying-control".into(),
            variant: None,
            parameter: ParameterValue::Choice("attractive".into()),
            seed: 1,
            controller: None,
        };
        let mut t = Trial::new(mouse).unwrap();
        t.begin();
        let held = || ControlInput::pointer(swarm_core::Vec2::new(10.0, 2.0));
        t.run_ticks(IDLE_TICKS_BEFORE_PAUSE + 10, held);
        assert_eq!(t.phase(), Phase::Running);
        assert_eq!(t.sim().pointer(), Some(swarm_core::Vec2::new(10.0, 2.0)));
        let record = t.record_now();
        assert_eq!(replay(&record).unwrap().final_hash, t.sim().state_hash());
    }

    #[test]
    fn unknown_games_and_variants_are_refused() {
        let mut s = start(3);
        s.game = "chess".into();
        assert!(Trial::new(s).err().unwrap().contains("chess"));
        let mut s = start(3);
        s.variant = Some("turbo".into());
        assert!(Trial::new(s).err().unwrap().contains("turbo"));
        let mut s = start(3);
        s.variant = None;
        assert_eq!(Trial::new(s).unwrap().state_json()["variant"], "constant-total-force");
    }
}
