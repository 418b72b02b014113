//! Python bindings of quadsmc: thin wrappers over `quadsmc-core` and
//! `quadsmc-sim`, with no numerics of their own. The pure-Python side
//! (`python/quadsmc/`) builds the public API on these functions.
//!
//! One module per job: `sim` the runs and batches, `step` the step-level
//! controllers, `plant` the plants' equations, `signals` Ctrl-C while
//! Rust flies, `convert` the Python values read and made.

mod convert;
mod plant;
mod signals;
mod sim;
mod step;

use pyo3::prelude::*;

#[pymodule]
fn _quadsmc(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(sim::_simulate, m)?)?;
    m.add_function(wrap_pyfunction!(sim::_scenario_gains, m)?)?;
    m.add_function(wrap_pyfunction!(sim::_rust_run_seconds, m)?)?;
    m.add_function(wrap_pyfunction!(sim::_compare, m)?)?;
    m.add_function(wrap_pyfunction!(sim::_montecarlo, m)?)?;
    m.add_function(wrap_pyfunction!(sim::_csv_rows, m)?)?;
    m.add_function(wrap_pyfunction!(sim::_summary_table, m)?)?;
    m.add_function(wrap_pyfunction!(sim::_builtin_scenario, m)?)?;
    m.add_function(wrap_pyfunction!(sim::_trajectory_samples, m)?)?;
    m.add_function(wrap_pyfunction!(sim::_max_threads, m)?)?;
    m.add_function(wrap_pyfunction!(sim::scenarios, m)?)?;
    m.add_function(wrap_pyfunction!(sim::metrics, m)?)?;
    m.add_function(wrap_pyfunction!(sim::controllers, m)?)?;
    m.add_function(wrap_pyfunction!(plant::paper_params, m)?)?;
    m.add_function(wrap_pyfunction!(plant::preset_params, m)?)?;
    m.add_function(wrap_pyfunction!(plant::plant_derivative, m)?)?;
    m.add_function(wrap_pyfunction!(plant::rigid_body_derivative, m)?)?;
    m.add_function(wrap_pyfunction!(step::reference, m)?)?;
    m.add_function(wrap_pyfunction!(step::euler_state, m)?)?;
    m.add_class::<step::StepController>()?;
    m.add_class::<step::Setpoint>()?;
    m.add_class::<sim::BatchStatistics>()?;
    // The most rows a batch returns in memory, for the Dask campaign's
    // check of the same limit.
    m.add(
        "MAX_ROWS_IN_MEMORY",
        quadsmc_sim::montecarlo::MAX_ROWS_IN_MEMORY,
    )?;
    Ok(())
}
