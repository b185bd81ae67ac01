//! What a `lab` command runs: its configurations (a setup and the values that name it in
//! the CSVs), the seeds of each, and the name of its files.

use swarm_core::controller::pd::PdGains;
use swarm_core::lab::{LabRun, LabSample, LabSetup};

use super::{Common, LawCommand};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Mean,
    Variance,
    Hybrid,
}

pub struct Config {
    pub setup: LabSetup,
    /// The values of [`Plan::key_headers`], as written in the CSVs and the summary.
    pub key: Vec<String>,
}

pub struct Plan {
    pub kind: Kind,
    pub name: String,
    pub common: Common,
    pub key_headers: &'static [&'static str],
    pub configs: Vec<Config>,
}

/// One seed's run of one configuration.
pub struct Run {
    pub seed: u64,
    pub samples: Vec<LabSample>,
}

/// The gain sweep of the original's 2014 files: Kp at Kd 1, then Kd at Kp 4.
const GAINS: [(f32, f32); 10] = [
    (1.0, 1.0),
    (2.0, 1.0),
    (4.0, 1.0),
    (5.0, 1.0),
    (8.0, 1.0),
    (10.0, 1.0),
    (100.0, 1.0),
    (4.0, 0.5),
    (4.0, 2.0),
    (4.0, 4.0),
];

fn number(item: &str, option: &str) -> Result<f32, String> {
    item.trim()
        .parse::<f32>()
        .ok()
        .filter(|v| v.is_finite() && *v >= 0.0)
        .ok_or_else(|| format!("{option}: {item:?} is not a number ≥ 0"))
}

fn gains(text: &Option<String>) -> Result<Vec<(f32, f32)>, String> {
    let Some(text) = text else { return Ok(GAINS.to_vec()) };
    text.split(',')
        .map(|pair| {
            let (kp, kd) = pair
                .split_once(':')
                .ok_or_else(|| format!("--gains: {pair:?} is not kp:kd"))?;
            Ok((number(kp, "--gains")?, number(kd, "--gains")?))
        })
        .collect()
}

impl Plan {
    pub fn from_args(law: &LawCommand) -> Result<Self, String> {
        let positive = |v: u32, option: &str| {
            if v == 0 {
                Err(format!("{option} must be at least 1"))
            } else {
                Ok(v)
            }
        };
        let (kind, default_name, common, key_headers, configs) = match law {
            LawCommand::Mean(a) => {
                let h = positive(a.half_period, "--half-period")?;
                let configs = gains(&a.gains)?
                    .into_iter()
                    .map(|(kp, kd)| Config {
                        setup: LabSetup::mean(PdGains { kp, kd }, h, a.steps).with_noise(a.noise),
                        key: vec![kp.to_string(), kd.to_string(), a.noise.to_string(), h.to_string()],
                    })
                    .collect();
                let headers: &[&str] = &["kp", "kd", "noise", "half_period"];
                (Kind::Mean, "lab-mean".to_owned(), &a.common, headers, configs)
            }
            LawCommand::Variance(a) => {
                let h = positive(a.half_period, "--half-period")?;
                let configs = a
                    .noise
                    .split(',')
                    .map(|w| {
                        let w = number(w, "--noise")?;
                        Ok(Config {
                            setup: LabSetup::variance(w, h, a.cycles),
                            key: vec![w.to_string(), h.to_string()],
                        })
                    })
                    .collect::<Result<_, String>>()?;
                let headers: &[&str] = &["noise", "half_period"];
                (Kind::Variance, "lab-variance".to_owned(), &a.common, headers, configs)
            }
            LawCommand::Hybrid(a) => {
                let h = positive(a.half_period, "--half-period")?;
                let setup = match a.variant.as_str() {
                    "coded" => LabSetup::hybrid_coded(h, a.ticks),
                    "demo" => LabSetup::hybrid_demo(h, a.ticks),
                    "paper" => LabSetup::hybrid_paper(h, a.ticks),
                    other => return Err(format!("--variant: {other:?} is not coded, demo or paper")),
                };
                let configs = vec![Config {
                    setup: setup.with_noise(a.noise),
                    key: vec![a.variant.clone(), a.noise.to_string(), h.to_string()],
                }];
                let headers: &[&str] = &["variant", "noise", "half_period"];
                (
                    Kind::Hybrid,
                    format!("lab-hybrid-{}", a.variant),
                    &a.common,
                    headers,
                    configs,
                )
            }
        };
        Ok(Self {
            kind,
            name: common.name.clone().unwrap_or(default_name),
            common: common.clone(),
            key_headers,
            configs,
        })
    }

    pub fn seed_of(&self, i: u32) -> u64 {
        self.common.seed + u64::from(i)
    }

    /// Job `job`: configuration job / seeds, seed index job % seeds.
    pub fn run(&self, job: usize) -> Run {
        let seeds = self.common.seeds as usize;
        let config = &self.configs[job / seeds];
        let seed = self.seed_of((job % seeds) as u32);
        Run {
            seed,
            samples: LabRun::new(config.setup, seed).run_to_end(),
        }
    }
}
