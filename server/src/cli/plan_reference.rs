//! `swarmcontrol plan EXPERIMENT --reference OUT.csv --seeds N`: the planner on every level
//! of an experiment (a large integer domain at the results pages' default bins, one level
//! in the middle of each: `analysis::levels::representatives`) and seeds 1..N, each record
//! verified as a person's; writes the reference file the server reads
//! (`analysis::reference`) and prints each level's median best time and wins.

use std::path::Path;
use std::time::Instant;

use super::plan::{experiment_of, options_of, plan_verified, PlanArgs};
use crate::analysis::levels;
use crate::analysis::reference::{self, ReferenceRow};

pub fn run(args: &PlanArgs, out: &Path) -> Result<(), String> {
    let game = experiment_of(&args.experiment)?;
    let seeds = args.seeds.unwrap_or(0);
    if seeds == 0 {
        return Err("--seeds must be at least 1".into());
    }
    if !game.measure.is_time() {
        return Err(format!(
            "{} measures {}, not a completion time: a reference is a best time",
            game.name,
            game.measure.label().to_lowercase()
        ));
    }
    let version = game
        .version
        .ok_or_else(|| format!("{} has no definition version to tie a reference to", game.name))?;
    let (options, budget) = options_of(args)?;
    let variant = args.variant.as_deref();
    let started = Instant::now();
    let mut rows = Vec::new();
    let mut summary = Vec::new();
    for level in levels::representatives(game) {
        let mut times = Vec::new();
        for seed in 1..=seeds {
            let (found, record) = plan_verified(game, variant, &level, seed, options, budget)?;
            let ticks = record.completion_ticks;
            let seconds = swarm_core::time::ticks_to_seconds(ticks);
            eprintln!(
                "{} {level} seed {seed}: {} ({} candidates, {:.0} s wall so far)",
                game.name,
                if found.won() {
                    format!("won in {seconds:.2} s")
                } else {
                    "not won".into()
                },
                found.candidates,
                started.elapsed().as_secs_f64()
            );
            times.push(found.won().then_some(seconds));
            rows.push(ReferenceRow {
                experiment: game.name.to_owned(),
                definition_version: version.to_owned(),
                variant: variant.unwrap_or_default().to_owned(),
                level: level.to_string(),
                seed,
                won: found.won(),
                ticks,
                seconds,
                candidates: found.candidates,
                budget: options.candidates,
                budget_seconds: args.budget,
            });
        }
        let won = times.iter().flatten().count();
        let median = reference::median_won(times.into_iter());
        summary.push((level, median, won));
    }
    let text = reference::write_csv(&rows)?;
    std::fs::write(out, text).map_err(|e| format!("{}: {e}", out.display()))?;
    println!(
        "{} (version {version}), seeds 1..{seeds}, {} candidates each: {}",
        game.name,
        options.candidates,
        out.display()
    );
    for (level, median, won) in summary {
        let median = median.map_or_else(|| "none (not won on most seeds)".to_owned(), |m| format!("{m:.2} s"));
        println!("  {level}: median best time {median}, won {won} of {seeds}");
    }
    println!("  {:.1} s wall", started.elapsed().as_secs_f64());
    Ok(())
}
