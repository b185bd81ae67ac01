//! `swarmcontrol._core`: the SwarmControl core (`swarm-core`) as a Python extension. Thin:
//! every rule, replay and decision is the core's own code, the very code the server verifies
//! trials with and the browser plays them with; this crate only carries values across. The
//! Python package around it (`python/swarmcontrol/`) adds numpy arrays, the Gymnasium
//! environment and pandas.

mod controller;
mod game;
mod replay;
mod trial;

use pyo3::prelude::*;

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<game::Game>()?;
    m.add_class::<trial::Trial>()?;
    m.add_class::<controller::Controller>()?;
    m.add_function(wrap_pyfunction!(replay::verify_many, m)?)?;
    m.add_function(wrap_pyfunction!(game::builtin_names, m)?)?;
    m.add_function(wrap_pyfunction!(controller::preset_names, m)?)?;
    Ok(())
}
