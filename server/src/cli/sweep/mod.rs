//! `swarmcontrol sweep`: headless trials of the automatic controller in the journal maze,
//! many at once on every core, for reproducing the paper's table and its parameter sweeps.
//! Each list-valued option adds a dimension; every combination (a *group*) runs the same
//! seeds `seed, seed + 1, …`, so groups differ by their parameters, not by their luck.
//! Writes one CSV row per trial and prints a summary per group; `--svg` draws the groups
//! next to the numbers the paper's authors recorded.

mod paper;
mod plan;
mod report;
mod runner;
mod svg;

use std::io::IsTerminal;
use std::path::PathBuf;

use clap::Args;

use plan::Plan;

use super::pool;

#[derive(Args, Debug, Clone)]
pub struct SweepArgs {
    /// Controller presets, comma-separated, or "all" for the table's six rows: the paper's
    /// vi, vi-pf, vi-or, bfs-pf-or, vi-pf-or, and ours.
    #[arg(long, default_value = "vi-pf-or")]
    pub preset: String,
    /// Trials per group.
    #[arg(long, default_value_t = 30)]
    pub trials: u32,
    /// Seed of each group's first trial (the noise stream); trial i uses seed + i.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Numbers of robots, comma-separated (default: the preset's, 100).
    #[arg(long)]
    pub robots: Option<String>,
    /// Brownian noise W, comma-separated (default: the preset's).
    #[arg(long)]
    pub noise: Option<String>,
    /// Object linear and angular damping (Box2D units), comma-separated (default 1).
    #[arg(long)]
    pub damping: Option<String>,
    /// Object shapes, comma-separated: hexagon, square, short-rect, long-rect, circle,
    /// triangle (default hexagon). Each brings the density and friction the authors' shape
    /// sweep gave it (8 / 0.3; the triangle 6 / 0.8; the hexagon its preset's).
    #[arg(long)]
    pub shape: Option<String>,
    /// Run the original code's bugs unfixed: the undefined re-gather corner (a NaN
    /// failure) and the once-per-trial re-gather latch.
    #[arg(long)]
    pub as_coded: bool,
    /// Worker threads (default: every core).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Where to write the per-trial CSV (default: none).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Where to write an SVG plot of the groups next to the paper's numbers.
    #[arg(long)]
    pub svg: Option<PathBuf>,
}

/// Runs the sweep; an error is a message for the command line.
pub fn run(args: &SweepArgs) -> Result<(), String> {
    let plan = Plan::from_args(args)?;
    let threads = pool::threads(args.threads);
    eprintln!(
        "sweep: {} group(s) × {} trials = {} trials on {threads} thread(s)",
        plan.groups.len(),
        plan.trials,
        plan.total()
    );
    let progress = pool::Progress::new(("sweep", "trials"), plan.total(), std::io::stderr().is_terminal());
    let started = std::time::Instant::now();
    let results = runner::run(&plan, threads, progress);
    let wall = started.elapsed().as_secs_f64();
    if let Some(path) = &args.out {
        std::fs::write(path, report::csv(&plan, &results))
            .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        eprintln!("sweep: wrote {}", path.display());
    }
    let summaries = report::summaries(&results);
    print!("{}", report::summary_table(&plan, &summaries));
    let simulated: f64 = results.iter().flatten().map(|t| t.seconds).sum();
    println!(
        "{} trials in {wall:.1} s wall on {threads} thread(s): {:.0} simulated seconds per wall second",
        plan.total(),
        simulated / wall.max(1e-9)
    );
    if let Some(path) = &args.svg {
        std::fs::write(path, svg::plot(&plan, &summaries))
            .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        eprintln!("sweep: wrote {}", path.display());
    }
    Ok(())
}
