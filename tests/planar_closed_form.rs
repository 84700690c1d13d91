//! Closed-form dynamics of a planar n-link chain, derived by hand, against CRBA, RNEA and the
//! Coriolis matrix on random lengths, masses, centres of mass, inertias and states.
//!
//! Joint i turns about z; φₛ = θ₀ + … + θₛ is the absolute angle of link s and e(φ) = (cos φ,
//! sin φ). Link k has length lₖ, mass mₖ, centre of mass cₖ = rₖ e(αₖ) in its own frame and
//! inertia Iₖ about z at the centre of mass. The vector from joint i to the centre of mass of
//! link k ≥ i is a sum of terms ρ e(φₛ + α):
//!   pₖ − oᵢ = Σ_{s=i}^{k−1} lₛ e(φₛ) + rₖ e(φₖ + αₖ).
//! Since (z × a)·(z × b) = a·b in the plane,
//!   M_ij = Σ_{k ≥ max(i,j)} [ mₖ (pₖ − oᵢ)·(pₖ − oⱼ) + Iₖ ],
//! each product of two terms being ρ ρ' cos(φₛ − φₜ + α − α'), whose derivative in θ_q is
//! −ρ ρ' sin(·) ([t < q ≤ s] − [s < q ≤ t]). Then C_ij = Σₖ Γ_ijk q̇ₖ with the Christoffel
//! symbols Γ_ijk = ½ (∂M_ij/∂q_k + ∂M_ik/∂q_j − ∂M_jk/∂q_i), and with in-plane gravity g⃗,
//!   gᵢ = −Σ_{k ≥ i} mₖ g⃗ · (z × (pₖ − oᵢ)).

mod common;

use std::fmt::Write;

use common::assert_close;
use proptest::prelude::*;
use rbd_core::{Data, Model, coriolis_matrix, crba, gravity_torque, rnea};

#[derive(Clone, Debug)]
struct Link {
    length: f64,
    mass: f64,
    com: [f64; 2],
    izz: f64,
}

/// ρ e(φₛ + α) as (ρ, α, s).
type Term = (f64, f64, usize);

fn terms(links: &[Link], i: usize, k: usize) -> Vec<Term> {
    let mut t: Vec<Term> = (i..k).map(|s| (links[s].length, 0.0, s)).collect();
    let [cx, cy] = links[k].com;
    t.push((cx.hypot(cy), cy.atan2(cx), k));
    t
}

fn phi(theta: &[f64], s: usize) -> f64 {
    theta[..=s].iter().sum()
}

/// ∂(φₛ − φₜ)/∂θ_q.
fn dphi(s: usize, t: usize, q: usize) -> f64 {
    if t < q && q <= s {
        1.0
    } else if s < q && q <= t {
        -1.0
    } else {
        0.0
    }
}

/// M(θ) and ∂M/∂θ_q for every q.
fn closed_form_mass(links: &[Link], theta: &[f64]) -> (Vec<Vec<f64>>, Vec<Vec<Vec<f64>>>) {
    let n = links.len();
    let mut m = vec![vec![0.0; n]; n];
    let mut dm = vec![vec![vec![0.0; n]; n]; n];
    for i in 0..n {
        for j in 0..n {
            for k in i.max(j)..n {
                m[i][j] += links[k].izz;
                for &(ra, aa, sa) in &terms(links, i, k) {
                    for &(rb, ab, sb) in &terms(links, j, k) {
                        let angle = phi(theta, sa) - phi(theta, sb) + aa - ab;
                        let w = links[k].mass * ra * rb;
                        m[i][j] += w * angle.cos();
                        for (q, dm_q) in dm.iter_mut().enumerate() {
                            dm_q[i][j] -= w * angle.sin() * dphi(sa, sb, q);
                        }
                    }
                }
            }
        }
    }
    (m, dm)
}

fn closed_form_coriolis(links: &[Link], theta: &[f64], dtheta: &[f64]) -> Vec<Vec<f64>> {
    let n = links.len();
    let (_, dm) = closed_form_mass(links, theta);
    let mut c = vec![vec![0.0; n]; n];
    for i in 0..n {
        for j in 0..n {
            for k in 0..n {
                let gamma = 0.5 * (dm[k][i][j] + dm[j][i][k] - dm[i][j][k]);
                c[i][j] += gamma * dtheta[k];
            }
        }
    }
    c
}

fn closed_form_gravity(links: &[Link], theta: &[f64], g: [f64; 2]) -> Vec<f64> {
    let n = links.len();
    (0..n)
        .map(|i| {
            (i..n)
                .map(|k| {
                    let (mut x, mut y) = (0.0, 0.0);
                    for (rho, alpha, s) in terms(links, i, k) {
                        let a = phi(theta, s) + alpha;
                        x += rho * a.cos();
                        y += rho * a.sin();
                    }
                    // z × (x, y) = (−y, x)
                    -links[k].mass * (g[0] * -y + g[1] * x)
                })
                .sum()
        })
        .collect()
}

fn urdf(links: &[Link]) -> String {
    let mut s = String::from("<robot name=\"planar\"><link name=\"base\"/>");
    let mut offset = 0.0;
    for (k, l) in links.iter().enumerate() {
        let [cx, cy] = l.com;
        let _ = write!(
            s,
            "<joint name=\"j{k}\" type=\"continuous\"><parent link=\"{}\"/><child link=\"l{k}\"/>\
             <origin xyz=\"{offset} 0 0\"/><axis xyz=\"0 0 1\"/></joint>\
             <link name=\"l{k}\"><inertial><origin xyz=\"{cx} {cy} 0\"/><mass value=\"{}\"/>\
             <inertia ixx=\"{}\" ixy=\"0\" ixz=\"0\" iyy=\"{}\" iyz=\"0\" izz=\"{}\"/></inertial></link>",
            if k == 0 {
                "base".to_owned()
            } else {
                format!("l{}", k - 1)
            },
            l.mass,
            l.izz,
            l.izz,
            l.izz,
        );
        offset = l.length;
    }
    s.push_str("</robot>");
    s
}

fn links() -> impl Strategy<Value = Vec<Link>> {
    prop::collection::vec(
        (
            0.2..2.0f64,
            0.5..20.0f64,
            -1.0..1.0f64,
            -0.3..0.3f64,
            0.01..2.0f64,
        ),
        1..7,
    )
    .prop_map(|v| {
        v.into_iter()
            .map(|(length, mass, cx, cy, izz)| Link {
                length,
                mass,
                com: [cx * length, cy],
                izz,
            })
            .collect()
    })
}

fn rows(m: faer::MatRef<'_, f64>) -> Vec<f64> {
    common::mat_rows(m)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn planar_chain_matches_closed_form(
        links in links(),
        state in prop::collection::vec(-3.0..3.0f64, 18),
        g in (-10.0..10.0f64, -10.0..10.0f64),
    ) {
        let n = links.len();
        let (theta, rest) = state.split_at(n);
        let (dtheta, rest) = rest.split_at(n);
        let ddtheta = &rest[..n];
        let mut model = Model::from_urdf_str(&urdf(&links)).unwrap();
        model.set_gravity(nalgebra::Vector3::new(g.0, g.1, 0.0));
        let mut data = Data::new(&model);

        let (m, _) = closed_form_mass(&links, theta);
        let c = closed_form_coriolis(&links, theta, dtheta);
        let gq = closed_form_gravity(&links, theta, [g.0, g.1]);
        let tau: Vec<f64> = (0..n)
            .map(|i| (0..n).map(|j| m[i][j] * ddtheta[j] + c[i][j] * dtheta[j]).sum::<f64>() + gq[i])
            .collect();
        let flat = |x: &Vec<Vec<f64>>| x.iter().flatten().copied().collect::<Vec<_>>();

        assert_close("M", &rows(crba(&model, &mut data, theta).as_ref()), &flat(&m), 1e-12);
        assert_close("g", gravity_torque(&model, &mut data, theta), &gq, 1e-12);
        assert_close("tau", rnea(&model, &mut data, theta, dtheta, ddtheta), &tau, 1e-12);
        // Our C is the Christoffel-symbol one (Echeandia & Wensing), not just any C with C q̇ = N − g.
        assert_close("C", &rows(coriolis_matrix(&model, &mut data, theta, dtheta).as_ref()), &flat(&c), 1e-12);
    }
}

#[test]
fn paper_arm_mass_matrix_at_start() {
    // θ₀ = (180°, −90°, 0°), three 10 kg unit rods: M by hand.
    let model = Model::from_urdf_file(common::robot_path("planar3.urdf")).unwrap();
    let mut data = Data::new(&model);
    let pi = std::f64::consts::PI;
    let m = rows(crba(&model, &mut data, &[pi, -pi / 2.0, 0.0]).as_ref());
    // Three uniform unit rods of mass m (I = m/12 at the centre, m/3 about an end):
    //   M11 = 4m + m (3 c2 + c3 + c23)      M12 = m (5/3 + 3/2 c2 + c3 + 1/2 c23)
    //   M22 = m (5/3 + c3)                  M13 = m (1/3 + 1/2 c3 + 1/2 c23)
    //   M33 = m/3                           M23 = m (1/3 + 1/2 c3)
    let mm = 10.0;
    let (c2, c3, c23) = (0.0, 1.0, 0.0); // θ2 = −90°, θ3 = 0
    let m11 = 4.0 * mm + mm * (3.0 * c2 + c3 + c23);
    let m12 = mm * (5.0 / 3.0 + 1.5 * c2 + c3 + 0.5 * c23);
    let m13 = mm * (1.0 / 3.0 + 0.5 * c3 + 0.5 * c23);
    let m22 = mm * (5.0 / 3.0 + c3);
    let m23 = mm * (1.0 / 3.0 + 0.5 * c3);
    let m33 = mm / 3.0;
    let want = [m11, m12, m13, m12, m22, m23, m13, m23, m33];
    assert_close("M(θ₀)", &m, &want, 1e-12);
}
