//! The planar n-link arm in closed form, and the paper's minors (Eqs. 24–26) for the 3-link
//! arm of robots/planar3.urdf.
//!
//! With θ_{1..k} = θ₁ + … + θ_k, the tip is x = Σ l_k cos θ_{1..k}, y = Σ l_k sin θ_{1..k};
//! column j of the Jacobian is (−Σ_{k≥j} l_k sin θ_{1..k}, Σ_{k≥j} l_k cos θ_{1..k}) in
//! (x, y), 1 in ωz, 0 elsewhere; its derivative replaces (−sin, cos) by (−cos, −sin) · θ̇_{1..k}.

use faer::Mat;
use proptest::prelude::*;
use rbd_core::{Data, Model, forward_kinematics, forward_kinematics_velocity};
use rbd_jacobian::{
    AspectTracker, FullRowRankMinors, ReferenceFrame, Task, frame_id, frame_jacobian,
    frame_jacobian_time_derivative, manipulability, planar3_paper_minors,
};
use rbd_test_support::Rng;
use rbd_test_support::compare::mat_max_abs_diff;
use std::f64::consts::{FRAC_PI_2, PI};

const PLANAR3: &str = include_str!("../../../robots/planar3.urdf");
const THETA0: [f64; 3] = [PI, -FRAC_PI_2, 0.0];

/// A planar chain about z with links `lengths` along x and a fixed `tip` at the end.
fn planar_urdf(lengths: &[f64]) -> String {
    let mut s = String::from("<robot name=\"planar\">\n  <link name=\"link0\"/>\n");
    let mut offset = 0.0;
    for (k, l) in lengths.iter().enumerate() {
        s += &format!(
            "  <joint name=\"joint{0}\" type=\"continuous\"><parent link=\"link{k}\"/><child link=\"link{0}\"/><origin xyz=\"{offset} 0 0\"/><axis xyz=\"0 0 1\"/></joint>\n  <link name=\"link{0}\"><inertial><mass value=\"1\"/><inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.01\"/></inertial></link>\n",
            k + 1
        );
        offset = *l;
    }
    s += &format!(
        "  <joint name=\"tip_joint\" type=\"fixed\"><parent link=\"link{}\"/><child link=\"tip\"/><origin xyz=\"{offset} 0 0\"/></joint>\n  <link name=\"tip\"/>\n</robot>\n",
        lengths.len()
    );
    s
}

fn closed_form(lengths: &[f64], q: &[f64], v: &[f64]) -> (Mat<f64>, Mat<f64>) {
    let n = lengths.len();
    let mut j = Mat::<f64>::zeros(6, n);
    let mut dj = Mat::<f64>::zeros(6, n);
    let (mut angle, mut rate) = (0.0, 0.0);
    let mut terms = Vec::new();
    for k in 0..n {
        angle += q[k];
        rate += v[k];
        terms.push((lengths[k], angle, rate));
    }
    for c in 0..n {
        for &(l, a, w) in &terms[c..] {
            j[(0, c)] -= l * a.sin();
            j[(1, c)] += l * a.cos();
            dj[(0, c)] -= l * a.cos() * w;
            dj[(1, c)] -= l * a.sin() * w;
        }
        j[(5, c)] = 1.0;
    }
    (j, dj)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn planar_chain_matches_closed_form(seed in any::<u64>(), n in 1usize..=7) {
        let mut rng = Rng::new(seed);
        let lengths: Vec<f64> = (0..n).map(|_| rng.uniform(0.2, 2.0)).collect();
        let model = Model::from_urdf_str(&planar_urdf(&lengths)).unwrap();
        let frame = frame_id(&model, "tip").unwrap();
        let q: Vec<f64> = (0..n).map(|_| rng.uniform(-PI, PI)).collect();
        let v: Vec<f64> = (0..n).map(|_| rng.uniform(-2.0, 2.0)).collect();
        let mut data = Data::new(&model);
        forward_kinematics_velocity(&model, &mut data, &q, &v);
        let (j_ref, dj_ref) = closed_form(&lengths, &q, &v);
        let mut j = Mat::<f64>::zeros(6, n);
        let mut dj = Mat::<f64>::zeros(6, n);
        frame_jacobian(&model, &data, frame, ReferenceFrame::LocalWorldAligned, j.as_mut()).unwrap();
        frame_jacobian_time_derivative(&model, &data, frame, ReferenceFrame::LocalWorldAligned, dj.as_mut()).unwrap();
        let scale = 1.0 + lengths.iter().sum::<f64>() * 2.0 * n as f64;
        prop_assert!(mat_max_abs_diff(j.as_ref(), j_ref.as_ref()) <= 1e-13 * scale);
        prop_assert!(mat_max_abs_diff(dj.as_ref(), dj_ref.as_ref()) <= 1e-13 * scale);
    }

    /// Eqs. 24–26 with general link lengths, at random angles.
    #[test]
    fn paper_minor_formulas_hold(seed in any::<u64>()) {
        let mut rng = Rng::new(seed);
        let l: Vec<f64> = (0..3).map(|_| rng.uniform(0.2, 2.0)).collect();
        let q: Vec<f64> = (0..3).map(|_| rng.uniform(-PI, PI)).collect();
        let model = Model::from_urdf_str(&planar_urdf(&l)).unwrap();
        let mut data = Data::new(&model);
        forward_kinematics(&model, &mut data, &q);
        let mut task = Task::planar_position(&model, "tip").unwrap();
        let j = task.jacobian(&model, &data).unwrap();
        let (s2, s3, s23) = (q[1].sin(), q[2].sin(), (q[1] + q[2]).sin());
        let paper = [
            l[0] * l[1] * s2 + l[0] * l[2] * s23,  // Eq. 24: δ₁ = det[J¹ J²]
            l[1] * l[2] * s3,                      // Eq. 25: δ₂ = det[J² J³]
            -l[1] * l[2] * s3 - l[0] * l[2] * s23, // Eq. 26: δ₃ = det[J³ J¹]
        ];
        let mut cyclic = FullRowRankMinors::cyclic(2, 3).unwrap();
        let d = cyclic.compute(j).unwrap().to_vec();
        let helper = planar3_paper_minors(j).unwrap();
        for k in 0..3 {
            prop_assert!((d[k] - paper[k]).abs() < 1e-12, "δ{} = {} vs {}", k + 1, d[k], paper[k]);
            prop_assert!((helper[k] - paper[k]).abs() < 1e-12);
        }
        // lexicographic order lists det[J¹ J³] = −δ₃ second
        let mut lex = FullRowRankMinors::lexicographic(2, 3).unwrap();
        let e = lex.compute(j).unwrap();
        prop_assert!((e[0] - paper[0]).abs() < 1e-12);
        prop_assert!((e[1] + paper[2]).abs() < 1e-12);
        prop_assert!((e[2] - paper[1]).abs() < 1e-12);
        // Eq. 22
        let w = manipulability(j).unwrap();
        prop_assert!((w - paper.iter().map(|d| d * d).sum::<f64>().sqrt()).abs() < 1e-12);
    }
}

#[test]
fn paper_minors_at_theta0_are_minus2_0_1() {
    let model = Model::from_urdf_str(PLANAR3).unwrap();
    let mut data = Data::new(&model);
    forward_kinematics(&model, &mut data, &THETA0);
    let mut task = Task::planar_position(&model, "tip").unwrap();
    // the tip at θ₀: (−1, 0) + (0, 1) + (0, 1) → (−1, 2)
    let x = task.position(&model, &data).unwrap().to_vec();
    assert!(
        (x[0] + 1.0).abs() < 1e-15 && (x[1] - 2.0).abs() < 1e-15,
        "{x:?}"
    );
    let j = task.jacobian(&model, &data).unwrap();
    let mut cyclic = FullRowRankMinors::cyclic(2, 3).unwrap();
    let d = cyclic.compute(j).unwrap().to_vec();
    let expected = [-2.0, 0.0, 1.0];
    for k in 0..3 {
        assert!((d[k] - expected[k]).abs() < 1e-14, "δ = {d:?}");
    }
    assert_eq!(cyclic.columns(2), Some(&[2, 0][..]));
    let helper = planar3_paper_minors(j).unwrap();
    assert!(
        helper
            .iter()
            .zip(&expected)
            .all(|(a, b)| (a - b).abs() < 1e-14)
    );
    // lexicographic: det[J¹ J²], det[J¹ J³], det[J² J³] = (−2, −1, 0)
    let mut lex = FullRowRankMinors::lexicographic(2, 3).unwrap();
    let e = lex.compute(j).unwrap().to_vec();
    let expected = [-2.0, -1.0, 0.0];
    for k in 0..3 {
        assert!((e[k] - expected[k]).abs() < 1e-14, "lexicographic = {e:?}");
    }
    // w = √5 both ways
    let w = manipulability(j).unwrap();
    assert!((w - 5f64.sqrt()).abs() < 1e-14);
    assert!((lex.manipulability() - w).abs() < 1e-14);
    assert!((cyclic.manipulability() - w).abs() < 1e-14);
    // the start on the δ₂ = 0 boundary is not an aspect switch
    let mut tracker = AspectTracker::new(3, 1e-9).unwrap();
    assert_eq!(tracker.record(0.0, &d).unwrap(), 0);
}

/// Moving θ₃ through 0 from θ₀ changes the sign of δ₂ = s₃ only: one switch of minor 1.
#[test]
fn sweeping_theta3_through_zero_switches_delta2_once() {
    let model = Model::from_urdf_str(PLANAR3).unwrap();
    let mut data = Data::new(&model);
    let mut task = Task::planar_position(&model, "tip").unwrap();
    let mut minors = FullRowRankMinors::cyclic(2, 3).unwrap();
    let mut tracker = AspectTracker::new(3, 1e-9).unwrap();
    for step in 0..=200 {
        let t = step as f64 * 0.01;
        let q = [PI, -FRAC_PI_2, -0.3 + 0.3 * t]; // θ₃ from −0.3 to 0.3 rad
        forward_kinematics(&model, &mut data, &q);
        let j = task.jacobian(&model, &data).unwrap();
        tracker.record(t, minors.compute(j).unwrap()).unwrap();
    }
    let s = tracker.switches();
    assert_eq!(s.len(), 1, "{s:?}");
    assert_eq!(s[0].minor, 1);
    assert!(
        s[0].last_time_before < 1.0 && 1.0 <= s[0].time,
        "{:?}",
        s[0]
    );
}
