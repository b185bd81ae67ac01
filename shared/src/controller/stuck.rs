//! The stuck rule (docs/original.md C3.9) and what it does to the mode switch and the corner (C3.4,
//! C3.5).
//!
//! As coded, a window starts with the swarm mean x̄₀ at t₀; once the window has run, the
//! mean's displacement |x̄ − x̄₀| is compared with `stuck_distance` (0.1 m):
//! * below it, variance mode is forced (`flagVar = true`) and the stuck flag `timer_var` set;
//! * otherwise push mode is forced (`flagVar = false`) and the flag cleared. This else branch
//!   is kept on purpose: every preset ran it, and it overrides the hysteresis every 5 s
//!   whenever the swarm moved (C3.9, C5.3);
//! * either way a new window starts at the current mean.
//!
//! The tracked point is the swarm mean x̄ as in the code (the config's `stuck_distance` is
//! documented as |x̄ − x̄₀|), not the object's COM. The original's 5 s were wall-clock with a
//! strict `>`; here a window is exactly `stuck_window_ticks` (300) ticks (C5.2.4).

use super::config::ControllerConfig;
use super::hysteresis::{euclidean, nearest_corner, Band, Hysteresis, Mode};
use crate::Vec2;

/// The outcome of a finished window.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    /// The mean moved less than `stuck_distance`: force variance mode, set the stuck flag.
    Stuck,
    /// It moved at least that far: force push mode, clear the flag.
    Moving,
}

impl Verdict {
    /// The mode the verdict forces (call before the hysteresis update of the same tick).
    pub fn mode(self) -> Mode {
        match self {
            Self::Stuck => Mode::Variance,
            Self::Moving => Mode::Push,
        }
    }

    /// Forces that mode on the switch.
    pub fn apply(self, switch: &mut Hysteresis) {
        switch.set(self.mode());
    }
}

/// The tick-based window tracker: `timer_var` and the window's start.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StuckWindow {
    /// Tick and mean at the window's start; `None` before the first tick.
    start: Option<(u32, Vec2)>,
    stuck: bool,
}

impl StuckWindow {
    /// One tick at `now` with the swarm mean `mean`. The first call starts the window; a
    /// verdict comes when `stuck_window_ticks` have passed since its start, and a new window
    /// starts at that tick's mean.
    pub fn update(&mut self, now: u32, mean: Vec2, cfg: &ControllerConfig) -> Option<Verdict> {
        let Some((t0, m0)) = self.start else {
            self.start = Some((now, mean));
            return None;
        };
        if now.wrapping_sub(t0) < cfg.stuck_window_ticks {
            return None;
        }
        self.start = Some((now, mean));
        self.stuck = euclidean(mean, m0) < cfg.stuck_distance;
        Some(if self.stuck { Verdict::Stuck } else { Verdict::Moving })
    }

    /// The stuck flag `timer_var`: set by the last window's verdict.
    pub fn is_stuck(&self) -> bool {
        self.stuck
    }
}

/// The variance-mode corner while stuck (C3.5): the corner nearest to the **object's COM**,
/// stepped back by the configuration's `stuck_corner` (k − 1, 0 → 1; FlowAroundOnly can end
/// at 0).
pub fn stuck_corner(object: Vec2, cfg: &ControllerConfig) -> usize {
    let k = nearest_corner(&cfg.layout.corners, object, euclidean).expect("the corner list is not empty");
    cfg.stuck_corner.apply(k)
}

/// The band of C3.4 with the stuck override: while stuck, with the swarm mean within
/// `stuck_override_radius` of the object and no re-gather running, σ²min drops to
/// `stuck_sigma_min` (0.1), so variance mode persists until the next verdict.
pub fn override_band(
    band: Band,
    stuck: bool,
    object: Vec2,
    mean: Vec2,
    regather_active: bool,
    cfg: &ControllerConfig,
) -> Band {
    if stuck && !regather_active && euclidean(object, mean) < cfg.stuck_override_radius {
        band.with_min(cfg.stuck_sigma_min)
    } else {
        band
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::controller::config::Preset;

    fn cfg() -> ControllerConfig {
        Preset::ViPfOr.config()
    }

    #[test]
    fn a_moving_swarm_never_triggers() {
        let c = cfg();
        let mut w = StuckWindow::default();
        // 0.001 m per tick: 0.3 m per window, well above 0.1.
        for now in 0..3000 {
            let v = w.update(now, Vec2::new(2.0 + 0.001 * now as f32, 17.0), &c);
            assert_ne!(v, Some(Verdict::Stuck), "tick {now}");
            assert!(!w.is_stuck());
        }
    }

    #[test]
    fn a_still_swarm_triggers_exactly_at_the_window_end_and_the_window_restarts() {
        let c = cfg();
        assert_eq!(c.stuck_window_ticks, 300);
        let mut w = StuckWindow::default();
        let mut verdicts = Vec::new();
        // Jitter of 0.04 m stays below 0.1.
        for now in 10..911 {
            let jitter = if now % 2 == 0 { 0.04 } else { 0.0 };
            if let Some(v) = w.update(now, Vec2::new(5.0 + jitter, 17.0), &c) {
                verdicts.push((now, v));
            }
        }
        assert_eq!(
            verdicts,
            [(310, Verdict::Stuck), (610, Verdict::Stuck), (910, Verdict::Stuck)]
        );
        assert!(w.is_stuck());
        // Moving in the next window clears the flag and forces push mode.
        let mut verdict = None;
        for now in 911..=1210 {
            verdict = w.update(now, Vec2::new(5.0 + 0.002 * (now - 910) as f32, 17.0), &c);
        }
        assert_eq!(verdict, Some(Verdict::Moving));
        assert!(!w.is_stuck());
    }

    #[test]
    fn the_threshold_is_strict_and_the_verdict_forces_the_mode() {
        let c = cfg();
        let mut w = StuckWindow::default();
        w.update(0, Vec2::ZERO, &c);
        assert_eq!(w.update(300, Vec2::new(0.1, 0.0), &c), Some(Verdict::Moving));
        assert_eq!(w.update(600, Vec2::new(0.1, 0.099), &c), Some(Verdict::Stuck));
        let mut h = Hysteresis::default();
        Verdict::Stuck.apply(&mut h);
        assert_eq!(h.mode(), Mode::Variance);
        Verdict::Moving.apply(&mut h);
        assert_eq!(h.mode(), Mode::Push);
    }

    #[test]
    fn stuck_corner_and_override_band() {
        let c = cfg();
        // The object's start (7, 15.5) is nearest to corner 3 (1, 13): stuck steps back to 2.
        assert_eq!(stuck_corner(Vec2::new(7.0, 15.5), &c), 2);
        assert_eq!(stuck_corner(Vec2::new(2.0, 18.0), &c), 1, "0 → 1");
        assert_eq!(stuck_corner(Vec2::new(2.0, 18.0), &Preset::ViPf.config()), 0);
        let band = Band { max: 13.5, min: 7.5 };
        let b = Vec2::new(7.0, 15.5);
        let near = Vec2::new(5.0, 16.0);
        assert_eq!(override_band(band, true, b, near, false, &c).min, 0.1);
        assert_eq!(override_band(band, false, b, near, false, &c), band);
        assert_eq!(override_band(band, true, b, near, true, &c), band, "re-gather");
        assert_eq!(override_band(band, true, b, Vec2::new(2.0, 18.0), false, &c), band);
    }
}
