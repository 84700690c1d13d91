//! The Python package `rbd`: rbd's dynamics, Jacobians, controllers and simulator from numpy.
//!
//! This crate is the native part, imported as `rbd._rbd`; `python/rbd/__init__.py` re-exports
//! it under Pinocchio-like names. Conventions are rbd's: SI units, joint-space vectors in
//! `model.joint_names` order, 6D rows `[linear; angular]`.
//!
//! Every dynamics function takes one state (1-D arrays of nq / nv entries) or a batch (2-D
//! C-contiguous float64 arrays of shape (B, nq) / (B, nv)). A batch runs with the GIL released,
//! split by `rbd-batch` into `threads` contiguous chunks on rayon's pool, one
//! [`rbd_core::Data`] per chunk.
//! Inputs are checked here, before the engine sees them: the engine asserts its input
//! contract, and a panic must never cross into Python.

use pyo3::prelude::*;

mod batch;
mod centroidal;
mod controller;
mod derivatives;
mod dynamics;
mod errors;
mod joint_controller;
mod model;
mod one_state;
mod report;
mod rollout;
mod scenario;
mod simulate;
mod simulation;
mod sweep;

/// The extension module `rbd._rbd`.
#[pymodule]
fn _rbd(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("UrdfError", py.get_type::<errors::UrdfError>())?;
    m.add("DynamicsError", py.get_type::<errors::DynamicsError>())?;
    m.add("ScenarioError", py.get_type::<errors::ScenarioError>())?;
    m.add("ControlError", py.get_type::<errors::ControlError>())?;
    m.add_class::<model::Model>()?;
    m.add_class::<model::Data>()?;
    m.add_class::<controller::Controller>()?;
    m.add_class::<joint_controller::JointController>()?;
    m.add_class::<simulate::SimResult>()?;
    m.add_class::<simulation::Simulation>()?;
    m.add_class::<report::Report>()?;
    dynamics::register(m)?;
    centroidal::register(m)?;
    derivatives::register(m)?;
    rollout::register(m)?;
    m.add_function(wrap_pyfunction!(simulate::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(simulate::compare, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_plan, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_chunks, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_local, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_finish, m)?)?;
    Ok(())
}
