//! The game pages: `/play/{name}` (a recorded trial) and `/sandbox/{name}` (free play, with
//! its settings form). Both are the same page around the canvas; the canvas' data
//! attributes (`trial_protocol::page::attribute`) tell the client which game, and in the
//! sandbox which settings. The play page also carries the start script's settings
//! (`StartScript`), which ask for its trial while the module downloads.

use maud::{html, Markup};
use swarm_core::game::{GameDefinition, InputModel, ParameterDomain, ParameterValue};
use swarm_core::look::FIELD_PX;
use swarm_core::rng::MAX_SEED;
use swarm_core::trial_protocol::page::{StartScript, START_SCRIPT_ID};
use swarm_core::visualization::Visualization;

use super::form::options;
use super::layout::{game_page, Bundle};
use super::touch_arrows::touch_arrows;

/// The sandbox's checked settings.
pub struct Sandbox<'a> {
    pub parameter: &'a ParameterValue,
    /// The parameter as JSON, as the client reads it.
    pub parameter_json: &'a str,
    pub view: Option<Visualization>,
    pub seed: u64,
}

/// The experiment's page of `game`, whose input is `input`.
pub fn play_page(game: &GameDefinition, input: InputModel) -> Markup {
    let intro = html! {
        p class="game-links" {
            "Want to practise first? "
            a href={ "/sandbox/" (game.name) } { "Play in the sandbox" }
            " (not recorded)."
        }
    };
    game_page(
        game.title,
        Bundle::Play,
        trial_request(game),
        game_body(game, input, None, intro),
    )
}

/// The head's start on the play page: the start script's settings and the script, which
/// sends the trial's request while the rest of the page arrives (a classic script, so it
/// runs at once; it is in the browser's cache on a repeat visit). The sandbox has neither:
/// its trial is the page's own.
fn trial_request(game: &GameDefinition) -> Markup {
    html! {
        (super::json_script(START_SCRIPT_ID, &StartScript::for_game(game.name)))
        script src=(crate::static_names::url("/static/js/trial-start.js")) {}
    }
}

/// The sandbox page of `game` with settings `s`.
pub fn sandbox_page(game: &GameDefinition, input: InputModel, s: &Sandbox) -> Markup {
    let intro = html! {
        p class="notice" {
            "Sandbox: choose any setting and view; nothing you do here is recorded. "
            a href={ "/play/" (game.name) } { "Play the experiment" }
            " to take part."
        }
        (sandbox_form(game, s))
    };
    game_page(
        &format!("{} sandbox", game.title),
        Bundle::Play,
        html! {},
        game_body(game, input, Some(s), intro),
    )
}

/// Everything around the canvas, for both the experiment and the sandbox.
fn game_body(game: &GameDefinition, input: InputModel, sandbox: Option<&Sandbox>, intro: Markup) -> Markup {
    let keyboard = matches!(input, InputModel::Keyboard { .. });
    let mouse = matches!(input, InputModel::Mouse { .. });
    html! {
        h1 { (game.title) }
        (intro)
        section class="how-to-play" {
            h2 { "How to play" }
            ul {
                @for line in game.how_to_play {
                    li { (line) }
                }
            }
        }
        div class={ "game" @if mouse { " mouse-game" } } {
            // The attributes' names are `trial_protocol::page::attribute`'s (maud takes them
            // literally; the tests hold them to the constants).
            canvas id="game-canvas" width=(FIELD_PX) height=(FIELD_PX) data-game=(game.name)
                data-sandbox[sandbox.is_some()]
                data-parameter=[sandbox.map(|s| s.parameter_json)]
                data-view=[sandbox.map(|s| s.view.map_or("", |v| v.name()))]
                data-seed=[sandbox.map(|s| s.seed)]
                role="img" aria-label=(format!("The game field of {}: the robots, the walls and the goal", game.title))
                tabindex="0" {}
            @if keyboard {
                (touch_arrows())
            }
            div id="game-status" role="status" {}
            section id="end-screen" class="end-screen" hidden aria-live="polite" {}
        }
        section class="science" {
            h2 { "The science" }
            @for line in game.science {
                p { (line) }
            }
        }
        (super::loaded_experiments())
        script type="module" src=(crate::static_names::url("/static/js/play.js")) {}
    }
}

/// The sandbox's settings: a plain GET form, so every setting is a shareable URL.
fn sandbox_form(game: &GameDefinition, s: &Sandbox) -> Markup {
    let levels: Vec<String> = game.domain.levels().iter().map(ToString::to_string).collect();
    html! {
        form class="sandbox-form" method="get" {
            label for="sandbox-parameter" { (game.parameter_label) }
            " "
            @match (game.domain, s.parameter) {
                (ParameterDomain::Integer { min, max, step }, ParameterValue::Integer(v)) => {
                    input id="sandbox-parameter" name="parameter" type="number" min=(min) max=(max) step=(step) value=(v);
                }
                _ => {
                    select id="sandbox-parameter" name="parameter" {
                        (options(&levels, &s.parameter.to_string(), None))
                    }
                }
            }
            " "
            label for="sandbox-view" { "View" }
            " "
            select id="sandbox-view" name="view" {
                (options(&Visualization::NAMES, s.view.map_or("", |v| v.name()), Some("the game's own")))
            }
            " "
            label for="sandbox-seed" { "Seed" }
            " "
            input id="sandbox-seed" name="seed" type="number" min="0" max=(MAX_SEED) value=(s.seed);
            " "
            button type="submit" { "Start" }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use swarm_core::games;
    use swarm_core::trial_protocol::page::attribute;

    fn game() -> &'static GameDefinition {
        games::find("varying-number").unwrap()
    }

    fn sandbox() -> String {
        let settings = Sandbox {
            parameter: &ParameterValue::Integer(137),
            parameter_json: "137",
            view: Some(Visualization::ConvexHull),
            seed: 42,
        };
        sandbox_page(game(), game().input(), &settings).into_string()
    }

    #[test]
    fn the_canvas_carries_the_attributes_the_client_reads_at_the_renderers_size() {
        let play = play_page(game(), game().input()).into_string();
        assert!(
            play.contains(&format!(r#"{}="varying-number""#, attribute::GAME)),
            "{play}"
        );
        assert!(!play.contains(attribute::SANDBOX));
        let sandbox = sandbox();
        for (name, value) in [
            (attribute::GAME, "varying-number"),
            (attribute::PARAMETER, "137"),
            (attribute::VIEW, "convex-hull"),
            (attribute::SEED, "42"),
        ] {
            assert!(sandbox.contains(&format!(r#" {name}="{value}""#)), "{name}: {sandbox}");
        }
        assert!(sandbox.contains(&format!(" {} ", attribute::SANDBOX)), "{sandbox}");
        for page in [play, sandbox] {
            assert!(page.contains(&format!(r#"width="{FIELD_PX}" height="{FIELD_PX}""#)));
        }
        assert_eq!(FIELD_PX, 600, "the original's field");
    }

    #[test]
    fn only_the_play_page_carries_the_start_scripts_settings() {
        let play = play_page(game(), game().input()).into_string();
        assert!(
            play.contains(
                r#"<script type="application/json" id="trial-start-settings">{"url":"/api/trials/start","request":{"game":"varying-number"},"preview":"/preview/varying-number","preview_query":["parameter","seed","variant"]}</script>"#
            ),
            "{play}"
        );
        assert!(
            !sandbox().contains(START_SCRIPT_ID) && !sandbox().contains("trial-start.js"),
            "the sandbox asks the server for nothing"
        );
    }

    #[test]
    fn the_trial_is_asked_for_before_the_stylesheet_holds_scripts_back() {
        let play = play_page(game(), game().input()).into_string();
        let at = |what: &str| play.find(what).unwrap_or_else(|| panic!("no {what} in {play}"));
        let script = at(r#"/js/trial-start.js"></script>"#);
        assert!(
            at(START_SCRIPT_ID) < script,
            "the settings are there when the script runs"
        );
        assert!(script < at(r#"rel="stylesheet""#), "{play}");
        let tag = &play[play[..script].rfind("<script").unwrap()..script];
        assert!(
            !tag.contains("type=") && !tag.contains("defer") && !tag.contains("async"),
            "a classic script, run as it is parsed, not after the page: {tag}"
        );
    }

    #[test]
    fn the_start_script_reads_the_settings_and_spells_no_path_or_attribute() {
        for (name, script) in [
            ("trial-start.js", include_str!("../../../static/js/trial-start.js")),
            ("play.js", include_str!("../../../static/js/play.js")),
        ] {
            for spelled in ["/api/", "/preview", "/trials/", "data-", "dataset"] {
                assert!(!script.contains(spelled), "{name} spells {spelled}");
            }
        }
        let start = include_str!("../../../static/js/trial-start.js");
        assert!(start.contains(&format!(r#""{START_SCRIPT_ID}""#)));
    }

    #[test]
    fn a_value_cannot_end_the_settings_element_early() {
        let html = super::super::json_script(START_SCRIPT_ID, &"</script><b>").into_string();
        assert!(html.ends_with(r#">"<\/script><b>"</script>"#), "{html}");
        assert_eq!(
            serde_json::from_str::<String>(r#""<\/script><b>""#).unwrap(),
            "</script><b>",
            "JSON reads it back as it was"
        );
    }
}
