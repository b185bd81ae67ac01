//! The journal paper's automatic controller (a preset, or ours) at the wheel of a Python
//! trial: the core's `Autopilot` built for the trial's scene as `/watch` builds it
//! (`Autopilot::for_scene`), reading the world after each tick and giving the next tick's
//! control vector, exactly as the headless trials (`controller::ai_trial::AiRun`) step it.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use swarm_core::controller::autopilot::Autopilot;
use swarm_core::controller::config::Preset;
use swarm_core::controller::hybrid::DecisionMode;

use crate::trial::Trial;

/// The presets' names: the paper's five rows and ours.
#[pyfunction]
pub fn preset_names() -> Vec<&'static str> {
    Preset::NAMES.to_vec()
}

#[pyclass(module = "swarmcontrol._core")]
pub struct Controller {
    pilot: Autopilot,
    /// The tick the pilot last observed (its decision is that tick's): it observes each
    /// tick once, however often it is asked.
    observed: u32,
    preset: Preset,
}

#[pymethods]
impl Controller {
    /// The controller `preset` for `trial`'s scene; an error unless the scene is an
    /// S-maze with a goal, an object and robots (the worlds the controller drives).
    #[new]
    fn new(trial: PyRef<'_, Trial>, preset: &str) -> PyResult<Self> {
        let p = Preset::from_name(preset).ok_or_else(|| {
            PyValueError::new_err(format!(
                "unknown controller {preset:?}; the presets are {}",
                Preset::NAMES.join(", ")
            ))
        })?;
        let pilot = Autopilot::for_scene(trial.run.sim().scene(), p.config()).ok_or_else(|| {
            PyValueError::new_err(
                "the automatic controller drives an S-maze with a goal, an object and robots; this scene is not one",
            )
        })?;
        Ok(Self {
            pilot,
            observed: 0,
            preset: p,
        })
    }

    /// The control vector for `trial`'s next tick (full-force units), after observing the
    /// tick it has reached: nothing before its first tick, as on `/watch` and in the sweeps.
    fn act(&mut self, trial: PyRef<'_, Trial>) -> (f32, f32) {
        let tick = trial.run.tick();
        if tick > self.observed {
            self.pilot.observe(trial.run.sim());
            self.observed = tick;
        }
        self.pilot.input().force.map_or((0.0, 0.0), |f| {
            let v = f.vector();
            (v.x, v.y)
        })
    }

    /// The mode of the last decision: "push", "variance", "regather", "stuck", "failed"
    /// (the NaN guard: the headless trial stops there), or `None` before the first.
    #[getter]
    fn mode(&self) -> Option<&'static str> {
        self.pilot.decision().map(|d| match d.mode {
            DecisionMode::Push => "push",
            DecisionMode::Variance => "variance",
            DecisionMode::Regather => "regather",
            DecisionMode::Stuck => "stuck",
            DecisionMode::Failed => "failed",
        })
    }

    #[getter]
    fn preset(&self) -> &'static str {
        self.preset.name()
    }
}
