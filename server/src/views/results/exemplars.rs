//! A results page's exemplar replays: per group, links to watch the fastest, the median and
//! the slowest win (or the largest, median and smallest share saved) and a typical
//! abandoned game among the trials counted (`crate::analysis::exemplars` chooses them).

use maud::{html, Markup};

use crate::analysis::report::ResultsReport;

pub fn exemplars_section(report: &ResultsReport) -> Markup {
    let measure = report.measure;
    let label = report.parameter_label.to_lowercase();
    let any = report.levels.iter().any(|l| !l.exemplars.is_empty());
    html! {
        section class="exemplars" {
            h2 { "Watch a game of each " (label) }
            p {
                "Replays of the games counted above, played back from their inputs: per " (label) " the "
                @if measure.is_time() {
                    "fastest, the median and the slowest win within the cutoff"
                } @else {
                    "largest, the median and the smallest share saved"
                }
                ", and a typical abandoned game (the one of median length; a median of an even number is \
                 the lower middle game). Only games played here and verified by replay can be watched."
            }
            @if any {
                ul class="exemplar-list" {
                    @for level in report.levels.iter().filter(|l| !l.exemplars.is_empty()) {
                        li {
                            span class="exemplar-level" { (report.parameter_label) " " (level.label) ": " }
                            @for (i, e) in level.exemplars.iter().enumerate() {
                                @if i > 0 { " · " }
                                @let text = e.text(measure);
                                a href=(e.replay_url) aria-label={ (text) ", " (label) " " (level.label) } { (text) }
                            }
                        }
                    }
                }
            } @else {
                p class="no-exemplars" { "None of these games can be replayed yet." }
            }
        }
    }
}
