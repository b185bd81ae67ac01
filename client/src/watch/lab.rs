//! A watched run of the control-law lab (`/watch?world=lab-…`), free of the browser: the
//! core's [`LabRun`], one of its ticks per simulated tick as the headless `swarmcontrol lab`
//! steps it, with the watch page's pause, single steps and speeds. Nobody takes over: the
//! laws have no keys to hand the swarm back to. What the overlays draw comes from the last
//! [`LabSample`].

use swarm_core::input::ControlInput;
use swarm_core::lab::scenes::LabScene;
use swarm_core::lab::{LabRun, LabSample};
use swarm_core::watch_protocol::Speed;

use super::overlay::Toggles;
use crate::clock::{self, FixedStep, Ticked};
use crate::render::controller::{Arrow, Ellipse, Marks};

/// The control arrow's scale: the lab's u is in newtons per robot, about 20 at the start of a
/// 5 m step with Kp = 4, so one world unit of arrow per 10 N keeps it on the field.
const NEWTONS_PER_ARROW_UNIT: f32 = 10.0;

pub struct LabWatch {
    scene: LabScene,
    run: LabRun,
    seed: u64,
    last: Option<LabSample>,
    paused: bool,
    hidden: bool,
    speed: Speed,
    clock: FixedStep,
}

impl LabWatch {
    pub fn new(scene: LabScene, noise: Option<f32>, seed: u64) -> Self {
        Self {
            scene,
            run: LabRun::new(scene.setup(noise), seed),
            seed,
            last: None,
            paused: false,
            hidden: false,
            speed: Speed::X1,
            clock: FixedStep::new(),
        }
    }

    pub fn scene(&self) -> LabScene {
        self.scene
    }

    pub fn seed(&self) -> u64 {
        self.seed
    }

    pub fn run(&self) -> &LabRun {
        &self.run
    }

    /// The last tick's sample (none before the first tick).
    pub fn sample(&self) -> Option<&LabSample> {
        self.last.as_ref()
    }

    pub fn is_finished(&self) -> bool {
        self.run.is_done()
    }

    pub fn is_paused(&self) -> bool {
        self.paused
    }

    pub fn speed(&self) -> u32 {
        self.speed.ticks()
    }

    /// One animation frame: the clock's ticks times the speed. Returns the ticks run.
    /// `more(ran)` is the frame's time budget, as on the controller's runs.
    pub fn frame(&mut self, now_ms: f64, more: impl FnMut(u32) -> bool) -> u32 {
        if self.paused || self.hidden || self.is_finished() {
            return 0;
        }
        let n = self.clock.advance(now_ms) * self.speed.ticks();
        clock::forward(self, n, ControlInput::default, more)
    }

    /// Up to `n` ticks, stopping at the run's end.
    pub fn run_ticks(&mut self, n: u32) -> u32 {
        clock::forward(self, n, ControlInput::default, |_| true)
    }

    pub fn toggle_pause(&mut self) {
        self.paused = !self.paused;
        if !self.paused {
            self.clock = FixedStep::new();
        }
    }

    /// Pauses (if running) and runs one tick.
    pub fn step(&mut self) -> bool {
        self.paused = true;
        self.run_ticks(1) == 1
    }

    /// Hidden, the run stands still; shown again, a fresh clock (the time away is not owed).
    pub fn set_hidden(&mut self, hidden: bool) {
        if self.hidden && !hidden {
            self.clock = FixedStep::new();
        }
        self.hidden = hidden;
    }

    pub fn set_speed(&mut self, speed: Speed) {
        self.speed = speed;
    }

    /// The hybrid's mode as the page names it, or the law's one mode.
    pub fn mode_name(&self) -> &'static str {
        let Some(s) = &self.last else { return "Starting" };
        match (s.band.is_some(), s.flags.x, s.flags.y) {
            (false, _, _) if s.reference.is_some() => "Variance control",
            (false, _, _) => "Mean control",
            (true, false, false) => "Tracking the mean",
            (true, true, true) => "Gathering (x and y)",
            (true, true, false) => "Gathering x",
            (true, false, true) => "Gathering y",
        }
    }
}

impl Ticked for LabWatch {
    fn ticking(&self) -> bool {
        !self.is_finished()
    }

    /// The law alone steers: a lab run takes no input.
    fn tick(&mut self, _input: ControlInput) {
        self.last = Some(self.run.step());
    }
}

/// The marks of a sample: the mean, the variance ellipse (standard deviations as semi-axes),
/// the hybrid's thresholds (√σ²max, √σ²min) or the variance law's reference (√σ²ref) as
/// circles about the mean, the goal, and the control vector from the mean.
pub fn marks(s: &LabSample, on: Toggles) -> Marks {
    let circle = |r2: f32| Ellipse {
        center: s.mean,
        rx: r2.max(0.0).sqrt(),
        ry: r2.max(0.0).sqrt(),
    };
    let mut m = Marks::default();
    if on.statistics {
        m.mean = Some(s.mean);
        m.variance = Some(Ellipse {
            center: s.mean,
            rx: s.var_x.max(0.0).sqrt(),
            ry: s.var_y.max(0.0).sqrt(),
        });
        m.band_max = s.band.map(|b| circle(b.max));
        m.band_min = s.band.map(|b| circle(b.min)).or(s.reference.map(circle));
    }
    if on.control {
        m.corner = Some(s.goal);
        m.control = Some(Arrow {
            from: s.mean,
            to: s.mean + s.control / NEWTONS_PER_ARROW_UNIT,
        });
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_watched_run_steps_the_same_run_as_the_headless_lab() {
        let mut w = LabWatch::new(LabScene::HybridCoded, None, 7);
        assert_eq!(w.run_ticks(300), 300);
        let mut headless = LabRun::new(LabScene::HybridCoded.setup(None), 7);
        let last = (0..300).map(|_| headless.step()).last().unwrap();
        assert_eq!(w.sample(), Some(&last));
        assert_eq!(w.mode_name(), "Tracking the mean");
    }

    #[test]
    fn paused_runs_nothing_and_a_step_runs_one_tick() {
        let mut w = LabWatch::new(LabScene::Mean, None, 1);
        w.toggle_pause();
        assert_eq!(w.frame(0.0, |_| true), 0);
        assert!(w.step());
        assert_eq!(w.sample().unwrap().tick, 1);
        assert!(w.is_paused());
    }

    #[test]
    fn the_marks_follow_the_law() {
        let mut w = LabWatch::new(LabScene::Variance, None, 1);
        w.run_ticks(10);
        let s = *w.sample().unwrap();
        let m = marks(&s, Toggles::ALL_ON);
        let reference = s.reference.unwrap().sqrt();
        assert_eq!(m.band_min.unwrap().rx, reference, "the reference circle");
        assert_eq!(m.band_max, None, "no thresholds without a hybrid");
        assert_eq!((m.mean, m.corner), (Some(s.mean), Some(s.goal)));
        let mut hybrid = LabWatch::new(LabScene::HybridPaper, None, 1);
        hybrid.run_ticks(1);
        let m = marks(hybrid.sample().unwrap(), Toggles::ALL_ON);
        let band = hybrid.sample().unwrap().band.unwrap();
        assert_eq!(m.band_max.unwrap().rx, band.max.sqrt());
        let off = Toggles {
            statistics: false,
            control: false,
            ..Toggles::ALL_ON
        };
        assert_eq!(marks(&s, off), Marks::default());
    }
}
