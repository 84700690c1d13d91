//! Cross-validation against Pinocchio 4.1 on real URDFs (tests/fixtures/*.json): τ, M, N, g,
//! ABA, kinetic energy and the end-effector placement, 20 random states per robot.

mod common;

use common::*;
use rbd_core::{
    Data, aba, crba, forward_kinematics, frame_placement, gravity_torque, kinetic_energy,
    nonlinear_effects, rnea,
};

/// Pinocchio's own consistency checks on these files reach ~1e-12 absolute; 1e-9 relative to
/// the size of each quantity is the agreement the project promises.
const REL: f64 = 1e-9;

#[test]
fn joint_order_and_mass_match_pinocchio() {
    for name in REFERENCES {
        let reference = load_reference(name);
        let model = reference_model(&reference);
        let names: Vec<&str> = model.joint_names().collect();
        assert_eq!(names, reference.joint_names, "{name}: joint order");
        assert!(
            (model.total_mass() - reference.total_mass).abs() < 1e-9 * reference.total_mass,
            "{name}: total mass {} vs {}",
            model.total_mass(),
            reference.total_mass
        );
    }
}

#[test]
fn dynamics_match_pinocchio() {
    for name in REFERENCES {
        let reference = load_reference(name);
        let model = reference_model(&reference);
        let mut data = Data::new(&model);
        let ee = model
            .frame_index(&reference.ee_frame)
            .expect("ee frame exists");
        assert_eq!(reference.samples.len(), 20, "{name}: samples");
        for (k, s) in reference.samples.iter().enumerate() {
            let at = |what: &str| format!("{name} sample {k}: {what}");
            assert_close(
                &at("rnea"),
                rnea(&model, &mut data, &s.q, &s.v, &s.a),
                &s.tau,
                REL,
            );
            assert_close(
                &at("nle"),
                nonlinear_effects(&model, &mut data, &s.q, &s.v),
                &s.nle,
                REL,
            );
            assert_close(
                &at("gravity"),
                gravity_torque(&model, &mut data, &s.q),
                &s.g,
                REL,
            );
            let m = mat_rows(crba(&model, &mut data, &s.q).as_ref());
            assert_close(&at("crba"), &m, &nested(&s.m), REL);
            assert_close(
                &at("aba"),
                aba(&model, &mut data, &s.q, &s.v, &s.tau_test).expect("M is SPD"),
                &s.ddq_aba,
                REL,
            );
            let ke = kinetic_energy(&model, &mut data, &s.q, &s.v);
            assert_close(&at("kinetic energy"), &[ke], &[s.kinetic_energy], REL);
            forward_kinematics(&model, &mut data, &s.q);
            let pose = frame_placement(&model, &data, ee);
            let rotation: Vec<f64> = (0..3)
                .flat_map(|i| (0..3).map(move |j| (i, j)))
                .map(|(i, j)| pose.rotation[(i, j)])
                .collect();
            assert_close(&at("ee rotation"), &rotation, &nested(&s.ee_rotation), REL);
            assert_close(
                &at("ee translation"),
                pose.translation.as_slice(),
                &s.ee_translation,
                REL,
            );
        }
    }
}

/// The floating-base and armature files also hold V(q) and `integrate(q, 0.01 v)`.
#[test]
fn potential_energy_and_integrate_match_pinocchio() {
    let mut checked = 0;
    for name in REFERENCES {
        let reference = load_reference(name);
        let model = reference_model(&reference);
        let mut data = Data::new(&model);
        for (k, s) in reference.samples.iter().enumerate() {
            let at = |what: &str| format!("{name} sample {k}: {what}");
            if let Some(pe) = s.potential_energy {
                let ours = rbd_core::potential_energy(&model, &mut data, &s.q);
                assert_close(&at("potential energy"), &[ours], &[pe], REL);
                checked += 1;
            }
            if let Some(q_next) = &s.q_next {
                let mut ours = vec![0.0; model.nq()];
                rbd_core::integrate(&model, &s.q, &s.v, 0.01, &mut ours);
                assert_close(&at("integrate"), &ours, q_next, REL);
                let mut dv = vec![0.0; model.nv()];
                rbd_core::difference(&model, &s.q, q_next, &mut dv);
                let expected: Vec<f64> = s.v.iter().map(|v| 0.01 * v).collect();
                assert_close(&at("difference"), &dv, &expected, REL);
            }
        }
    }
    assert_eq!(checked, 4 * 20, "four files carry potential energies");
}

/// The floating-base files are what they say: nq = nv + 1, the free flyer first.
#[test]
fn floating_base_models_have_pinocchio_layout() {
    for (name, nq, nv) in [
        ("solo12_floating.json", 19, 18),
        ("talos_floating.json", 39, 38),
    ] {
        let reference = load_reference(name);
        let model = reference_model(&reference);
        assert!(model.has_floating_base(), "{name}");
        assert_eq!((model.nq(), model.nv()), (nq, nv), "{name}");
        assert_eq!(model.joint_names().next(), Some("root_joint"));
        assert_eq!(reference.samples[0].q.len(), nq);
    }
}
