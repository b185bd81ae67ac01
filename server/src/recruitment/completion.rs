//! The end of a crowdsourced study: once a recruited participant has played the study's
//! trials (`--completion-trials`), their end screen shows a completion code and a button
//! back to the recruiting service (`--completion-url`, where `{code}` stands for the code),
//! e.g. Prolific's `https://app.prolific.com/submissions/complete?cc={code}`. Before that it
//! shows how many trials are left. Participants who came on their own see none of it.
//!
//! The code is the study's one static string (`--completion-code`), or with
//! `--completion-secret` each participant's own ([`super::code`]), which a researcher can
//! check. A trial counts only when it was played: verified (so plausible in real time and
//! consistent with its log), not left while it ran, with input, and, when abandoned, with
//! at least `--completion-min-control-seconds` from its first to its last tick of input.

use std::borrow::Cow;

use swarm_core::input::InputLog;
use swarm_core::time::TICK_HZ;

use super::code::participant_code;
use crate::config::ServeConfig;
use crate::trials::analysable::RecruitedTrial;
use crate::trials::kinds::{Outcome, Status};

/// Longest completion URL accepted; recruiters' are well under 200 characters.
const MAX_URL_CHARS: usize = 2048;

/// The study's end, as configured.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Completion {
    /// The static code.
    code: Option<String>,
    /// The secret the participants' own codes are derived from.
    secret: Option<String>,
    /// The URL, checked, with its `{code}` placeholder.
    url: Option<String>,
    /// Trials a participant plays before the end.
    trials: u32,
    /// Ticks from the first to the last input an abandoned trial needs to count.
    min_control_ticks: u64,
}

impl Completion {
    /// The configured end, `None` when no code, secret or URL is set. Fails on values that
    /// cannot be right, so a typo stops the server at start rather than leaving
    /// participants without their code.
    pub fn from_config(config: &ServeConfig) -> Result<Option<Self>, String> {
        let code = config.completion_code.as_deref().filter(|c| !c.is_empty());
        let url = config.completion_url.as_deref().filter(|u| !u.is_empty());
        let secret = crate::researcher::check_secret("--completion-secret", config.completion_secret.as_deref())?;
        if code.is_none() && url.is_none() && secret.is_none() {
            return Ok(None);
        }
        if let Some(code) = code {
            // Shown to participants and put into a URL: the recruiters' codes are short
            // letters and digits.
            if code.len() > 64
                || !code
                    .bytes()
                    .all(|b| b.is_ascii_alphanumeric() || b == b'-' || b == b'_')
            {
                return Err("--completion-code must be 1 to 64 letters, digits, '-' or '_'".to_owned());
            }
        }
        let url = url
            .map(|url| check_url(url, code.is_some() || secret.is_some()))
            .transpose()?;
        if config.completion_trials == 0 {
            return Err("--completion-trials must be at least 1".to_owned());
        }
        Ok(Some(Self {
            code: code.map(str::to_owned),
            secret,
            url,
            trials: config.completion_trials,
            min_control_ticks: u64::from(config.completion_min_control_seconds) * u64::from(TICK_HZ),
        }))
    }

    /// Whether a trial of `outcome` with `input` was played enough to count: some input
    /// (a key or the pointer; the automatic controller's force is no person's), and for an
    /// abandoned trial the minimum of ticks under control. A win is control enough.
    pub fn counts(&self, outcome: Outcome, input: &InputLog) -> bool {
        match control_ticks(input) {
            None => false,
            Some(_) if outcome == Outcome::Won => true,
            Some(ticks) => ticks >= self.min_control_ticks,
        }
    }

    /// A recruitment's trials toward the completion: (verified, pending), of those that
    /// [`Self::counts`] (a trial left while it ran, or rejected, is not among `trials`).
    pub fn tally<'t>(&self, trials: impl IntoIterator<Item = &'t RecruitedTrial>) -> (u64, u64) {
        trials
            .into_iter()
            .filter(|t| self.counts(t.outcome, &t.input))
            .fold((0, 0), |(verified, pending), t| match t.status {
                Status::Verified => (verified + 1, pending),
                Status::Pending => (verified, pending + 1),
                _ => (verified, pending),
            })
    }

    /// Whether `played` verified trials that count complete the study.
    pub fn earned(&self, played: u64) -> bool {
        played >= u64::from(self.trials)
    }

    /// The code the participant `recruited_as` (the recruiting service's id) is shown: their
    /// own with a secret, else the static one.
    pub fn code_for(&self, recruited_as: &str) -> Option<Cow<'_, str>> {
        match (&self.secret, &self.code) {
            (Some(secret), _) => Some(Cow::Owned(participant_code(secret, recruited_as))),
            (None, code) => code.as_deref().map(Cow::Borrowed),
        }
    }

    /// Where the participant `recruited_as` stands, having played `played` verified trials
    /// that count with `checking` more awaiting their verdict (which count once verified: a
    /// forged record earns nothing).
    pub fn progress(&self, played: u64, checking: u64, recruited_as: &str) -> Progress<'_> {
        let needed = u64::from(self.trials);
        if !self.earned(played) {
            return Progress::Playing {
                played,
                needed,
                checking,
                gives_code: self.code.is_some() || self.secret.is_some(),
            };
        }
        let code = self.code_for(recruited_as);
        // The recruiter's URL carries the code it knows: the static one where set (Prolific's
        // `cc=`), else the participant's own.
        let link = self.url.as_deref().map(|url| {
            match self.code.as_deref().map(Cow::Borrowed).or_else(|| code.clone()) {
                // The code's characters need no percent-encoding in a URL.
                Some(c) if url.contains("{code}") => Cow::Owned(url.replace("{code}", &c)),
                _ => Cow::Borrowed(url),
            }
        });
        Progress::Complete { code, link }
    }
}

/// Ticks from a log's first tick with a key or the pointer to its last, both counted;
/// `None`: no such tick.
fn control_ticks(input: &InputLog) -> Option<u64> {
    let mut at = 0u64;
    let mut span = None;
    for run in input.runs() {
        if run.k.0 != 0 || run.p.is_some() {
            let first = span.map_or(at, |(first, _)| first);
            span = Some((first, at + u64::from(run.n)));
        }
        at += u64::from(run.n);
    }
    span.map(|(first, end)| end - first)
}

/// Where a recruited participant is in the study (`crate::views::completion` shows it).
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Progress<'a> {
    /// `played` of the `needed` trials verified, `checking` more awaiting their verdict;
    /// `gives_code`: the end shows a completion code (otherwise only the way back).
    Playing {
        played: u64,
        needed: u64,
        checking: u64,
        gives_code: bool,
    },
    /// Done: the completion code and the link back to the recruiter, as configured.
    Complete {
        code: Option<Cow<'a, str>>,
        link: Option<Cow<'a, str>>,
    },
}

/// `url` checked: an absolute http(s) URL of printable ASCII whose only placeholder is
/// `{code}`, which needs a code to stand for.
fn check_url(url: &str, has_code: bool) -> Result<String, String> {
    if !(url.starts_with("https://") || url.starts_with("http://")) {
        return Err("--completion-url must start with https:// (or http://)".to_owned());
    }
    if url.len() > MAX_URL_CHARS || !url.bytes().all(|b| b.is_ascii_graphic()) {
        return Err(format!(
            "--completion-url must be at most {MAX_URL_CHARS} printable ASCII characters, without spaces (percent-encode the rest)"
        ));
    }
    if url.contains("{code}") && !has_code {
        return Err(
            "--completion-url has a {code} placeholder but no --completion-code or --completion-secret is set"
                .to_owned(),
        );
    }
    if url.replace("{code}", "").contains(['{', '}']) {
        return Err("--completion-url: the only placeholder is {code}".to_owned());
    }
    Ok(url.to_owned())
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Parser)]
    struct Cli {
        #[command(flatten)]
        serve: ServeConfig,
    }

    fn completion(args: &[&str]) -> Result<Option<Completion>, String> {
        let cli = Cli::try_parse_from(std::iter::once("serve").chain(args.iter().copied())).unwrap();
        Completion::from_config(&cli.serve)
    }

    #[test]
    fn nothing_configured_is_no_end() {
        assert_eq!(completion(&[]), Ok(None));
        assert_eq!(completion(&["--completion-trials", "3"]), Ok(None));
    }

    #[test]
    fn the_code_goes_into_the_prolific_url() {
        let c = completion(&[
            "--completion-code",
            "C1A2B3C4",
            "--completion-url",
            "https://app.prolific.com/submissions/complete?cc={code}",
        ])
        .unwrap()
        .unwrap();
        assert_eq!(
            c.progress(1, 0, "P"),
            Progress::Complete {
                code: Some("C1A2B3C4".into()),
                link: Some("https://app.prolific.com/submissions/complete?cc=C1A2B3C4".into()),
            }
        );
    }

    #[test]
    fn progress_until_the_last_trial() {
        let c = completion(&["--completion-code", "X", "--completion-trials", "3"])
            .unwrap()
            .unwrap();
        let playing = |played, checking| Progress::Playing {
            played,
            needed: 3,
            checking,
            gives_code: true,
        };
        assert_eq!(c.progress(1, 0, "P"), playing(1, 0));
        let done = Progress::Complete {
            code: Some("X".into()),
            link: None,
        };
        assert_eq!(c.progress(3, 0, "P"), done.clone());
        assert_eq!(c.progress(4, 0, "P"), done);
        // Trials awaiting their verdict count once verified.
        assert_eq!(c.progress(1, 1, "P"), playing(1, 1));
        assert_eq!(c.progress(2, 1, "P"), playing(2, 1));
    }

    #[test]
    fn a_url_alone_is_a_button() {
        let c = completion(&["--completion-url", "https://example.org/done?a=1&b=2"])
            .unwrap()
            .unwrap();
        assert_eq!(
            c.progress(1, 0, "P"),
            Progress::Complete {
                code: None,
                link: Some("https://example.org/done?a=1&b=2".into()),
            }
        );
        assert!(matches!(
            c.progress(0, 0, "P"),
            Progress::Playing { gives_code: false, .. }
        ));
    }

    #[test]
    fn a_secret_gives_each_participant_their_own_code_and_the_url_the_static_one() {
        let secret = "a-study-secret-long-enough";
        let own = |id| Some(Cow::Owned(participant_code(secret, id)));
        let c = completion(&[
            "--completion-secret",
            secret,
            "--completion-url",
            "https://x.org/?cc={code}",
        ])
        .unwrap()
        .unwrap();
        assert_eq!(
            c.progress(1, 0, "W1"),
            Progress::Complete {
                code: own("W1"),
                link: Some(format!("https://x.org/?cc={}", participant_code(secret, "W1")).into()),
            }
        );
        assert_ne!(c.code_for("W1"), c.code_for("W2"));
        let both = completion(&[
            "--completion-secret",
            secret,
            "--completion-code",
            "STATIC",
            "--completion-url",
            "https://x.org/?cc={code}",
        ])
        .unwrap()
        .unwrap();
        assert_eq!(
            both.progress(1, 0, "W1"),
            Progress::Complete {
                code: own("W1"),
                link: Some("https://x.org/?cc=STATIC".into()),
            }
        );
        assert!(completion(&["--completion-secret", "short"]).is_err());
    }

    #[test]
    fn a_trial_counts_with_input_and_an_abandoned_one_with_seconds_under_control() {
        use swarm_core::input::{InputRun, Pointer};
        let c = completion(&["--completion-code", "X", "--completion-min-control-seconds", "3"])
            .unwrap()
            .unwrap();
        let log = |runs| InputLog::from_runs(runs);
        let idle = log(vec![InputRun::keys(600, 0)]);
        assert!(!c.counts(Outcome::Abandoned, &idle), "no input");
        assert!(!c.counts(Outcome::Won, &idle), "no input, even won");
        // 180 ticks from the first input to the last, idle between them: 3 s.
        let three_s = log(vec![
            InputRun::keys(10, 0),
            InputRun::keys(1, 4),
            InputRun::keys(178, 0),
            InputRun::keys(1, 1),
            InputRun::keys(600, 0),
        ]);
        assert_eq!(control_ticks(&three_s), Some(180));
        assert!(c.counts(Outcome::Abandoned, &three_s));
        let short = log(vec![InputRun::keys(179, 2), InputRun::keys(600, 0)]);
        assert!(!c.counts(Outcome::Abandoned, &short), "2.98 s");
        assert!(c.counts(Outcome::Won, &short), "a win is control enough");
        let pointer = log(vec![InputRun {
            n: 200,
            k: swarm_core::input::Keys(0),
            p: Some(Pointer(5, 5)),
            u: None,
        }]);
        assert!(c.counts(Outcome::Abandoned, &pointer));
        let forced = log(vec![InputRun {
            n: 900,
            k: swarm_core::input::Keys(0),
            p: None,
            u: Some(swarm_core::input::Force(10_000, 0)),
        }]);
        assert!(
            !c.counts(Outcome::Won, &forced),
            "the controller's force is no person's input"
        );
        let any = completion(&["--completion-code", "X", "--completion-min-control-seconds", "0"])
            .unwrap()
            .unwrap();
        assert!(any.counts(Outcome::Abandoned, &short) && !any.counts(Outcome::Abandoned, &idle));
    }

    #[test]
    fn bad_settings_stop_the_server() {
        let bad: [&[&str]; 7] = [
            &["--completion-code", "a b"],
            &["--completion-code", "<b>"],
            &["--completion-url", "javascript:alert(1)"],
            &["--completion-url", "https://x.org/{code}"],
            &[
                "--completion-code",
                "A",
                "--completion-url",
                "https://x.org/{participant}",
            ],
            &["--completion-code", "A", "--completion-url", "https://x.org/a b"],
            &["--completion-code", "A", "--completion-trials", "0"],
        ];
        for args in bad {
            assert!(completion(args).is_err(), "{args:?}");
        }
    }
}
