//! The lab's outputs in text: the measures of every run (CSV), the first seed's series
//! (CSV) and the summary (Markdown), each configuration's measures averaged over its seeds
//! and steps.

use std::fmt::Write;

use swarm_core::lab::metrics::{hybrid_summary, mean_steps, variance_steps};
use swarm_core::lab::{LabSample, Law};
use swarm_core::stats::{summarize, Tally};

use super::paper;
use super::plan::{Config, Kind, Plan, Run};

const TICK_S: f64 = 1.0 / 60.0;

fn opt<T: std::fmt::Display>(v: Option<T>) -> String {
    v.map_or(String::new(), |v| v.to_string())
}

/// One row per step (mean: per step and axis; variance: per reference step) or per run
/// (hybrid), after the configuration's key and the seed.
pub fn measures_csv(plan: &Plan, runs: &[&[Run]]) -> String {
    let columns = match plan.kind {
        Kind::Mean => "seed,step,axis,rise_ticks,overshoot_pct,settling_ticks",
        Kind::Variance => "seed,step,from,to,reach_ticks,plateau",
        Kind::Hybrid => "seed,entries_x,entries_y,ticks_x,ticks_y,max_var_x,max_var_y",
    };
    let mut out = format!("{},{columns}\n", plan.key_headers.join(","));
    for (config, runs) in plan.configs.iter().zip(runs) {
        let key = config.key.join(",");
        for run in runs.iter() {
            let s = &run.samples;
            match plan.kind {
                Kind::Mean => {
                    for (k, axis, r) in mean_steps(&config.setup, s) {
                        let rise = r.rise.map(|v| format!("{v:.3}"));
                        let (o, settle) = (r.overshoot_pct, opt(r.settling));
                        let _ = writeln!(out, "{key},{},{k},{axis},{},{o:.3},{settle}", run.seed, opt(rise));
                    }
                }
                Kind::Variance => {
                    for (k, r) in variance_steps(&config.setup, s) {
                        let (from, to, reach, p) = (r.from, r.to, opt(r.reach), r.plateau);
                        let _ = writeln!(out, "{key},{},{k},{from},{to},{reach},{p:.4}", run.seed);
                    }
                }
                Kind::Hybrid => {
                    let h = hybrid_summary(s);
                    let _ = writeln!(
                        out,
                        "{key},{},{},{},{},{},{:.4},{:.4}",
                        run.seed, h.entries_x, h.entries_y, h.ticks_x, h.ticks_y, h.max_var_x, h.max_var_y
                    );
                }
            }
        }
    }
    out
}

/// The first seed's run of every configuration, every `every`-th tick.
pub fn series_csv(plan: &Plan, runs: &[&[Run]], every: u32) -> String {
    let columns = match plan.kind {
        Kind::Mean => "tick,mean_x,mean_y,goal_x,goal_y,u_x,u_y",
        Kind::Variance => "tick,mean_x,mean_y,var_x,var_y,reference,goal_x,u_x",
        Kind::Hybrid => {
            "tick,mean_x,mean_y,var_x,var_y,cov_xy,target_x,goal_x,goal_y,flag_x,flag_y,band_max,band_min,u_x,u_y"
        }
    };
    let mut out = format!("{},seed,{columns}\n", plan.key_headers.join(","));
    for (config, runs) in plan.configs.iter().zip(runs) {
        let run = &runs[0];
        for s in run.samples.iter().filter(|s| s.tick % every == 0) {
            let _ = write!(
                out,
                "{},{},{},{:.5},{:.5},",
                config.key.join(","),
                run.seed,
                s.tick,
                s.mean.x,
                s.mean.y
            );
            let _ = match plan.kind {
                Kind::Mean => writeln!(out, "{},{},{:.3},{:.3}", s.goal.x, s.goal.y, s.control.x, s.control.y),
                Kind::Variance => writeln!(
                    out,
                    "{:.5},{:.5},{},{},{:.3}",
                    s.var_x,
                    s.var_y,
                    opt(s.reference),
                    s.goal.x,
                    s.control.x
                ),
                Kind::Hybrid => {
                    let band = s.band.map_or((f32::NAN, f32::NAN), |b| (b.max, b.min));
                    writeln!(
                        out,
                        "{:.5},{:.5},{:.5},{},{},{},{},{},{},{},{:.3},{:.3}",
                        s.var_x,
                        s.var_y,
                        s.cov_xy,
                        s.target.x,
                        s.goal.x,
                        s.goal.y,
                        u8::from(s.flags.x),
                        u8::from(s.flags.y),
                        band.0,
                        band.1,
                        s.control.x,
                        s.control.y
                    )
                }
            };
        }
    }
    out
}

/// "mean ± SD" of `values`, or "–" for none.
fn mean_sd(values: impl IntoIterator<Item = f64>, decimals: usize) -> (Option<f64>, String) {
    let t = Tally::from_values(&values.into_iter().collect::<Vec<_>>());
    match summarize(&t) {
        None => (None, "–".into()),
        Some(s) => {
            let sd = s.sd.map_or(String::new(), |sd| format!(" ± {sd:.decimals$}"));
            (Some(s.mean), format!("{:.decimals$}{sd}", s.mean))
        }
    }
}

pub fn summary(plan: &Plan, runs: &[&[Run]]) -> String {
    let mut out = String::new();
    let seeds = plan.common.seeds;
    let first = plan.common.seed;
    let _ = writeln!(
        out,
        "# swarmcontrol lab: {} ({} configuration(s), seeds {first}–{}, 60 ticks = 1 simulated s)\n",
        plan.name,
        plan.configs.len(),
        first + u64::from(seeds) - 1
    );
    match plan.kind {
        Kind::Mean => mean_summary(&mut out, plan, runs),
        Kind::Variance => variance_summary(&mut out, plan, runs),
        Kind::Hybrid => hybrid_table(&mut out, plan, runs),
    }
    // The control input clamps each component at 4 full forces: say how close the runs came.
    let largest = runs
        .iter()
        .flat_map(|r| r.iter())
        .flat_map(|r| &r.samples)
        .map(|s| s.control.x.abs().max(s.control.y.abs()))
        .fold(0.0f32, f32::max);
    let layout = plan.configs[0].setup.layout;
    let full = swarm_core::lab::world::scene(layout, 0.0).robots[0].max_force;
    let clamp = full * swarm_core::input::Force::MAX as f32 / swarm_core::input::Force::UNIT;
    let _ = writeln!(
        out,
        "\nLargest control component commanded: {largest:.1} N per robot (the input's clamp: {clamp:.0} N{}).",
        if largest > clamp {
            "; some ticks were clamped"
        } else {
            "; none was clamped"
        }
    );
    out
}

fn mean_summary(out: &mut String, plan: &Plan, runs: &[&[Run]]) {
    let _ = writeln!(
        out,
        "Step responses of the mean, x and y, every complete step of every seed: mean ± SD. \
         Original: the notes' Box2D point-mass model, which the recorded logs match in frames.\n"
    );
    let _ = writeln!(
        out,
        "| Kp | Kd | steps | rise (ticks) | rise (s) | overshoot % | settled | 2 % settling (ticks) | settling (s) | original rise / overshoot / settling (frames, %, frames) |"
    );
    let _ = writeln!(out, "|---|---|---|---|---|---|---|---|---|---|");
    for (config, runs) in plan.configs.iter().zip(runs) {
        let Law::Mean { gains, .. } = config.setup.law else {
            continue;
        };
        let steps: Vec<_> = runs
            .iter()
            .flat_map(|r| mean_steps(&config.setup, &r.samples))
            .collect();
        let (rise, rise_text) = mean_sd(steps.iter().filter_map(|s| s.2.rise), 2);
        let (_, overshoot) = mean_sd(steps.iter().map(|s| s.2.overshoot_pct), 2);
        let settled: Vec<f64> = steps.iter().filter_map(|s| s.2.settling.map(f64::from)).collect();
        let (settling, settling_text) = mean_sd(settled.iter().copied(), 1);
        let seconds = |v: Option<f64>, d: usize| v.map_or("–".into(), |v| format!("{:.d$}", v * TICK_S));
        let original = paper::original(gains.kp, gains.kd).map_or("–".into(), |(r, o, s)| format!("{r} / {o} / {s}"));
        let _ = writeln!(
            out,
            "| {} | {} | {} | {rise_text} | {} | {overshoot} | {}/{} | {settling_text} | {} | {original} |",
            config.key[0],
            config.key[1],
            steps.len(),
            seconds(rise, 3),
            settled.len(),
            steps.len(),
            seconds(settling, 3)
        );
    }
    let _ = writeln!(
        out,
        "\nThe paper quotes {} % overshoot and a {} s rise for Kp 4, Kd 1: the rise in the browser's wall-clock \
         seconds (about 17–20 frames per second); simulated, the original's rise is 26.2 steps = 0.437 s.",
        paper::PAPER_OVERSHOOT_PCT,
        paper::PAPER_RISE_S
    );
}

fn variance_summary(out: &mut String, plan: &Plan, runs: &[&[Run]]) {
    let _ = writeln!(
        out,
        "Reference steps of σx² (0.5 → 1.5 up, 1.5 → 0.5 down): ticks from the switch to the first tick within \
         10 % of the new reference, over the steps that got there (mean ± SD), and the mean σx² over each \
         segment's second half (plateau).\n"
    );
    let _ = writeln!(
        out,
        "| W | up: reached | up: response (ticks) | up: (s) | plateau at 1.5 | down: reached | down: response (ticks) | down: (s) | plateau at 0.5 |"
    );
    let _ = writeln!(out, "|---|---|---|---|---|---|---|---|---|");
    for (config, runs) in plan.configs.iter().zip(runs) {
        let steps: Vec<_> = runs
            .iter()
            .flat_map(|r| variance_steps(&config.setup, &r.samples))
            .collect();
        let mut cells = Vec::new();
        for to in [1.5, 0.5] {
            let these: Vec<_> = steps.iter().filter(|s| s.1.to == to).map(|s| s.1).collect();
            let reached: Vec<f64> = these.iter().filter_map(|r| r.reach.map(f64::from)).collect();
            let (mean, text) = mean_sd(reached.iter().copied(), 1);
            let (_, plateau) = mean_sd(these.iter().map(|r| r.plateau), 3);
            cells.push(format!(
                "{}/{} | {text} | {} | {plateau}",
                reached.len(),
                these.len(),
                mean.map_or("–".into(), |m| format!("{:.2}", m * TICK_S))
            ));
        }
        let _ = writeln!(out, "| {} | {} |", config.key[0], cells.join(" | "));
    }
}

/// Variance-mode spans of a run's x flag: (first tick, last tick).
pub fn spans(samples: &[LabSample], flag: impl Fn(&LabSample) -> bool) -> Vec<(u32, u32)> {
    let mut out: Vec<(u32, u32)> = Vec::new();
    let mut open: Option<u32> = None;
    for s in samples {
        match (flag(s), open) {
            (true, None) => open = Some(s.tick),
            (false, Some(a)) => {
                out.push((a, s.tick - 1));
                open = None;
            }
            _ => {}
        }
    }
    if let (Some(a), Some(last)) = (open, samples.last()) {
        out.push((a, last.tick));
    }
    out
}

fn hybrid_table(out: &mut String, plan: &Plan, runs: &[&[Run]]) {
    let config: &Config = &plan.configs[0];
    let runs = runs[0];
    let band = runs[0].samples[0].band.expect("a hybrid sample carries its band");
    let ticks = config.setup.ticks;
    let _ = writeln!(
        out,
        "{} ticks ({:.0} s simulated) per run, target half-period {} ticks; thresholds σ²max {:.3}, σ²min {:.3}. \
         Per seed: how often each axis entered variance mode, ticks spent in it, the largest σ² (mean ± SD over seeds).\n",
        ticks,
        f64::from(ticks) * TICK_S,
        config.setup.half_period,
        band.max,
        band.min
    );
    let h: Vec<_> = runs.iter().map(|r| hybrid_summary(&r.samples)).collect();
    let col = |f: &dyn Fn(&swarm_core::lab::metrics::HybridSummary) -> f64, d| mean_sd(h.iter().map(f), d).1;
    let _ = writeln!(
        out,
        "| | entries x | entries y | ticks in x mode | ticks in y mode | max σx² | max σy² |"
    );
    let _ = writeln!(out, "|---|---|---|---|---|---|---|");
    let _ = writeln!(
        out,
        "| {} | {} | {} | {} | {} | {} | {} |",
        config.key[0],
        col(&|s| f64::from(s.entries_x), 2),
        col(&|s| f64::from(s.entries_y), 2),
        col(&|s| f64::from(s.ticks_x), 1),
        col(&|s| f64::from(s.ticks_y), 1),
        col(&|s| s.max_var_x, 3),
        col(&|s| s.max_var_y, 3)
    );
    let first = &runs[0];
    for (axis, flag) in [("x", true), ("y", false)] {
        let spans = spans(&first.samples, |s| if flag { s.flags.x } else { s.flags.y });
        let list: Vec<String> = spans
            .iter()
            .take(8)
            .map(|(a, b)| {
                let exit = &first.samples[(*b as usize).min(first.samples.len()) - 1];
                let var = if flag { exit.var_x } else { exit.var_y };
                format!(
                    "{a}–{b} (σ² {var:.2} at exit, mean {:.2}, {:.2})",
                    exit.mean.x, exit.mean.y
                )
            })
            .collect();
        let shown = if list.is_empty() {
            "none".to_owned()
        } else {
            list.join("; ")
        };
        let _ = writeln!(out, "\nSeed {}, {axis} in variance mode: {shown}.", first.seed);
    }
}
