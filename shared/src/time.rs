//! Simulated time. A trial's clock is the number of simulated ticks, never the wall clock,
//! so a slow browser gets slower frames, not slower robots or longer completion times.

/// Control ticks (and physics steps) per simulated second.
pub const TICK_HZ: u32 = 60;

/// Length of one tick in simulated seconds.
pub const DT: f32 = 1.0 / TICK_HZ as f32;

/// Converts a tick count into simulated seconds.
pub fn ticks_to_seconds(ticks: u32) -> f64 {
    f64::from(ticks) / f64::from(TICK_HZ)
}

/// Converts simulated seconds into whole ticks (rounded to the nearest tick).
pub fn seconds_to_ticks(seconds: f64) -> u32 {
    (seconds * f64::from(TICK_HZ)).round() as u32
}
