//! Random robots as URDF text, for property tests on arbitrary chains and trees: one
//! description ([`RandomLink`]), one writer ([`urdf`]), drawn either by proptest
//! ([`random_links`], [`model_and_state`]) or from a seed ([`seeded_robot`]).

use std::fmt::Write;

use proptest::prelude::*;

use crate::Rng;

/// The joint that attaches a [`RandomLink`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RandomJoint {
    /// `revolute`, limits ±3 rad.
    Revolute,
    /// `continuous`.
    Continuous,
    /// `prismatic`, limits ±3 m.
    Prismatic,
    /// `fixed` (merged into its parent by the model build).
    Fixed,
    /// `planar` (3 DOF in the joint frame's x-y plane; the axis is ignored).
    Planar,
    /// `floating` (a 6-DOF free flyer below its parent link).
    Floating,
}

impl RandomJoint {
    /// The URDF `type` attribute.
    pub fn urdf_name(self) -> &'static str {
        match self {
            RandomJoint::Revolute => "revolute",
            RandomJoint::Continuous => "continuous",
            RandomJoint::Prismatic => "prismatic",
            RandomJoint::Fixed => "fixed",
            RandomJoint::Planar => "planar",
            RandomJoint::Floating => "floating",
        }
    }

    /// A movable kind from `k` in 0..4: revolute twice as often as each other kind.
    fn movable(k: usize) -> Self {
        [
            RandomJoint::Revolute,
            RandomJoint::Revolute,
            RandomJoint::Continuous,
            RandomJoint::Prismatic,
        ][k % 4]
    }
}

/// One random link and the joint that attaches it.
#[derive(Clone, Debug)]
pub struct RandomLink {
    /// Index of the parent link (0 = base), always below this link's own index.
    pub parent: usize,
    /// The joint's kind.
    pub joint: RandomJoint,
    /// Joint axis in the joint frame (not necessarily unit; the reader normalises it).
    pub axis: [f64; 3],
    /// Joint origin in the parent link frame, m.
    pub xyz: [f64; 3],
    /// Joint origin rotation (roll, pitch, yaw), rad.
    pub rpy: [f64; 3],
    /// Link mass, kg.
    pub mass: f64,
    /// Centre of mass in the link frame, m.
    pub com: [f64; 3],
    /// Rotation of the principal axes of inertia (roll, pitch, yaw), rad.
    pub com_rpy: [f64; 3],
    /// Principal moments at the centre of mass (kg·m²), meeting the triangle inequality.
    pub moments: [f64; 3],
}

impl RandomLink {
    /// Whether the joint carries a degree of freedom.
    pub fn is_movable(&self) -> bool {
        self.joint != RandomJoint::Fixed
    }
}

fn vec3(range: f64) -> impl Strategy<Value = [f64; 3]> {
    [-range..range, -range..range, -range..range]
}

/// A random robot of `links` links: a chain when `tree` is false, otherwise each link hangs
/// from a random earlier link. Every link has mass; at least one joint moves.
pub fn random_links(
    links: std::ops::Range<usize>,
    tree: bool,
) -> impl Strategy<Value = Vec<RandomLink>> {
    prop::collection::vec(
        (
            0.0..1.0f64,
            0usize..5,
            vec3(1.0).prop_filter("axis not too short", |a| {
                a.iter().map(|x| x * x).sum::<f64>() > 0.05
            }),
            vec3(0.5),
            vec3(std::f64::consts::PI),
            0.2..5.0f64,
            vec3(0.3),
            vec3(std::f64::consts::PI),
            (0.01..0.5f64, 0.01..0.5f64, 0.3..1.0f64),
        ),
        links,
    )
    .prop_map(move |raw| {
        let mut out: Vec<RandomLink> = raw
            .into_iter()
            .enumerate()
            .map(
                |(k, (p, kind, axis, xyz, rpy, mass, com, com_rpy, (a, b, c)))| RandomLink {
                    parent: if tree {
                        (p * (k + 1) as f64) as usize
                    } else {
                        k
                    },
                    joint: if kind == 4 {
                        RandomJoint::Fixed
                    } else {
                        RandomJoint::movable(kind)
                    },
                    axis,
                    xyz,
                    rpy,
                    mass,
                    com,
                    com_rpy,
                    moments: [a, b, (a + b) * c],
                },
            )
            .collect();
        if out.iter().all(|l| !l.is_movable()) {
            out[0].joint = RandomJoint::Revolute;
        }
        out
    })
}

/// `movable` movable joints with up to 3 fixed joints scattered among them, drawn from `seed`:
/// a chain, or (`tree`) each link hanging from a random earlier link. The same seed gives the
/// same robot on every machine.
pub fn seeded_robot(seed: u64, movable: usize, tree: bool) -> Vec<RandomLink> {
    let mut rng = Rng::new(seed);
    let fixed = rng.below(4);
    let total = movable + fixed;
    let mut is_fixed = vec![false; total];
    let mut placed = 0;
    while placed < fixed {
        let k = rng.below(total);
        if !is_fixed[k] {
            is_fixed[k] = true;
            placed += 1;
        }
    }
    let mut links = Vec::with_capacity(total);
    for (k, &fixed_joint) in is_fixed.iter().enumerate() {
        let parent = if tree { rng.below(k + 1) } else { k };
        let joint = if fixed_joint {
            RandomJoint::Fixed
        } else {
            RandomJoint::movable(rng.below(4))
        };
        let mut axis = rng.vec3(-1.0, 1.0);
        let norm = axis.iter().map(|a| a * a).sum::<f64>().sqrt().max(1e-3);
        axis.iter_mut().for_each(|a| *a /= norm);
        let (a, b) = (rng.uniform(0.01, 0.2), rng.uniform(0.01, 0.2));
        let c = rng.uniform((a - b).abs() + 0.001, a + b);
        links.push(RandomLink {
            parent,
            joint,
            axis,
            xyz: rng.vec3(-0.6, 0.6),
            rpy: rng.vec3(-3.0, 3.0),
            mass: rng.uniform(0.2, 3.0),
            com: rng.vec3(-0.3, 0.3),
            com_rpy: rng.vec3(-3.0, 3.0),
            moments: [a, b, c],
        });
    }
    links
}

/// URDF text for `links`: base link `l0` (massless), link `k + 1` attached by joint `j{k+1}`.
pub fn urdf(links: &[RandomLink]) -> String {
    let mut s = String::from("<robot name=\"random\">\n<link name=\"l0\"/>\n");
    let f = |v: [f64; 3]| format!("{} {} {}", v[0], v[1], v[2]);
    for (k, l) in links.iter().enumerate() {
        let k = k + 1;
        let kind = l.joint.urdf_name();
        let [ixx, iyy, izz] = l.moments;
        let _ = write!(
            s,
            "<link name=\"l{k}\"><inertial><origin xyz=\"{}\" rpy=\"{}\"/><mass value=\"{}\"/>\
             <inertia ixx=\"{ixx}\" ixy=\"0\" ixz=\"0\" iyy=\"{iyy}\" iyz=\"0\" izz=\"{izz}\"/></inertial></link>\n\
             <joint name=\"j{k}\" type=\"{kind}\"><parent link=\"l{}\"/><child link=\"l{k}\"/>\
             <origin xyz=\"{}\" rpy=\"{}\"/><axis xyz=\"{}\"/>\
             <limit lower=\"-3\" upper=\"3\" effort=\"100\" velocity=\"10\"/></joint>\n",
            f(l.com),
            f(l.com_rpy),
            l.mass,
            l.parent,
            f(l.xyz),
            f(l.rpy),
            f(l.axis),
        );
    }
    s.push_str("</robot>\n");
    s
}

/// A random model (chain or tree) with a random state (q, v, a) in [−2, 2].
pub fn model_and_state(
    links: std::ops::Range<usize>,
    tree: bool,
) -> impl Strategy<Value = (rbd_core::Model, Vec<f64>, Vec<f64>, Vec<f64>)> {
    random_links(links, tree).prop_flat_map(|links| {
        let model = rbd_core::Model::from_urdf_str(&urdf(&links)).expect("generated URDF loads");
        let n = model.nv();
        let state = prop::collection::vec(-2.0..2.0f64, n);
        (Just(model), state.clone(), state.clone(), state)
    })
}

/// A random model (chain or tree) mixing every joint kind — revolute, continuous, prismatic,
/// fixed, planar and floating joints anywhere — with a random state: one-coordinate joints and
/// planar positions in [−2, 2], each planar angle's (cos θ, sin θ) and each free flyer's
/// quaternion drawn in the square (cube) and normalised, v and a in [−2, 2]. At least one
/// joint has several coordinates.
pub fn mixed_model_and_state(
    links: std::ops::Range<usize>,
    tree: bool,
) -> impl Strategy<Value = (rbd_core::Model, Vec<f64>, Vec<f64>, Vec<f64>)> {
    let kinds = prop::collection::vec(0usize..6, links.end);
    (random_links(links, tree), kinds).prop_flat_map(|(mut links, kinds)| {
        // a quarter of the joints planar, a quarter floating, the first always one or the other
        for (k, (link, kind)) in links.iter_mut().zip(kinds).enumerate() {
            match kind {
                0 => link.joint = RandomJoint::Planar,
                1 => link.joint = RandomJoint::Floating,
                _ if k == 0 => link.joint = RandomJoint::Planar,
                _ => {}
            }
        }
        let model = rbd_core::Model::from_urdf_str(&urdf(&links)).expect("generated URDF loads");
        let (nq, nv) = (model.nq(), model.nv());
        let shape = model.clone();
        let q = prop::collection::vec(-2.0..2.0f64, nq)
            .prop_map(move |q| valid_configuration(&shape, q));
        let state = prop::collection::vec(-2.0..2.0f64, nv);
        (Just(model), q, state.clone(), state)
    })
}

/// `q` (length nq, entries in [−2, 2]) made a configuration of `model`: each free flyer's
/// quaternion and each planar joint's `(cos θ, sin θ)` moved away from zero and normalised.
pub fn valid_configuration(model: &rbd_core::Model, mut q: Vec<f64>) -> Vec<f64> {
    for body in model.bodies() {
        let start = model.idx_q(body);
        let Some((unit, _)) = model.joint_kind(body).unit_coordinates() else {
            continue;
        };
        let rotation = start + unit.start..start + unit.end;
        let last = rotation.end - 1;
        q[last] = if q[last] >= 0.0 {
            q[last] + 0.5
        } else {
            q[last] - 0.5
        };
        let norm = q[rotation.clone()]
            .iter()
            .map(|x| x * x)
            .sum::<f64>()
            .sqrt();
        q[rotation].iter_mut().for_each(|x| *x /= norm);
    }
    q
}

/// Random joint positions within ±3.1 rad (±1 m for prismatic joints) and velocities in
/// [−2, 2] for `model`.
pub fn random_state(model: &rbd_core::Model, rng: &mut Rng) -> (Vec<f64>, Vec<f64>) {
    let q = model
        .joints()
        .iter()
        .map(|j| match j.kind {
            rbd_core::JointKind::Prismatic => rng.uniform(-1.0, 1.0),
            _ => rng.uniform(-3.1, 3.1),
        })
        .collect();
    let v = (0..model.nv()).map(|_| rng.uniform(-2.0, 2.0)).collect();
    (q, v)
}

/// A random model (chain or tree) on a floating base ([`rbd_core::LoadOptions::floating_base`])
/// with a random state: the base anywhere in [−2, 2]³ m with a random orientation (a unit
/// quaternion), joints, v and a in [−2, 2]. The base link gets a mass of 3 kg with an inertia
/// off its origin (a free body of point masses alone could not turn about their line).
pub fn floating_model_and_state(
    links: std::ops::Range<usize>,
    tree: bool,
) -> impl Strategy<Value = (rbd_core::Model, Vec<f64>, Vec<f64>, Vec<f64>)> {
    random_links(links, tree).prop_flat_map(|links| {
        let options = rbd_core::LoadOptions::default().with_floating_base(true);
        let text = urdf(&links).replacen(
            "<link name=\"l0\"/>",
            "<link name=\"l0\"><inertial><origin xyz=\"0.1 -0.05 0.02\" rpy=\"0.3 0.1 -0.2\"/>\
             <mass value=\"3\"/><inertia ixx=\"0.04\" ixy=\"0\" ixz=\"0\" iyy=\"0.03\" iyz=\"0\" \
             izz=\"0.05\"/></inertial></link>",
            1,
        );
        let model = rbd_core::Model::from_urdf_str_with(&text, options).expect("URDF loads");
        let (nq, nv) = (model.nq(), model.nv());
        let q = prop::collection::vec(-2.0..2.0f64, nq).prop_map(|mut q| {
            // a quaternion drawn in the 4-cube, kept away from zero, then normalised
            q[6] = if q[6] >= 0.0 { q[6] + 0.5 } else { q[6] - 0.5 };
            let norm = q[3..7].iter().map(|x| x * x).sum::<f64>().sqrt();
            q[3..7].iter_mut().for_each(|x| *x /= norm);
            q
        });
        let state = prop::collection::vec(-2.0..2.0f64, nv);
        (Just(model), q, state.clone(), state)
    })
}
