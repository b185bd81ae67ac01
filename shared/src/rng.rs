//! The one random generator of the simulation: PCG32 (rand_pcg), seeded by the trial seed.
//!
//! Each purpose draws from its own stream of the same seed (start layout, noise, parameter
//! draw), so adding a draw to one purpose never shifts the numbers another purpose sees.
//! Floats are made from the integer output by our own exact arithmetic, not by a library's
//! distribution code, so a dependency upgrade cannot change a replay.

use rand_core::RngCore;
use rand_pcg::Pcg32;

/// Largest seed a trial may use: seeds travel as JSON numbers, which JavaScript reads exactly
/// only up to 2^53 - 1.
pub const MAX_SEED: u64 = (1 << 53) - 1;

/// What a stream of random numbers is used for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stream {
    /// Drawing the trial's parameter value from its domain.
    Parameter = 1,
    /// Start positions of robots and objects.
    Layout = 2,
    /// Brownian noise forces, per robot per tick.
    Noise = 3,
}

/// A seeded deterministic generator for one [`Stream`].
#[derive(Clone, Debug)]
pub struct SimRng(Pcg32);

impl SimRng {
    pub fn new(seed: u64, stream: Stream) -> Self {
        Self(Pcg32::new(seed, stream as u64))
    }

    pub fn next_u32(&mut self) -> u32 {
        self.0.next_u32()
    }

    /// Uniform in [0, 1), with 24 random bits (every value exactly representable in f32).
    pub fn unit_f32(&mut self) -> f32 {
        (self.next_u32() >> 8) as f32 * (1.0 / (1u32 << 24) as f32)
    }

    /// Uniform in [lo, hi).
    pub fn range_f32(&mut self, lo: f32, hi: f32) -> f32 {
        lo + (hi - lo) * self.unit_f32()
    }

    /// Uniform integer in the inclusive range [lo, hi], without modulo bias (Lemire's method
    /// with rejection).
    pub fn range_inclusive_u32(&mut self, lo: u32, hi: u32) -> u32 {
        assert!(lo <= hi, "empty range {lo}..={hi}");
        let span = u64::from(hi - lo) + 1;
        if span > u64::from(u32::MAX) {
            return self.next_u32();
        }
        let threshold = ((1u64 << 32) - span) % span;
        loop {
            let product = u64::from(self.next_u32()) * span;
            if (product & 0xffff_ffff) >= threshold {
                return lo + (product >> 32) as u32;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn streams_of_one_seed_differ_and_repeat() {
        let a: Vec<u32> = (0..4)
            .map({
                let mut r = SimRng::new(7, Stream::Layout);
                move |_| r.next_u32()
            })
            .collect();
        let b: Vec<u32> = (0..4)
            .map({
                let mut r = SimRng::new(7, Stream::Noise);
                move |_| r.next_u32()
            })
            .collect();
        let a2: Vec<u32> = (0..4)
            .map({
                let mut r = SimRng::new(7, Stream::Layout);
                move |_| r.next_u32()
            })
            .collect();
        assert_ne!(a, b);
        assert_eq!(a, a2);
    }

    #[test]
    fn unit_floats_stay_in_the_half_open_interval() {
        let mut r = SimRng::new(1, Stream::Noise);
        for _ in 0..100_000 {
            let x = r.unit_f32();
            assert!((0.0..1.0).contains(&x));
        }
    }

    #[test]
    fn inclusive_integer_range_hits_both_ends_and_nothing_outside() {
        let mut r = SimRng::new(3, Stream::Parameter);
        let mut seen = [false; 5];
        for _ in 0..10_000 {
            let v = r.range_inclusive_u32(1, 5);
            assert!((1..=5).contains(&v));
            seen[(v - 1) as usize] = true;
        }
        assert!(seen.iter().all(|s| *s));
    }
}
