//! `swarmcontrol plan EXPERIMENT --level L --seed S [--budget SECONDS] [--out record.json]`:
//! the best time the core's planner (`swarm_core::planner`) finds for one trial of a
//! built-in experiment or an experiment file (checked as the server checks its
//! `--experiments` files), verified as a person's trial before it is printed or written.
//! With `--reference OUT.csv --seeds N` instead, every level and seeds 1..N
//! (`super::plan_reference`).

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use swarm_core::game::{GameDefinition, ParameterValue};
use swarm_core::planner::{plan, Found, Options};
use swarm_core::record::{Outcome, TrialRecord};
use swarm_core::verify::{verify_checked, PlayedBy, Verdict};
use swarm_core::{experiment, games};

#[derive(clap::Args)]
pub struct PlanArgs {
    /// A built-in experiment's name, or the path of an experiment file (NAME.json).
    pub experiment: String,
    /// The level (the parameter's value: a number, or a choice's name).
    #[arg(long, required_unless_present = "reference", conflicts_with = "reference")]
    pub level: Option<String>,
    /// The trial's seed.
    #[arg(long, required_unless_present = "reference", conflicts_with = "reference")]
    pub seed: Option<u64>,
    /// Plans every level (a large integer domain at the results pages' bins) on seeds
    /// 1..--seeds and writes the reference file the server reads (docs/results.md).
    #[arg(long, requires = "seeds", conflicts_with = "out")]
    pub reference: Option<PathBuf>,
    /// Seeds per level of --reference (1..N).
    #[arg(long, requires = "reference")]
    pub seeds: Option<u64>,
    /// The game's variant (its default if absent).
    #[arg(long)]
    pub variant: Option<String>,
    /// Wall-clock budget in seconds, checked between decisions (the result then depends on
    /// the machine's speed; --candidates alone is reproducible).
    #[arg(long)]
    pub budget: Option<f64>,
    /// Budget in candidates simulated (one action held from one trial of the beam).
    #[arg(long, default_value_t = Options::default().candidates)]
    pub candidates: u64,
    /// Trials kept per decision.
    #[arg(long, default_value_t = Options::default().beam)]
    pub beam: usize,
    /// Ticks an action is held.
    #[arg(long, default_value_t = Options::default().hold_ticks)]
    pub hold: u32,
    /// Threads (the result does not depend on them).
    #[arg(long, default_value_t = 1)]
    pub threads: usize,
    /// Where the record (TrialRecord JSON) goes.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// The experiment by name or file: a path (anything ending in `.json` or naming a file) is
/// loaded with the server's checks, its name the file's own.
pub fn experiment_of(name: &str) -> Result<&'static GameDefinition, String> {
    let path = Path::new(name);
    if name.ends_with(".json") || path.is_file() {
        let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
        let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or_default();
        let game = experiment::file::load_file(stem, &text).map_err(|e| format!("{}: {e}", path.display()))?;
        return Ok(Box::leak(Box::new(game)));
    }
    games::find(name).ok_or_else(|| format!("there is no experiment {name:?} (a built-in name or a file)"))
}

/// A found trial as the record a person's page would send.
pub fn record_of(
    game: &GameDefinition,
    variant: Option<&str>,
    parameter: ParameterValue,
    seed: u64,
    found: &Found,
) -> TrialRecord {
    let run = &found.run;
    TrialRecord {
        game: game.name.into(),
        variant: variant.map(str::to_owned),
        parameter,
        seed,
        outcome: if found.won() { Outcome::Won } else { Outcome::Abandoned },
        completion_ticks: run.tick(),
        input: run.log().clone(),
        end_reason: run.end().and_then(|e| e.reason()),
    }
}

/// The planner's options and stop rule from the flags shared by both forms of the command:
/// the stop rule gives each call its wall-clock `--budget` from the moment it is made.
pub fn options_of(args: &PlanArgs) -> Result<(Options, Option<Duration>), String> {
    if args.threads == 0 || args.beam == 0 || args.hold == 0 {
        return Err("--threads, --beam and --hold must be at least 1".into());
    }
    let options = Options {
        beam: args.beam,
        hold_ticks: args.hold,
        candidates: args.candidates,
        threads: args.threads,
    };
    let budget = match args.budget {
        Some(s) if s.is_finite() && s > 0.0 => Some(Duration::from_secs_f64(s)),
        Some(_) => return Err("--budget must be a positive number of seconds".into()),
        None => None,
    };
    Ok((options, budget))
}

/// Plans one trial and verifies the record found as the server verifies a person's: the
/// one home of both forms of the command, so no reference time is one the server would
/// reject.
pub fn plan_verified(
    game: &GameDefinition,
    variant: Option<&str>,
    parameter: &ParameterValue,
    seed: u64,
    options: Options,
    budget: Option<Duration>,
) -> Result<(Found, TrialRecord), String> {
    let started = Instant::now();
    let stop = move |part: f64| budget.is_some_and(|b| started.elapsed() >= b.mul_f64(part));
    let found = plan(game, parameter, variant, seed, options, &stop).map_err(|e| e.to_string())?;
    let record = record_of(game, variant, parameter.clone(), seed, &found);
    let checked = record.validate_for(game).map_err(|e| e.to_string())?;
    match verify_checked(&checked, PlayedBy::Person)
        .map_err(|e| e.to_string())?
        .verdict
    {
        Verdict::Verified => Ok((found, record)),
        Verdict::Rejected(m) => Err(format!("the planned log does not verify: {m}")),
    }
}

pub fn run(args: &PlanArgs) -> Result<(), String> {
    let game = experiment_of(&args.experiment)?;
    let (Some(level), Some(seed)) = (&args.level, args.seed) else {
        return Err("give --level and --seed, or --reference OUT.csv and --seeds N".into());
    };
    let parameter = crate::analysis::levels::parse_value(game, level).map_err(|e| format!("--{e}"))?;
    let (options, budget) = options_of(args)?;
    let started = Instant::now();
    let (found, record) = plan_verified(game, args.variant.as_deref(), &parameter, seed, options, budget)?;
    let seconds = swarm_core::time::ticks_to_seconds(record.completion_ticks);
    let what = format!("{} {} seed {}", game.name, record.parameter, seed);
    if found.won() {
        println!("{what}: won in {seconds:.2} s ({} ticks)", record.completion_ticks);
    } else {
        println!(
            "{what}: not won within the budget (abandoned at the time limit, {seconds:.2} s; \
             the closest trial had {:.2} of the progress measure still to go)",
            found.left
        );
    }
    println!(
        "  {} candidates, {} decisions, {} ticks simulated, {:.1} s wall, verified as a person's trial",
        found.candidates,
        found.decisions,
        found.simulated_ticks,
        started.elapsed().as_secs_f64()
    );
    if let Some(out) = &args.out {
        let json = serde_json::to_string(&record).map_err(|e| e.to_string())?;
        std::fs::write(out, json).map_err(|e| format!("{}: {e}", out.display()))?;
        println!("  record: {}", out.display());
    }
    Ok(())
}
