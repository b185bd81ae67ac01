//! `swarmcontrol lab mean|variance|hybrid`: the paper's §VI control-law simulations
//! (`swarm_core::lab`) headless, every configuration over the seeds `seed, seed + 1, …`
//! on every core (the tools' pool, `super::pool`; the output does not depend on the thread
//! count). Writes into `--out`: `<name>.csv` (the measures of every run), `<name>-series.csv`
//! (the first seed's run of every configuration, tick by tick, for plotting), `<name>.svg`
//! and `<name>.md` (the summary, also printed).

mod paper;
mod plan;
mod report;
mod svg;

use std::io::IsTerminal;
use std::path::PathBuf;

use clap::{Args, Subcommand};

use plan::Plan;

use super::pool;

#[derive(Args, Debug, Clone)]
pub struct LabArgs {
    #[command(subcommand)]
    pub law: LawCommand,
}

#[derive(Subcommand, Debug, Clone)]
pub enum LawCommand {
    /// The mean PD law's step responses over a gain sweep (goal (5, 5) ↔ (10, 10)).
    Mean(MeanArgs),
    /// The variance law as coded, σ²ref 0.5 ↔ 1.5, per noise W.
    Variance(VarianceArgs),
    /// The hybrid (Alg. 1) in the open box: coded (the figure's code), demo (1.91 / 0.663,
    /// 200 robots), paper (eq. sigMaxMin, per axis).
    Hybrid(HybridArgs),
}

#[derive(Args, Debug, Clone)]
pub struct Common {
    /// Seed of each configuration's first run (the noise stream); run i uses seed + i.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Runs per configuration, averaged in the summary.
    #[arg(long, default_value_t = 10)]
    pub seeds: u32,
    /// Worker threads (default: every core).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Folder for the outputs.
    #[arg(long, default_value = ".")]
    pub out: PathBuf,
    /// The outputs' file name stem (default lab-mean, lab-variance, lab-hybrid-<variant>).
    #[arg(long)]
    pub name: Option<String>,
    /// Write every this many ticks to the series CSV (the measures use every tick).
    #[arg(long, default_value_t = 1)]
    pub every: u32,
}

#[derive(Args, Debug, Clone)]
pub struct MeanArgs {
    #[command(flatten)]
    pub common: Common,
    /// Gains as kp:kd pairs, comma-separated (default: Kp 1, 2, 4, 5, 8, 10, 100 at Kd 1
    /// and Kd 0.5, 2, 4 at Kp 4).
    #[arg(long)]
    pub gains: Option<String>,
    /// Ticks per goal half-period: 600 is the code's 10 s, 200 what its browser ran.
    #[arg(long, default_value_t = swarm_core::lab::MEAN_HALF_PERIOD_INTENDED)]
    pub half_period: u32,
    /// Complete steps after the start segment.
    #[arg(long, default_value_t = 4)]
    pub steps: u32,
    /// Brownian noise W.
    #[arg(long, default_value_t = 1.0)]
    pub noise: f32,
}

#[derive(Args, Debug, Clone)]
pub struct VarianceArgs {
    #[command(flatten)]
    pub common: Common,
    /// Brownian noise W, comma-separated.
    #[arg(long, default_value = "0.5,1,2,5,10")]
    pub noise: String,
    /// Ticks per reference half-period: 1200 is the code's 20 s, 350 what its browser ran.
    #[arg(long, default_value_t = swarm_core::lab::VARIANCE_HALF_PERIOD_INTENDED)]
    pub half_period: u32,
    /// Reference cycles (two steps each).
    #[arg(long, default_value_t = 2)]
    pub cycles: u32,
}

#[derive(Args, Debug, Clone)]
pub struct HybridArgs {
    #[command(flatten)]
    pub common: Common,
    /// coded, demo or paper.
    #[arg(long, default_value = "coded")]
    pub variant: String,
    /// Ticks per target half-period (7.5 ↔ 12.5): 200 is what the figure's browser ran.
    #[arg(long, default_value_t = swarm_core::lab::MEAN_HALF_PERIOD_RECORDED)]
    pub half_period: u32,
    /// Ticks per run.
    #[arg(long, default_value_t = 3600)]
    pub ticks: u32,
    /// Brownian noise W.
    #[arg(long, default_value_t = 1.0)]
    pub noise: f32,
}

/// Runs the lab; an error is a message for the command line.
pub fn run(args: &LabArgs) -> Result<(), String> {
    let plan = Plan::from_args(&args.law)?;
    let common = plan.common.clone();
    if common.seeds == 0 || common.every == 0 {
        return Err("--seeds and --every must be at least 1".into());
    }
    let threads = pool::threads(common.threads);
    let total = plan.configs.len() * common.seeds as usize;
    eprintln!(
        "lab: {} configuration(s) × {} seeds = {total} runs on {threads} thread(s)",
        plan.configs.len(),
        common.seeds
    );
    let progress = pool::Progress::new(("lab", "runs"), total, std::io::stderr().is_terminal());
    let started = std::time::Instant::now();
    let runs = pool::parallel(total, threads, progress, |job| plan.run(job));
    let wall = started.elapsed().as_secs_f64();
    let runs: Vec<&[plan::Run]> = runs.chunks(common.seeds as usize).collect();
    std::fs::create_dir_all(&common.out).map_err(|e| format!("cannot create {}: {e}", common.out.display()))?;
    let write = |suffix: &str, text: String| {
        let path = common.out.join(format!("{}{suffix}", plan.name));
        std::fs::write(&path, text).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        eprintln!("lab: wrote {}", path.display());
        Ok::<(), String>(())
    };
    write(".csv", report::measures_csv(&plan, &runs))?;
    write("-series.csv", report::series_csv(&plan, &runs, common.every))?;
    write(".svg", svg::plot(&plan, &runs))?;
    let summary = report::summary(&plan, &runs);
    write(".md", summary.clone())?;
    print!("{summary}");
    let ticks: u64 = runs.iter().flat_map(|r| r.iter()).map(|r| r.samples.len() as u64).sum();
    eprintln!("lab: {total} runs, {ticks} ticks in {wall:.1} s wall on {threads} thread(s)");
    Ok(())
}
