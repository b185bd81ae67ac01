//! How many device pixels per CSS pixel a game canvas is drawn at: the screen's own ratio
//! while frames keep up, less where they do not. A phone at devicePixelRatio 3 has nine
//! device pixels to rasterise per CSS pixel, in software on many phones, and that raster is
//! what made its frames slow (docs/performance.md, "Frames at a phone's pixel ratio"). The
//! governor steps the density down while the frames it measures are slow and back up when
//! they have been at the screen's rate for a while, remembering (with a growing wait) a
//! density that proved too slow. Pure, so it is tested natively; `page::Page` feeds it the
//! frames it drew and `page::canvas_fit` applies what it chooses. Only the picture's
//! resolution changes: the simulation and its ticks never see it.

/// The densities tried below the screen's ratio, highest first.
const STEPS: [f64; 3] = [2.0, 1.5, 1.0];
/// Frame intervals judged at a time (their median).
const WINDOW: usize = 30;
/// A window whose median interval is longer than this (under 50 frames a second) is slow;
/// one over twice as long (under 25) skips a level, so a phone far behind is at its
/// density within a few seconds.
const SLOW_MS: f64 = 20.0;
/// ... and one at most this long is at the screen's rate (60 Hz and faster screens).
const FAST_MS: f64 = 17.5;
/// Fast windows in a row (about 4 s at 60 Hz) before a higher density is tried.
const FAST_WINDOWS_TO_RAISE: u32 = 8;
/// Frames a density that proved slow is not tried again; doubled each time it does.
const FIRST_WAIT_FRAMES: u64 = 600;
/// An interval this long is a pause (overview, countdown, hidden page), not a frame.
const PAUSE_MS: f64 = 1000.0;

/// The density governor of one canvas.
#[derive(Clone, Debug, PartialEq)]
pub struct Governor {
    /// The densities it may use, highest (the screen's ratio) first.
    levels: Vec<f64>,
    at: usize,
    last_ms: Option<f64>,
    intervals: Vec<f64>,
    fast_windows: u32,
    frames: u64,
    /// Per level: the frame count before which it is not tried again, and the next wait.
    retry_after: Vec<u64>,
    wait: Vec<u64>,
}

impl Governor {
    /// For a screen of `ratio` device pixels per CSS pixel, starting at `start` (a density
    /// an earlier page chose, kept for the session) if it is one of its levels, else at the
    /// screen's ratio.
    pub fn new(ratio: f64, start: Option<f64>) -> Self {
        let ratio = if ratio.is_finite() && ratio > 0.0 { ratio } else { 1.0 };
        let mut levels = vec![ratio];
        levels.extend(STEPS.iter().copied().filter(|&s| s < ratio - 0.05));
        let at = start.and_then(|s| levels.iter().position(|&l| l == s)).unwrap_or(0);
        let n = levels.len();
        Self {
            levels,
            at,
            last_ms: None,
            intervals: Vec::with_capacity(WINDOW),
            fast_windows: 0,
            frames: 0,
            retry_after: vec![0; n],
            wait: vec![FIRST_WAIT_FRAMES; n],
        }
    }

    /// The density to draw at now.
    pub fn density(&self) -> f64 {
        self.levels[self.at]
    }

    /// A frame that drew at `now_ms` (the animation frame's timestamp); the new density if
    /// this frame changed it.
    pub fn drew(&mut self, now_ms: f64) -> Option<f64> {
        let last = self.last_ms.replace(now_ms)?;
        let interval = now_ms - last;
        if !(interval.is_finite() && interval > 0.0 && interval < PAUSE_MS) {
            return None;
        }
        self.frames += 1;
        self.intervals.push(interval);
        if self.intervals.len() < WINDOW {
            return None;
        }
        let median = median(&mut self.intervals);
        self.intervals.clear();
        if median > SLOW_MS {
            self.fast_windows = 0;
            let once = self.lower();
            return if median > 2.0 * SLOW_MS {
                self.lower().or(once)
            } else {
                once
            };
        }
        if median <= FAST_MS {
            self.fast_windows += 1;
            if self.fast_windows >= FAST_WINDOWS_TO_RAISE {
                // Tried at every fast window from then on, until the level above may be.
                let raised = self.raise();
                if raised.is_some() {
                    self.fast_windows = 0;
                }
                return raised;
            }
        } else {
            self.fast_windows = 0;
        }
        None
    }

    /// Frames stopped (a pause, a hidden page): the next frame starts a new interval.
    pub fn paused(&mut self) {
        self.last_ms = None;
    }

    fn lower(&mut self) -> Option<f64> {
        if self.at + 1 >= self.levels.len() {
            return None;
        }
        // The level left proved slow: not again for a while, and longer each time.
        self.retry_after[self.at] = self.frames + self.wait[self.at];
        self.wait[self.at] = self.wait[self.at].saturating_mul(2);
        self.at += 1;
        Some(self.density())
    }

    fn raise(&mut self) -> Option<f64> {
        if self.at == 0 || self.frames < self.retry_after[self.at - 1] {
            return None;
        }
        self.at -= 1;
        Some(self.density())
    }
}

fn median(values: &mut [f64]) -> f64 {
    values.sort_by(f64::total_cmp);
    values[values.len() / 2]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Feeds `n` frames `interval_ms` apart; the densities chosen on the way.
    fn frames(g: &mut Governor, now: &mut f64, n: usize, interval_ms: f64) -> Vec<f64> {
        let mut changes = Vec::new();
        for _ in 0..n {
            *now += interval_ms;
            changes.extend(g.drew(*now));
        }
        changes
    }

    #[test]
    fn a_phone_whose_frames_keep_up_stays_at_its_ratio() {
        let (mut g, mut now) = (Governor::new(3.0, None), 0.0);
        assert_eq!(g.density(), 3.0);
        assert!(frames(&mut g, &mut now, 2000, 16.7).is_empty());
        assert_eq!(g.density(), 3.0);
    }

    #[test]
    fn slow_frames_step_the_density_down_a_window_at_a_time_to_one() {
        let (mut g, mut now) = (Governor::new(3.0, None), 0.0);
        assert_eq!(
            frames(&mut g, &mut now, 29, 30.0),
            Vec::<f64>::new(),
            "one window is judged whole"
        );
        assert_eq!(frames(&mut g, &mut now, 2, 30.0), vec![2.0]);
        assert_eq!(frames(&mut g, &mut now, 200, 30.0), vec![1.5, 1.0]);
        assert_eq!(g.density(), 1.0, "never below one device pixel per CSS pixel");
        // Far behind (15 frames a second): two levels a window.
        let (mut g, mut now) = (Governor::new(3.0, None), 0.0);
        assert_eq!(frames(&mut g, &mut now, 200, 66.7), vec![1.5, 1.0]);
    }

    #[test]
    fn cheap_frames_raise_it_again_and_a_level_that_proved_slow_waits_longer_each_time() {
        let (mut g, mut now) = (Governor::new(2.0, None), 0.0);
        assert_eq!(frames(&mut g, &mut now, 31, 40.0), vec![1.5]);
        // Fast at 1.5: 2 is not tried before its wait of 600 frames, then after 8 fast windows.
        let back = frames(&mut g, &mut now, 600, 16.7);
        assert_eq!(back, vec![2.0]);
        // Slow again at 2: down, and this time 2 waits 1,200 frames.
        assert_eq!(frames(&mut g, &mut now, 30, 40.0), vec![1.5]);
        assert!(frames(&mut g, &mut now, 1000, 16.7).is_empty());
        assert_eq!(frames(&mut g, &mut now, 400, 16.7), vec![2.0]);
    }

    #[test]
    fn pauses_are_not_frames_and_a_start_density_is_kept_from_earlier() {
        let mut g = Governor::new(3.0, Some(1.0));
        assert_eq!(g.density(), 1.0);
        let mut now = 0.0;
        for _ in 0..100 {
            // A frame, then a countdown's second with nothing drawn: never a slow window.
            now += 16.7;
            assert_eq!(g.drew(now), None);
            now += 1500.0;
            assert_eq!(g.drew(now), None);
            g.paused();
        }
        assert_eq!(Governor::new(3.0, Some(2.5)).density(), 3.0, "not one of its levels");
    }

    #[test]
    fn a_screen_at_one_or_between_the_steps() {
        let mut g = Governor::new(1.0, None);
        let mut now = 0.0;
        assert!(frames(&mut g, &mut now, 300, 100.0).is_empty(), "nothing below 1");
        let g = Governor::new(1.25, None);
        assert_eq!(g.levels, vec![1.25, 1.0]);
        assert_eq!(Governor::new(f64::NAN, None).density(), 1.0);
    }
}
