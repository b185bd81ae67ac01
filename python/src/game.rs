//! A game definition as Python sees it: a built-in game by name, or an experiment file
//! checked as the server checks it (`experiment::file::load_file`, the server's message).

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use swarm_core::game::{GameDefinition, InputModel, ParameterValue};
use swarm_core::{experiment, games};

use crate::replay::{replay_log_one, verify_one, LogReplay, Verdict};

#[pyclass(frozen, module = "swarmcontrol._core")]
pub struct Game {
    pub def: &'static GameDefinition,
}

/// The names `Game.builtin` takes: the six experiments and the journal maze.
#[pyfunction]
pub fn builtin_names() -> Vec<&'static str> {
    games::builtins()
        .into_iter()
        .chain(games::controller_worlds().iter().copied())
        .map(|g| g.name)
        .collect()
}

/// A level as JSON (a bare number or name), the form records carry it in.
pub fn level_json(value: &ParameterValue) -> String {
    serde_json::to_string(value).expect("a level always serialises")
}

#[pymethods]
impl Game {
    #[staticmethod]
    fn builtin(name: &str) -> PyResult<Self> {
        games::find(name)
            .map(|def| Self { def })
            .ok_or_else(|| PyValueError::new_err(format!("there is no built-in game {name:?}")))
    }

    /// The text of a file named `stem`.json; the error is the server's message without
    /// the path (the Python side puts the path first, as the server does).
    #[staticmethod]
    fn from_file(stem: &str, text: &str) -> PyResult<Self> {
        let def = experiment::file::load_file(stem, text).map_err(PyValueError::new_err)?;
        Ok(Self {
            def: Box::leak(Box::new(def)),
        })
    }

    #[getter]
    fn name(&self) -> &'static str {
        self.def.name
    }

    #[getter]
    fn title(&self) -> &'static str {
        self.def.title
    }

    #[getter]
    fn version(&self) -> Option<&'static str> {
        self.def.version
    }

    #[getter]
    fn variants(&self) -> Vec<&'static str> {
        self.def.variants.to_vec()
    }

    #[getter]
    fn default_variant(&self) -> &'static str {
        self.def.default_variant()
    }

    /// Every level of the parameter's domain, each as JSON.
    #[getter]
    fn levels_json(&self) -> Vec<String> {
        self.def.domain.levels().iter().map(level_json).collect()
    }

    #[getter]
    fn input_kind(&self) -> &'static str {
        match self.def.input() {
            InputModel::Keyboard { .. } => "keys",
            InputModel::Mouse { .. } => "pointer",
        }
    }

    #[getter]
    fn measure(&self) -> &'static str {
        self.def.measure.name()
    }

    #[getter]
    fn max_ticks(&self) -> u32 {
        self.def.max_ticks
    }

    #[getter]
    fn source(&self) -> Option<&'static str> {
        self.def.source
    }

    /// The verifier's answer on one record (its JSON), as `controller` played it (a
    /// preset's name, or `None` for a person), with the derived measures if `measures`,
    /// without the GIL.
    #[pyo3(signature = (record_json, controller=None, measures=false))]
    fn verify(&self, py: Python<'_>, record_json: &str, controller: Option<&str>, measures: bool) -> PyResult<Verdict> {
        let def = self.def;
        py.detach(|| verify_one(def, record_json, controller, measures))
            .map_err(PyValueError::new_err)
    }

    /// The bare replay of a record's log (`record::replay`: no rule but the win test, input
    /// after a win ignored), which the determinism fixtures' hashes are of.
    fn replay_log(&self, py: Python<'_>, record_json: &str) -> PyResult<LogReplay> {
        let def = self.def;
        py.detach(|| replay_log_one(def, record_json))
            .map_err(PyValueError::new_err)
    }
}
