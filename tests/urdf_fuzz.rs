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
use rbd_core::Model;

use common::identities::{Checked, check_dynamics};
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

/// `text` with the spans `a` and `b` exchanged, or `None` when they overlap.
fn swap_spans(text: &str, a: (usize, usize), b: (usize, usize)) -> Option<String> {
    let (first, second) = if a.0 < b.0 { (a, b) } else { (b, a) };
    (first.1 <= second.0).then(|| {
        format!(
            "{}{}{}{}{}",
            &text[..first.0],
            &text[second.0..second.1],
            &text[first.1..second.0],
            &text[first.0..first.1],
            &text[second.1..]
        )
    })
}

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
                s = swap_spans(text, e1, e2).unwrap_or(s);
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
                s = swap_spans(text, v1, v2).unwrap_or(s);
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
                // one line per error, each naming the string
                let lines = e.kinds().count() + usize::from(e.omitted > 0);
                prop_assert_eq!(message.split('\n').count(), lines, "{}", message);
                for line in message.split('\n') {
                    prop_assert!(line.starts_with("<string>: "), "{}", message);
                }
                Ok(())
            }
            Ok(model) => {
                loaded.fetch_add(1, Ordering::Relaxed);
                let checked = check_dynamics(&model, &state)
                    .map_err(|why| TestCaseError::fail(format!("{why}\n{text}")))?;
                if checked == Checked::All {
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
