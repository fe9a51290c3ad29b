//! The `dualtrack` Python module: robot dynamics and their exact derivatives with Pinocchio's
//! names (numpy float64 in and out), their batch forms, and the gain schedules and closed-loop
//! runs of the simulation library, and the box-constrained DDP solver.

mod arrays;
mod batch;
mod box_ddp;
mod error;
mod model;
mod simulation;
mod single;

use pyo3::prelude::*;

#[pymodule]
fn dualtrack(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<model::PyModel>()?;
    m.add_class::<model::PyData>()?;
    m.add_function(wrap_pyfunction!(single::rnea, m)?)?;
    m.add_function(wrap_pyfunction!(single::crba, m)?)?;
    m.add_function(wrap_pyfunction!(single::aba, m)?)?;
    m.add_function(wrap_pyfunction!(single::compute_rnea_derivatives, m)?)?;
    m.add_function(wrap_pyfunction!(single::compute_aba_derivatives, m)?)?;
    m.add_function(wrap_pyfunction!(
        single::compute_rnea_second_order_derivatives,
        m
    )?)?;
    m.add_function(wrap_pyfunction!(batch::rnea_batch, m)?)?;
    m.add_function(wrap_pyfunction!(batch::aba_batch, m)?)?;
    m.add_function(wrap_pyfunction!(batch::compute_rnea_derivatives_batch, m)?)?;
    m.add_function(wrap_pyfunction!(batch::compute_aba_derivatives_batch, m)?)?;
    m.add_class::<simulation::PyScenario>()?;
    m.add_class::<simulation::PyGainSchedule>()?;
    m.add_function(wrap_pyfunction!(simulation::gain_schedule, m)?)?;
    m.add_function(wrap_pyfunction!(simulation::run, m)?)?;
    m.add_function(wrap_pyfunction!(simulation::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(box_ddp::solve_box_ddp, m)?)?;
    Ok(())
}
