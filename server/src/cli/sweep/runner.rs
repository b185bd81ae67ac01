//! Runs a plan's trials on the tools' worker pool (`crate::cli::pool`): each worker takes
//! the next (group, trial), so a slow trial (a timeout is 60,000 ticks) does not hold up the
//! others, and the results are the same whatever the number of threads.

use swarm_core::controller::ai_trial::{run_journal, AiOutcome};

use super::plan::Plan;
use crate::cli::pool::{parallel, Progress};

/// What the CSV and the summary need of one trial (not its input log).
#[derive(Clone, Debug, PartialEq)]
pub struct TrialResult {
    pub seed: u64,
    pub outcome: AiOutcome,
    pub ticks: u32,
    pub seconds: f64,
    pub push_ticks: u32,
    pub variance_ticks: u32,
    pub regather_ticks: u32,
    pub stuck_ticks: u32,
}

/// Every trial of the plan, `results[group][trial]`.
pub fn run(plan: &Plan, threads: usize, progress: Progress) -> Vec<Vec<TrialResult>> {
    let trials = plan.trials as usize;
    let flat = parallel(plan.total(), threads, progress, |job| {
        let group = &plan.groups[job / trials];
        let seed = plan.seed_of((job % trials) as u32);
        let t = run_journal(&group.config, &group.planner, seed);
        TrialResult {
            seed,
            outcome: t.outcome,
            ticks: t.ticks,
            seconds: t.seconds(),
            push_ticks: t.push_ticks,
            variance_ticks: t.variance_ticks,
            regather_ticks: t.regather_ticks,
            stuck_ticks: t.stuck_ticks,
        }
    });
    let mut flat = flat.into_iter();
    (0..plan.groups.len())
        .map(|_| flat.by_ref().take(trials).collect())
        .collect()
}
