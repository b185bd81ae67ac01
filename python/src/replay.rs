//! Replays by the server's verifier itself (`verify::verify_checked` under the rules of
//! who played, as the server's judge calls it): the answer is bit for bit the server's.
//! Many at once run on scoped threads, without the GIL.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use swarm_core::game::GameDefinition;
use swarm_core::hash::format_hash;
use swarm_core::measures::{TickState, MEASURES};
use swarm_core::record::{replay_checked, TrialRecord};
use swarm_core::verify::{self, PlayedBy};

use crate::game::Game;

/// (verdict, why rejected, outcome, completion_ticks, end_reason, score, final_hash, the
/// derived measures where asked for and verified): the Python side makes it a dict.
pub type Verdict = (
    &'static str,
    Option<String>,
    &'static str,
    u32,
    Option<&'static str>,
    Option<f64>,
    Option<String>,
    Option<Vec<(&'static str, Option<f64>)>>,
);

/// The verdict on one record of `game`, with the derived measures of `measures::MEASURES`
/// computed on the same replay when `measures` (as `swarmcontrol replay --measures` does);
/// `Err`: the record is malformed or cannot be laid out (the server answers such a
/// submission with 400).
pub fn verify_one(
    game: &GameDefinition,
    record_json: &str,
    controller: Option<&str>,
    measures: bool,
) -> Result<Verdict, String> {
    let record: TrialRecord = serde_json::from_str(record_json).map_err(|e| format!("not a trial record: {e}"))?;
    let by = PlayedBy::of_controller(controller)?;
    let checked = record.validate_for(game).map_err(|e| e.to_string())?;
    let mut states = Vec::new();
    let c = verify::verify_watched(&checked, by, |run, input| {
        if measures {
            states.push(TickState::of(run, input));
        }
    })
    .map_err(|e| e.to_string())?;
    let derived = || measures.then(|| MEASURES.iter().map(|m| (m.name, (m.of)(&states))).collect::<Vec<_>>());
    Ok(match c.verdict {
        verify::Verdict::Verified => (
            "verified",
            None,
            record.outcome.as_str(),
            record.completion_ticks,
            c.end_reason.map(|r| r.as_str()),
            c.score,
            c.final_hash.map(format_hash),
            derived(),
        ),
        verify::Verdict::Rejected(m) => (
            "rejected",
            Some(m.to_string()),
            record.outcome.as_str(),
            record.completion_ticks,
            record.end_reason.map(|r| r.as_str()),
            None,
            None,
            None,
        ),
    })
}

/// (outcome, ticks, final_hash) of a bare replay.
pub type LogReplay = (&'static str, u32, String);

/// `record::replay` of one record of `game`.
pub fn replay_log_one(game: &GameDefinition, record_json: &str) -> Result<LogReplay, String> {
    let record: TrialRecord = serde_json::from_str(record_json).map_err(|e| format!("not a trial record: {e}"))?;
    let checked = record.validate_for(game).map_err(|e| e.to_string())?;
    let r = replay_checked(&checked).map_err(|e| e.to_string())?;
    Ok((r.outcome.as_str(), r.ticks, format_hash(r.final_hash)))
}

/// Verdicts on many records (`games[i]` is record i's game), on `threads` threads, in
/// order; a record that is malformed gives its message in place of a verdict.
#[pyfunction]
pub fn verify_many(
    py: Python<'_>,
    games: Vec<PyRef<'_, Game>>,
    records: Vec<String>,
    controllers: Vec<Option<String>>,
    threads: usize,
    measures: bool,
) -> PyResult<Vec<(Option<Verdict>, Option<String>)>> {
    if games.len() != records.len() || controllers.len() != records.len() {
        return Err(PyValueError::new_err("games, records and controllers differ in length"));
    }
    let defs: Vec<&'static GameDefinition> = games.iter().map(|g| g.def).collect();
    let threads = threads.max(1).min(records.len().max(1));
    Ok(py.detach(|| {
        let chunk = records.len().div_ceil(threads).max(1);
        std::thread::scope(|s| {
            let work: Vec<_> = (0..records.len())
                .step_by(chunk)
                .map(|start| {
                    let end = (start + chunk).min(records.len());
                    let (defs, records, controllers) = (&defs, &records, &controllers);
                    s.spawn(move || {
                        (start..end)
                            .map(
                                |i| match verify_one(defs[i], &records[i], controllers[i].as_deref(), measures) {
                                    Ok(v) => (Some(v), None),
                                    Err(e) => (None, Some(e)),
                                },
                            )
                            .collect::<Vec<_>>()
                    })
                })
                .collect();
            work.into_iter()
                .flat_map(|h| h.join().expect("a replay never panics"))
                .collect()
        })
    }))
}
