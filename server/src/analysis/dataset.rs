//! `/results/<game>/dataset.zip`: the game's trials of a filter as a Psych-DS dataset,
//! written as a zip while it is sent. The zip writer needs no seeking (each entry's sizes
//! and CRC follow it in a data descriptor), so rows go from the database a chunk at a time
//! through the compressor into the response, as the CSV download's do: memory stays at a
//! chunk of rows and the compressor's window however many trials there are. It is a
//! download like the others: the same filters, streams, send timeout and recruiter-id rule.
//!
//! The entries, in order: `dataset_description.json`, `data/study-<game>_data.csv` (the CSV
//! download's columns without the input log), `logs/study-<game>_trials.jsonl` (the JSON
//! Lines download with input logs, which `swarmcontrol replay` reads), every definition
//! version the trials were played under (`definitions/<game>@<version>.json`), README.md.

use std::collections::BTreeSet;
use std::io::Write;
use std::sync::{Arc, Mutex};

use axum::body::Body;
use axum::response::{IntoResponse, Response};
use futures_util::TryStreamExt;
use sqlx::{AnyPool, Row};
use swarm_core::game::GameDefinition;
use tokio::sync::mpsc;
use tokio_stream::wrappers::ReceiverStream;
use zip::write::{SimpleFileOptions, StreamWriter};
use zip::{CompressionMethod, ZipWriter};

use super::dataset_description::{description, Terms, ENGINE_VERSION};
use super::download::{attachment, csv_header, Trial, CHUNKS_BUFFERED, ROWS_PER_CHUNK};
use super::download_limit::{DownloadLimit, Ended, Stream};
use crate::trials::export::download_sql;
use crate::trials::filters::ResultsFilter;
use crate::trials::sql::bind_all;

/// What one dataset holds: `game`'s trials of `filter` as `participant` sees them, with the
/// recruiting services' ids when `recruiting_ids` (the researcher key was given).
pub struct Request {
    pub game: &'static GameDefinition,
    pub filter: ResultsFilter,
    pub participant: String,
    pub recruiting_ids: bool,
    pub terms: Arc<Terms>,
}

/// A Psych-DS keyword's value: letters and digits only (`varying-number` → `varyingnumber`).
pub fn file_value(name: &str) -> String {
    name.chars().filter(char::is_ascii_alphanumeric).collect()
}

/// The streamed zip; 429 when `limit`'s streams are all taken.
pub fn response(pool: AnyPool, limit: &DownloadLimit, request: Request) -> Response {
    let stream = match limit.start() {
        Ok(stream) => stream,
        Err(too_many) => return too_many.into_response(),
    };
    let name = format!("swarmcontrol-{}-dataset.zip", request.game.name);
    let recruiting_ids = request.recruiting_ids;
    let (tx, rx) = mpsc::channel::<Result<Vec<u8>, std::io::Error>>(CHUNKS_BUFFERED);
    tokio::spawn(async move {
        let mut out = Out {
            sink: Sink::default(),
            stream,
            tx,
        };
        match write_dataset(&pool, &mut out, &request).await {
            Ok(()) | Err(Failed::Ended(Ended::Gone)) => {}
            Err(Failed::Ended(Ended::Stalled)) => tracing::info!("dataset ended: its client stopped reading"),
            Err(Failed::Other(e)) => {
                // The status line is sent: break the body, so no one keeps a short zip.
                tracing::error!("dataset failed: {e}");
                let _ = out
                    .stream
                    .send(&out.tx, Err(std::io::Error::other("dataset failed")))
                    .await;
            }
        }
    });
    attachment(
        &name,
        "application/zip",
        recruiting_ids,
        Body::from_stream(ReceiverStream::new(rx)),
    )
}

/// Why the dataset stopped.
enum Failed {
    Ended(Ended),
    Other(String),
}

impl From<Ended> for Failed {
    fn from(e: Ended) -> Self {
        Self::Ended(e)
    }
}

impl From<zip::result::ZipError> for Failed {
    fn from(e: zip::result::ZipError) -> Self {
        Self::Other(format!("zip: {e}"))
    }
}

impl From<std::io::Error> for Failed {
    fn from(e: std::io::Error) -> Self {
        Self::Other(format!("zip: {e}"))
    }
}

impl From<sqlx::Error> for Failed {
    fn from(e: sqlx::Error) -> Self {
        Self::Other(format!("database: {e}"))
    }
}

/// The bytes the zip writer has written and the response has not yet taken.
#[derive(Clone, Default)]
struct Sink(Arc<Mutex<Vec<u8>>>);

impl Write for Sink {
    fn write(&mut self, bytes: &[u8]) -> std::io::Result<usize> {
        self.0.lock().expect("never poisoned").extend_from_slice(bytes);
        Ok(bytes.len())
    }

    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

/// Where the zip's bytes go: the sink, emptied into the response a piece at a time.
struct Out {
    sink: Sink,
    stream: Stream,
    tx: mpsc::Sender<Result<Vec<u8>, std::io::Error>>,
}

impl Out {
    /// Hands what the sink holds to the response (within the send timeout).
    async fn send(&self) -> Result<(), Ended> {
        let bytes = std::mem::take(&mut *self.sink.0.lock().expect("never poisoned"));
        if bytes.is_empty() {
            return Ok(());
        }
        self.stream.send(&self.tx, Ok(bytes)).await
    }
}

type Zip = ZipWriter<StreamWriter<Sink>>;

/// What the trials' pass found for the entries after it.
#[derive(Default)]
struct Seen {
    trials: u64,
    versions: BTreeSet<String>,
    unversioned: bool,
}

async fn write_dataset(pool: &AnyPool, out: &mut Out, request: &Request) -> Result<(), Failed> {
    let game = request.game;
    let key = file_value(game.name);
    let mut zip = ZipWriter::new_stream(out.sink.clone());
    let small = SimpleFileOptions::default().compression_method(CompressionMethod::Deflated);
    // Zip64 sizes for the tables, which may pass 4 GiB; their size is unknown when they start.
    let large = small.large_file(true);

    zip.start_file("dataset_description.json", small)?;
    zip.write_all(&serde_json::to_vec_pretty(&description(game, &request.terms)).expect("a JSON value"))?;

    zip.start_file(format!("data/study-{key}_data.csv"), large)?;
    zip.write_all(csv_header(false).as_bytes())?;
    let without_logs = ResultsFilter {
        input_logs: false,
        ..request.filter.clone()
    };
    let mut seen = Seen::default();
    copy_rows(pool, out, &mut zip, request, &without_logs, |trial| {
        seen.trials += 1;
        match &trial.definition_version {
            Some(v) => {
                seen.versions.insert(v.clone());
            }
            None => seen.unversioned = true,
        }
        trial.csv(false)
    })
    .await?;

    zip.start_file(format!("logs/study-{key}_trials.jsonl"), large)?;
    let with_logs = ResultsFilter {
        input_logs: true,
        ..request.filter.clone()
    };
    copy_rows(pool, out, &mut zip, request, &with_logs, |trial| trial.json_line(true)).await?;

    // Trials from before versions were played under the built-in definition, whose
    // current version lays out the same scenes (see the definition_version column).
    if seen.unversioned {
        if let Some(v) = game.version {
            seen.versions.insert(v.to_owned());
        }
    }
    for version in &seen.versions {
        let source = match sqlx::query("SELECT source FROM experiment_definitions WHERE version = $1")
            .bind(version)
            .fetch_optional(pool)
            .await?
        {
            Some(row) => row.try_get::<String, _>("source")?,
            None if game.version == Some(version.as_str()) => game.source.unwrap_or_default().to_owned(),
            None => return Err(Failed::Other(format!("definition version {version} is not stored"))),
        };
        zip.start_file(format!("definitions/{}@{version}.json", game.name), small)?;
        zip.write_all(source.as_bytes())?;
        out.send().await?;
    }

    zip.start_file("README.md", small)?;
    zip.write_all(readme(game, &key, &seen, &request.terms).as_bytes())?;
    zip.finish()?;
    out.send().await?;
    Ok(())
}

/// Writes the rows of `filter` into the zip's open entry, each as `line` makes it, sending
/// the zip's bytes every [`ROWS_PER_CHUNK`] rows.
async fn copy_rows(
    pool: &AnyPool,
    out: &Out,
    zip: &mut Zip,
    request: &Request,
    filter: &ResultsFilter,
    mut line: impl FnMut(&Trial) -> String,
) -> Result<(), Failed> {
    let (sql, binds) = download_sql(
        Some(request.game.name),
        filter,
        &request.participant,
        request.recruiting_ids,
    );
    // Constant fragments and bound values only (see trials::sql).
    let query = bind_all!(sqlx::query(sqlx::AssertSqlSafe(crate::db::numbered(&sql))), binds);
    let mut rows = query.fetch(pool);
    let mut in_chunk = 0;
    while let Some(row) = rows.try_next().await? {
        zip.write_all(line(&Trial::from_row(&row)?).as_bytes())?;
        in_chunk += 1;
        if in_chunk == ROWS_PER_CHUNK {
            in_chunk = 0;
            out.send().await?;
        }
    }
    out.send().await?;
    Ok(())
}

/// The dataset's README: what it is, how to re-verify it and how to cite it.
fn readme(game: &GameDefinition, key: &str, seen: &Seen, terms: &Terms) -> String {
    let versions: String = seen
        .versions
        .iter()
        .map(|v| format!("- `definitions/{}@{v}.json`\n", game.name))
        .collect();
    format!(
        "# SwarmControl dataset: {title} (`{name}`)\n\n\
         {trials} trials of the SwarmControl experiment `{name}`, downloaded from the site's \
         `/results/{name}/dataset.zip` with the filters of its results page. It is a Psych-DS \
         dataset (https://psych-ds.github.io/): `dataset_description.json` describes every \
         column (`variableMeasured`, with units).\n\n\
         - `data/study-{key}_data.csv`: one row per trial, the columns of the site's CSV \
         download (its data dictionary, `/results/columns`) without the input log.\n\
         - `logs/study-{key}_trials.jsonl`: the same trials as JSON Lines, each with its \
         input log (the keys or pointer held, tick by tick at 60 Hz).\n\
         - `definitions/`: the experiment's definition for every version its trials were \
         played under (the `definition_version` column):\n{versions}\n\
         Written by SwarmControl {engine} (swarm-core). Each verified trial's row has its \
         `seed` and `final_hash`, the hash of the final state the server's replay reached \
         (empty for trials verified before the hash was kept).\n\n\
         ## Re-verifying it\n\n\
         Every trial played on the site was verified by re-simulating its input log in the \
         deterministic core; anyone can do it again:\n\n\
         ```sh\n\
         swarmcontrol replay swarmcontrol-{name}-dataset.zip\n\
         ```\n\n\
         `swarmcontrol replay` reads the zip as it is (or the JSON Lines file \
         `logs/study-{key}_trials.jsonl` alone, with `--experiments DIR` for a file \
         experiment), replays each trial under its definition version (those of \
         `definitions/`) and reports whether it reaches the row's outcome, time, score and \
         final hash; it exits non-zero naming any row that disagrees. Imported trials (`origin` imported) have no input log and cannot be \
         replayed.\n\n\
         ## Licence and citation\n\n\
         Licence: {license}\n\n\
         Please cite: {citation}\n",
        title = game.title,
        name = game.name,
        trials = seen.trials,
        engine = ENGINE_VERSION,
        license = terms.license,
        citation = terms.citation,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keyword_values_are_letters_and_digits() {
        assert_eq!(file_value("varying-number"), "varyingnumber");
        assert_eq!(file_value("peg_in_hole2"), "peginhole2");
    }
}
