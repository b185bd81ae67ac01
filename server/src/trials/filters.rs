//! What a results page, its JSON and its downloads are about: the query parameters, checked
//! strictly (an unknown or repeated parameter, or a bad value, is an error that says so,
//! never silently ignored: a researcher must not read numbers for a filter they did not get).

use swarm_core::game::{GameDefinition, ParameterDomain};

use super::kinds::Origin;

/// Completion times above this many seconds are excluded unless the query says otherwise
/// (the paper's rule).
pub const DEFAULT_CUTOFF_SECONDS: f64 = 300.0;

/// Which trials, by origin (`source=` in the query): played here by people, imported from
/// the original site, both (the default: every human trial), or the automatic controller's
/// (`/watch`), which are never mixed into the human analysis unless asked for by name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SourceFilter {
    /// Live and imported: the human trials.
    All,
    Live,
    Imported,
    Ai,
}

impl SourceFilter {
    pub const NAMES: [&'static str; 4] = ["all", "live", "imported", "ai"];

    pub fn name(self) -> &'static str {
        match self {
            Self::All => "all",
            Self::Live => Origin::Live.as_str(),
            Self::Imported => Origin::Imported.as_str(),
            Self::Ai => Origin::Ai.as_str(),
        }
    }

    fn from_name(name: &str) -> Option<Self> {
        [Self::All, Self::Live, Self::Imported, Self::Ai]
            .into_iter()
            .find(|f| f.name() == name)
    }

    /// Whether trials of `origin` are selected.
    pub fn selects(self, origin: Origin) -> bool {
        match self {
            Self::All => matches!(origin, Origin::Live | Origin::Imported),
            Self::Live => origin == Origin::Live,
            Self::Imported => origin == Origin::Imported,
            Self::Ai => origin == Origin::Ai,
        }
    }

    /// The SQL condition on `analysis_trials.origin`.
    pub fn sql(self) -> String {
        let names: Vec<String> = Origin::ALL
            .into_iter()
            .filter(|o| self.selects(*o))
            .map(|o| format!("'{}'", o.as_str()))
            .collect();
        format!("origin IN ({})", names.join(", "))
    }
}

/// Which of a participant's trials the results count (`trials=` in the query): at each
/// level only the first they played there of those verified (the default: one participant,
/// one observation per group, as a between-subjects analysis assumes), or every verified
/// trial. "First" is by the trial's start, whatever order the verdicts came in. Downloads
/// always hold every trial, with each one's order (`participant_trial_index`,
/// `first_at_level`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Counted {
    #[default]
    FirstPerParticipant,
    All,
}

impl Counted {
    pub const NAMES: [&'static str; 2] = ["first", "all"];

    pub fn name(self) -> &'static str {
        match self {
            Self::FirstPerParticipant => "first",
            Self::All => "all",
        }
    }

    fn from_name(name: &str) -> Option<Self> {
        [Self::FirstPerParticipant, Self::All]
            .into_iter()
            .find(|c| c.name() == name)
    }
}

/// The filters of one results request, valid for its game.
#[derive(Clone, Debug, PartialEq)]
pub struct ResultsFilter {
    /// Won trials slower than this are excluded from the statistics (and counted).
    pub cutoff_seconds: f64,
    /// First day included, `YYYY-MM-DD` (UTC).
    pub from: Option<String>,
    /// Last day included, `YYYY-MM-DD` (UTC).
    pub to: Option<String>,
    pub origin: SourceFilter,
    /// Only the asking participant's own trials.
    pub mine: bool,
    /// Each participant's first verified trial per level, or every one.
    pub counted: Counted,
    /// Bin edges for a numeric parameter (each bin is `[edge, next edge)`, the last one
    /// closed); `None`: the game's default bins.
    pub bins: Option<Vec<u32>>,
    /// Downloads: include each trial's input log.
    pub input_logs: bool,
    /// Downloads: every stored trial whatever its verification (`status=all`), not only
    /// the analysed ones. The statistics never read this: they analyse verified trials only.
    pub all_statuses: bool,
}

impl Default for ResultsFilter {
    fn default() -> Self {
        Self {
            cutoff_seconds: DEFAULT_CUTOFF_SECONDS,
            from: None,
            to: None,
            origin: SourceFilter::All,
            mine: false,
            counted: Counted::FirstPerParticipant,
            bins: None,
            input_logs: false,
            all_statuses: false,
        }
    }
}

const KNOWN: [&str; 9] = [
    "cutoff",
    "from",
    "to",
    "source",
    "mine",
    "trials",
    "bins",
    "input_logs",
    "status",
];

impl ResultsFilter {
    /// Reads the query pairs of a request for `game` (`None`: every game, as the download of
    /// all trials, where bins mean nothing).
    pub fn parse(pairs: &[(String, String)], game: Option<&GameDefinition>) -> Result<Self, String> {
        let mut filter = Self::default();
        let mut seen: Vec<&str> = Vec::new();
        for (key, value) in pairs {
            let Some(known) = KNOWN.iter().find(|k| **k == key.as_str()) else {
                return Err(format!(
                    "unknown query parameter {key:?}; the parameters are {}",
                    KNOWN.join(", ")
                ));
            };
            if seen.contains(known) {
                return Err(format!("query parameter {key:?} is given twice"));
            }
            seen.push(known);
            let value = value.trim();
            if value.is_empty() {
                continue; // An empty form field means "not set".
            }
            match *known {
                "cutoff" => filter.cutoff_seconds = parse_cutoff(value)?,
                "from" => filter.from = Some(parse_day(value, "from")?),
                "to" => filter.to = Some(parse_day(value, "to")?),
                "source" => {
                    filter.origin = SourceFilter::from_name(value).ok_or_else(|| {
                        format!(
                            "source must be one of {}, not {value:?}",
                            SourceFilter::NAMES.join(", ")
                        )
                    })?
                }
                "mine" => filter.mine = parse_flag(value, "mine")?,
                "trials" => {
                    filter.counted = Counted::from_name(value)
                        .ok_or_else(|| format!("trials must be one of {}, not {value:?}", Counted::NAMES.join(", ")))?
                }
                "input_logs" => filter.input_logs = parse_flag(value, "input_logs")?,
                "bins" => filter.bins = Some(parse_bins(value, game)?),
                "status" => {
                    filter.all_statuses = match value {
                        "analysed" => false,
                        "all" => true,
                        _ => return Err(format!("status must be analysed or all, not {value:?}")),
                    }
                }
                _ => unreachable!("every known parameter is handled"),
            }
        }
        if let (Some(from), Some(to)) = (&filter.from, &filter.to) {
            if from > to {
                return Err(format!("from ({from}) is after to ({to})"));
            }
        }
        Ok(filter)
    }

    /// The cutoff in ticks: a won trial is kept when its completion ticks are at most this.
    pub fn cutoff_ticks(&self) -> i64 {
        (self.cutoff_seconds * f64::from(swarm_core::time::TICK_HZ)).floor() as i64
    }

    /// The query string that gives this filter back (for links to downloads and the JSON).
    pub fn query_string(&self) -> String {
        let mut parts = vec![format!("cutoff={}", self.cutoff_seconds)];
        if let Some(from) = &self.from {
            parts.push(format!("from={from}"));
        }
        if let Some(to) = &self.to {
            parts.push(format!("to={to}"));
        }
        if self.origin != SourceFilter::All {
            parts.push(format!("source={}", self.origin.name()));
        }
        if self.mine {
            parts.push("mine=true".into());
        }
        if self.counted != Counted::default() {
            parts.push(format!("trials={}", self.counted.name()));
        }
        if let Some(bins) = &self.bins {
            let edges: Vec<String> = bins.iter().map(u32::to_string).collect();
            parts.push(format!("bins={}", edges.join("%2C")));
        }
        parts.join("&")
    }
}

fn parse_cutoff(value: &str) -> Result<f64, String> {
    match value.parse::<f64>() {
        Ok(s) if s.is_finite() && s > 0.0 && s <= 86_400.0 => Ok(s),
        _ => Err(format!(
            "cutoff must be a number of seconds above 0 and at most 86400, not {value:?}"
        )),
    }
}

/// A calendar day `YYYY-MM-DD`, checked to exist.
fn parse_day(value: &str, name: &str) -> Result<String, String> {
    let format = time::macros::format_description!("[year]-[month]-[day]");
    time::Date::parse(value, &format)
        .map(|_| value.to_owned())
        .map_err(|_| format!("{name} must be a date like 2013-08-23, not {value:?}"))
}

fn parse_flag(value: &str, name: &str) -> Result<bool, String> {
    match value {
        "true" | "1" | "on" | "yes" => Ok(true),
        "false" | "0" | "off" | "no" => Ok(false),
        _ => Err(format!("{name} must be true or false, not {value:?}")),
    }
}

/// Bin edges: ascending whole numbers inside the game's numeric domain, at least two.
fn parse_bins(value: &str, game: Option<&GameDefinition>) -> Result<Vec<u32>, String> {
    let Some(game) = game else {
        return Err("bins apply to the results of one experiment, not to all of them".into());
    };
    let ParameterDomain::Integer { min, max, .. } = game.domain else {
        return Err(format!(
            "{} has named levels; bins apply only to numeric parameters",
            game.title
        ));
    };
    let edges = value
        .split(',')
        .map(|e| e.trim().parse::<u32>())
        .collect::<Result<Vec<u32>, _>>()
        .map_err(|_| format!("bins must be whole numbers separated by commas, like 1,10,100,{max}; not {value:?}"))?;
    if edges.len() < 2 {
        return Err("bins needs at least two edges (one bin)".into());
    }
    if edges.windows(2).any(|w| w[0] >= w[1]) {
        return Err("bin edges must be strictly ascending".into());
    }
    if edges[0] > min || *edges.last().expect("two edges") < max {
        return Err(format!(
            "bin edges must cover the whole domain {min}..{max}: start at {min} or below and end at {max} or above"
        ));
    }
    if edges.len() > 51 {
        return Err("at most 50 bins".into());
    }
    Ok(edges)
}

#[cfg(test)]
mod tests {
    use super::*;
    use swarm_core::games::{varying_number, varying_visualization};

    fn pairs(q: &[(&str, &str)]) -> Vec<(String, String)> {
        q.iter().map(|(k, v)| ((*k).to_owned(), (*v).to_owned())).collect()
    }

    #[test]
    fn defaults_are_the_papers_cutoff_and_everything() {
        let f = ResultsFilter::parse(&[], Some(&varying_number::GAME)).unwrap();
        assert_eq!(f, ResultsFilter::default());
        assert_eq!(f.cutoff_ticks(), 18_000);
        assert_eq!(f.counted, Counted::FirstPerParticipant, "one participant, one voice");
        assert!(!f.query_string().contains("trials="), "the default needs no parameter");
    }

    #[test]
    fn every_value_is_read_and_given_back() {
        let q = pairs(&[
            ("cutoff", "350"),
            ("from", "2013-08-01"),
            ("to", "2013-10-14"),
            ("source", "imported"),
            ("mine", "true"),
            ("trials", "all"),
            ("bins", "1,10,100,500"),
        ]);
        let f = ResultsFilter::parse(&q, Some(&varying_number::GAME)).unwrap();
        assert_eq!(f.cutoff_seconds, 350.0);
        assert_eq!(f.counted, Counted::All);
        assert_eq!(f.bins, Some(vec![1, 10, 100, 500]));
        let again: Vec<(String, String)> = f
            .query_string()
            .split('&')
            .map(|kv| {
                let (k, v) = kv.split_once('=').unwrap();
                (k.to_owned(), v.replace("%2C", ","))
            })
            .collect();
        assert_eq!(ResultsFilter::parse(&again, Some(&varying_number::GAME)).unwrap(), f);
    }

    #[test]
    fn bad_values_say_what_is_wrong() {
        let game = &varying_number::GAME;
        let err = |q: &[(&str, &str)]| ResultsFilter::parse(&pairs(q), Some(game)).unwrap_err();
        assert!(err(&[("cutof", "1")]).contains("unknown query parameter"));
        assert!(err(&[("cutoff", "1"), ("cutoff", "2")]).contains("twice"));
        assert!(err(&[("cutoff", "-5")]).contains("cutoff"));
        assert!(err(&[("cutoff", "NaN")]).contains("cutoff"));
        assert!(err(&[("from", "2013-02-30")]).contains("date"));
        assert!(err(&[("from", "2013-09-01"), ("to", "2013-08-01")]).contains("after"));
        assert!(err(&[("source", "mars")]).contains("source"));
        assert!(err(&[("source", "human")]).contains("all, live, imported, ai"));
        assert!(err(&[("trials", "last")]).contains("first, all"));
        assert!(err(&[("bins", "10,5,500")]).contains("ascending"));
        assert!(err(&[("bins", "5,500")]).contains("cover"));
        let choice = ResultsFilter::parse(&pairs(&[("bins", "1,2")]), Some(&varying_visualization::GAME));
        assert!(choice.unwrap_err().contains("named levels"));
        let all = ResultsFilter::parse(&pairs(&[("bins", "1,2")]), None);
        assert!(all.unwrap_err().contains("one experiment"));
    }

    #[test]
    fn all_means_the_human_trials_and_ai_only_by_name() {
        assert!(SourceFilter::All.selects(Origin::Live) && SourceFilter::All.selects(Origin::Imported));
        assert!(!SourceFilter::All.selects(Origin::Ai) && !SourceFilter::Live.selects(Origin::Ai));
        assert!(SourceFilter::Ai.selects(Origin::Ai) && !SourceFilter::Ai.selects(Origin::Live));
        assert_eq!(SourceFilter::All.sql(), "origin IN ('live', 'imported')");
        assert_eq!(SourceFilter::Ai.sql(), "origin IN ('ai')");
        let f = ResultsFilter::parse(&pairs(&[("source", "ai")]), Some(&varying_number::GAME)).unwrap();
        assert_eq!(f.origin, SourceFilter::Ai);
        assert!(f.query_string().contains("source=ai"));
    }

    #[test]
    fn empty_fields_mean_not_set() {
        let f = ResultsFilter::parse(&pairs(&[("from", ""), ("cutoff", " ")]), Some(&varying_number::GAME)).unwrap();
        assert_eq!(f, ResultsFilter::default());
    }
}
