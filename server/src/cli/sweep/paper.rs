//! What the paper's authors recorded (docs/original.md C0.2 and C4.2, mean ±
//! sample SD over successes, recomputed from their result files), for the comparison.

use swarm_core::controller::config::{ObjectShape, Preset};

use super::plan::{Dimension, Group};

/// A recorded mean ± SD and the number of successes it is over.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Recorded {
    pub mean: f64,
    /// `None` where the spec gives only an approximate mean.
    pub sd: Option<f64>,
    pub n: u32,
}

impl Recorded {
    /// "90.8 ± 35.7 (n = 10)"; n is left out where the spec does not give it (0), and an
    /// approximate mean without its SD reads "about 162".
    pub fn describe(self) -> String {
        let n = if self.n > 0 {
            format!(" (n = {})", self.n)
        } else {
            String::new()
        };
        match self.sd {
            Some(sd) => format!("{:.1} ± {sd:.1}{n}", self.mean),
            None => format!("about {:.0}", self.mean),
        }
    }
}

const fn rec(mean: f64, sd: f64, n: u32) -> Option<Recorded> {
    Some(Recorded { mean, sd: Some(sd), n })
}

/// A mean the spec gives only roughly (its group labels uncertain).
const fn about(mean: f64) -> Option<Recorded> {
    Some(Recorded { mean, sd: None, n: 0 })
}

/// The recorded result for `group` when the sweep varies `shown` (one dimension; the
/// others at the VI+PF+OR defaults, as the authors' sweeps ran).
pub fn recorded(group: &Group, shown: &[Dimension]) -> Option<Recorded> {
    let c = &group.config;
    let &[dimension] = shown else { return None };
    match dimension {
        Dimension::Preset => {
            let (mean, sd) = group.preset.reported_seconds()?;
            let n = if group.preset == Preset::Vi { 8 } else { 10 };
            rec(mean, sd, n)
        }
        _ if group.preset != Preset::ViPfOr => None,
        // `Complete_numrobots woah.txt`, 20 runs each.
        Dimension::Robots => match c.robot_count {
            20 => rec(430.0, 145.0, 20),
            35 => rec(162.0, 101.0, 20),
            50 => rec(141.0, 124.0, 20),
            100 => rec(87.5, 42.9, 20),
            125 => rec(54.4, 17.0, 20),
            150 => rec(53.6, 17.2, 20),
            _ => None,
        },
        // `Complete_Noise_50_wMSD`, `Complete_Noise_100_wMSD` (n not in the spec).
        Dimension::Noise => match c.noise_w as u32 {
            5 => rec(90.83, 35.70, 10),
            50 => rec(114.1, 41.9, 0),
            100 => rec(340.8, 245.8, 0),
            _ => None,
        },
        // `Object Density Simulations.txt` (partly hand-edited; later groups uncertain).
        Dimension::Damping => match (c.object_damping * 10.0).round() as u32 {
            5 => rec(94.0, 38.0, 0),
            10 => rec(118.0, 40.0, 0),
            15 => about(162.0),
            20 => about(173.0),
            30 => about(279.0),
            _ => None,
        },
        Dimension::Shape => match c.object {
            ObjectShape::Hexagon => rec(90.83, 35.70, 10),
            ObjectShape::Square => rec(163.2, 44.7, 13),
            ObjectShape::Circle => rec(121.7, 67.5, 14),
            ObjectShape::ShortRect => rec(139.7, 50.5, 0),
            ObjectShape::Triangle => rec(113.9, 37.7, 0),
            ObjectShape::LongRect => None,
        },
    }
}
