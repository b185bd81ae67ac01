//! The original's numbers to set beside the lab's (docs/notes/sandbox-control-laws.md
//! §3.3): per gain, the 10 → 90 % rise and the 2 % settling in frames and the overshoot,
//! of the Box2D point-mass model that every recorded response matches (Kp 100 excepted);
//! and the two numbers the paper quotes for Kp 4, Kd 1.

/// (Kp, Kd, rise in frames, overshoot %, settling in frames).
const ORIGINAL: [(f32, f32, f64, f64, u32); 10] = [
    (1.0, 1.0, 134.7, 0.0, 245),
    (2.0, 1.0, 60.8, 0.0, 110),
    (4.0, 1.0, 26.2, 1.11, 40),
    (5.0, 1.0, 20.6, 3.38, 54),
    (8.0, 1.0, 13.1, 10.71, 43),
    (10.0, 1.0, 10.9, 14.91, 51),
    (100.0, 1.0, 2.4, 61.46, 47),
    (4.0, 0.5, 16.2, 20.70, 88),
    (4.0, 2.0, 63.3, 0.0, 115),
    (4.0, 4.0, 133.0, 0.0, 238),
];

/// The original's response at these gains: (rise frames, overshoot %, settling frames).
pub fn original(kp: f32, kd: f32) -> Option<(f64, f64, u32)> {
    ORIGINAL
        .iter()
        .find(|o| o.0 == kp && o.1 == kd)
        .map(|&(_, _, rise, overshoot, settling)| (rise, overshoot, settling))
}

/// The paper's §VI figures for Kp 4, Kd 1: overshoot 1 %, rise 1.52 s, which is the
/// browser's wall-clock time of about 26 frames at 17–20 frames/s.
pub const PAPER_OVERSHOOT_PCT: f64 = 1.0;
pub const PAPER_RISE_S: f64 = 1.52;
