//! `swarmcontrol import-legacy FILE`: imports the original site's CSV export into the store
//! (`crate::legacy`) and prints what it did: rows read, imported, already present, rejected
//! by reason, per game.

use std::fmt;
use std::path::PathBuf;

use crate::db;
use crate::legacy::{self, Report, SOURCE};

/// Arguments of `swarmcontrol import-legacy`.
#[derive(clap::Args, Debug, Clone)]
pub struct ImportArgs {
    /// The original site's CSV export, e.g. show_results1014.csv.
    pub file: PathBuf,

    #[command(flatten)]
    pub store: crate::config::StoreArg,
}

/// `swarmcontrol import-legacy`: imports the file and prints the report on stdout.
pub async fn run(args: &ImportArgs) -> Result<(), Box<dyn std::error::Error>> {
    let store = db::connect(&args.store.database_url).await?;
    let result = legacy::import_file(&store.pool, &args.file).await;
    store.pool.close().await;
    print!("{}", result?);
    Ok(())
}

/// How many line numbers and values a reason lists before "…".
const LIST_AT_MOST: usize = 12;

fn list<T: fmt::Display>(items: &[T]) -> String {
    let mut s = items
        .iter()
        .take(LIST_AT_MOST)
        .map(ToString::to_string)
        .collect::<Vec<_>>()
        .join(", ");
    if items.len() > LIST_AT_MOST {
        s.push_str(&format!(", … {} more", items.len() - LIST_AT_MOST));
    }
    s
}

/// The report as `import-legacy` prints it on stdout and `serve --import-legacy` on stderr.
impl fmt::Display for Report {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "Legacy import of {} (source {SOURCE})", self.file.display())?;
        writeln!(f, "  rows read:       {:>6}", self.rows_read)?;
        writeln!(f, "  imported:        {:>6}", self.imported)?;
        write!(f, "  already present: {:>6}", self.already_present)?;
        if self.repeated_in_file > 0 {
            write!(
                f,
                " ({} of them repeat an earlier row of this file)",
                self.repeated_in_file
            )?;
        }
        writeln!(f)?;
        writeln!(f, "  rejected:        {:>6}", self.rejected_total())?;
        for (kind, rejected) in &self.rejected {
            write!(
                f,
                "    {:>6}  {kind} (lines {})",
                rejected.lines.len(),
                list(&rejected.lines)
            )?;
            let details: Vec<&String> = rejected.details.iter().filter(|d| !d.is_empty()).collect();
            if !details.is_empty() {
                write!(f, ": {}", list(&details))?;
            }
            writeln!(f)?;
        }
        writeln!(
            f,
            "  per game:                                   imported  already present"
        )?;
        for (game, variant, count) in &self.per_game {
            writeln!(
                f,
                "    {:<40} {:>8}  {:>15}",
                format!("{game} ({variant})"),
                count.imported,
                count.already_present
            )?;
        }
        if self.longer_than_max_ticks > 0 {
            writeln!(
                f,
                "  note: {} of the file's rows ran longer than their game's longest trial today (max_ticks); kept as they are",
                self.longer_than_max_ticks
            )?;
        }
        if self.unknown_participants > 0 {
            writeln!(
                f,
                "  note: {} of the file's rows have an unknown participant (#NAME? or empty, shared by several people): kept verbatim in original_participant, no participant in the analysis",
                self.unknown_participants
            )?;
        }
        writeln!(f, "  took {:.2} s", self.elapsed.as_secs_f64())
    }
}
