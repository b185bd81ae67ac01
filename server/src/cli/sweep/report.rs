//! The sweep's outputs in text: one CSV row per trial, and a summary per group (successes,
//! failures by kind, mean and sample SD over successes, median and quartiles), the paper's
//! way of reporting (docs/original.md C5.2: failures counted apart).

use std::fmt::Write;

use swarm_core::controller::ai_trial::AiOutcome;
use swarm_core::stats::{summarize, Summary, Tally};

use super::paper;
use super::plan::{Dimension, Plan};
use super::runner::TrialResult;

const ALL_DIMENSIONS: [Dimension; 5] = [
    Dimension::Preset,
    Dimension::Robots,
    Dimension::Noise,
    Dimension::Damping,
    Dimension::Shape,
];

/// The CSV: a header, then every trial in group order and seed order.
pub fn csv(plan: &Plan, results: &[Vec<TrialResult>]) -> String {
    let mut out = String::from(
        "preset,robots,noise,object_damping,shape,seed,outcome,seconds,ticks,push_ticks,variance_ticks,regather_ticks,stuck_ticks\n",
    );
    for (group, trials) in plan.groups.iter().zip(results) {
        let values: Vec<String> = ALL_DIMENSIONS.iter().map(|d| group.value(*d)).collect();
        for t in trials {
            let _ = writeln!(
                out,
                "{},{},{},{:.4},{},{},{},{},{}",
                values.join(","),
                t.seed,
                t.outcome.as_str(),
                t.seconds,
                t.ticks,
                t.push_ticks,
                t.variance_ticks,
                t.regather_ticks,
                t.stuck_ticks
            );
        }
    }
    out
}

/// One group's outcome.
pub struct GroupSummary {
    pub trials: usize,
    pub delivered: usize,
    pub timeouts: usize,
    pub failed: usize,
    /// Over the delivered trials' seconds; `None` if none was delivered.
    pub seconds: Option<Summary>,
}

pub fn summaries(results: &[Vec<TrialResult>]) -> Vec<GroupSummary> {
    results
        .iter()
        .map(|trials| {
            let count = |o| trials.iter().filter(|t| t.outcome == o).count();
            let times: Vec<f64> = trials
                .iter()
                .filter(|t| t.outcome == AiOutcome::Delivered)
                .map(|t| t.seconds)
                .collect();
            GroupSummary {
                trials: trials.len(),
                delivered: times.len(),
                timeouts: count(AiOutcome::Timeout),
                failed: count(AiOutcome::Failed),
                seconds: summarize(&Tally::from_values(&times)),
            }
        })
        .collect()
}

/// The summary as a Markdown table, with the paper's recorded numbers where there are some.
pub fn summary_table(plan: &Plan, summaries: &[GroupSummary]) -> String {
    let shown = &plan.shown;
    let mut out = String::new();
    let heads: Vec<&str> = shown.iter().map(|d| d.label()).collect();
    let _ = writeln!(
        out,
        "| {} | delivered | timeouts | NaN | mean ± SD (s) | median (s) | quartiles (s) | recorded by the authors (s) |",
        heads.join(" | ")
    );
    let _ = writeln!(out, "|{}", "---|".repeat(shown.len() + 7));
    for (group, s) in plan.groups.iter().zip(summaries) {
        let values: Vec<String> = shown.iter().map(|d| group.value(*d)).collect();
        let (mean, median, quartiles) = match &s.seconds {
            Some(x) => (
                format!("{:.1} ± {}", x.mean, x.sd.map_or("–".into(), |sd| format!("{sd:.1}"))),
                format!("{:.1}", x.median),
                format!("{:.1} – {:.1}", x.q1, x.q3),
            ),
            None => ("–".into(), "–".into(), "–".into()),
        };
        // Our preset's row says so where the paper's rows give the authors' figure.
        let recorded = match paper::recorded(group, shown) {
            Some(r) => r.describe(),
            None if group.preset.is_ours() => "ours, not the paper's".into(),
            None => String::new(),
        };
        let _ = writeln!(
            out,
            "| {} | {}/{} | {} | {} | {mean} | {median} | {quartiles} | {recorded} |",
            values.join(" | "),
            s.delivered,
            s.trials,
            s.timeouts,
            s.failed
        );
    }
    out
}
