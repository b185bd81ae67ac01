//! One trial stepped by a program: the core's `TrialRun` under `TrialRules::for_programs`
//! (the game's time limit, no idle pause), each tick's input logged as the browser logs it,
//! so the finished trial is a record the server verifies. The robots' positions and the
//! pieces' poses go to Python as little-endian f32 bytes, which numpy reads without a copy
//! per element.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyBytes;
use swarm_core::game::ParameterValue;
use swarm_core::hash::format_hash;
use swarm_core::input::{ControlInput, Force, Keys, Pointer};
use swarm_core::record::TrialRecord;
use swarm_core::sim::Simulation;
use swarm_core::swarm_stats::{convex_hull, Moments};
use swarm_core::trial_run::{TrialRules, TrialRun};
use swarm_core::Vec2;

use crate::game::Game;

#[pyclass(module = "swarmcontrol._core")]
pub struct Trial {
    game: &'static swarm_core::game::GameDefinition,
    variant: Option<String>,
    level: ParameterValue,
    seed: u64,
    pub run: TrialRun,
    buf: Vec<f32>,
}

fn bytes<'py>(py: Python<'py>, v: &[f32]) -> Bound<'py, PyBytes> {
    let raw: Vec<u8> = v.iter().flat_map(|x| x.to_le_bytes()).collect();
    PyBytes::new(py, &raw)
}

#[pymethods]
impl Trial {
    /// A trial of `game` at `level_json` (a level as JSON), under `variant` (`None`: the
    /// default), laid out from `seed`; the error is the core's (a level outside the domain,
    /// an unknown variant, a seed too large).
    #[new]
    #[pyo3(signature = (game, level_json, seed, variant=None))]
    fn new(game: PyRef<'_, Game>, level_json: &str, seed: u64, variant: Option<String>) -> PyResult<Self> {
        let def = game.def;
        let level: ParameterValue =
            serde_json::from_str(level_json).map_err(|e| PyValueError::new_err(format!("not a level: {e}")))?;
        if seed > swarm_core::rng::MAX_SEED {
            return Err(PyValueError::new_err(format!(
                "seed {seed} is larger than the largest seed {}",
                swarm_core::rng::MAX_SEED
            )));
        }
        def.check_parameter(&level)
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        let sim = Simulation::for_trial(def, &level, variant.as_deref(), seed)
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        Ok(Self {
            game: def,
            variant,
            level,
            seed,
            run: TrialRun::new(sim, TrialRules::for_programs(def)),
            buf: Vec::new(),
        })
    }

    /// One tick: held keys (bits left 1, right 2, up 4, down 8), the pointer where pressed
    /// (world units), or a control vector (full-force units, the controller's). Returns
    /// the state after it: "running", "won" or "time-limit"; after the end it does nothing.
    #[pyo3(signature = (keys=0, pointer=None, force=None))]
    fn step(&mut self, keys: u8, pointer: Option<(f32, f32)>, force: Option<(f32, f32)>) -> PyResult<&'static str> {
        if !Keys(keys).is_valid() {
            return Err(PyValueError::new_err(format!(
                "key bits {keys}; only bits 0-3 (left 1, right 2, up 4, down 8) exist"
            )));
        }
        let input = ControlInput {
            keys: Keys(keys),
            pointer: pointer.map(|(x, y)| Pointer::at(Vec2::new(x, y))),
            force: force.map(|(x, y)| Force::of(Vec2::new(x, y))),
        };
        Ok(self.run.step(input).name())
    }

    /// Runs `ticks` ticks of the same held keys (or until the end): a policy that holds a key
    /// for a while costs one call, not one per tick.
    fn hold(&mut self, keys: u8, ticks: u32) -> PyResult<&'static str> {
        let mut state = self.run.state().name();
        for _ in 0..ticks {
            state = self.step(keys, None, None)?;
            if state != "running" {
                break;
            }
        }
        Ok(state)
    }

    #[getter]
    fn state(&self) -> &'static str {
        self.run.state().name()
    }

    #[getter]
    fn tick(&self) -> u32 {
        self.run.tick()
    }

    #[getter]
    fn robot_count(&self) -> usize {
        self.run.sim().robot_count()
    }

    #[getter]
    fn piece_count(&self) -> usize {
        self.run.sim().scene().workpieces.len()
    }

    #[getter]
    fn goal_count(&self) -> usize {
        self.run.sim().scene().goals.len()
    }

    /// The robots' positions, x y per robot, as f32 bytes.
    fn robots<'py>(&mut self, py: Python<'py>) -> Bound<'py, PyBytes> {
        self.buf.clear();
        self.run.sim().robot_positions_into(&mut self.buf);
        bytes(py, &self.buf)
    }

    /// The pieces' poses, x y angle per piece (food brought home keeps its last pose).
    fn pieces<'py>(&mut self, py: Python<'py>) -> Bound<'py, PyBytes> {
        let sim = self.run.sim();
        self.buf.clear();
        for i in 0..sim.scene().workpieces.len() {
            let (p, a) = sim.workpiece_pose(i);
            self.buf.extend([p.x, p.y, a]);
        }
        bytes(py, &self.buf)
    }

    /// The goals' centres, x y per goal.
    fn goals<'py>(&mut self, py: Python<'py>) -> Bound<'py, PyBytes> {
        self.buf.clear();
        for g in &self.run.sim().scene().goals {
            self.buf.extend([g.position.x, g.position.y]);
        }
        bytes(py, &self.buf)
    }

    /// The swarm's mean and population covariance (mx, my, var_x, var_y, cov_xy), the
    /// core's `Moments` that the page's views draw.
    fn moments(&self) -> Option<(f32, f32, f32, f32, f32)> {
        Moments::of(&self.run.sim().robot_positions()).map(|m| (m.mean.x, m.mean.y, m.var_x, m.var_y, m.cov_xy))
    }

    /// The swarm's convex hull, x y per corner, as f32 bytes.
    fn hull<'py>(&self, py: Python<'py>) -> Bound<'py, PyBytes> {
        let hull: Vec<f32> = convex_hull(&self.run.sim().robot_positions())
            .iter()
            .flat_map(|p| [p.x, p.y])
            .collect();
        bytes(py, &hull)
    }

    /// The result under the game's measure once it has one (seconds of a win, or the share
    /// saved), as the verifier computes it.
    fn result(&self) -> Option<f64> {
        self.run.result(self.game.measure)
    }

    /// The percentage of robots saved so far (0..100; the predator game), for rewards.
    fn percent_saved(&self) -> f64 {
        self.run.sim().percent_saved()
    }

    fn state_hash(&self) -> String {
        format_hash(self.run.sim().state_hash())
    }

    /// The trial as a record (JSON), what the page would submit: won, abandoned at the
    /// time limit, or, while it still runs, abandoned because its player left.
    fn record_json(&self) -> String {
        let record = TrialRecord::of_run(self.game, self.variant.as_deref(), &self.level, self.seed, &self.run);
        serde_json::to_string(&record).expect("a record always serialises")
    }
}
