//! The replay page's state, free of the browser: the trial's [`Track`], playing or paused at
//! a speed from ¼× to 16× on the frame clock, the view it is drawn in, the overlays, and the
//! automatic controller's race on the same level and seed (a second track, its log
//! computed once when the race is first asked for). What the replay found is compared with
//! what the server stored: the outcome, the completion tick and the final-state hash.

use swarm_core::controller::ai_trial::{self, AiOutcome};
use swarm_core::controller::autopilot::Autopilot;
use swarm_core::controller::config::Preset;
use swarm_core::game::GameDefinition;
use swarm_core::hash::format_hash;
use swarm_core::record::TrialRecord;
use swarm_core::replay_protocol::{ReplayOverlay, ReplayView};
use swarm_core::sim::Simulation;
use swarm_core::trial_run::TrialRules;
use swarm_core::verify::PlayedBy;
use swarm_core::visualization::Visualization;

use super::track::Track;
use crate::clock::{FixedStep, MAX_TICKS_PER_FRAME, TICK_MS};

/// The preset that races the player: `/watch`'s default, the paper's full controller.
pub const RACE_PRESET: Preset = Preset::ViPfOr;

pub struct ReplaySession {
    game: &'static GameDefinition,
    view: ReplayView,
    track: Track,
    /// The controller's run on the same level and seed, once asked for; `Err`: why there is
    /// none.
    race: Option<Result<Track, String>>,
    /// How the race's trial ends, and when (known once it is computed).
    race_result: Option<(AiOutcome, u32)>,
    playing: bool,
    /// A seek under way: the tick it goes to, reached a frame's budget at a time so the page
    /// never stalls (the first seek to the end of a long trial simulates all of it).
    seeking: Option<u32>,
    speed: f64,
    clock: FixedStep,
    /// The view drawn; `None`: the player's own.
    shown_view: Option<Visualization>,
    overlays: Vec<ReplayOverlay>,
}

/// What the replay reached, held against the stored trial.
#[derive(Clone, Debug, PartialEq)]
pub struct Agreement {
    pub outcome_agrees: bool,
    pub ticks_agree: bool,
    /// `None`: the server kept no hash (a trial not verified, or verified before hashes).
    pub hash_agrees: Option<bool>,
    pub final_hash: String,
}

impl ReplaySession {
    /// The replay of `view`, whose game is `game` (the definition it was played under).
    pub fn new(game: &'static GameDefinition, view: ReplayView) -> Result<Self, String> {
        let record = &view.record;
        let checked = record.validate_for(game).map_err(|e| e.to_string())?;
        let by = PlayedBy::of_controller(view.controller.as_deref())?;
        let sim = Simulation::for_trial(game, &record.parameter, Some(checked.variant()), record.seed)
            .map_err(|e| e.to_string())?;
        let track = Track::new(sim, by.rules(game), record.input.iter().collect());
        Ok(Self {
            game,
            view,
            track,
            race: None,
            race_result: None,
            playing: false,
            seeking: None,
            speed: 1.0,
            clock: FixedStep::new(),
            shown_view: None,
            overlays: ReplayOverlay::ALL.into_iter().filter(|o| o.on_at_first()).collect(),
        })
    }

    pub fn game(&self) -> &'static GameDefinition {
        self.game
    }

    pub fn record(&self) -> &TrialRecord {
        &self.view.record
    }

    pub fn stored(&self) -> &ReplayView {
        &self.view
    }

    pub fn track(&self) -> &Track {
        &self.track
    }

    pub fn tick(&self) -> u32 {
        self.track.tick()
    }

    pub fn last_tick(&self) -> u32 {
        self.track.last_tick()
    }

    pub fn is_playing(&self) -> bool {
        self.playing
    }

    pub fn speed(&self) -> f64 {
        self.speed
    }

    /// The view the swarm is drawn in: the chosen one, or the player's.
    pub fn shown_view(&self) -> Visualization {
        self.shown_view.unwrap_or(self.track.sim().scene().visualization)
    }

    pub fn played_view(&self) -> Visualization {
        self.track.sim().scene().visualization
    }

    pub fn set_view(&mut self, view: Option<Visualization>) {
        self.shown_view = view;
    }

    pub fn overlay(&self, overlay: ReplayOverlay) -> bool {
        self.overlays.contains(&overlay)
    }

    /// Turns an overlay on or off; the race's run is computed when it is first turned on.
    pub fn set_overlay(&mut self, overlay: ReplayOverlay, on: bool) {
        self.overlays.retain(|o| *o != overlay);
        if on {
            self.overlays.push(overlay);
            if overlay == ReplayOverlay::Race && self.race.is_none() {
                self.race = Some(self.race_track().map(|(track, result)| {
                    self.race_result = Some(result);
                    track
                }));
                // The race catches up with the replay in the next frames.
                self.seek(self.shown_tick());
            }
        }
    }

    /// The controller's track, while the race is shown.
    pub fn race(&self) -> Option<&Track> {
        match &self.race {
            Some(Ok(track)) if self.overlay(ReplayOverlay::Race) => Some(track),
            _ => None,
        }
    }

    /// How the race's trial ends and at which tick, while the race is shown.
    pub fn race_result(&self) -> Option<(AiOutcome, u32)> {
        self.race().and(self.race_result)
    }

    /// Why the race cannot be run, once asked for.
    pub fn race_error(&self) -> Option<&str> {
        match &self.race {
            Some(Err(why)) if self.overlay(ReplayOverlay::Race) => Some(why),
            _ => None,
        }
    }

    pub fn toggle_play(&mut self) {
        if self.playing {
            self.playing = false;
        } else {
            if self.track.at_end() {
                self.seek_now(0);
            }
            self.playing = true;
            self.reset_clock();
        }
    }

    pub fn pause(&mut self) {
        self.playing = false;
    }

    pub fn set_speed(&mut self, speed: f64) {
        self.speed = speed;
        self.reset_clock();
    }

    /// The ticks the frame at `now_ms` is due while playing, each allowed by `more(ran)`
    /// (the frame's budget); the number run. Stops at the end; none while a seek is under
    /// way (the page goes on with it: [`Self::go_on_seeking`]).
    pub fn frame(&mut self, now_ms: f64, more: impl FnMut(u32) -> bool) -> u32 {
        if self.seeking.is_some() {
            return 0;
        }
        if !self.playing {
            return 0;
        }
        let due = self.clock.advance(now_ms);
        let n = if self.speed >= 1.0 {
            due * self.speed as u32
        } else {
            due
        };
        let ran = self.track.forward(n, more);
        self.follow();
        if self.track.at_end() {
            self.playing = false;
        }
        ran
    }

    /// `n` ticks now, whatever the clock (a browser test's manual clock), after finishing a
    /// seek under way; the number run.
    pub fn run_ticks(&mut self, n: u32) -> u32 {
        self.go_on_seeking(|_| true);
        let ran = self.track.forward(n, |_| true);
        self.follow();
        ran
    }

    /// The tick a seek under way goes to.
    pub fn seeking(&self) -> Option<u32> {
        self.seeking
    }

    /// The tick the scrub bar shows: where a seek goes, else where the replay is.
    pub fn shown_tick(&self) -> u32 {
        self.seeking.unwrap_or_else(|| self.tick())
    }

    /// Ticks of the seek under way while `more(ran)` allows, the replay's then the race's;
    /// the number run.
    pub fn go_on_seeking(&mut self, mut more: impl FnMut(u32) -> bool) -> u32 {
        let Some(target) = self.seeking else { return 0 };
        let mut ran = 0;
        while more(ran) {
            let stepped = if self.track.tick() < target {
                self.track.step()
            } else {
                match &mut self.race {
                    Some(Ok(race)) if race.tick() < target.min(race.last_tick()) => race.step(),
                    _ => false,
                }
            };
            if !stepped {
                self.seeking = None;
                self.reset_clock();
                break;
            }
            ran += 1;
        }
        ran
    }

    /// One tick on, paused.
    pub fn step(&mut self) {
        self.playing = false;
        self.go_on_seeking(|_| true);
        self.track.step();
        self.follow();
    }

    /// One tick back, paused.
    pub fn step_back(&mut self) {
        self.playing = false;
        let t = self.track.tick();
        self.seek_now(t.saturating_sub(1));
    }

    /// Starts a seek to tick `target` (clamped), keeping play or pause: going back restores
    /// a snapshot at once, the ticks from there come in the next frames
    /// ([`Self::go_on_seeking`]).
    pub fn seek(&mut self, target: u32) {
        let target = self.track.rewind_for(target);
        if let Some(Ok(race)) = &mut self.race {
            race.rewind_for(target);
        }
        self.seeking = Some(target);
    }

    /// [`Self::seek`] to the end at once (the tests').
    pub fn seek_now(&mut self, target: u32) {
        self.seek(target);
        self.go_on_seeking(|_| true);
    }

    /// The replay's findings against the stored trial, once its end is reached.
    pub fn agreement(&self) -> Option<Agreement> {
        let ending = self.track.ending()?;
        let record = &self.view.record;
        let final_hash = format_hash(ending.final_hash);
        Some(Agreement {
            outcome_agrees: ending.end.is_ok_and(|e| e.outcome() == record.outcome),
            ticks_agree: ending.tick == record.completion_ticks,
            hash_agrees: self.view.final_hash.as_ref().map(|h| *h == final_hash),
            final_hash,
        })
    }

    /// The race keeps to the replay's tick (or its own end, if it finished sooner).
    fn follow(&mut self) {
        let t = self.track.tick();
        if let Some(Ok(race)) = &mut self.race {
            race.seek(t);
        }
    }

    fn reset_clock(&mut self) {
        self.clock = if self.speed >= 1.0 {
            FixedStep::new()
        } else {
            FixedStep::with_limits(TICK_MS / self.speed, MAX_TICKS_PER_FRAME)
        };
    }

    /// The automatic controller's trial on the trial's own scene and seed, played through
    /// to get its log, as a track to race beside the player's.
    fn race_track(&self) -> Result<(Track, (AiOutcome, u32)), String> {
        let record = &self.view.record;
        let cannot = || format!("the automatic controller cannot drive {}", self.game.title);
        if self.game.automatic_controller.is_none() {
            return Err(cannot());
        }
        let variant = self
            .game
            .variant(record.variant.as_deref())
            .map_err(|e| e.to_string())?;
        let scene = self
            .game
            .scene(&record.parameter, Some(variant), record.seed)
            .map_err(|e| e.to_string())?;
        let config = RACE_PRESET.config();
        let timeout = config.timeout_ticks.min(self.game.max_ticks);
        let pilot = Autopilot::for_scene(&scene, config).ok_or_else(cannot)?;
        let trial = ai_trial::run(scene.clone(), pilot, record.seed, timeout);
        let track = Track::new(
            Simulation::new(scene, record.seed),
            TrialRules::for_controller(timeout),
            trial.input.iter().collect(),
        );
        Ok((track, (trial.outcome, trial.ticks)))
    }
}
