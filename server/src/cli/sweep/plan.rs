//! What a sweep runs: the groups (every combination of the list-valued options) and the
//! seeds, each group with its controller configuration and solved planner.

use swarm_core::controller::config::{ControllerConfig, ObjectShape, Preset};
use swarm_core::controller::hybrid::SolvedPlanner;
use swarm_core::controller::world::scene_for;

use super::SweepArgs;

/// The dimension a sweep varies, for labelling and for the paper's numbers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Dimension {
    Preset,
    Robots,
    Noise,
    Damping,
    Shape,
}

impl Dimension {
    pub fn label(self) -> &'static str {
        match self {
            Self::Preset => "preset",
            Self::Robots => "robots",
            Self::Noise => "noise W",
            Self::Damping => "object damping",
            Self::Shape => "shape",
        }
    }
}

/// One combination of parameters.
pub struct Group {
    pub preset: Preset,
    pub config: ControllerConfig,
    pub planner: SolvedPlanner,
}

impl Group {
    /// The value of `dimension` in this group, as the CSV and the plot write it.
    pub fn value(&self, dimension: Dimension) -> String {
        let c = &self.config;
        match dimension {
            Dimension::Preset => self.preset.name().to_owned(),
            Dimension::Robots => c.robot_count.to_string(),
            Dimension::Noise => number(c.noise_w),
            Dimension::Damping => number(c.object_damping),
            Dimension::Shape => c.object.name().to_owned(),
        }
    }
}

/// A float as the command line would give it: 5, 0.5.
fn number(v: f32) -> String {
    format!("{v}")
}

pub struct Plan {
    pub groups: Vec<Group>,
    pub trials: u32,
    pub seed: u64,
    /// The dimensions that label the groups: those given with more than one value, in the
    /// order of the options, or the preset when nothing varies.
    pub shown: Vec<Dimension>,
}

impl Plan {
    pub fn total(&self) -> usize {
        self.groups.len() * self.trials as usize
    }

    pub fn from_args(args: &SweepArgs) -> Result<Self, String> {
        if args.trials == 0 {
            return Err("--trials must be at least 1".into());
        }
        let presets: Vec<Preset> = if args.preset == "all" {
            Preset::TABLE.to_vec()
        } else {
            list(&args.preset, "--preset", |s| {
                Preset::from_name(s).ok_or_else(|| format!("one of all, {}", Preset::NAMES.join(", ")))
            })?
        };
        let robots = optional(&args.robots, "--robots", |s| match s.parse::<u32>() {
            Ok(n) if (1..=2000).contains(&n) => Ok(n),
            _ => Err("a whole number of robots in 1..=2000".into()),
        })?;
        let non_negative = |s: &str| match s.parse::<f32>() {
            Ok(v) if v.is_finite() && (0.0..=1000.0).contains(&v) => Ok(v),
            _ => Err("a number in 0..=1000".to_owned()),
        };
        let noise = optional(&args.noise, "--noise", non_negative)?;
        let damping = optional(&args.damping, "--damping", non_negative)?;
        let shapes = optional(&args.shape, "--shape", |s| {
            ObjectShape::from_name(s).ok_or_else(|| format!("one of {}", ObjectShape::NAMES.join(", ")))
        })?;
        let mut varied = Vec::new();
        for (dimension, n) in [
            (Dimension::Preset, presets.len()),
            (Dimension::Robots, robots.as_ref().map_or(1, Vec::len)),
            (Dimension::Noise, noise.as_ref().map_or(1, Vec::len)),
            (Dimension::Damping, damping.as_ref().map_or(1, Vec::len)),
            (Dimension::Shape, shapes.as_ref().map_or(1, Vec::len)),
        ] {
            if n > 1 {
                varied.push(dimension);
            }
        }
        let shown = if varied.is_empty() {
            vec![Dimension::Preset]
        } else {
            varied
        };
        let mut groups = Vec::new();
        for &preset in &presets {
            let base = ControllerConfig {
                fix_undefined_corner: !args.as_coded,
                fix_regather_latch: !args.as_coded,
                ..preset.config()
            };
            for &n in robots.as_deref().unwrap_or(&[base.robot_count]) {
                for &w in noise.as_deref().unwrap_or(&[base.noise_w]) {
                    for &d in damping.as_deref().unwrap_or(&[base.object_damping]) {
                        for &shape in shapes.as_deref().unwrap_or(&[base.object]) {
                            let config = ControllerConfig {
                                robot_count: n,
                                noise_w: w,
                                object_damping: d,
                                ..base.clone()
                            }
                            .with_object(shape);
                            let planner = SolvedPlanner::for_scene(&scene_for(&config), &config)
                                .expect("the journal maze has a goal");
                            groups.push(Group {
                                preset,
                                config,
                                planner,
                            });
                        }
                    }
                }
            }
        }
        Ok(Self {
            groups,
            trials: args.trials,
            seed: args.seed,
            shown,
        })
    }

    /// Seed of trial `i` of every group.
    pub fn seed_of(&self, i: u32) -> u64 {
        self.seed + u64::from(i)
    }
}

/// A comma-separated list, each item parsed by `parse` (its error says what is expected).
fn list<T>(text: &str, option: &str, parse: impl Fn(&str) -> Result<T, String>) -> Result<Vec<T>, String> {
    text.split(',')
        .map(str::trim)
        .map(|item| parse(item).map_err(|expected| format!("{option}: {item:?} is not {expected}")))
        .collect()
}

fn optional<T>(
    text: &Option<String>,
    option: &str,
    parse: impl Fn(&str) -> Result<T, String>,
) -> Result<Option<Vec<T>>, String> {
    text.as_deref().map(|t| list(t, option, parse)).transpose()
}
