//! Every trial, as CSV (RFC 4180) or JSON Lines, streamed from the database a row at a time
//! through a bounded channel, so a million trials never sit in memory. The columns and
//! their meaning are [`COLUMNS`]: the CSV header, the JSON keys, the data dictionary page and
//! docs/data-dictionary.md all come from it.

use axum::body::Body;
use axum::http::header;
use axum::response::{IntoResponse, Response};
use futures_util::TryStreamExt;
use serde_json::{json, Value};
use sqlx::{AnyPool, Row};
use swarm_core::time::TICK_HZ;
use tokio::sync::mpsc;
use tokio_stream::wrappers::ReceiverStream;

use super::download_limit::{DownloadLimit, Ended};
use super::pseudonym::published_participant;
use crate::trials::export::download_sql;
use crate::trials::filters::{ResultsFilter, SourceFilter};
use crate::trials::sql::bind_all;

/// The columns of a download, in order, with what they mean.
pub const COLUMNS: [(&str, &str); 28] = [
    ("trial_id", "The trial's id: a UUID (live trials, issued by the server at start; imported trials, derived from the original row)."),
    ("origin", "live: played on this site by a person; ai: played on this site by the automatic controller (/watch); imported: from another platform's export. source=all selects live and imported, never ai."),
    ("source", "Where the row comes from: live, ai, or the import's name (swarmcontrol-2013 for the original site's export of 2013-10-14)."),
    ("status", "Replay verification: verified (the server re-simulated the input log and got the same outcome and time); imported for imported rows, which cannot be replayed. Only these are analysed and downloaded by default; with status=all the download adds pending (acknowledged, not yet re-simulated) and rejected trials (never in results)."),
    ("participant", "Who played, as origin:value so no spreadsheet reads it as a number, date or formula, and ids of different origins never meet: live:<pseudonym>, ai:<the pseudonym of the participant who watched the run>, imported:<the import's own pseudonym of the original site's value: 32 hex digits drawn at random once per value, the same for all of that participant's imported trials; the original value, an MD5 of the IP or a cookie, is in no download>; empty (JSON null) for an imported trial whose participant is unknown, the original #NAME? or empty value that several people share, so that nothing counts them as one person. The pseudonym is the same for a participant in every download: 32 hex digits, the first half of SHA-256 of \"swarmcontrol participant pseudonym v1\", a zero byte and our participant id. Never the id itself, which is the participant cookie's value and would let anyone act as them."),
    ("game", "The experiment's name: varying-number, varying-visualization, varying-noise, varying-control, robot-positioning or foraging (built in), the name of an experiment file the server loaded (e.g. peg-in-hole, predator); journal-maze for the automatic controller's world."),
    ("variant", "The game's variant (varying-number: the force scaling, constant-total-force or diameter-force; journal-maze: the object's shape)."),
    ("definition_version", "The version of the game's definition the trial was assigned, played and verified under: the 16-hex-digit hash of its experiment file (docs/experiments.md); a new version when the file changes. Empty for imported trials and trials from before versions (played under the built-in games, whose files lay out the same scenes)."),
    ("parameter", "The value of the varied parameter assigned to the trial: robots, view, noise percent, controller (journal-maze: the noise W). AI trials: the value the viewer chose."),
    ("outcome", "won: the task was completed; abandoned: the player stopped or stayed inactive."),
    ("end_reason", "How an abandoned trial ended: time-limit (the game's length limit of 15 minutes passed; ai trials: the controller's timeout), idle (the pause after ten seconds without input ran out) or left (the page was closed, reloaded or left while the trial ran: the browser's own report, which the replay checks only for not contradicting the input log). Empty for won and imported trials, an ai trial its controller stopped, and trials verified before records stated an end reason. Pending and rejected trials (status=all): the record's claim."),
    ("completion_ticks", "Simulated ticks at 60 Hz from the first input to the win (or to the abandonment); imported: the original run time × 60, rounded."),
    ("completion_seconds", "completion_ticks / 60, in seconds."),
    ("score", "The trial's result where its game measures something other than time (the game's measure, docs/experiments.md): for percent-saved games such as predator, the share of robots saved, in percent, as the server's replay found it when it verified the trial; set for trials that ran to their end (won: no robot left; or the time limit), empty for those left or idle, for pending and rejected trials, and in every game measured by completion time."),
    ("created_at", "When the trial was stored (imported: when the original site stored it), ISO 8601 UTC."),
    ("participant_trial_index", "The trial's place among its participant's trials of this experiment, 1 for the first they played, by start time (the server's time at the trial's start; imported trials: when the original site stored them), counting every stored trial of theirs whatever its status; empty (JSON null) for an imported trial whose participant is unknown."),
    ("first_at_level", "true for the participant's first verified (or imported) trial at this variant and parameter by start time, the one the results count by default (trials=first); false for their later ones there and for pending and rejected trials. A trial whose participant is unknown is a first: it cannot be matched with anyone's."),
    ("controller", "ai trials: the automatic controller's preset (vi, vi-pf, vi-or, bfs-pf-or, vi-pf-or); empty for human trials."),
    ("rejection_reason", "rejected trials: why the replay disagreed with the claim (e.g. the replay is won at tick 1200, not 900 as claimed); empty otherwise."),
    ("recruiter", "The recruiting service the participant came from, for trials started after arriving with its study link: prolific (?PROLIFIC_PID=) or mturk (?workerId=); empty otherwise (they came on their own, or an ai or imported trial)."),
    ("recruiter_participant", "The recruiting service's id of the participant, as service:id (prolific:<PROLIFIC_PID>, mturk:<workerId>). Only in downloads made with the researcher key (Authorization: Bearer, see --researcher-key); empty in every other download, since the services' ids are not to be published."),
    ("recruiter_study", "The study the trial was played for, as service:id (prolific:<STUDY_ID>, mturk:<hitId>); empty when the link carried none. Researcher key only, as recruiter_participant."),
    ("recruiter_session", "The participant's submission, as service:id (prolific:<SESSION_ID>, mturk:<assignmentId>); empty when the link carried none. Researcher key only, as recruiter_participant."),
    ("client_ticks_per_second", "The browser's own report, not verified: simulated ticks per wall second over the trial's running phase (pauses left out). 60 is real time; below it the device could not keep up and the game ran in slow motion (the page cuts a frame's ticks to keep drawing), so the player had more wall time per simulated second than others. Empty for imported and ai trials and trials sent by pages from before the report."),
    ("client_frames_per_second", "The browser's own report, not verified: animation frames per wall second over the running phase (each frame that ran ticks draws the new state; a 144 Hz screen gives frames without a tick). Empty where client_ticks_per_second is."),
    ("seed", "The seed of the trial's random draws (the start scene, the noise), which with the input log and the definition replays it: `swarmcontrol replay`. Empty for imported trials."),
    ("final_hash", "The verifier's hash of the final state of a verified trial's replay (every body's position, rotation and velocity bit for bit, and the tick; FNV-1a, 16 hex digits): a replay elsewhere that ends with the same hash played the same game. Empty for imported, pending and rejected trials and trials verified before it was kept."),
    ("input_log", "Only with input_logs=true: the run-length input log as JSON ([{\"n\":ticks,\"k\":keys,\"p\":[x,y]}]; the controller's force as \"u\":[x,y] in ten-thousandths of full force), empty for imported trials."),
];

/// The unit of a column of [`COLUMNS`] that measures something (the datasets' `unitText`);
/// `None` for ids, names, dates, flags and counts.
pub fn unit(column: &str) -> Option<&'static str> {
    match column {
        "completion_ticks" => Some("ticks (1/60 s of simulated time)"),
        "completion_seconds" => Some("s"),
        "score" => Some("percent"),
        "client_ticks_per_second" => Some("ticks per second"),
        "client_frames_per_second" => Some("frames per second"),
        _ => None,
    }
}

/// CSV or JSON Lines.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    Csv,
    JsonLines,
}

impl Format {
    pub fn from_extension(ext: &str) -> Option<Self> {
        match ext {
            "csv" => Some(Self::Csv),
            "jsonl" => Some(Self::JsonLines),
            _ => None,
        }
    }

    fn content_type(self) -> &'static str {
        match self {
            Self::Csv => "text/csv; charset=utf-8; header=present",
            Self::JsonLines => "application/jsonl; charset=utf-8",
        }
    }

    fn extension(self) -> &'static str {
        match self {
            Self::Csv => "csv",
            Self::JsonLines => "jsonl",
        }
    }
}

/// One field of a CSV record, quoted when it must be (RFC 4180: fields holding a comma, a
/// quote, CR or LF are quoted, quotes doubled).
fn csv_field(out: &mut String, value: &str) {
    if value.contains([',', '"', '\r', '\n']) || value.starts_with(' ') || value.ends_with(' ') {
        out.push('"');
        out.push_str(&value.replace('"', "\"\""));
        out.push('"');
    } else {
        out.push_str(value);
    }
}

fn csv_record(fields: &[String]) -> String {
    let mut line = String::new();
    for (i, f) in fields.iter().enumerate() {
        if i > 0 {
            line.push(',');
        }
        csv_field(&mut line, f);
    }
    line.push_str("\r\n");
    line
}

/// A nullable number as a CSV field: its shortest exact text, or empty.
fn optional_number(value: Option<f64>) -> String {
    value.map(|v| v.to_string()).unwrap_or_default()
}

/// The header line of a CSV download.
pub(super) fn csv_header(with_logs: bool) -> String {
    let names: Vec<String> = COLUMNS
        .iter()
        .filter(|(name, _)| with_logs || *name != "input_log")
        .map(|(name, _)| (*name).to_owned())
        .collect();
    csv_record(&names)
}

/// One database row of the download query as its fields, in [`COLUMNS`] order (also what
/// `/my-data` shows a participant of their own trials).
pub struct Trial {
    pub id: String,
    origin: String,
    source: String,
    pub status: String,
    /// `None` for an imported trial whose participant is unknown (the view's NULL).
    participant: Option<String>,
    pub game: String,
    variant: String,
    pub(super) definition_version: Option<String>,
    parameter: String,
    pub outcome: String,
    end_reason: Option<String>,
    completion_ticks: i64,
    score: Option<f64>,
    pub created_at: String,
    participant_trial_index: Option<i64>,
    first_at_level: bool,
    controller: Option<String>,
    rejection_reason: Option<String>,
    recruiter: Option<String>,
    recruiter_participant: Option<String>,
    recruiter_study: Option<String>,
    recruiter_session: Option<String>,
    client_ticks_per_second: Option<f64>,
    client_frames_per_second: Option<f64>,
    seed: Option<i64>,
    final_hash: Option<String>,
    input_log: Option<String>,
}

impl Trial {
    pub(super) fn from_row(row: &sqlx::any::AnyRow) -> sqlx::Result<Self> {
        Ok(Self {
            id: row.try_get("id")?,
            origin: row.try_get("origin")?,
            source: row.try_get("source")?,
            status: row.try_get("status")?,
            participant: row.try_get("participant")?,
            game: row.try_get("game")?,
            variant: row.try_get("variant")?,
            definition_version: row.try_get("definition_version")?,
            parameter: row.try_get("parameter")?,
            outcome: row.try_get("outcome")?,
            end_reason: row.try_get("end_reason")?,
            completion_ticks: row.try_get("completion_ticks")?,
            score: row.try_get("score")?,
            created_at: row.try_get("created_at")?,
            participant_trial_index: row.try_get("participant_trial_index")?,
            first_at_level: row.try_get::<i64, _>("first_at_level")? == 1,
            controller: row.try_get("controller")?,
            rejection_reason: row.try_get("rejection_reason")?,
            recruiter: row.try_get("recruiter")?,
            recruiter_participant: row.try_get("recruiter_participant")?,
            recruiter_study: row.try_get("recruiter_study")?,
            recruiter_session: row.try_get("recruiter_session")?,
            client_ticks_per_second: row.try_get("client_ticks_per_second")?,
            client_frames_per_second: row.try_get("client_frames_per_second")?,
            seed: row.try_get("seed")?,
            final_hash: row.try_get("final_hash")?,
            input_log: row.try_get("input_log")?,
        })
    }

    /// A recruiting service's id as `service:id`, like the participant column, so no
    /// spreadsheet reads an id for a number or a formula; `None` when absent or withheld
    /// (absent study and session ids are stored as '').
    fn recruiting_id(&self, id: Option<&str>) -> Option<String> {
        let service = self.recruiter.as_deref()?;
        id.filter(|id| !id.is_empty()).map(|id| format!("{service}:{id}"))
    }

    /// The parameter as it reads: a number, or a name without JSON quotes.
    pub fn parameter_text(&self) -> String {
        match serde_json::from_str::<Value>(&self.parameter) {
            Ok(Value::String(s)) => s,
            _ => self.parameter.clone(),
        }
    }

    /// The participant column; `None` (empty in CSV, null in JSON) for an unknown imported
    /// participant, rather than `imported:`, which would make all of them one person again.
    fn participant_text(&self) -> Option<String> {
        let participant = self.participant.as_deref()?;
        Some(published_participant(&self.origin, participant))
    }

    pub fn seconds(&self) -> f64 {
        self.completion_ticks as f64 / f64::from(TICK_HZ)
    }

    pub(super) fn csv(&self, with_logs: bool) -> String {
        let mut fields = vec![
            self.id.clone(),
            self.origin.clone(),
            self.source.clone(),
            self.status.clone(),
            self.participant_text().unwrap_or_default(),
            self.game.clone(),
            self.variant.clone(),
            self.definition_version.clone().unwrap_or_default(),
            self.parameter_text(),
            self.outcome.clone(),
            self.end_reason.clone().unwrap_or_default(),
            self.completion_ticks.to_string(),
            format!("{:.3}", self.seconds()),
            optional_number(self.score),
            self.created_at.clone(),
            self.participant_trial_index.map(|i| i.to_string()).unwrap_or_default(),
            self.first_at_level.to_string(),
            self.controller.clone().unwrap_or_default(),
            self.rejection_reason.clone().unwrap_or_default(),
            self.recruiter.clone().unwrap_or_default(),
            self.recruiting_id(self.recruiter_participant.as_deref())
                .unwrap_or_default(),
            self.recruiting_id(self.recruiter_study.as_deref()).unwrap_or_default(),
            self.recruiting_id(self.recruiter_session.as_deref())
                .unwrap_or_default(),
            optional_number(self.client_ticks_per_second),
            optional_number(self.client_frames_per_second),
            self.seed.map(|s| s.to_string()).unwrap_or_default(),
            self.final_hash.clone().unwrap_or_default(),
        ];
        if with_logs {
            fields.push(self.input_log.clone().unwrap_or_default());
        }
        csv_record(&fields)
    }

    pub(super) fn json_line(&self, with_logs: bool) -> String {
        let mut line = self.json(with_logs).to_string();
        line.push('\n');
        line
    }

    /// The row as a JSON object, keyed by [`COLUMNS`]' names.
    pub fn json(&self, with_logs: bool) -> Value {
        let parameter: Value = serde_json::from_str(&self.parameter).unwrap_or(Value::Null);
        let mut object = json!({
            "trial_id": self.id,
            "origin": self.origin,
            "source": self.source,
            "status": self.status,
            "participant": self.participant_text(),
            "game": self.game,
            "variant": self.variant,
            "definition_version": self.definition_version,
            "parameter": parameter,
            "outcome": self.outcome,
            "end_reason": self.end_reason,
            "completion_ticks": self.completion_ticks,
            "completion_seconds": self.seconds(),
            "score": self.score,
            "created_at": self.created_at,
            "participant_trial_index": self.participant_trial_index,
            "first_at_level": self.first_at_level,
            "controller": self.controller,
            "rejection_reason": self.rejection_reason,
            "recruiter": self.recruiter,
            "recruiter_participant": self.recruiting_id(self.recruiter_participant.as_deref()),
            "recruiter_study": self.recruiting_id(self.recruiter_study.as_deref()),
            "recruiter_session": self.recruiting_id(self.recruiter_session.as_deref()),
            "client_ticks_per_second": self.client_ticks_per_second,
            "client_frames_per_second": self.client_frames_per_second,
            "seed": self.seed,
            "final_hash": self.final_hash,
        });
        if with_logs {
            let log = self
                .input_log
                .as_deref()
                .and_then(|l| serde_json::from_str::<Value>(l).ok())
                .unwrap_or(Value::Null);
            object["input_log"] = log;
        }
        object
    }
}

/// Every trial of `participant` (ours, the cookie's id), their own and the automatic
/// controller's runs they started, whatever its status, with input logs and their
/// recruiter ids: the participant's copy of their data (`/my-data.json`). Few rows: read
/// whole.
pub async fn participant_trials(pool: &AnyPool, participant: &str) -> sqlx::Result<Vec<Trial>> {
    let mut trials = Vec::new();
    for origin in [SourceFilter::Live, SourceFilter::Ai] {
        let filter = ResultsFilter {
            origin,
            mine: true,
            all_statuses: true,
            input_logs: true,
            ..ResultsFilter::default()
        };
        let (sql, binds) = download_sql(None, &filter, participant, true);
        let rows = bind_all!(sqlx::query(sqlx::AssertSqlSafe(crate::db::numbered(&sql))), binds)
            .fetch_all(pool)
            .await?;
        for row in &rows {
            trials.push(Trial::from_row(row)?);
        }
    }
    Ok(trials)
}

/// Rows sent to the response per channel message, and messages buffered: memory stays at a
/// few hundred rows however large the download.
pub(super) const ROWS_PER_CHUNK: usize = 256;
pub(super) const CHUNKS_BUFFERED: usize = 4;

/// The streamed response of a download of `game` (all games when `None`), with the
/// recruiting services' ids when `recruiting_ids` (the researcher key was given); 429 when
/// `limit`'s streams are all taken.
pub fn response(
    pool: AnyPool,
    limit: &DownloadLimit,
    game: Option<&str>,
    filter: &ResultsFilter,
    participant: &str,
    format: Format,
    recruiting_ids: bool,
) -> Response {
    let stream = match limit.start() {
        Ok(stream) => stream,
        Err(too_many) => return too_many.into_response(),
    };
    let (sql, binds) = download_sql(game, filter, participant, recruiting_ids);
    let with_logs = filter.input_logs;
    let (tx, rx) = mpsc::channel::<Result<String, std::io::Error>>(CHUNKS_BUFFERED);
    tokio::spawn(async move {
        // Constant fragments and bound values only (see trials::sql).
        let query = bind_all!(sqlx::query(sqlx::AssertSqlSafe(crate::db::numbered(&sql))), binds);
        let mut rows = query.fetch(&pool);
        let mut chunk = match format {
            Format::Csv => csv_header(with_logs),
            Format::JsonLines => String::new(),
        };
        let mut in_chunk = 0;
        loop {
            match rows.try_next().await {
                Ok(Some(row)) => {
                    let line = match Trial::from_row(&row) {
                        Ok(t) => match format {
                            Format::Csv => t.csv(with_logs),
                            Format::JsonLines => t.json_line(with_logs),
                        },
                        Err(e) => {
                            tracing::error!("download: unreadable row: {e}");
                            let _ = stream.send(&tx, Err(std::io::Error::other("unreadable row"))).await;
                            return;
                        }
                    };
                    chunk.push_str(&line);
                    in_chunk += 1;
                    if in_chunk == ROWS_PER_CHUNK {
                        in_chunk = 0;
                        match stream.send(&tx, Ok(std::mem::take(&mut chunk))).await {
                            Ok(()) => {}
                            Err(Ended::Gone) => return,
                            Err(Ended::Stalled) => {
                                // Returning drops the rows and the connection with them.
                                tracing::info!("download ended: its client stopped reading");
                                return;
                            }
                        }
                    }
                }
                Ok(None) => break,
                Err(e) => {
                    // The status line is already sent: end the body early, so the client
                    // sees a broken transfer rather than a silently short file.
                    tracing::error!("download failed: {e}");
                    let _ = stream.send(&tx, Err(std::io::Error::other("download failed"))).await;
                    return;
                }
            }
        }
        if !chunk.is_empty() {
            let _ = stream.send(&tx, Ok(chunk)).await;
        }
    });
    let name = format!("swarmcontrol-{}-trials.{}", game.unwrap_or("all"), format.extension());
    attachment(
        &name,
        format.content_type(),
        recruiting_ids,
        Body::from_stream(ReceiverStream::new(rx)),
    )
}

/// A streamed download's response: the file `name` of `content_type`, never cached when it
/// holds the recruiting services' ids.
pub(super) fn attachment(name: &str, content_type: &str, recruiting_ids: bool, body: Body) -> Response {
    let mut response = Response::builder()
        .header(header::CONTENT_TYPE, content_type)
        .header(header::CONTENT_DISPOSITION, format!("attachment; filename=\"{name}\""));
    if recruiting_ids {
        // The services' ids are personal data: no cache (a browser's, a proxy's) keeps them.
        response = response.header(header::CACHE_CONTROL, "no-store");
    }
    response.body(body).expect("static headers are valid")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fields_are_quoted_only_when_they_must_be() {
        let line = csv_record(&[
            "plain".into(),
            "a,b".into(),
            "say \"hi\"".into(),
            "two\nlines".into(),
            String::new(),
        ]);
        assert_eq!(line, "plain,\"a,b\",\"say \"\"hi\"\"\",\"two\nlines\",\r\n");
    }

    #[test]
    fn the_data_dictionary_documents_every_column_in_order() {
        let doc = include_str!("../../../docs/data-dictionary.md");
        let mut at = 0;
        for (name, _) in COLUMNS {
            let row = format!("| `{name}` |");
            let found = doc[at..]
                .find(&row)
                .unwrap_or_else(|| panic!("docs/data-dictionary.md lacks {name} (in order)"));
            at += found + row.len();
        }
    }

    #[test]
    fn the_header_names_every_column() {
        assert_eq!(csv_header(true).trim_end().split(',').count(), COLUMNS.len());
        assert!(!csv_header(false).contains("input_log"));
    }
}
