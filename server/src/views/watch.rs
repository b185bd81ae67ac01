//! `/watch`, "Watch the AI play": the settings form, the run's buttons, the canvas with the
//! checked settings as data attributes, the overlay checkboxes and what they show.

use maud::{html, Markup};
use swarm_core::controller::config::{ObjectShape, Preset};
use swarm_core::lab::scenes::LabScene;
use swarm_core::look::FIELD_PX;
use swarm_core::rng::MAX_SEED;
use swarm_core::visualization::Visualization;
use swarm_core::watch_protocol::{Overlay, Speed, WatchAction};

use super::form::options;
use super::layout::{game_page, Bundle};
use super::touch_arrows::touch_arrows;

/// The checked settings, as the canvas attributes carry them ("" = the world's own).
pub struct Settings {
    pub world: &'static str,
    /// The lab run `world` names, if it is one (then the controller's settings are unused).
    pub lab: Option<LabScene>,
    pub preset: &'static str,
    pub robots: String,
    pub noise: String,
    pub shape: &'static str,
    pub view: &'static str,
    pub seed: u64,
    /// The speed pressed at the start (a run watched again keeps its speed).
    pub speed: Speed,
}

/// The ranges the form offers.
pub struct Limits {
    pub max_robots: u32,
    pub max_noise: u32,
}

/// The overlays a lab run draws: there is no plan, region or field.
const LAB_OVERLAYS: [Overlay; 2] = [Overlay::Statistics, Overlay::Control];

/// What each overlay's checkbox says.
fn overlay_label(overlay: Overlay, lab: bool) -> &'static str {
    match overlay {
        Overlay::Control if lab => "Goal, control vector and mode",
        Overlay::Policy => "Policy arrows",
        Overlay::Region => "Region",
        Overlay::Statistics => "Mean, variance, thresholds",
        Overlay::Field => "Attractive point, repulsion, corner",
        Overlay::Control => "Control vector and mode",
    }
}

/// The page of a run with settings `s`; `worlds` are the worlds offered.
pub fn watch_page(s: &Settings, worlds: &[&str], limits: &Limits) -> Markup {
    game_page(
        "Watch the AI play",
        Bundle::Watch,
        html! {},
        html! {
            h1 { "Watch the AI play" }
            p class="intro" {
                @if let Some(lab) = s.lab {
                    (lab.title()) ". " (lab.about())
                    " No keys steer here: the law alone drives every robot with one shared force."
                } @else {
                    "The automatic controller of the journal paper steers every robot with one shared input, using only \
                     the swarm's mean and variance and a plan of the maze. Press an arrow key (or WASD, or an arrow under the field \
                     on a touch screen) to take over, H or \"Hand back\" to hand back."
                }
            }
            (form(s, worlds, limits))
            div class="game watch" {
                div class="watch-controls" role="toolbar" aria-label="Run controls" {
                    button type="button" data-watch=(WatchAction::Pause.name()) aria-pressed="false" { "Pause" }
                    button type="button" data-watch=(WatchAction::Step.name()) title="One tick (N)" { "Step" }
                    span class="watch-speeds" {
                        "Speed "
                        @for speed in Speed::ALL {
                            button type="button" data-watch=(WatchAction::Speed(speed).name())
                                aria-pressed=(if speed == s.speed { "true" } else { "false" }) { (speed.ticks()) "x" }
                        }
                    }
                    @if s.lab.is_none() {
                        button type="button" data-watch=(WatchAction::HandBack.name()) disabled { "Hand back to the AI (H)" }
                    }
                    button type="button" data-watch=(WatchAction::Restart.name()) { "Restart" }
                }
                @if let Some(lab) = s.lab {
                    canvas id="game-canvas" width=(FIELD_PX) height=(FIELD_PX) data-lab=(lab.name()) data-noise=(s.noise)
                        data-seed=(s.seed) tabindex="0" role="img" aria-label=(format!("The field of the run {}", lab.title())) {}
                } @else {
                    canvas id="game-canvas" width=(FIELD_PX) height=(FIELD_PX) data-world=(s.world) data-preset=(s.preset)
                        data-robots=(s.robots) data-noise=(s.noise) data-shape=(s.shape) data-view=(s.view)
                        data-seed=(s.seed) tabindex="0" role="img"
                        aria-label=(format!("The field of {}: the robots, the object, the maze and the controller's overlays", s.world)) {}
                    (touch_arrows())
                }
                fieldset class="watch-overlays" {
                    legend { "Overlays" }
                    @for overlay in Overlay::ALL.into_iter().filter(|o| s.lab.is_none() || LAB_OVERLAYS.contains(o)) {
                        label { input type="checkbox" data-overlay=(overlay.name()) checked; " " (overlay_label(overlay, s.lab.is_some())) }
                    }
                }
                div id="game-status" role="status" {}
                section id="end-screen" class="end-screen" hidden aria-live="polite" {}
            }
            @if s.lab.is_some() { (lab_science()) } @else { (science()) }
            (super::loaded_experiments())
            script type="module" src=(crate::static_names::url("/static/js/watch.js")) {}
        },
    )
}

/// The settings form: a GET form, so the URL is the run.
fn form(s: &Settings, worlds: &[&str], limits: &Limits) -> Markup {
    html! {
        form class="sandbox-form watch-form" method="get" action="/watch" {
            label for="watch-world" { "World" } " "
            select id="watch-world" name="world" { (options(worlds, s.world, None)) } " "
            label for="watch-preset" { "Controller" } " "
            select id="watch-preset" name="preset" { (options(Preset::NAMES, s.preset, None)) } " "
            label for="watch-robots" { "Robots" } " "
            input id="watch-robots" name="robots" type="number" min="1" max=(limits.max_robots) value=(s.robots) placeholder="100";
            " "
            label for="watch-noise" { "Noise W" } " "
            input id="watch-noise" name="noise" type="number" min="0" max=(limits.max_noise) value=(s.noise) placeholder="own";
            " "
            label for="watch-shape" { "Object" } " "
            select id="watch-shape" name="shape" { (options(ObjectShape::NAMES, s.shape, None)) } " "
            label for="watch-view" { "View" } " "
            select id="watch-view" name="view" {
                (options(&Visualization::NAMES, s.view, Some("the world's own")))
            } " "
            label for="watch-seed" { "Seed" } " "
            input id="watch-seed" name="seed" type="number" min="0" max=(MAX_SEED) value=(s.seed);
            " "
            button type="submit" { "Watch" }
        }
    }
}

/// What a lab run's overlays show.
fn lab_science() -> Markup {
    html! {
        section class="science" {
            h2 { "What the overlays show" }
            ul {
                li {
                    strong { "Statistics" }
                    ": the blue dot is the swarm's mean and the blue ellipse has its standard deviations as \
                     semi-axes. In the hybrid runs the dashed red circle is √σ²max (past it the swarm is gathered \
                     against the wall) and the dashed green one √σ²min (inside it, tracking resumes); in the \
                     variance run the green circle is the reference √σ²ref."
                }
                li {
                    strong { "Control" }
                    ": the orange dot is the goal the law steers the mean to, the black arrow from the mean the \
                     force every robot gets (one unit per 10 N), and the label the mode."
                }
            }
            p {
                "These are the control-law simulations of the journal paper's §VI, seeded and in simulated time: \
                 the same runs as " code { "swarmcontrol lab" } ". A lab run is not a trial and is not stored."
            }
        }
    }
}

/// What the overlays show, and what becomes of a run.
fn science() -> Markup {
    html! {
        section class="science" {
            h2 { "What the overlays show" }
            ul {
                li {
                    strong { "Policy" }
                    ": grey arrows, the direction the planner wants the object to move from each 1 × 1 cell \
                     (value iteration on the maze grid, or the BFS gradient)."
                }
                li {
                    strong { "Region" }
                    ": the yellow box, the corridor or transfer column whose robots the controller counts \
                     (outlier rejection; absent in presets without it)."
                }
                li {
                    strong { "Statistics" }
                    ": the blue ellipse has the swarm's standard deviations as semi-axes around its mean; the \
                     dashed red circle is √σ²max (grown past it on either axis, the swarm is gathered first) and \
                     the dashed green one √σ²min (inside it on both axes, pushing resumes)."
                }
                li {
                    strong { "Field" }
                    ": the purple cross is the attractive point behind the object, the dashed purple circle the \
                     repulsion radius ρ0 while repulsion is on, the orange dot the corner the swarm is packed against."
                }
                li {
                    strong { "Control" }
                    ": the black arrow from the mean is the control vector u (2 units per full force), and the \
                     label the mode: Push, Gather (variance), Re-gather, Stuck."
                }
            }
            p {
                "Time is simulated: 16x runs 16 ticks of 1/60 s per screen tick. A finished run is stored as an AI \
                 trial, apart from the people's results, unless its world is not one of a game's records (then it \
                 says “not stored: custom world”) or a human took over. See "
                a href="/results/journal-maze?source=ai" { "the controller's stored runs" }
                "."
            }
        }
    }
}
