//! The derived measures file: a row per replayed trial, its identity and then every measure
//! of `swarm_core::measures::MEASURES` in order (docs/data-dictionary.md, "Derived measures").

use std::io::Write;

use swarm_core::measures::{TickState, MEASURES};

use super::check::parameter_text;
use super::row::Trial;

const IDENTITY: [&str; 6] = [
    "trial_id",
    "game",
    "variant",
    "parameter",
    "outcome",
    "completion_ticks",
];

pub fn header() -> String {
    let names: Vec<&str> = IDENTITY
        .iter()
        .copied()
        .chain(MEASURES.iter().map(|m| m.name))
        .collect();
    names.join(",") + "\n"
}

/// A trial's row: its fields never hold a comma or a quote (ids, names, numbers).
pub fn row(trial: &Trial, states: &[TickState]) -> String {
    let r = &trial.record;
    let mut fields = vec![
        trial.id.clone(),
        r.game.clone(),
        r.variant.clone().unwrap_or_default(),
        parameter_text(&r.parameter),
        r.outcome.as_str().to_owned(),
        r.completion_ticks.to_string(),
    ];
    fields.extend(
        MEASURES
            .iter()
            .map(|m| (m.of)(states).map(|v| v.to_string()).unwrap_or_default()),
    );
    fields.join(",") + "\n"
}

pub fn write(path: &std::path::Path, rows: impl Iterator<Item = String>) -> std::io::Result<()> {
    let mut out = std::io::BufWriter::new(std::fs::File::create(path)?);
    out.write_all(header().as_bytes())?;
    for row in rows {
        out.write_all(row.as_bytes())?;
    }
    out.flush()
}
