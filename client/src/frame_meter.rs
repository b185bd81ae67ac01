//! The browser's own report of how smoothly a trial ran: simulated ticks per wall second and
//! frames per second over its running phase. Sent beside the record, outside what is
//! replayed, so a researcher can spot trials played in slow motion on a device too slow for
//! real time (the frame's time budget, `clock::TICK_BUDGET_MS`, cuts ticks there). Nothing
//! checks it: it is what the page measured, stated as such in the data dictionary.

/// The highest rate reported; a higher measure is cut to this.
pub use swarm_core::record::MAX_REPORTED_RATE as MAX_RATE;
/// The report sent: the two rates, per wall second, to one decimal (this page measures
/// both, or neither yet).
pub use swarm_core::trial_protocol::FrameReport;

/// Counts running frames, the ticks they ran and the wall time between them. A frame outside
/// the running phase (the overview, a pause, a hidden page) breaks the count, so the time
/// until the next running frame is not measured.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FrameMeter {
    last_ms: Option<f64>,
    measured_ms: f64,
    frames: u32,
    ticks: u32,
}

impl FrameMeter {
    /// A frame of the running phase at `now_ms` that ran `ticks`. Its ticks count once the
    /// time since the previous running frame is known (the first frame after a break only
    /// starts the clock).
    pub fn running(&mut self, now_ms: f64, ticks: u32) {
        if let Some(last) = self.last_ms {
            let dt = now_ms - last;
            if !(dt.is_finite() && dt > 0.0) {
                return;
            }
            self.measured_ms += dt;
            self.frames += 1;
            self.ticks += ticks;
        }
        if now_ms.is_finite() {
            self.last_ms = Some(now_ms);
        }
    }

    /// A frame outside the running phase.
    pub fn stopped(&mut self) {
        self.last_ms = None;
    }

    /// The rates so far; `None` before two running frames.
    pub fn report(&self) -> Option<FrameReport> {
        if self.measured_ms <= 0.0 {
            return None;
        }
        let per_second = |n: u32| (f64::from(n) * 1000.0 / self.measured_ms).min(MAX_RATE);
        let tenth = |x: f64| (x * 10.0).round() / 10.0;
        Some(FrameReport {
            ticks_per_second: Some(tenth(per_second(self.ticks))),
            frames_per_second: Some(tenth(per_second(self.frames))),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_real_time_trial_reports_sixty_ticks_and_its_frame_rate() {
        let mut m = FrameMeter::default();
        assert_eq!(m.report(), None);
        // 30 Hz frames, two ticks each: real time.
        for i in 0..=90 {
            m.running(f64::from(i) * 1000.0 / 30.0, if i == 0 { 1 } else { 2 });
        }
        assert_eq!(
            m.report(),
            Some(FrameReport {
                ticks_per_second: Some(60.0),
                frames_per_second: Some(30.0)
            })
        );
    }

    #[test]
    fn slow_motion_shows_and_pauses_are_not_measured() {
        let mut m = FrameMeter::default();
        // 8 frames a second, one tick each (the budget cut the rest): 8 ticks a second.
        for i in 0..=8 {
            m.running(f64::from(i) * 125.0, 1);
        }
        m.stopped();
        // A minute of pause, then the same again: the minute does not count.
        for i in 0..=8 {
            m.running(61_000.0 + f64::from(i) * 125.0, 1);
        }
        let r = m.report().unwrap();
        assert_eq!((r.ticks_per_second, r.frames_per_second), (Some(8.0), Some(8.0)));
    }

    #[test]
    fn clocks_that_stand_still_or_go_back_add_nothing_and_rates_are_bounded() {
        let mut m = FrameMeter::default();
        m.running(100.0, 1);
        m.running(100.0, 5);
        m.running(50.0, 5);
        m.running(f64::NAN, 5);
        assert_eq!(m.report(), None);
        m.running(100.01, 50);
        assert_eq!(m.report().unwrap().ticks_per_second, Some(MAX_RATE));
    }
}
