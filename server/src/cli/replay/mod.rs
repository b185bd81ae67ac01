//! `swarmcontrol replay FILE…`: re-verifies JSON Lines downloads made with input logs. Every
//! verified trial is replayed by the server's own verifier (`swarm_core::verify`), under
//! the definition version it was played under, on every core; a line per trial says whether
//! the replay gives the row's outcome, time, score and final-state hash, and the exit code
//! is 1 when any row disagrees. `--measures OUT.csv` adds the derived measures of
//! `swarm_core::measures`, computed on the same replay.

mod check;
mod dataset;
mod definitions;
mod measures_csv;
mod row;

use std::io::IsTerminal;
use std::path::PathBuf;

use definitions::Definitions;
use row::{Skip, Trial};

use super::pool;

#[derive(clap::Args)]
pub struct ReplayArgs {
    /// JSON Lines downloads made with input logs (/results/trials.jsonl?input_logs=true), or
    /// datasets (/results/<game>/dataset.zip), which carry their own definitions.
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    /// The experiment files the trials were played under, as `serve --experiments` loads
    /// them (the built-in games need none).
    #[arg(long)]
    pub experiments: Option<PathBuf>,
    /// Where to write the derived measures, a CSV row per replayed trial.
    #[arg(long)]
    pub measures: Option<PathBuf>,
    /// Worker threads (default: every core).
    #[arg(long)]
    pub threads: Option<usize>,
}

/// The rows of the files: the trials to replay and how many were skipped, by why.
#[derive(Default)]
struct Rows {
    trials: Vec<Trial>,
    imported: usize,
    not_verified: usize,
}

/// The rows of `files` and the definitions the datasets among them carry.
fn read(files: &[PathBuf]) -> Result<(Rows, Vec<swarm_core::game::GameDefinition>), String> {
    let mut rows = Rows::default();
    let mut carried = Vec::new();
    for file in files {
        let texts = if dataset::is_dataset(file) {
            let dataset = dataset::read(file)?;
            carried.extend(dataset.definitions);
            let shown = file.display();
            dataset
                .logs
                .into_iter()
                .map(|(name, text)| (format!("{shown}: {name}"), text))
                .collect()
        } else {
            let text = std::fs::read_to_string(file).map_err(|e| format!("{}: {e}", file.display()))?;
            vec![(file.display().to_string(), text)]
        };
        for (source, text) in texts {
            rows.add(&source, &text)?;
        }
    }
    Ok((rows, carried))
}

impl Rows {
    fn add(&mut self, source: &str, text: &str) -> Result<(), String> {
        for (n, line) in text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty()) {
            match row::parse(line).map_err(|e| format!("{source}, line {}: {e}", n + 1))? {
                Ok(trial) => self.trials.push(trial),
                Err(Skip::Imported) => self.imported += 1,
                Err(Skip::NotVerified) => self.not_verified += 1,
            }
        }
        Ok(())
    }
}

pub fn run(args: &ReplayArgs) -> Result<(), String> {
    let (rows, carried) = read(&args.files)?;
    let definitions = Definitions::load(args.experiments.as_deref(), carried)?;
    let started = std::time::Instant::now();
    let progress = pool::Progress::new(("replay", "trials"), rows.trials.len(), std::io::stderr().is_terminal());
    let with_measures = args.measures.is_some();
    let results = pool::parallel(rows.trials.len(), pool::threads(args.threads), progress, |i| {
        let trial = &rows.trials[i];
        let game = match definitions.find(&trial.record.game, trial.definition_version.as_deref()) {
            Ok(game) => game,
            Err(why) => {
                let differences = vec![why];
                return (
                    check::Finding {
                        differences,
                        hash_checked: false,
                    },
                    None,
                );
            }
        };
        let mut states = Vec::new();
        let found = check::check(trial, game, with_measures.then_some(&mut states));
        let measures = with_measures.then(|| measures_csv::row(trial, &states));
        (found, measures)
    });
    let (mut differ, mut hashed) = (0, 0);
    for (trial, (found, _)) in rows.trials.iter().zip(&results) {
        hashed += usize::from(found.hash_checked);
        if found.differences.is_empty() {
            println!("ok      {}", trial.id);
        } else {
            differ += 1;
            println!("DIFFERS {}: {}", trial.id, found.differences.join("; "));
        }
    }
    if let Some(path) = &args.measures {
        measures_csv::write(path, results.into_iter().filter_map(|(_, m)| m))
            .map_err(|e| format!("{}: {e}", path.display()))?;
    }
    let total = rows.trials.len();
    println!(
        "replay: {total} trials replayed in {:.1} s: {} agree ({hashed} with their final hash compared), {differ} differ; skipped: {} imported (no input log), {} not verified",
        started.elapsed().as_secs_f64(),
        total - differ,
        rows.imported,
        rows.not_verified
    );
    if differ > 0 {
        return Err(format!("{differ} of {total} trials differ from their replay"));
    }
    Ok(())
}
