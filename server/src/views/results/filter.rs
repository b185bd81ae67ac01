//! The results page's filter form: a GET form, so every view of the numbers is a URL.

use maud::{html, Markup};
use swarm_core::game::{GameDefinition, ParameterDomain};

use crate::trials::filters::{Counted, ResultsFilter, SourceFilter};
use crate::views::form::options;

pub fn filter_form(game: &GameDefinition, filter: &ResultsFilter) -> Markup {
    let bins = matches!(game.domain, ParameterDomain::Integer { .. }).then(|| {
        filter
            .bins
            .as_ref()
            .map(|b| b.iter().map(u32::to_string).collect::<Vec<_>>().join(","))
            .unwrap_or_default()
    });
    html! {
        form class="results-filter" method="get" action={ "/results/" (game.name) } {
            // The cutoff is on completion times; a share saved has none.
            @if game.measure.is_time() {
                label { "Cutoff (s) " input name="cutoff" type="number" min="1" step="any" value=(filter.cutoff_seconds) size="6"; }
                " "
            }
            label { "From " input name="from" type="date" value=(filter.from.as_deref().unwrap_or("")); }
            " "
            label { "To " input name="to" type="date" value=(filter.to.as_deref().unwrap_or("")); }
            " "
            label {
                "Source "
                select name="source" { (options(&SourceFilter::NAMES, filter.origin.name(), None)) }
            }
            " "
            label { input name="mine" type="checkbox" value="true" checked[filter.mine]; " Only my trials" }
            " "
            // Which of a participant's trials count: the first per level (the default) or all.
            label {
                "Trials per participant "
                select name="trials" { (options(&Counted::NAMES, filter.counted.name(), None)) }
            }
            @if let Some(bins) = bins {
                " "
                label { "Bin edges " input name="bins" value=(bins) placeholder="default" size="18"; }
            }
            " "
            button type="submit" { "Apply" }
        }
    }
}
