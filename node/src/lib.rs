//! The SwarmControl core for Node (and any JavaScript host): `swarm-core` compiled to wasm32
//! and bound with wasm-bindgen. As thin as the Python extension: loading a game (built in,
//! or an experiment file checked as the server checks it), the verifier's replay, the bare
//! replay the determinism fixtures record, and a trial stepped tick by tick under the rules
//! for a program. Values cross as JSON text and typed arrays; `index.js` wraps them.

use swarm_core::game::{GameDefinition, InputModel, ParameterValue};
use swarm_core::hash::format_hash;
use swarm_core::input::{ControlInput, Force, Keys, Pointer};
use swarm_core::record::{replay_checked, TrialRecord};
use swarm_core::sim::Simulation;
use swarm_core::trial_run::{TrialRules, TrialRun};
use swarm_core::verify::{verify_checked, PlayedBy, Verdict};
use swarm_core::{experiment, games, Vec2};
use wasm_bindgen::prelude::*;

fn err(e: impl ToString) -> JsError {
    JsError::new(&e.to_string())
}

#[wasm_bindgen]
pub struct Game {
    def: &'static GameDefinition,
}

/// A built-in game by name.
#[wasm_bindgen(js_name = builtinGame)]
pub fn builtin_game(name: &str) -> Result<Game, JsError> {
    games::find(name)
        .map(|def| Game { def })
        .ok_or_else(|| err(format!("there is no built-in game {name:?}")))
}

/// An experiment file's text, the file named `stem`.json: the server's checks and message.
#[wasm_bindgen(js_name = fileGame)]
pub fn file_game(stem: &str, text: &str) -> Result<Game, JsError> {
    let def = experiment::file::load_file(stem, text).map_err(err)?;
    Ok(Game {
        def: Box::leak(Box::new(def)),
    })
}

fn record_of(json: &str) -> Result<TrialRecord, JsError> {
    serde_json::from_str(json).map_err(|e| err(format!("not a trial record: {e}")))
}

#[wasm_bindgen]
impl Game {
    #[wasm_bindgen(getter)]
    pub fn name(&self) -> String {
        self.def.name.to_owned()
    }

    #[wasm_bindgen(getter)]
    pub fn version(&self) -> Option<String> {
        self.def.version.map(str::to_owned)
    }

    /// `{"levels": [...], "variants": [...], "input_kind", "measure", "max_ticks"}`.
    #[wasm_bindgen(js_name = describeJson)]
    pub fn describe_json(&self) -> String {
        let d = self.def;
        serde_json::json!({
            "levels": d.domain.levels(),
            "variants": d.variants,
            "input_kind": match d.input() {
                InputModel::Keyboard { .. } => "keys",
                InputModel::Mouse { .. } => "pointer",
            },
            "measure": d.measure.name(),
            "max_ticks": d.max_ticks,
        })
        .to_string()
    }

    /// The verifier's answer (`verify_checked`, the server's judge's call) as JSON.
    #[wasm_bindgen(js_name = verifyJson)]
    pub fn verify_json(&self, record_json: &str, controller: Option<String>) -> Result<String, JsError> {
        let record = record_of(record_json)?;
        let by = PlayedBy::of_controller(controller.as_deref()).map_err(err)?;
        let checked = record.validate_for(self.def).map_err(err)?;
        let c = verify_checked(&checked, by).map_err(err)?;
        let (verdict, reason) = match c.verdict {
            Verdict::Verified => ("verified", None),
            Verdict::Rejected(m) => ("rejected", Some(m.to_string())),
        };
        Ok(serde_json::json!({
            "verdict": verdict,
            "reason": reason,
            "outcome": record.outcome,
            "completion_ticks": record.completion_ticks,
            "end_reason": c.end_reason.or(record.end_reason),
            "score": c.score,
            "final_hash": c.final_hash.map(format_hash),
        })
        .to_string())
    }

    /// The bare replay (`record::replay`): outcome, ticks, final_hash, as JSON.
    #[wasm_bindgen(js_name = replayLogJson)]
    pub fn replay_log_json(&self, record_json: &str) -> Result<String, JsError> {
        let record = record_of(record_json)?;
        let checked = record.validate_for(self.def).map_err(err)?;
        let r = replay_checked(&checked).map_err(err)?;
        Ok(serde_json::json!({
            "outcome": r.outcome,
            "ticks": r.ticks,
            "final_hash": format_hash(r.final_hash),
        })
        .to_string())
    }
}

/// One trial under `TrialRules::for_programs`: the game's time limit, no idle pause.
#[wasm_bindgen]
pub struct Trial {
    game: &'static GameDefinition,
    variant: Option<String>,
    level: ParameterValue,
    seed: u64,
    run: TrialRun,
}

#[wasm_bindgen]
impl Trial {
    /// `level_json`: the level as JSON (`30`, `"mean"`); `seed` a whole number.
    #[wasm_bindgen(constructor)]
    pub fn new(game: &Game, level_json: &str, seed: f64, variant: Option<String>) -> Result<Trial, JsError> {
        let level: ParameterValue = serde_json::from_str(level_json).map_err(|e| err(format!("not a level: {e}")))?;
        if !(seed >= 0.0 && seed.fract() == 0.0 && seed <= swarm_core::rng::MAX_SEED as f64) {
            return Err(err(format!(
                "seed {seed} is not a whole number in 0..={}",
                swarm_core::rng::MAX_SEED
            )));
        }
        game.def.check_parameter(&level).map_err(err)?;
        let sim = Simulation::for_trial(game.def, &level, variant.as_deref(), seed as u64).map_err(err)?;
        Ok(Trial {
            game: game.def,
            variant,
            level,
            seed: seed as u64,
            run: TrialRun::new(sim, TrialRules::for_programs(game.def)),
        })
    }

    /// One tick with held keys (left 1, right 2, up 4, down 8); returns the state after it.
    #[wasm_bindgen(js_name = stepKeys)]
    pub fn step_keys(&mut self, keys: u8) -> Result<String, JsError> {
        if !Keys(keys).is_valid() {
            return Err(err(format!("key bits {keys}; only bits 0-3 exist")));
        }
        Ok(self.run.step(ControlInput::keys(keys)).name().to_owned())
    }

    /// One tick with the pointer pressed at (x, y) in world units, or released.
    #[wasm_bindgen(js_name = stepPointer)]
    pub fn step_pointer(&mut self, x: f32, y: f32, pressed: bool) -> String {
        let input = if pressed {
            ControlInput {
                pointer: Some(Pointer::at(Vec2::new(x, y))),
                ..ControlInput::default()
            }
        } else {
            ControlInput::default()
        };
        self.run.step(input).name().to_owned()
    }

    /// One tick with a control vector in full-force units (the automatic controller's kind).
    #[wasm_bindgen(js_name = stepForce)]
    pub fn step_force(&mut self, ux: f32, uy: f32) -> String {
        let input = ControlInput {
            force: Some(Force::of(Vec2::new(ux, uy))),
            ..ControlInput::default()
        };
        self.run.step(input).name().to_owned()
    }

    #[wasm_bindgen(getter)]
    pub fn state(&self) -> String {
        self.run.state().name().to_owned()
    }

    #[wasm_bindgen(getter)]
    pub fn tick(&self) -> u32 {
        self.run.tick()
    }

    /// The robots' positions, x y per robot.
    pub fn robots(&self) -> Vec<f32> {
        let mut out = Vec::new();
        self.run.sim().robot_positions_into(&mut out);
        out
    }

    #[wasm_bindgen(js_name = stateHash)]
    pub fn state_hash(&self) -> String {
        format_hash(self.run.sim().state_hash())
    }

    /// The trial as a record, JSON: won, ended at the time limit, or (still running) left.
    #[wasm_bindgen(js_name = recordJson)]
    pub fn record_json(&self) -> String {
        let record = TrialRecord::of_run(self.game, self.variant.as_deref(), &self.level, self.seed, &self.run);
        serde_json::to_string(&record).expect("a record always serialises")
    }
}
