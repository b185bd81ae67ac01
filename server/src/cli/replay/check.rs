//! One row's replay, by the server's verifier itself (`swarm_core::verify`, under the rules
//! of who played it and the definition it was played under), and what differs from the row.

use swarm_core::game::{GameDefinition, ParameterValue};
use swarm_core::hash::format_hash;
use swarm_core::measures::TickState;
use swarm_core::verify::{verify_watched, PlayedBy, Verdict};

use super::row::Trial;

/// What the replay of a row found: what differs (empty: it agrees) and whether its final
/// hash was compared (rows verified before the hash was kept have none).
pub struct Finding {
    pub differences: Vec<String>,
    pub hash_checked: bool,
}

/// Replays `trial` under `game`; `states` collects the replay's per-tick states when given.
pub fn check(trial: &Trial, game: &GameDefinition, mut states: Option<&mut Vec<TickState>>) -> Finding {
    let mut found = Finding {
        differences: Vec::new(),
        hash_checked: false,
    };
    let checked = PlayedBy::of_controller(trial.controller.as_deref()).and_then(|by| {
        let record = trial.record.validate_for(game).map_err(|e| e.to_string())?;
        verify_watched(&record, by, |run, input| {
            if let Some(states) = states.as_deref_mut() {
                states.push(TickState::of(run, input));
            }
        })
        .map_err(|e| e.to_string())
    });
    let checked = match checked {
        Ok(c) => c,
        Err(why) => {
            found.differences.push(format!("cannot be replayed: {why}"));
            return found;
        }
    };
    if let Verdict::Rejected(mismatch) = checked.verdict {
        found.differences.push(mismatch.to_string());
        return found;
    }
    if !same_score(trial.score, checked.score) {
        found.differences.push(format!(
            "score: the row has {}, the replay gives {}",
            shown(trial.score),
            shown(checked.score)
        ));
    }
    if let Some(stored) = &trial.final_hash {
        found.hash_checked = true;
        let replayed = checked.final_hash.map(format_hash).unwrap_or_default();
        if *stored != replayed {
            found
                .differences
                .push(format!("final_hash: the row has {stored}, the replay gives {replayed}"));
        }
    }
    found
}

/// Scores go through the download's JSON as the shortest text that reads back exactly; a
/// margin far below a robot's share still allows for a reader that rounds.
fn same_score(row: Option<f64>, replay: Option<f64>) -> bool {
    match (row, replay) {
        (Some(a), Some(b)) => (a - b).abs() < 1e-9,
        (a, b) => a.is_none() && b.is_none(),
    }
}

fn shown(score: Option<f64>) -> String {
    score.map_or("none".into(), |s| s.to_string())
}

/// The parameter as the measures CSV shows it (a number, or a name).
pub fn parameter_text(p: &ParameterValue) -> String {
    match serde_json::to_value(p) {
        Ok(serde_json::Value::String(s)) => s,
        Ok(v) => v.to_string(),
        Err(_) => String::new(),
    }
}
