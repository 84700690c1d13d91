//! Kinetic and potential energy. Allocate nothing.

use crate::data::{Data, check_inputs};
use crate::kinematics::{forward_kinematics, forward_kinematics_velocity};
use crate::model::Model;

/// Kinetic energy ½ Σ vᵢ · (Iᵢ vᵢ) + ½ Σ armature q̇² = ½ q̇ᵀ M q̇, J: the bodies' and the
/// rotors' ([`Model::armature`]; as Pinocchio's `computeKineticEnergy`).
/// Runs forward kinematics on (`q`, `v`).
pub fn kinetic_energy(model: &Model, data: &mut Data, q: &[f64], v: &[f64]) -> f64 {
    check_inputs("kinetic_energy", model, data, Some(q), &[("v", v)]);
    forward_kinematics_velocity(model, data, q, v);
    let bodies = model
        .bodies()
        .map(|i| {
            let vi = &data.velocities[i];
            vi.dot(&model.inertias[i].mul_motion(vi))
        })
        .sum::<f64>();
    let rotors = model
        .armature
        .iter()
        .zip(v)
        .map(|(armature, v)| armature * v * v)
        .sum::<f64>();
    0.5 * (bodies + rotors)
}

/// Potential energy −Σ mᵢ g · cᵢ of the moving bodies in the model's gravity, J, with the
/// world origin as reference (cᵢ: centre of mass in world coordinates). Runs forward kinematics.
pub fn potential_energy(model: &Model, data: &mut Data, q: &[f64]) -> f64 {
    check_inputs("potential_energy", model, data, Some(q), &[]);
    forward_kinematics(model, data, q);
    -model
        .bodies()
        .map(|i| {
            let inertia = &model.inertias[i];
            let pose = &data.placements[i];
            // m c in world coordinates = R (m c_body) + m p
            let first_moment =
                pose.rotation * inertia.first_moment + pose.translation * inertia.mass;
            model.gravity.dot(&first_moment)
        })
        .sum::<f64>()
}
