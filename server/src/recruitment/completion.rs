//! The end of a crowdsourced study: once a recruited participant has played the study's
//! trials (`--completion-trials`), their end screen shows the completion code the
//! recruiting service expects (`--completion-code`) and a button back to it
//! (`--completion-url`, where `{code}` stands for the code), e.g. Prolific's
//! `https://app.prolific.com/submissions/complete?cc={code}`. Before that it shows how many
//! trials are left. Participants who came on their own see none of it.

use crate::config::ServeConfig;

/// Longest completion URL accepted; recruiters' are well under 200 characters.
const MAX_URL_CHARS: usize = 2048;

/// The study's end, as configured.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Completion {
    code: Option<String>,
    /// The URL with `{code}` filled in.
    link: Option<String>,
    /// Trials a participant plays before the end.
    trials: u32,
}

impl Completion {
    /// The configured end, `None` when neither a code nor a URL is set. Fails on values
    /// that cannot be right, so a typo stops the server at start rather than leaving
    /// participants without their code.
    pub fn from_config(config: &ServeConfig) -> Result<Option<Self>, String> {
        let code = config.completion_code.as_deref().filter(|c| !c.is_empty());
        let url = config.completion_url.as_deref().filter(|u| !u.is_empty());
        if code.is_none() && url.is_none() {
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
        let link = url.map(|url| completion_link(url, code)).transpose()?;
        if config.completion_trials == 0 {
            return Err("--completion-trials must be at least 1".to_owned());
        }
        Ok(Some(Self {
            code: code.map(str::to_owned),
            link,
            trials: config.completion_trials,
        }))
    }

    /// Where a participant recruited for the study stands, having played `played`
    /// verified trials of it with `checking` more awaiting their verdict (which count once
    /// verified: a forged record earns nothing).
    pub fn progress(&self, played: u64, checking: u64) -> Progress<'_> {
        let needed = u64::from(self.trials);
        if played < needed {
            return Progress::Playing {
                played,
                needed,
                checking,
                gives_code: self.code.is_some(),
            };
        }
        Progress::Complete {
            code: self.code.as_deref(),
            link: self.link.as_deref(),
        }
    }
}

/// Where a recruited participant is in the study (`crate::views::completion` shows it).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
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
        code: Option<&'a str>,
        link: Option<&'a str>,
    },
}

/// `url` checked (an absolute http(s) URL of printable ASCII whose only placeholder is
/// `{code}`) with `{code}` replaced by `code`.
fn completion_link(url: &str, code: Option<&str>) -> Result<String, String> {
    if !(url.starts_with("https://") || url.starts_with("http://")) {
        return Err("--completion-url must start with https:// (or http://)".to_owned());
    }
    if url.len() > MAX_URL_CHARS || !url.bytes().all(|b| b.is_ascii_graphic()) {
        return Err(format!(
            "--completion-url must be at most {MAX_URL_CHARS} printable ASCII characters, without spaces (percent-encode the rest)"
        ));
    }
    let has_code = url.contains("{code}");
    let link = match code {
        // The code's characters need no percent-encoding in a URL.
        Some(code) => url.replace("{code}", code),
        None if has_code => {
            return Err("--completion-url has a {code} placeholder but no --completion-code is set".to_owned())
        }
        None => url.to_owned(),
    };
    if link.contains(['{', '}']) {
        return Err("--completion-url: the only placeholder is {code}".to_owned());
    }
    Ok(link)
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
            c.progress(1, 0),
            Progress::Complete {
                code: Some("C1A2B3C4"),
                link: Some("https://app.prolific.com/submissions/complete?cc=C1A2B3C4"),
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
        assert_eq!(c.progress(1, 0), playing(1, 0));
        let done = Progress::Complete {
            code: Some("X"),
            link: None,
        };
        assert_eq!(c.progress(3, 0), done);
        assert_eq!(c.progress(4, 0), done);
        // Trials awaiting their verdict count once verified.
        assert_eq!(c.progress(1, 1), playing(1, 1));
        assert_eq!(c.progress(2, 1), playing(2, 1));
    }

    #[test]
    fn a_url_alone_is_a_button() {
        let c = completion(&["--completion-url", "https://example.org/done?a=1&b=2"])
            .unwrap()
            .unwrap();
        assert_eq!(
            c.progress(1, 0),
            Progress::Complete {
                code: None,
                link: Some("https://example.org/done?a=1&b=2"),
            }
        );
        assert!(matches!(c.progress(0, 0), Progress::Playing { gives_code: false, .. }));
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
