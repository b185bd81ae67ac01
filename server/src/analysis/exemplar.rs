//! An exemplar replay as a results page links it and its JSON gives it (chosen by
//! `crate::analysis::exemplars`), and its words on the page.

use serde::Serialize;
use swarm_core::game::Measure;

/// What an exemplar stands for in its group.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Kind {
    /// The best result: the fastest win, or the most saved.
    Best,
    /// The lower median result.
    Median,
    /// The worst result within the cutoff: the slowest win, or the fewest saved.
    Worst,
    /// The abandoned trial of median length.
    TypicalAbandoned,
}

/// One exemplar replay.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Exemplar {
    /// What it stands for (several when one trial is both, e.g. the fastest and the median
    /// of two).
    pub kinds: Vec<Kind>,
    pub trial: String,
    pub replay_url: String,
    /// Its result in the measure's unit, or for an abandoned trial the seconds it ran.
    pub value: f64,
    /// Its result key, or for an abandoned trial its ticks (for the page's words).
    #[serde(skip)]
    pub key: i64,
}

impl Exemplar {
    /// Its words on the page, e.g. "fastest win, 12.3 s", "typical abandoned game, 40.0 s"
    /// (numbers by `Measure::format`, the pages' one way to write a result).
    pub fn text(&self, measure: Measure) -> String {
        let abandoned = self.kinds.contains(&Kind::TypicalAbandoned);
        let words: Vec<&str> = self.kinds.iter().map(|k| kind_word(*k, measure)).collect();
        let noun = match (abandoned, measure) {
            (true, _) => "abandoned game",
            (false, Measure::CompletionTime) => "win",
            (false, Measure::PercentSaved) => "share saved",
        };
        let value = if abandoned {
            Measure::CompletionTime.format(self.key)
        } else {
            measure.format(self.key)
        };
        format!("{} {noun}, {value}", words.join(" and "))
    }
}

fn kind_word(kind: Kind, measure: Measure) -> &'static str {
    match (kind, measure) {
        (Kind::Best, Measure::CompletionTime) => "fastest",
        (Kind::Worst, Measure::CompletionTime) => "slowest",
        (Kind::Best, Measure::PercentSaved) => "largest",
        (Kind::Worst, Measure::PercentSaved) => "smallest",
        (Kind::Median, _) => "median",
        (Kind::TypicalAbandoned, _) => "typical",
    }
}
