//! Random robots as URDF text, for property tests on arbitrary chains and trees.

use std::fmt::Write;

use proptest::prelude::*;

/// One random link and the joint that attaches it.
#[derive(Clone, Debug)]
pub struct RandomLink {
    /// Index of the parent link (0 = base), always below this link's own index.
    pub parent: usize,
    /// 0, 1: revolute; 2: continuous; 3: prismatic; 4: fixed.
    pub kind: u8,
    pub axis: [f64; 3],
    pub xyz: [f64; 3],
    pub rpy: [f64; 3],
    pub mass: f64,
    pub com: [f64; 3],
    pub com_rpy: [f64; 3],
    /// Principal moments at the centre of mass (kg·m²), meeting the triangle inequality.
    pub moments: [f64; 3],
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
            0u8..5,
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
                    kind,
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
        if out.iter().all(|l| l.kind == 4) {
            out[0].kind = 0;
        }
        out
    })
}

/// URDF text for `links`: base link `l0`, link `k + 1` attached by joint `j{k+1}`.
pub fn urdf(links: &[RandomLink]) -> String {
    let mut s = String::from("<robot name=\"random\">\n<link name=\"l0\"/>\n");
    let f = |v: [f64; 3]| format!("{} {} {}", v[0], v[1], v[2]);
    for (k, l) in links.iter().enumerate() {
        let k = k + 1;
        let kind = ["revolute", "revolute", "continuous", "prismatic", "fixed"][l.kind as usize];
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
