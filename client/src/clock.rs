//! The fixed-step accumulator that turns animation-frame timestamps into simulation ticks,
//! the frame's time budget, and the one loop that forwards a frame's ticks to a run.
//!
//! The simulation always advances in whole 1/60 s ticks (the record is replayed tick by tick
//! on the server), so the browser's frame rate must only decide *when* ticks run, never how
//! long they are: a 144 Hz screen runs a tick on some frames and none on others, a 30 Hz one
//! runs two per frame. This struct is pure (no clocks of its own) so it is tested natively.

use swarm_core::input::ControlInput;
use swarm_core::time::TICK_HZ;

/// Length of one tick in milliseconds (the unit of `requestAnimationFrame` timestamps).
pub const TICK_MS: f64 = 1000.0 / TICK_HZ as f64;

/// Most ticks run in one frame (fewer when the frame's time budget runs out first:
/// [`TICK_BUDGET_MS`]). After a stall (a hidden tab, a GC pause, a slow machine) the
/// backlog is dropped instead of being caught up: catching up would make the next frames
/// even slower (the "spiral of death") and would move the robots in a burst the player never
/// saw. Simulated time, and so the completion time, simply pauses during the stall.
pub const MAX_TICKS_PER_FRAME: u32 = 10;

/// Wall time a frame may spend on its ticks before it stops and draws, in ms. A device too
/// slow for real time (a low-end phone at 500 robots) then runs fewer ticks than the clock
/// owes, drops the rest and draws: the game slows down smoothly instead of stalling for up
/// to ten ticks between pictures. 40 ms of ticks and a frame's drawing keep it above 12
/// frames a second wherever one tick and one drawing fit in 83 ms. The first tick of a frame
/// always runs, so the game never stops.
pub const TICK_BUDGET_MS: f64 = 40.0;

/// Whether another tick may run in this frame: the first always (`ran` 0), later ones while
/// the frame's ticks have taken less than [`TICK_BUDGET_MS`] (`spent_ms` since the first).
pub fn within_budget(ran: u32, spent_ms: f64) -> bool {
    ran == 0 || spent_ms < TICK_BUDGET_MS
}

/// A run that the page's frames drive tick by tick: the play page's trial, `/watch`'s
/// controller run and a lab run.
pub trait Ticked {
    /// Whether the next tick may run (the run has neither ended nor paused).
    fn ticking(&self) -> bool;
    /// One tick, with the input sampled for it (a run without a player ignores it).
    fn tick(&mut self, input: ControlInput);
}

/// Forwards up to `n` ticks to `run`, each with one `input()` sample, while it ticks and
/// `more(ran)` allows another (the frame's budget, [`within_budget`]; always true for the
/// manual clock's ticks). The ticks `more` cuts are not owed later: the run slows down.
/// Returns the ticks run.
pub fn forward(
    run: &mut impl Ticked,
    n: u32,
    mut input: impl FnMut() -> ControlInput,
    mut more: impl FnMut(u32) -> bool,
) -> u32 {
    let mut ran = 0;
    while ran < n && run.ticking() && more(ran) {
        run.tick(input());
        ran += 1;
    }
    ran
}

/// How early a tick may run. Frame timestamps jitter by a fraction of a millisecond around
/// 16.67 ms on a 60 Hz screen; without this slack that jitter would alternate 0 and 2 ticks
/// per frame and the motion would stutter. The accumulator may go this far negative, so the
/// long-run rate stays exactly 60 ticks per second.
const SLACK_MS: f64 = 1.0;

#[derive(Clone, Debug)]
pub struct FixedStep {
    tick_ms: f64,
    max_per_frame: u32,
    last_ms: Option<f64>,
    /// Time owed to the simulation, in ms, in `[-SLACK_MS, tick_ms)` between frames.
    acc_ms: f64,
}

impl Default for FixedStep {
    fn default() -> Self {
        Self::new()
    }
}

impl FixedStep {
    pub fn new() -> Self {
        Self::with_limits(TICK_MS, MAX_TICKS_PER_FRAME)
    }

    pub fn with_limits(tick_ms: f64, max_per_frame: u32) -> Self {
        Self {
            tick_ms,
            max_per_frame,
            last_ms: None,
            acc_ms: 0.0,
        }
    }

    /// Takes the timestamp of an animation frame and returns how many ticks to run in it.
    ///
    /// The first frame runs one tick at once, so the key press that started the trial moves
    /// the robots on the very next frame; later frames run the ticks their elapsed time pays
    /// for, at most `max_per_frame`. Timestamps that do not advance (equal, earlier, NaN)
    /// run nothing.
    pub fn advance(&mut self, now_ms: f64) -> u32 {
        let Some(last) = self.last_ms else {
            if now_ms.is_finite() {
                self.last_ms = Some(now_ms);
            }
            self.acc_ms = 0.0;
            return 1;
        };
        let dt = now_ms - last;
        // Equal, earlier or NaN stamps (NaN fails `is_finite`).
        if !dt.is_finite() || dt <= 0.0 {
            return 0;
        }
        self.last_ms = Some(now_ms);
        self.acc_ms += dt;
        let mut ticks = 0;
        while ticks < self.max_per_frame && self.acc_ms >= self.tick_ms - SLACK_MS {
            self.acc_ms -= self.tick_ms;
            ticks += 1;
        }
        if self.acc_ms >= self.tick_ms - SLACK_MS {
            // Clamped: forget the backlog (see MAX_TICKS_PER_FRAME).
            self.acc_ms = 0.0;
        }
        ticks
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Runs frames at a fixed interval and returns the ticks of each frame after the first.
    fn run(interval_ms: f64, frames: usize) -> Vec<u32> {
        let mut c = FixedStep::new();
        assert_eq!(c.advance(1000.0), 1, "the first frame runs one tick at once");
        (1..=frames)
            .map(|i| c.advance(1000.0 + i as f64 * interval_ms))
            .collect()
    }

    #[test]
    fn sixty_hz_runs_exactly_one_tick_per_frame() {
        assert!(run(TICK_MS, 600).iter().all(|&n| n == 1));
    }

    #[test]
    fn small_jitter_at_sixty_hz_does_not_stutter() {
        let mut c = FixedStep::new();
        c.advance(0.0);
        let mut t = 0.0;
        for i in 0..600 {
            t += TICK_MS + if i % 2 == 0 { 0.4 } else { -0.4 };
            assert_eq!(c.advance(t), 1, "frame {i}");
        }
    }

    #[test]
    fn the_budget_always_allows_a_frames_first_tick_and_then_stops() {
        assert!(within_budget(0, 1000.0), "the game never stops");
        assert!(within_budget(5, TICK_BUDGET_MS - 0.1));
        assert!(!within_budget(1, TICK_BUDGET_MS));
    }

    /// A run that ends after `left` ticks, logging each tick's input.
    struct Countdown {
        left: u32,
        inputs: Vec<ControlInput>,
    }

    impl Ticked for Countdown {
        fn ticking(&self) -> bool {
            self.left > 0
        }
        fn tick(&mut self, input: ControlInput) {
            self.left -= 1;
            self.inputs.push(input);
        }
    }

    #[test]
    fn forwarding_stops_at_n_at_the_runs_end_or_where_the_budget_says() {
        let mut run = Countdown {
            left: 5,
            inputs: Vec::new(),
        };
        let mut samples: u8 = 0;
        let mut input = || {
            samples += 1;
            ControlInput::keys(samples)
        };
        assert_eq!(forward(&mut run, 2, &mut input, |_| true), 2);
        assert_eq!(forward(&mut run, 10, &mut input, |ran| ran < 1), 1, "the budget");
        assert_eq!(forward(&mut run, 10, &mut input, |_| true), 2, "the run's end");
        assert_eq!(forward(&mut run, 10, &mut input, |_| true), 0);
        assert_eq!(
            run.inputs,
            (1..=5u8).map(ControlInput::keys).collect::<Vec<_>>(),
            "one sample per tick run, none more"
        );
    }

    #[test]
    fn thirty_hz_runs_two_ticks_per_frame() {
        assert!(run(2.0 * TICK_MS, 300).iter().all(|&n| n == 2));
    }

    #[test]
    fn high_refresh_rates_keep_sixty_ticks_per_second() {
        for hz in [75.0, 120.0, 144.0, 240.0] {
            let frames = (hz * 10.0) as usize; // 10 s
            let ticks: u32 = run(1000.0 / hz, frames).iter().sum();
            assert!((599..=601).contains(&ticks), "{hz} Hz: {ticks} ticks in 10 s");
            assert!(
                run(1000.0 / hz, frames).iter().all(|&n| n <= 1),
                "{hz} Hz never doubles up"
            );
        }
    }

    #[test]
    fn a_long_stall_is_clamped_and_the_backlog_dropped() {
        let mut c = FixedStep::new();
        c.advance(0.0);
        assert_eq!(c.advance(TICK_MS), 1);
        assert_eq!(c.advance(TICK_MS + 5000.0), MAX_TICKS_PER_FRAME, "5 s stall");
        assert_eq!(
            c.advance(2.0 * TICK_MS + 5000.0),
            1,
            "back to normal at once, no catch-up"
        );
    }

    #[test]
    fn a_stall_just_under_the_clamp_is_fully_caught_up() {
        let mut c = FixedStep::new();
        c.advance(0.0);
        assert_eq!(c.advance(8.0 * TICK_MS), 8);
        assert_eq!(c.advance(9.0 * TICK_MS), 1);
    }

    #[test]
    fn timestamps_that_do_not_advance_run_nothing() {
        let mut c = FixedStep::new();
        c.advance(100.0);
        assert_eq!(c.advance(100.0), 0);
        assert_eq!(c.advance(50.0), 0, "backwards");
        assert_eq!(c.advance(f64::NAN), 0);
        assert_eq!(c.advance(100.0 + TICK_MS), 1, "the earlier bad stamps changed nothing");
    }

    #[test]
    fn long_run_rate_is_exact_for_irregular_frames() {
        let mut c = FixedStep::new();
        let mut total = c.advance(0.0);
        let mut t = 0.0;
        // Frame intervals cycling through 7, 16, 25 and 33 ms: 81 ms per 4 frames.
        for i in 0..4000 {
            t += [7.0, 16.0, 25.0, 33.0][i % 4];
            total += c.advance(t);
        }
        let expected = 1.0 + t / TICK_MS;
        assert!((f64::from(total) - expected).abs() <= 1.5, "{total} vs {expected}");
    }
}
