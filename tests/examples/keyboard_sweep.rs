//! Measures the persistent keyboard autopilot (`swarm_tests::keyboard_search`) on "Varying
//! number" over N and seeds: won or not (and with which plan), ticks to the win, detours,
//! simulated ticks, key runs and wall time per call; with `plain`, also the keyboard
//! autopilot without detours (one line to the game's limit). A development aid for
//! `keyboard_win`; tab-separated on stdout.
//!   cargo run --release -p swarm-tests --example keyboard_sweep -- [N,N,...] [SEED,...] [both|as-coded|for-the-hexagon] [BUDGET_SCALE] [plain]

use std::time::Instant;

use swarm_core::controller::config::Preset;
use swarm_core::controller::keyboard;
use swarm_core::game::ParameterValue;
use swarm_core::games::varying_number;
use swarm_tests::keyboard_search::{keyboard_win, pilot_for, NoWin, Plan};

fn list<T: std::str::FromStr + Clone>(arg: Option<String>, default: &[T]) -> Vec<T> {
    arg.map_or(default.to_vec(), |a| {
        a.split(',').filter_map(|t| t.parse().ok()).collect()
    })
}

fn main() {
    let mut args = std::env::args().skip(1);
    let ns = list(args.next(), &[1u32, 2, 5, 10, 30, 100, 200, 300, 400, 500]);
    let seeds = list(args.next(), &[1u64, 42]);
    let plans: Vec<Plan> = match args.next().as_deref() {
        Some("as-coded") => vec![Plan::AsCoded],
        Some("for-the-hexagon") => vec![Plan::ForTheHexagon],
        _ => vec![Plan::ForTheHexagon, Plan::AsCoded],
    };
    let scale: f64 = args.next().map_or(1.0, |s| s.parse().expect("a budget scale"));
    let plain = args.next().as_deref() == Some("plain");
    let variant: Option<String> = None;
    let game = &varying_number::GAME;
    println!("N\tseed\twon\tticks\tdetours_kept\tdetours_tried\tsimulated\truns\twall_s\tplain");
    let (mut won, mut calls) = (0, 0);
    for &n in &ns {
        for &seed in &seeds {
            let parameter = ParameterValue::Integer(n);
            let config = Preset::ViPfOr.config();
            let started = Instant::now();
            let result = keyboard_win(
                game,
                variant.as_deref(),
                &parameter,
                seed,
                config.clone(),
                &plans,
                scale,
            );
            let wall = started.elapsed().as_secs_f64();
            let plain = plain.then(|| {
                let scene = game.scene(&parameter, variant.as_deref(), seed).unwrap();
                let pilot = pilot_for(&scene, config, plans[0]).unwrap();
                let t = keyboard::run(scene, pilot, seed, game.max_ticks);
                format!("{} after {}", t.outcome.as_str(), t.ticks)
            });
            calls += 1;
            let row = match &result {
                Ok(win) => {
                    won += 1;
                    format!(
                        "yes ({:?})\t{}\t{}\t{}\t{}\t{}",
                        win.plan,
                        win.record.completion_ticks,
                        win.found.detours_kept,
                        win.found.detours_tried,
                        win.simulated_before + win.found.simulated_ticks,
                        win.record.input.runs().len()
                    )
                }
                Err(NoWin::NotWon(found)) => format!(
                    "no\t-\t-\t{}\t{}\t-\tfurthest ({:.1},{:.1})",
                    found.detours_tried, found.simulated_ticks, found.object.x, found.object.y
                ),
                Err(e) => format!("error: {e}"),
            };
            println!("{n}\t{seed}\t{row}\t{wall:.1}\t{}", plain.unwrap_or_default());
        }
    }
    println!("won {won} of {calls}");
}
