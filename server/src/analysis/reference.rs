//! The planner's reference times: the CSV that `swarmcontrol plan --reference` writes, the
//! folder of them a server reads at start (`serve --references DIR`), and their summary per
//! results group, beside the people's (or the controller's) times. A reference is the best
//! found by a search with full knowledge of the simulation, not the optimum
//! (docs/results.md, docs/decisions.md).

use std::collections::HashMap;
use std::path::Path;

use serde::{Deserialize, Serialize};
use swarm_core::game::{GameDefinition, ParameterValue};
use swarm_core::games;

use super::levels::{self, Levels};

/// What a reference time is, in the words every page and JSON use.
pub const WHAT: &str = "the best found by a search with full knowledge of the simulation, not the optimum";

/// One planned trial: a row of the reference file. The header names the columns, so the
/// file says what it is: the experiment, its definition version, and per level and seed
/// whether the planner won, in how long, and at what cost and budget.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ReferenceRow {
    pub experiment: String,
    /// The definition's version (the content hash of its experiment file): a server serving
    /// another version ignores the file.
    pub definition_version: String,
    /// The variant played; empty for the game's default.
    pub variant: String,
    pub level: String,
    pub seed: u64,
    pub won: bool,
    /// The found trial's length: its completion time when won, else where it was abandoned.
    pub ticks: u32,
    pub seconds: f64,
    /// Candidates the search simulated, and its budget of them (`--candidates`).
    pub candidates: u64,
    pub budget: u64,
    /// The wall-clock budget (`--budget`), when one was given: the row then depends on the
    /// machine's speed.
    pub budget_seconds: Option<f64>,
}

/// A game's reference as the server holds it: where it came from, and each seed's time at
/// its level (`None`: not won within the budget).
#[derive(Clone, Debug)]
pub struct GameReference {
    pub file: String,
    pub definition_version: String,
    /// The variant the planner played (empty: the default).
    pub variant: String,
    pub budget: u64,
    pub budget_seconds: Option<f64>,
    pub times: Vec<(ParameterValue, Option<f64>)>,
}

/// Every reference a server serves, by game name.
#[derive(Clone, Debug, Default)]
pub struct References(HashMap<String, GameReference>);

/// The reference beside a results page's numbers (`reference` in the JSON).
#[derive(Debug, Serialize)]
pub struct ReferenceEcho {
    pub what: &'static str,
    pub file: String,
    pub definition_version: String,
    /// The variant the planner played: the page pools its game's variants, so it names it.
    pub variant: String,
    /// The candidate budget of each search, and its wall-clock budget if it had one (the
    /// times then depend on the machine that computed them).
    pub budget_candidates: u64,
    pub budget_seconds: Option<f64>,
}

/// A group's reference (`planner` in each level of the JSON).
#[derive(Debug, Serialize)]
pub struct LevelReference {
    /// The levels planned in this group (one per default group).
    pub levels: Vec<String>,
    pub seeds: usize,
    pub won: usize,
    /// The median of the seeds' times, a seed not won counting as slower than any won one:
    /// `None` when it is not won on more than half of them.
    pub median: Option<f64>,
    /// The group's median (people's; the controller's with `source=ai`) over the planner's.
    pub ratio: Option<f64>,
}

/// Writes the rows as the reference CSV (header first).
pub fn write_csv(rows: &[ReferenceRow]) -> Result<String, String> {
    let mut w = csv::Writer::from_writer(Vec::new());
    for row in rows {
        w.serialize(row).map_err(|e| e.to_string())?;
    }
    let bytes = w.into_inner().map_err(|e| e.to_string())?;
    String::from_utf8(bytes).map_err(|e| e.to_string())
}

/// Reads one reference file; its rows must all be of one experiment and version.
pub fn read_csv(text: &str) -> Result<Vec<ReferenceRow>, String> {
    let mut rows = Vec::new();
    for (i, row) in csv::Reader::from_reader(text.as_bytes()).deserialize().enumerate() {
        let row: ReferenceRow = row.map_err(|e| format!("row {}: {e}", i + 1))?;
        if let Some(first) = rows.first() {
            let key = |r: &ReferenceRow| (r.experiment.clone(), r.definition_version.clone(), r.variant.clone());
            if key(first) != key(&row) {
                return Err(format!(
                    "row {}: one experiment, definition version and variant per file",
                    i + 1
                ));
            }
        }
        rows.push(row);
    }
    if rows.is_empty() {
        return Err("no rows".into());
    }
    Ok(rows)
}

/// Where a server looks for reference files when `--references` is not given.
pub const DEFAULT_DIR: &str = "references";

impl References {
    /// `--references DIR`, or the default folder if it exists (a server without one has no
    /// references, and its pages are as they were).
    pub fn from_config(dir: Option<&Path>) -> Result<Self, String> {
        match dir {
            Some(dir) => Self::load_dir(dir),
            None if Path::new(DEFAULT_DIR).is_dir() => Self::load_dir(Path::new(DEFAULT_DIR)),
            None => Ok(Self::default()),
        }
    }

    /// Reads every `*.csv` of `dir` (in name order). A file that cannot be read stops the
    /// start; one of a game not served, or of another definition version than the one
    /// served, is left out with a log line (the experiment changed since it was computed).
    pub fn load_dir(dir: &Path) -> Result<Self, String> {
        let shown = |p: &Path| p.display().to_string();
        let entries = std::fs::read_dir(dir).map_err(|e| format!("--references {}: {e}", shown(dir)))?;
        let mut files: Vec<_> = entries
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "csv"))
            .collect();
        files.sort();
        let mut out = HashMap::new();
        for file in files {
            let name = shown(&file);
            let text = std::fs::read_to_string(&file).map_err(|e| format!("{name}: {e}"))?;
            let rows = read_csv(&text).map_err(|e| format!("{name}: {e}"))?;
            let (experiment, version) = (rows[0].experiment.clone(), rows[0].definition_version.clone());
            let Some(game) = games::find(&experiment) else {
                tracing::warn!(file = %name, experiment, "reference ignored: no such experiment is served");
                continue;
            };
            if game.version != Some(version.as_str()) {
                tracing::warn!(file = %name, experiment, reference_version = version, served_version = ?game.version,
                    "reference ignored: computed for another definition version");
                continue;
            }
            let reference = of_rows(game, &name, &rows).map_err(|e| format!("{name}: {e}"))?;
            if out.insert(experiment.clone(), reference).is_some() {
                return Err(format!("{name}: a second reference file for {experiment:?}"));
            }
            tracing::info!(file = %name, experiment, "reference loaded");
        }
        Ok(Self(out))
    }

    /// `game`'s reference beside a report's groups, whose people's medians are `medians` (in
    /// the groups' order, as `levels` makes them), if there is one (completion times only: a
    /// share saved has no best time). `ResultsReport::set_reference` puts it in the report.
    pub fn beside(&self, game: &GameDefinition, levels: &Levels, medians: &[Option<f64>]) -> Option<Beside> {
        let reference = self.0.get(game.name).filter(|_| game.measure.is_time())?;
        let per_level = medians
            .iter()
            .enumerate()
            .map(|(i, people)| {
                let seeds: Vec<&(ParameterValue, Option<f64>)> = reference
                    .times
                    .iter()
                    .filter(|(v, _)| levels.index_of(v) == Some(i))
                    .collect();
                if seeds.is_empty() {
                    return None;
                }
                let mut planned: Vec<String> = Vec::new();
                for (v, _) in &seeds {
                    let v = v.to_string();
                    if !planned.contains(&v) {
                        planned.push(v);
                    }
                }
                let median = median_won(seeds.iter().map(|(_, t)| *t));
                Some(LevelReference {
                    levels: planned,
                    seeds: seeds.len(),
                    won: seeds.iter().filter(|(_, t)| t.is_some()).count(),
                    median,
                    ratio: people.zip(median).map(|(people, planner)| people / planner),
                })
            })
            .collect();
        let echo = ReferenceEcho {
            what: WHAT,
            file: reference.file.clone(),
            definition_version: reference.definition_version.clone(),
            variant: reference.variant.clone(),
            budget_candidates: reference.budget,
            budget_seconds: reference.budget_seconds,
        };
        Some(Beside { per_level, echo })
    }
}

/// A reference laid beside a report's groups: per group its planner's times (none where
/// the file has no level in it), and what the reference is.
pub struct Beside {
    pub per_level: Vec<Option<LevelReference>>,
    pub echo: ReferenceEcho,
}

fn of_rows(game: &GameDefinition, file: &str, rows: &[ReferenceRow]) -> Result<GameReference, String> {
    let times = rows
        .iter()
        .enumerate()
        .map(|(i, r)| {
            let v = levels::parse_value(game, &r.level).map_err(|e| format!("row {}: {e}", i + 1))?;
            Ok((v, r.won.then_some(r.seconds)))
        })
        .collect::<Result<Vec<_>, String>>()?;
    Ok(GameReference {
        file: Path::new(file)
            .file_name()
            .map_or_else(|| file.to_owned(), |f| f.to_string_lossy().into_owned()),
        definition_version: rows[0].definition_version.clone(),
        variant: if rows[0].variant.is_empty() {
            game.variants.first().map(|v| (*v).to_owned()).unwrap_or_default()
        } else {
            rows[0].variant.clone()
        },
        budget: rows.iter().map(|r| r.budget).max().unwrap_or_default(),
        budget_seconds: rows.iter().filter_map(|r| r.budget_seconds).reduce(f64::max),
        times,
    })
}

/// The median of times where `None` (not won) is slower than any time: `None` unless the
/// middle of the sorted seeds is won (more than half of them won).
pub fn median_won(times: impl Iterator<Item = Option<f64>>) -> Option<f64> {
    let mut sorted: Vec<f64> = times.map(|t| t.unwrap_or(f64::INFINITY)).collect();
    if sorted.is_empty() {
        return None;
    }
    sorted.sort_by(f64::total_cmp);
    let n = sorted.len();
    let median = if n % 2 == 1 {
        sorted[n / 2]
    } else {
        (sorted[n / 2 - 1] + sorted[n / 2]) / 2.0
    };
    median.is_finite().then_some(median)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_seed_not_won_is_slower_than_any_won_one() {
        assert_eq!(median_won([Some(3.0), None, Some(1.0)].into_iter()), Some(3.0));
        assert_eq!(median_won([Some(3.0), None, None].into_iter()), None);
        assert_eq!(median_won([Some(2.0), Some(4.0)].into_iter()), Some(3.0));
        assert_eq!(median_won([Some(2.0), None].into_iter()), None);
        assert_eq!(median_won(std::iter::empty()), None);
    }

    #[test]
    fn a_file_reads_back_as_written() {
        let row = ReferenceRow {
            experiment: "tiny-maze".into(),
            definition_version: "0123456789abcdef".into(),
            variant: String::new(),
            level: "4".into(),
            seed: 2,
            won: true,
            ticks: 447,
            seconds: 7.45,
            candidates: 2704,
            budget: 6000,
            budget_seconds: None,
        };
        let text = write_csv(std::slice::from_ref(&row)).unwrap();
        assert!(text.starts_with(
            "experiment,definition_version,variant,level,seed,won,ticks,seconds,candidates,budget,budget_seconds\n"
        ));
        assert_eq!(read_csv(&text).unwrap(), std::slice::from_ref(&row));
        let other = ReferenceRow {
            definition_version: "fedcba9876543210".into(),
            ..row.clone()
        };
        assert!(read_csv(&write_csv(&[row, other]).unwrap()).is_err());
    }
}
