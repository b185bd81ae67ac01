//! `swarmcontrol check-experiment FILE`: the checks the server gives an experiment file at
//! start, and a picture of its start scene at sampled levels (the ends of the domain and
//! some between, every variant), so a researcher sees the experiment before serving it.

use std::path::{Path, PathBuf};

use maud::{html, Markup};
use swarm_core::experiment::{self, validate};
use swarm_core::game::{GameDefinition, Scene};

use crate::svg::px;

#[derive(clap::Args)]
pub struct CheckArgs {
    /// The experiment file (JSON, docs/experiments.md).
    pub file: PathBuf,
    /// Where the picture goes (default: beside the file, NAME.svg).
    #[arg(long)]
    pub picture: Option<PathBuf>,
}

/// Pixels per world unit of a panel, and the panel's size (the 20 × 20 field).
const SCALE: f64 = 12.0;
const PANEL: f64 = swarm_core::look::FIELD_UNITS * SCALE;
const GAP: f64 = 16.0;
const CAPTION: f64 = 34.0;

/// Checks the file, writes the picture and prints the summary.
pub fn run(args: &CheckArgs) -> Result<(), String> {
    let text = std::fs::read_to_string(&args.file).map_err(|e| format!("{}: {e}", args.file.display()))?;
    let game = experiment::load(&text).map_err(|e| format!("{}: {e}", args.file.display()))?;
    let picture = args
        .picture
        .clone()
        .unwrap_or_else(|| args.file.with_file_name(format!("{}.svg", game.name)));
    let panels = panels(&game)?;
    std::fs::write(&picture, picture_of(&game, &panels).into_string())
        .map_err(|e| format!("{}: {e}", picture.display()))?;
    print!("{}", summary(&game, &panels, &picture));
    Ok(())
}

/// Each sampled (variant, level) and its start scene on seed 1.
/// A panel's caption: the level, and the variant where there are several.
type Caption = (String, Option<String>);

fn panels(game: &GameDefinition) -> Result<Vec<(Caption, Scene)>, String> {
    let mut out = Vec::new();
    for variant in game.variants {
        for level in validate::sampled_levels(&game.domain) {
            let scene = game.scene(&level, Some(variant), 1).map_err(|e| e.to_string())?;
            let variant = (game.variants.len() > 1).then(|| variant.to_string());
            out.push(((format!("{} = {level}", game.parameter_label), variant), scene));
        }
    }
    Ok(out)
}

fn summary(game: &GameDefinition, panels: &[(Caption, Scene)], picture: &Path) -> String {
    let robots: Vec<String> = panels.iter().map(|(_, s)| s.robots.len().to_string()).collect();
    format!(
        "ok: {} ({}), version {}\n  levels: {} ({} in all); variants: {}\n  robots at the sampled levels: {}\n  picture: {}\n",
        game.name,
        game.title,
        game.version.unwrap_or("-"),
        game.domain.describe(),
        game.domain.levels().len(),
        game.variants.join(", "),
        robots.join(", "),
        picture.display()
    )
}

fn picture_of(game: &GameDefinition, panels: &[(Caption, Scene)]) -> Markup {
    let columns = panels.len().min(5);
    let rows = panels.len().div_ceil(5);
    let width = columns as f64 * (PANEL + GAP) + GAP;
    let height = rows as f64 * (PANEL + CAPTION + GAP) + GAP + 24.0;
    html! {
        svg xmlns="http://www.w3.org/2000/svg" width=(px(width)) height=(px(height)) font-family="sans-serif" font-size="13" {
            title { (game.title) ": start scenes" }
            // Bodies reaching past the field (the S-maze's bars) are cut at its edge, as on the page.
            defs { clipPath id="field" { rect x="0" y="0" width=(px(PANEL)) height=(px(PANEL)) {} } }
            text x=(px(GAP)) y="18" font-weight="bold" { (game.title) " — start scenes (seed 1)" }
            @for (i, (label, scene)) in panels.iter().enumerate() {
                @let x = GAP + (i % 5) as f64 * (PANEL + GAP);
                @let y = 24.0 + GAP + (i / 5) as f64 * (PANEL + CAPTION + GAP);
                g transform=(format!("translate({:.1} {:.1})", x, y)) {
                    g clip-path="url(#field)" { (panel(scene)) }
                    text x="0" y=(px(PANEL + 18.0)) { (label.0) }
                    text x="0" y=(px(PANEL + 32.0)) fill="#555" {
                        (scene.robots.len()) @if scene.robots.len() == 1 { " robot" } @else { " robots" }
                        @if let Some(variant) = &label.1 { ", " (variant) }
                    }
                }
            }
        }
    }
}

/// One start scene as the game's first frame draws it, framed.
fn panel(scene: &Scene) -> Markup {
    html! {
        (crate::scene_svg::field(scene, SCALE))
        rect x="0" y="0" width=(px(PANEL)) height=(px(PANEL)) fill="none" stroke="#999" {}
    }
}
