//! Mutation fuzzing of the URDF loader: valid URDFs from `robots/` are mutated (elements and
//! attributes dropped, duplicated and swapped, numbers perturbed or replaced by NaN, ∞, huge or
//! garbage text, names exchanged, markup characters inserted, the text truncated). Loading must
//! never panic; it either fails with an error or yields a model whose dynamics are finite and
//! consistent: CRBA gives a symmetric M, and when M is positive definite
//! `rnea(q, v, a) = M a + nonlinear_effects(q, v)` and `aba(q, v, rnea(q, v, a)) = a`.
//! Each mutant is also read by `urdf_rs::read_from_string`, the oracle of the loader's reader
//! (`common::oracle::compare`): both read the same values, both refuse, or they differ in one of
//! the named ways of `tests/urdf_oracle.rs` and docs/urdf-support.md.
//!
//! `URDF_FUZZ_SCALE=30` runs 30 times as many cases; `FUZZ_DEBUG=1` prints every error message
//! and how many mutants loaded.

mod common;

use std::sync::atomic::{AtomicU32, Ordering};

use proptest::prelude::*;
use proptest::test_runner::{Config, TestCaseError, TestRunner};
use rbd_core::faer::Mat;
use rbd_core::nalgebra::{DMatrix, SymmetricEigen};
use rbd_core::{Data, Model, aba, cholesky, crba, nonlinear_effects, rnea};

use common::oracle::{Verdict, compare};

const SEEDS: [(&str, &str); 3] = [
    ("planar3", include_str!("../robots/planar3.urdf")),
    ("panda_arm", include_str!("../robots/panda_arm.urdf")),
    ("ur5", include_str!("../robots/ur5.urdf")),
];

/// Spans `(start, end)` of every element, from its `<` to the end of its end tag (or of its
/// self-closing tag). Comments and the XML declaration are not elements.
fn element_spans(text: &str) -> Vec<(usize, usize)> {
    let bytes = text.as_bytes();
    let mut spans = Vec::new();
    let mut open: Vec<usize> = Vec::new();
    let mut i = 0;
    while let Some(p) = text[i..].find('<') {
        let start = i + p;
        let Some(q) = text[start..].find('>') else {
            break;
        };
        let end = start + q + 1;
        match bytes.get(start + 1) {
            Some(b'?' | b'!') => {}
            Some(b'/') => {
                if let Some(s) = open.pop() {
                    spans.push((s, end));
                }
            }
            _ if bytes[end - 2] == b'/' => spans.push((start, end)),
            _ => open.push(start),
        }
        i = end;
    }
    spans
}

/// Spans of every `name="value"` attribute, and of its value alone.
fn attribute_spans(text: &str) -> Vec<((usize, usize), (usize, usize))> {
    let mut spans = Vec::new();
    let mut i = 0;
    while let Some(p) = text[i..].find("=\"") {
        let eq = i + p;
        let name_start = text[..eq]
            .rfind(|c: char| c.is_whitespace() || c == '<')
            .map_or(0, |s| s + 1);
        let value_start = eq + 2;
        let Some(len) = text[value_start..].find('"') else {
            break;
        };
        let value_end = value_start + len;
        spans.push(((name_start, value_end + 1), (value_start, value_end)));
        i = value_end + 1;
    }
    spans
}

fn pick<T: Copy>(items: &[T], selector: u32) -> Option<T> {
    (!items.is_empty()).then(|| items[selector as usize % items.len()])
}

/// Replacements for a number.
const NUMBER_REPLACEMENTS: [&str; 16] = [
    "nan", "inf", "-inf", "1e999", "1e308", "-1e300", "1e-320", "0", "-0", "abc", "", "0x10",
    "1,5", "1e", "--1", "1e9",
];
/// Markup inserted at random places.
const GARBAGE: [&str; 14] = [
    "<", ">", "\"", "&", "&bogus;", "<?", "?>", "<!--", "-->", "]]>", "</robot>", "<a>", "\0", "é",
];

/// Applies one mutation chosen by `op` (number perturbations, which most often still load,
/// weigh most), with `a`, `b`, `c` choosing where and how.
fn mutate(text: &str, op: u8, a: u32, b: u32, c: u32) -> String {
    let mut s = text.to_owned();
    let elements = element_spans(text);
    let attributes = attribute_spans(text);
    match op % 16 {
        // drop an element
        0 => {
            if let Some((x, y)) = pick(&elements, a) {
                s.replace_range(x..y, "");
            }
        }
        // duplicate an element
        1 => {
            if let Some((x, y)) = pick(&elements, a) {
                s.insert_str(y, &text[x..y]);
            }
        }
        // swap two elements that do not overlap
        2 => {
            if let (Some(e1), Some(e2)) = (pick(&elements, a), pick(&elements, b)) {
                let (first, second) = if e1.0 < e2.0 { (e1, e2) } else { (e2, e1) };
                if first.1 <= second.0 {
                    s = format!(
                        "{}{}{}{}{}",
                        &text[..first.0],
                        &text[second.0..second.1],
                        &text[first.1..second.0],
                        &text[first.0..first.1],
                        &text[second.1..]
                    );
                }
            }
        }
        // drop an attribute
        3 => {
            if let Some(((x, y), _)) = pick(&attributes, a) {
                s.replace_range(x..y, "");
            }
        }
        // duplicate an attribute within its tag
        4 => {
            if let Some(((x, y), _)) = pick(&attributes, a) {
                s.insert_str(y, &format!(" {}", &text[x..y]));
            }
        }
        // swap the values of two attributes
        5 => {
            if let (Some((_, v1)), Some((_, v2))) = (pick(&attributes, a), pick(&attributes, b)) {
                let (first, second) = if v1.0 < v2.0 { (v1, v2) } else { (v2, v1) };
                if first.1 <= second.0 {
                    s = format!(
                        "{}{}{}{}{}",
                        &text[..first.0],
                        &text[second.0..second.1],
                        &text[first.1..second.0],
                        &text[first.0..first.1],
                        &text[second.1..]
                    );
                }
            }
        }
        // perturb one number: scale, negate or replace
        6..=11 => {
            let numeric: Vec<_> = attributes
                .iter()
                .map(|&(_, v)| v)
                .filter(|&(x, y)| {
                    let value = &text[x..y];
                    !value.is_empty() && value.split_whitespace().all(|w| w.parse::<f64>().is_ok())
                })
                .collect();
            if let Some((x, y)) = pick(&numeric, a) {
                let words: Vec<&str> = text[x..y].split_whitespace().collect();
                let k = b as usize % words.len().max(1);
                let replaced: Vec<String> = words
                    .iter()
                    .enumerate()
                    .map(|(i, w)| {
                        if i != k {
                            return (*w).to_owned();
                        }
                        let value: f64 = w.parse().unwrap_or(0.0);
                        match c % 6 {
                            0 => format!("{}", -value),
                            1 => format!(
                                "{}",
                                value * [1e-6, 0.5, 2.0, 1e3, 1e6, 1e12][c as usize / 6 % 6]
                            ),
                            2 => format!("{}", value + 1.0),
                            _ => NUMBER_REPLACEMENTS[c as usize / 6 % NUMBER_REPLACEMENTS.len()]
                                .to_owned(),
                        }
                    })
                    .collect();
                s.replace_range(x..y, &replaced.join(" "));
            }
        }
        // give a link or joint the name of another one
        12 => {
            let names: Vec<_> = attributes
                .iter()
                .filter(|((x, _), _)| {
                    text[*x..].starts_with("name=") || text[*x..].starts_with("link=")
                })
                .map(|&(_, v)| v)
                .collect();
            if let (Some((x, y)), Some((p, q))) = (pick(&names, a), pick(&names, b)) {
                s.replace_range(x..y, &text[p..q]);
            }
        }
        // insert markup characters
        13 => {
            let mut at = a as usize % (text.len() + 1);
            while !s.is_char_boundary(at) {
                at -= 1;
            }
            s.insert_str(at, GARBAGE[b as usize % GARBAGE.len()]);
        }
        // truncate
        _ => {
            let mut at = a as usize % (text.len() + 1);
            while !s.is_char_boundary(at) {
                at -= 1;
            }
            s.truncate(at);
        }
    }
    s
}

fn max_abs(x: &[f64]) -> f64 {
    x.iter().fold(0.0, |m, v| m.max(v.abs()))
}

/// An upper bound on the size of the terms RNEA and CRBA add up, N·m: every body's inertia
/// moved out to the farthest any body can be from the base (the sum of all joint offsets plus
/// its own centre of mass), times the accelerations at play (a, v², gravity over that reach).
fn intermediate_size(model: &Model, v_max: f64, a_max: f64) -> f64 {
    let reach: f64 = model
        .bodies()
        .map(|i| model.joint_placement(i).translation.norm())
        .sum();
    model
        .bodies()
        .map(|i| {
            let inertia = model.inertia(i);
            let com = if inertia.mass > 0.0 {
                inertia.first_moment.norm() / inertia.mass
            } else {
                0.0
            };
            let r = reach + com;
            let moment = inertia.rotational.trace() + inertia.mass * r * r;
            moment * (a_max + v_max * v_max) + inertia.mass * model.gravity().norm() * r
        })
        .sum()
}

/// How far [`check_dynamics`] got.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Checked {
    /// No DOF.
    Nothing,
    /// M symmetric; M not positive definite.
    Symmetry,
    /// And RNEA = M a + N; M too ill-conditioned for the ABA bound.
    Rnea,
    /// And ABA inverts RNEA.
    All,
}

/// The dynamics identities on a model that loaded, at the state built from `state`.
fn check_dynamics(model: &Model, state: &[(f64, f64, f64)]) -> Result<Checked, TestCaseError> {
    let n = model.nv();
    if n == 0 {
        return Ok(Checked::Nothing);
    }
    let q: Vec<f64> = (0..n).map(|i| state[i % state.len()].0).collect();
    let v: Vec<f64> = (0..n).map(|i| state[i % state.len()].1).collect();
    let a: Vec<f64> = (0..n).map(|i| state[i % state.len()].2).collect();
    let mut data = Data::new(model);

    let m = crba(model, &mut data, &q).clone();
    let m_max = (0..n)
        .flat_map(|i| (0..n).map(move |j| (i, j)))
        .fold(0.0f64, |acc, (i, j)| acc.max(m[(i, j)].abs()));
    prop_assert!(m_max.is_finite(), "M not finite");
    for i in 0..n {
        for j in 0..i {
            prop_assert!(
                (m[(i, j)] - m[(j, i)]).abs() <= 1e-12 * m_max,
                "M not symmetric at ({i}, {j}): {} vs {}",
                m[(i, j)],
                m[(j, i)]
            );
        }
    }
    let mut l = Mat::zeros(n, n);
    if cholesky::factor(m.as_ref(), &mut l).is_err() {
        // A massless or mass-on-the-axis body: M is singular, only symmetry is asserted.
        return Ok(Checked::Symmetry);
    }

    // RNEA against CRBA: τ = M a + N. Both sum the same products, so the tolerance is relative
    // to the size of those products, whatever the conditioning of M: the results (`scale`) and
    // the intermediate terms (`budget`), which for a body of mass m at distance d from a joint
    // are of size m d² even where they cancel (an offset along a joint axis).
    let nle = nonlinear_effects(model, &mut data, &q, &v).to_vec();
    let tau = rnea(model, &mut data, &q, &v, &a).to_vec();
    prop_assert!(
        tau.iter().chain(&nle).all(|x| x.is_finite()),
        "τ or N not finite"
    );
    let ma: Vec<f64> = (0..n)
        .map(|i| (0..n).map(|j| m[(i, j)] * a[j]).sum())
        .collect();
    let scale = m_max * max_abs(&a) * n as f64 + max_abs(&nle) + max_abs(&tau);
    let budget = intermediate_size(model, max_abs(&v), max_abs(&a));
    let tolerance = 1e-9 * scale + 1e-12 * n as f64 * budget;
    for i in 0..n {
        let error = (tau[i] - ma[i] - nle[i]).abs();
        prop_assert!(
            error <= tolerance,
            "rnea ≠ M a + N at joint {i}: {} vs {} (tolerance {tolerance:e})",
            tau[i],
            ma[i] + nle[i]
        );
    }

    // ABA inverts RNEA: a = M⁻¹ (τ − N). Rounding of size ε·scale in τ − N comes back
    // amplified by ‖M⁻¹‖ = 1/λ_min. λ_min itself is only known to about ε·λ_max, so when
    // λ_max/λ_min exceeds 1e10 the bound says nothing and the check is skipped.
    let eigen = SymmetricEigen::new(DMatrix::from_fn(n, n, |i, j| m[(i, j)])).eigenvalues;
    let (lambda_min, lambda_max) = eigen.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), &e| {
        (lo.min(e), hi.max(e))
    });
    if lambda_min <= 0.0 || lambda_max / lambda_min > 1e10 {
        return Ok(Checked::Rnea);
    }
    let ddq = aba(model, &mut data, &q, &v, &tau).to_vec();
    let tolerance = 1e-11 * n as f64 * (scale + budget) / lambda_min;
    for i in 0..n {
        prop_assert!(
            (ddq[i] - a[i]).abs() <= tolerance,
            "aba(rnea(a)) ≠ a at joint {i}: {} vs {} (tolerance {tolerance:e}, κ {:e})",
            ddq[i],
            a[i],
            lambda_max / lambda_min
        );
    }
    Ok(Checked::All)
}

fn mutations() -> impl Strategy<Value = Vec<(u8, u32, u32, u32)>> {
    prop::collection::vec(
        (any::<u8>(), any::<u32>(), any::<u32>(), any::<u32>()),
        1..4,
    )
}

fn states() -> impl Strategy<Value = Vec<(f64, f64, f64)>> {
    prop::collection::vec((-3.2..3.2f64, -2.0..2.0f64, -3.0..3.0f64), 1..8)
}

/// Runs `cases` mutants of `seed_text` (times `URDF_FUZZ_SCALE` if set, for a longer hunt).
fn fuzz(seed_text: &str, cases: u32) {
    let scale = std::env::var("URDF_FUZZ_SCALE")
        .ok()
        .and_then(|s| s.parse::<u32>().ok())
        .unwrap_or(1);
    let cases = cases * scale;
    let config = Config {
        cases,
        failure_persistence: None,
        ..Config::default()
    };
    let mut runner = TestRunner::new(config);
    let loaded = AtomicU32::new(0);
    let compared = AtomicU32::new(0);
    let fully_checked = AtomicU32::new(0);
    let result = runner.run(&(mutations(), states()), |(ops, state)| {
        let mut text = seed_text.to_owned();
        for (op, a, b, c) in ops {
            text = mutate(&text, op, a, b, c);
        }
        // urdf-rs as the oracle of the reader: the same values, or a named difference.
        let verdict =
            compare(&text).map_err(|why| TestCaseError::fail(format!("{why}\n{text}")))?;
        if verdict == Verdict::Same {
            compared.fetch_add(1, Ordering::Relaxed);
        }
        if std::env::var("FUZZ_DEBUG").is_ok()
            && !matches!(verdict, Verdict::Same | Verdict::BothRefuse)
        {
            eprintln!("{verdict:?}");
        }
        match Model::from_urdf_str(&text) {
            Err(e) => {
                let message = e.to_string();
                if std::env::var("FUZZ_DEBUG").is_ok() {
                    eprintln!("{message}");
                }
                prop_assert!(!message.contains('\n'), "multi-line error: {message:?}");
                prop_assert!(message.starts_with("<string>: "), "{message}");
                Ok(())
            }
            Ok(model) => {
                loaded.fetch_add(1, Ordering::Relaxed);
                if check_dynamics(&model, &state)? == Checked::All {
                    fully_checked.fetch_add(1, Ordering::Relaxed);
                }
                Ok(())
            }
        }
    });
    if let Err(e) = result {
        panic!("{e}");
    }
    // Mutants that still load are the ones the identities test: make sure there are some.
    let (loaded, fully_checked) = (loaded.into_inner(), fully_checked.into_inner());
    if std::env::var("FUZZ_DEBUG").is_ok() {
        eprintln!("{loaded} of {cases} mutants loaded, {fully_checked} passed every identity");
    }
    assert!(
        loaded >= cases / 10,
        "only {loaded} of {cases} mutants loaded"
    );
    // And the oracle compared values on some: a reader refusing everything would pass it too.
    let compared = compared.into_inner();
    assert!(
        compared >= cases / 10,
        "only {compared} of {cases} mutants were read by both readers"
    );
    assert!(
        fully_checked >= cases / 20,
        "only {fully_checked} of {cases} mutants reached the ABA check"
    );
}

#[test]
fn mutated_planar3_never_panics_and_keeps_the_identities() {
    fuzz(SEEDS[0].1, 400);
}

#[test]
fn mutated_panda_arm_never_panics_and_keeps_the_identities() {
    fuzz(SEEDS[1].1, 300);
}

#[test]
fn mutated_ur5_never_panics_and_keeps_the_identities() {
    fuzz(SEEDS[2].1, 200);
}

#[test]
fn the_unmutated_seeds_load_and_pass_the_identities() {
    // Without this, a loader refusing everything would pass the fuzz tests.
    for (name, text) in SEEDS {
        let model = Model::from_urdf_str(text).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(model.nv() >= 3, "{name}");
        let state = [(0.3, -0.7, 1.1), (-1.2, 0.4, -0.5), (2.0, 1.5, 0.2)];
        let checked = check_dynamics(&model, &state).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(checked, Checked::All, "{name}");
    }
}
