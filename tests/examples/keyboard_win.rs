//! Wins a trial of an S-maze game with keys only, for the browser tests: the automatic
//! controller decides, the keyboard autopilot (`swarm_core::controller::keyboard`) holds the
//! arrow keys that come closest, detours get it out where it stalls
//! (`swarm_tests::keyboard_search`), and the log is checked by `swarm_core::verify` before it
//! is printed, with the check that the page can play it as it is (its first tick holds a
//! key; no 10 s without one). Prints the won TrialRecord as JSON on stdout (the input is
//! `{"n","k"}` runs only, what tests/e2e/site.mjs plays through real key events) and a
//! summary on stderr; exits 1 with the reason when it cannot win, 2 on bad arguments.
//!   cargo run --release -p swarm-tests --example keyboard_win -- --game varying-number --parameter 137 --seed 42
//! Options: --variant NAME (the game's default if absent; the record then has no variant),
//! --preset NAME (the controller, vi-pf-or by default), --plan both|for-the-hexagon|as-coded
//! (a plan that turns into the openings only where the hexagon fits, the controller's own, or
//! both at once, the first taken if both win: the default), --budget-scale F (simulated ticks
//! allowed, 1 by default: about 30 s at most; 2 for N near 500, which then takes about a
//! minute). The output depends on the arguments only, never on timing.

use std::process::ExitCode;
use std::time::Instant;

use swarm_core::controller::config::Preset;
use swarm_core::game::{GameDefinition, ParameterDomain, ParameterValue};
use swarm_core::games;
use swarm_tests::keyboard_search::{keyboard_win, NoWin, Plan};

struct Args {
    game: &'static GameDefinition,
    variant: Option<String>,
    parameter: ParameterValue,
    seed: u64,
    preset: Preset,
    plans: Vec<Plan>,
    budget_scale: f64,
}

fn parse() -> Result<Args, String> {
    let mut game = "varying-number".to_owned();
    let (mut variant, mut parameter, mut seed, mut preset) = (None, None, None, Preset::ViPfOr);
    let mut plans = vec![Plan::ForTheHexagon, Plan::AsCoded];
    let mut budget_scale: f64 = 1.0;
    let mut args = std::env::args().skip(1);
    while let Some(flag) = args.next() {
        let mut value = || args.next().ok_or(format!("{flag} needs a value"));
        match flag.as_str() {
            "--game" => game = value()?,
            "--variant" => variant = Some(value()?),
            "--parameter" => parameter = Some(value()?),
            "--seed" => seed = Some(value()?.parse().map_err(|e| format!("--seed: {e}"))?),
            "--preset" => {
                let name = value()?;
                preset = Preset::from_name(&name).ok_or(format!("there is no preset {name:?}"))?;
            }
            "--budget-scale" => {
                budget_scale = value()?.parse().map_err(|e| format!("--budget-scale: {e}"))?;
                if !budget_scale.is_finite() || budget_scale <= 0.0 {
                    return Err("--budget-scale must be a positive number".into());
                }
            }
            "--plan" => {
                plans = match value()?.as_str() {
                    "both" => vec![Plan::ForTheHexagon, Plan::AsCoded],
                    "as-coded" => vec![Plan::AsCoded],
                    "for-the-hexagon" => vec![Plan::ForTheHexagon],
                    other => return Err(format!("there is no plan {other:?} (both, as-coded, for-the-hexagon)")),
                }
            }
            _ => return Err(format!("unknown argument {flag:?}")),
        }
    }
    let game = games::find(&game).ok_or(format!("there is no game {game:?}"))?;
    let parameter = parameter.ok_or("--parameter is required (the N or level the server assigned)")?;
    // The same bare number or name a record's JSON holds.
    let parameter = match game.domain {
        ParameterDomain::Integer { .. } => {
            ParameterValue::Integer(parameter.parse().map_err(|e| format!("--parameter: {e}"))?)
        }
        ParameterDomain::Choice(_) => ParameterValue::Choice(parameter),
    };
    Ok(Args {
        game,
        variant,
        parameter,
        seed: seed.ok_or("--seed is required (the seed the server assigned)")?,
        preset,
        plans,
        budget_scale,
    })
}

fn main() -> ExitCode {
    let args = match parse() {
        Ok(a) => a,
        Err(e) => {
            eprintln!("keyboard_win: {e}");
            return ExitCode::from(2);
        }
    };
    let started = Instant::now();
    let what = format!("{} {} seed {}", args.game.name, args.parameter, args.seed);
    let config = args.preset.config();
    match keyboard_win(
        args.game,
        args.variant.as_deref(),
        &args.parameter,
        args.seed,
        config,
        &args.plans,
        args.budget_scale,
    ) {
        Ok(win) => {
            let record = &win.record;
            eprintln!(
                "keyboard_win: {what}: won and verified after {} ticks ({:.1} s simulated), {} key runs, \
                 plan {:?}, {} detours kept of {} tried, {} ticks simulated, {:.1} s wall",
                record.completion_ticks,
                f64::from(record.completion_ticks) / f64::from(swarm_core::time::TICK_HZ),
                record.input.runs().len(),
                win.plan,
                win.found.detours_kept,
                win.found.detours_tried,
                win.simulated_before + win.found.simulated_ticks,
                started.elapsed().as_secs_f64()
            );
            println!("{}", serde_json::to_string(record).expect("a record serialises"));
            ExitCode::SUCCESS
        }
        Err(e @ NoWin::Play(_)) => {
            eprintln!("keyboard_win: {e}");
            ExitCode::from(2)
        }
        Err(e) => {
            eprintln!(
                "keyboard_win: {what}: {e} ({:.1} s wall)",
                started.elapsed().as_secs_f64()
            );
            ExitCode::from(1)
        }
    }
}
