//! The headline of a person's finished trial: what became of it, in the one wording that the
//! page's end overlay (`client/src/text.rs`) and the server's end screen
//! (`server/src/views/end_screen.rs`) both show, so the two never tell one trial two ways.

use crate::game::Measure;
use crate::outcome::{EndReason, Outcome};
use crate::time::{format_seconds, ticks_to_seconds};

use super::idle_end_clause;

/// How a person's trial ended, as its headline tells it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ending {
    /// What the game's result measures.
    pub measure: Measure,
    pub outcome: Outcome,
    pub end_reason: Option<EndReason>,
    /// The ticks of play the record has.
    pub ticks: u32,
    /// The game's length limit in ticks.
    pub time_limit: u32,
    /// The share of robots saved where the game measures it and the trial ran to its end,
    /// once known (the page knows it at once, the server once the replay has found it).
    pub share_saved: Option<f64>,
}

/// The headline: "You finished in 51.7 seconds!", "You saved 87 % of the robots in 63.2
/// seconds.", "Time is up: the limit is 15 minutes.", or how an unfinished game ended.
pub fn headline(e: &Ending) -> String {
    let seconds = format_seconds(e.ticks);
    let ran_to_its_end = e.outcome == Outcome::Won || e.end_reason == Some(EndReason::TimeLimit);
    match (e.measure, e.outcome) {
        (Measure::CompletionTime, Outcome::Won) => format!("You finished in {seconds} seconds!"),
        // A share saved is the result, however the game ran to its end.
        (Measure::PercentSaved, _) if ran_to_its_end => match e.share_saved {
            Some(share) => {
                let saved = Measure::PercentSaved.format(Measure::key_of_score(share));
                format!("You saved {saved} of the robots in {seconds} seconds.")
            }
            None => format!("The game ended after {seconds} seconds."),
        },
        _ => match e.end_reason {
            Some(EndReason::TimeLimit) => time_is_up(e.time_limit),
            Some(EndReason::Idle) => {
                format!(
                    "This game ended unfinished after {seconds} seconds: {}.",
                    idle_end_clause()
                )
            }
            _ => format!("This game ended unfinished after {seconds} seconds."),
        },
    }
}

/// The end at a length limit of `limit_ticks` (a person's game's, or the automatic
/// controller's timeout): "Time is up: the limit is 15 minutes."
pub fn time_is_up(limit_ticks: u32) -> String {
    let secs = ticks_to_seconds(limit_ticks);
    let minutes = secs / 60.0;
    if secs >= 60.0 && minutes.fract() == 0.0 {
        format!("Time is up: the limit is {minutes} minutes.")
    } else {
        format!("Time is up: the limit is {secs} seconds.")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ending(measure: Measure, outcome: Outcome, end_reason: Option<EndReason>) -> Ending {
        Ending {
            measure,
            outcome,
            end_reason,
            ticks: 630,
            time_limit: 15 * 60 * 60,
            share_saved: None,
        }
    }

    #[test]
    fn a_win_gives_its_time_and_a_share_its_share() {
        let won = ending(Measure::CompletionTime, Outcome::Won, None);
        assert_eq!(headline(&won), "You finished in 10.5 seconds!");
        let herded = Ending {
            share_saved: Some(66.666),
            ..ending(Measure::PercentSaved, Outcome::Abandoned, Some(EndReason::TimeLimit))
        };
        assert_eq!(headline(&herded), "You saved 66.7 % of the robots in 10.5 seconds.");
        let all = Ending {
            share_saved: Some(100.0),
            ..ending(Measure::PercentSaved, Outcome::Won, None)
        };
        assert_eq!(headline(&all), "You saved 100 % of the robots in 10.5 seconds.");
        let unknown = ending(Measure::PercentSaved, Outcome::Won, None);
        assert_eq!(headline(&unknown), "The game ended after 10.5 seconds.");
    }

    #[test]
    fn an_unfinished_game_says_how_it_ended() {
        let at_the_limit = ending(Measure::CompletionTime, Outcome::Abandoned, Some(EndReason::TimeLimit));
        assert_eq!(headline(&at_the_limit), "Time is up: the limit is 15 minutes.");
        // The seconds of play and the idle seconds in one sentence that does not contradict
        // itself (the record's time stops when the pause opens).
        for measure in [Measure::CompletionTime, Measure::PercentSaved] {
            assert_eq!(
                headline(&ending(measure, Outcome::Abandoned, Some(EndReason::Idle))),
                "This game ended unfinished after 10.5 seconds: no input for 10 seconds, and nobody came back during the 30-second pause."
            );
        }
        for left in [Some(EndReason::Left), None] {
            assert_eq!(
                headline(&ending(Measure::PercentSaved, Outcome::Abandoned, left)),
                "This game ended unfinished after 10.5 seconds."
            );
        }
    }

    #[test]
    fn the_limit_is_in_minutes_where_it_is_whole_minutes() {
        assert_eq!(time_is_up(15 * 60 * 60), "Time is up: the limit is 15 minutes.");
        assert_eq!(time_is_up(30 * 60), "Time is up: the limit is 30 seconds.");
        assert_eq!(time_is_up(60_000), "Time is up: the limit is 1000 seconds.");
    }
}
