//! A cap on re-gather episodes, for our preset (docs/controller/tail.md): the paper's
//! re-gather ends only when 60 robots reach the corner or the stuck flag is set, and with a
//! fifth of the swarm stranded in another corridor neither happens for minutes. Capped, an
//! episode ends after `limit` ticks and a cool-down of as many ticks lets push mode work with
//! the robots that did gather before re-gather may start again.

/// The running episode's or cool-down's length.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct EpisodeLimit {
    ticks: u32,
    cooling: bool,
}

impl EpisodeLimit {
    /// One tick: whether re-gather, which `wants` to be active, may be.
    pub fn allow(&mut self, wants: bool, limit: u32) -> bool {
        if self.cooling {
            self.ticks += 1;
            if self.ticks >= limit {
                *self = Self::default();
            }
            return false;
        }
        if !wants {
            self.ticks = 0;
            return false;
        }
        self.ticks += 1;
        if self.ticks > limit {
            *self = Self {
                ticks: 1,
                cooling: true,
            };
            return false;
        }
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_episode_ends_at_the_limit_and_cools_down_as_long() {
        let mut l = EpisodeLimit::default();
        let allowed: Vec<bool> = (0..9).map(|_| l.allow(true, 3)).collect();
        assert_eq!(allowed, [true, true, true, false, false, false, true, true, true]);
        let mut l = EpisodeLimit::default();
        assert!(l.allow(true, 3) && l.allow(true, 3));
        assert!(!l.allow(false, 3), "a pause restarts the count");
        assert!(l.allow(true, 3) && l.allow(true, 3) && l.allow(true, 3));
    }
}
