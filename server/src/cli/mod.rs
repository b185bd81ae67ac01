//! The command line: one module per subcommand, each its flags (clap) and what it prints,
//! over library functions that live with their domain (the server's modules, the core's
//! controller and lab). `serve` is the web server; the others are the research tools.
//!
//! A new subcommand (replay, plan, …) is a module here with its `Args` and a
//! `run`, a variant of [`Command`] and its arm in [`run`].

pub mod check_code;
pub mod check_experiment;
mod connections;
pub mod import_legacy;
pub mod lab;
pub mod plan;
pub mod plan_reference;
mod pool;
pub mod replay;
pub mod serve;
pub mod sweep;
pub mod withdraw;

use clap::{Parser, Subcommand};

#[derive(Parser)]
#[command(
    name = "swarmcontrol",
    version,
    about = "SwarmControl: steer robot swarms in the browser"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand)]
pub enum Command {
    /// Runs the web server.
    Serve(Box<crate::config::ServeConfig>),
    /// Imports the original SwarmControl.net's CSV export (show_results1014.csv) into the
    /// database, skipping rows already imported, and prints a report.
    ImportLegacy(import_legacy::ImportArgs),
    /// Runs the automatic controller headless in the journal maze, many trials on every
    /// core: the paper's table (--preset all) and its parameter sweeps (comma-separated
    /// --robots, --noise, --damping, --shape). Writes a CSV per trial and prints a summary.
    Sweep(sweep::SweepArgs),
    /// The paper's §VI control-law simulations in the open box (mean PD, the variance law,
    /// the hybrid), seeded and on every core: CSVs, an SVG and a Markdown summary per run.
    Lab(lab::LabArgs),
    /// Checks an experiment file as the server would at start (docs/experiments.md) and
    /// draws its start scene at sampled levels (the ends and some between) into an SVG.
    CheckExperiment(check_experiment::CheckArgs),
    /// Checks a participant's completion code against the study's --completion-secret
    /// (exit 0: it is theirs; 1: it is not).
    CheckCode(check_code::CheckCodeArgs),
    /// Withdraws a participant: deletes their trials, starts, held levels, recruiter ids and
    /// participant row (their starts kept only as counts per level and day) and prints what
    /// was deleted.
    Withdraw(withdraw::WithdrawArgs),
    /// Re-verifies JSON Lines downloads made with input logs: replays every verified trial
    /// under its definition on every core and says per trial whether the replay gives the
    /// row's outcome, time, score and final-state hash (exit 1 when any differs);
    /// --measures OUT.csv writes the derived measures (docs/data-dictionary.md).
    Replay(replay::ReplayArgs),
    /// Plans one trial with the core's planner (a search with full knowledge of the
    /// simulation) and prints the time found; the record (--out) verifies as a person's.
    Plan(plan::PlanArgs),
}

/// Runs a subcommand. A failure is printed as `swarmcontrol NAME: reason` and ends the
/// process with the subcommand's exit code (2 for the simulations, 1 for the others).
pub fn run(command: Command) -> Result<(), Box<dyn std::error::Error>> {
    let runtime = tokio::runtime::Runtime::new()?;
    match command {
        Command::Serve(config) => exit_on_error("serve", 1, runtime.block_on(serve::run(*config))),
        Command::ImportLegacy(args) => exit_on_error("import-legacy", 1, runtime.block_on(import_legacy::run(&args))),
        Command::Sweep(args) => exit_on_error("sweep", 2, sweep::run(&args)),
        Command::Lab(args) => exit_on_error("lab", 2, lab::run(&args)),
        Command::CheckExperiment(args) => exit_on_error("check-experiment", 1, check_experiment::run(&args)),
        Command::CheckCode(args) => exit_on_error("check-code", 1, check_code::run(&args)),
        Command::Withdraw(args) => exit_on_error("withdraw", 1, runtime.block_on(withdraw::run(&args))),
        Command::Replay(args) => exit_on_error("replay", 1, replay::run(&args)),
        // `--reference OUT.csv` plans every level (plan_reference), else one (plan).
        Command::Plan(args) => exit_on_error(
            "plan",
            1,
            match &args.reference {
                Some(out) => plan_reference::run(&args, out),
                None => plan::run(&args),
            },
        ),
    }
    Ok(())
}

/// The reason in words (a bad experiment file names its file and field), not Debug.
fn exit_on_error<E: std::fmt::Display>(name: &str, code: i32, result: Result<(), E>) {
    if let Err(e) = result {
        eprintln!("swarmcontrol {name}: {e}");
        std::process::exit(code);
    }
}
