//! Malformed URDFs: every file under `tests/urdf-malformed/` is refused with the expected
//! [`UrdfErrorKind`] (a one-line message naming the file and the element at fault) or loads,
//! with the expected [`Warning`] or none. The files of `tests/urdf-malformed/several-errors/`
//! hold several independent errors each, all reported, one line each. Plus the size limits:
//! a 10,000-link chain loads, and so does a 100,000-deep nesting, without overflowing the
//! stack.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use rbd_core::urdf::MAX_ERRORS;
use rbd_core::{JointLimits, Model, UrdfErrorKind, Warning};

/// What loading one file must give.
enum Outcome {
    /// `Err(e)` with `check(&e.kind)`; the message names every string in `names`.
    Refused {
        check: fn(&UrdfErrorKind) -> bool,
        variant: &'static str,
        names: &'static [&'static str],
    },
    /// `Ok(model)` with `nv` DOF and one warning, for which `check` holds, or none.
    Loads {
        check: Option<fn(&Warning) -> bool>,
        warning: &'static str,
        nv: usize,
    },
}

macro_rules! refused {
    ($file:literal, $pattern:pat $(if $guard:expr)?, [$($name:literal),*]) => {
        (
            $file,
            Outcome::Refused {
                check: |kind| matches!(kind, $pattern $(if $guard)?),
                variant: stringify!($pattern $(if $guard)?),
                names: &[$($name),*],
            },
        )
    };
}

macro_rules! loads {
    ($file:literal, $pattern:pat $(if $guard:expr)?, nv = $nv:literal) => {
        (
            $file,
            Outcome::Loads {
                check: Some(|warning| matches!(warning, $pattern $(if $guard)?)),
                warning: stringify!($pattern $(if $guard)?),
                nv: $nv,
            },
        )
    };
    ($file:literal, nv = $nv:literal) => {
        (
            $file,
            Outcome::Loads {
                check: None,
                warning: "no warning",
                nv: $nv,
            },
        )
    };
}

use UrdfErrorKind as K;

/// A `Parse` error whose `expected` holds `$expected`.
macro_rules! parse_error {
    ($file:literal, $expected:literal) => {
        refused!(
            $file,
            K::Parse { line, column, expected, .. } if *line > 0 && *column > 0 && expected.contains($expected),
            ["line", "column", "expected"]
        )
    };
}

/// One row per file in `tests/urdf-malformed/`.
fn expectations() -> Vec<(&'static str, Outcome)> {
    vec![
        // not a URDF document at all
        parse_error!("empty.urdf", "a <robot> element"),
        parse_error!("whitespace-only.urdf", "a <robot> element"),
        parse_error!("binary-garbage.urdf", "UTF-8"),
        parse_error!("truncated.urdf", "end tags"),
        refused!(
            "not-robot-root.urdf",
            K::Parse { expected, found, .. } if expected.contains("<robot>") && found == "<model>",
            ["<model>"]
        ),
        refused!(
            "mismatched-end-tag.urdf",
            K::Parse { expected, found, .. } if expected == "</joint>" && found == "</jiont>",
            ["</jiont>"]
        ),
        parse_error!("trailing-content.urdf", ""),
        parse_error!("end-tag-after-self-closed-robot.urdf", ""),
        parse_error!("nameless-processing-instruction.urdf", ""),
        parse_error!("xml-declaration-inside.urdf", "XML declaration"),
        parse_error!("malformed-robot-end-tag.urdf", "'>'"),
        parse_error!("malformed-after-self-closed-robot.urdf", ""),
        loads!("deep-nesting-after-pi.urdf", nv = 0),
        parse_error!("deep-nesting-quote-in-name.urdf", ""),
        refused!("version-2.urdf", K::UnsupportedVersion { found } if found == "2", ["version", "'2'"]),
        refused!("version-foo.urdf", K::UnsupportedVersion { found } if found == "foo", ["version", "'foo'"]),
        refused!("version-1.0.0.urdf", K::UnsupportedVersion { found } if found == "1.0.0", ["1.0.0"]),
        // names and tree
        refused!("no-links.urdf", K::NoLinks, []),
        refused!("link-without-name.urdf", K::Missing { missing, .. } if missing.contains("'name'"), ["<link>"]),
        refused!(
            "unknown-parent-link.urdf",
            K::UnknownLink { joint, role: "parent", link } if joint == "j1" && link == "nowhere",
            ["j1", "nowhere"]
        ),
        refused!(
            "unknown-child-link.urdf",
            K::UnknownLink { joint, role: "child", link } if joint == "j1" && link == "nowhere",
            ["j1", "nowhere"]
        ),
        refused!("duplicate-link.urdf", K::DuplicateLink(l) if l == "link1", ["link1"]),
        refused!("duplicate-link-with-newline.urdf", K::DuplicateLink(l) if l == "a\nb", ["a\\nb"]),
        refused!("duplicate-joint.urdf", K::DuplicateJoint(j) if j == "j1", ["j1"]),
        refused!("cycle.urdf", K::Cycle(l) if l == "a", ["a"]),
        refused!("cycle-beside-root.urdf", K::Cycle(l) if l == "a", ["a"]),
        refused!("self-loop.urdf", K::Cycle(l) if l == "link2", ["link2"]),
        refused!(
            "two-roots.urdf",
            K::MultipleRoots(roots) if roots == &["base", "island"],
            ["base", "island"]
        ),
        refused!(
            "two-parents.urdf",
            K::TwoParents { link, first, second } if link == "link2" && first == "j2" && second == "j3",
            ["link2", "j2", "j3"]
        ),
        refused!("joint-without-parent.urdf", K::Missing { missing, .. } if missing == "<parent>", ["j1"]),
        refused!("joint-without-child.urdf", K::Missing { missing, .. } if missing == "<child>", ["j1"]),
        refused!("joint-without-type.urdf", K::Missing { missing, .. } if missing.contains("'type'"), ["j1"]),
        // numbers that are not numbers
        refused!("non-numeric-xyz.urdf", K::InvalidValue { found, .. } if found == "a b c", ["j1", "xyz"]),
        refused!("two-number-xyz.urdf", K::InvalidValue { found, .. } if found == "1 0", ["j1", "xyz"]),
        refused!("junk-word-in-xyz.urdf", K::InvalidValue { found, .. } if found == "1 junk 0 0", ["j1", "xyz"]),
        refused!("non-numeric-mass.urdf", K::InvalidValue { found, .. } if found == "heavy", ["link1", "mass"]),
        refused!("inertial-without-mass.urdf", K::Missing { missing, .. } if missing == "<mass>", ["link1"]),
        // numbers that are not finite, or too large
        refused!("nan-origin.urdf", K::NonFinite { value, .. } if value.is_nan(), ["j1", "origin xyz"]),
        refused!("nan-rpy.urdf", K::NonFinite { value, .. } if value.is_nan(), ["j1", "origin rpy"]),
        refused!("inf-rpy.urdf", K::NonFinite { value, .. } if *value == f64::NEG_INFINITY, ["j1", "rpy"]),
        refused!("nan-inertial-origin.urdf", K::NonFinite { value, .. } if value.is_nan(), ["link1", "inertial origin"]),
        refused!("inf-mass.urdf", K::NonFinite { value, .. } if *value == f64::INFINITY, ["link1", "mass"]),
        refused!("overflow-inertia.urdf", K::NonFinite { value, .. } if value.is_infinite(), ["link1", "ixx"]),
        refused!("inf-axis.urdf", K::NonFinite { value, .. } if value.is_infinite(), ["j1", "axis"]),
        refused!("nan-limit.urdf", K::NonFinite { value, .. } if value.is_nan(), ["j1", "upper"]),
        refused!("nan-mimic-multiplier.urdf", K::NonFinite { value, .. } if value.is_nan(), ["j2", "multiplier"]),
        refused!("huge-origin.urdf", K::OutOfRange { value, .. } if *value == 1e200, ["j1", "origin xyz"]),
        refused!("huge-mass.urdf", K::OutOfRange { value, .. } if *value == 1e300, ["link1", "mass"]),
        // physics
        refused!("negative-mass.urdf", K::NegativeMass { link, mass } if link == "link1" && *mass == -1.0, ["link1"]),
        refused!(
            "inertia-not-psd.urdf",
            K::InertiaNotPsd { link, min_eigenvalue, tolerance }
                if link == "link1" && *min_eigenvalue == -0.5 && *tolerance > 0.0 && *tolerance < 1e-9,
            // numbers in scientific notation
            ["link1", "-5e-1 kg·m²"]
        ),
        loads!("point-mass-rounding.urdf", nv = 1),
        loads!(
            "welded-inertia-not-psd.urdf",
            Warning::WeldedInertiaNotPsd { links } if links == &[("antenna".to_owned(), -1e-10)],
            nv = 1
        ),
        refused!("zero-axis.urdf", K::ZeroAxis(j) if j == "j1", ["j1"]),
        // joint types
        // a floating joint below a moving one is a joint block (nv 1 + 6), as in Pinocchio
        loads!("floating-joint.urdf", nv = 7),
        // a planar joint's axis is ignored, as Pinocchio's parser does, with a warning if not z
        loads!(
            "planar-joint.urdf",
            Warning::PlanarAxisIgnored { joints } if joints == &[("j1".to_owned(), [1.0, 0.0, 0.0])],
            nv = 3
        ),
        refused!("spherical-joint.urdf", K::UnsupportedJoint { joint, kind } if joint == "j1" && kind == "spherical", ["j1", "spherical"]),
        refused!("unknown-joint-type.urdf", K::UnsupportedJoint { joint, kind } if joint == "j1" && kind == "hinge", ["j1", "hinge"]),
        // limits and mimic
        refused!("revolute-without-limit.urdf", K::MissingLimit(j, "revolute") if j == "j1", ["j1"]),
        refused!("prismatic-without-limit.urdf", K::MissingLimit(j, "prismatic") if j == "j1", ["j1"]),
        refused!("limit-without-velocity.urdf", K::Missing { missing, .. } if missing.contains("'velocity'"), ["j1"]),
        refused!("lower-above-upper.urdf", K::InvalidLimit { joint, .. } if joint == "j1", ["j1"]),
        refused!("empty-limit-range.urdf", K::InvalidLimit { joint, .. } if joint == "j1", ["j1"]),
        refused!("negative-velocity-limit.urdf", K::InvalidLimit { joint, message } if joint == "j1" && message.contains("velocity"), ["j1"]),
        refused!("negative-effort-limit.urdf", K::InvalidLimit { joint, message } if joint == "j1" && message.contains("effort"), ["j1"]),
        loads!(
            "zero-limit-revolute.urdf",
            Warning::ZeroLimits { joints } if joints == &["j1"],
            nv = 1
        ),
        loads!(
            "mimic-unknown-joint.urdf",
            Warning::MimicUnknownJoint { joints } if joints == &[("j2".to_owned(), "ghost".to_owned())],
            nv = 2
        ),
        // odd but loadable
        loads!(
            "triangle-inequality.urdf",
            Warning::TriangleInequality { links } if links.len() == 1 && links[0].0 == "link1" && links[0].1[2] == 1.0,
            nv = 1
        ),
        loads!(
            "repeated-warnings.urdf",
            Warning::TriangleInequality { links } if links.len() == 5,
            nv = 5
        ),
        loads!(
            "massless-leaf.urdf",
            Warning::MasslessBody { joints } if joints == &[("j2".to_owned(), "link2".to_owned())],
            nv = 2
        ),
        loads!(
            "mimic.urdf",
            Warning::MimicIgnored { joints } if joints == &[("j2".to_owned(), "j1".to_owned())],
            nv = 2
        ),
        loads!(
            "non-unit-axis.urdf",
            Warning::AxisNormalized { joints } if joints == &[("j1".to_owned(), 2.0)],
            nv = 1
        ),
        loads!(
            "huge-axis.urdf",
            Warning::AxisNormalized { joints } if joints.len() == 1 && (joints[0].1 / 1e200 - 2f64.sqrt()).abs() < 1e-12,
            nv = 1
        ),
        // what urdfdom reads and the engine has no use for
        loads!("xmlns-on-robot.urdf", nv = 1),
        loads!("empty-texture.urdf", nv = 1),
        loads!("broken-visual.urdf", nv = 1),
        loads!("robot-link-attribute.urdf", nv = 1),
        loads!("deep-nesting.urdf", nv = 0),
        loads!("version-1.0.urdf", nv = 1),
    ]
}

fn corpus_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/urdf-malformed")
}

/// Checks one file against its expectation; `Err` says what went wrong.
fn check(path: &Path, outcome: &Outcome) -> Result<(), String> {
    let shown = path.display().to_string();
    match (Model::from_urdf_file(path), outcome) {
        (
            Err(e),
            Outcome::Refused {
                check,
                variant,
                names,
            },
        ) => {
            let message = e.to_string();
            if !check(&e.kind) || !e.more.is_empty() {
                return Err(format!("expected {variant} alone, got {:?}", e));
            }
            if e.file != shown {
                return Err(format!("error names file {:?}, not {shown:?}", e.file));
            }
            if message.lines().count() != 1 || message.contains(['\n', '\r']) {
                return Err(format!("message is not one line: {message:?}"));
            }
            if !message.starts_with(&format!("{shown}: ")) {
                return Err(format!("message does not start with the path: {message}"));
            }
            if let Some(name) = names.iter().find(|n| !message.contains(*n)) {
                return Err(format!("message does not name {name:?}: {message}"));
            }
            Ok(())
        }
        (Err(e), Outcome::Loads { warning, .. }) => {
            Err(format!("expected a load with {warning}, got error: {e}"))
        }
        (Ok(_), Outcome::Refused { variant, .. }) => {
            Err(format!("expected {variant}, but it loaded"))
        }
        (Ok(model), Outcome::Loads { check, warning, nv }) => {
            if model.nv() != *nv {
                return Err(format!("expected {nv} DOF, got {}", model.nv()));
            }
            let as_expected = match check {
                Some(check) => model.warnings().len() == 1 && check(&model.warnings()[0]),
                None => model.warnings().is_empty(),
            };
            if !as_expected {
                return Err(format!(
                    "expected {warning}, got warnings {:?}",
                    model.warnings()
                ));
            }
            Ok(())
        }
    }
}

#[test]
fn every_corpus_file_gives_its_expected_outcome() {
    let failures: Vec<String> = expectations()
        .iter()
        .filter_map(|(file, outcome)| {
            check(&corpus_dir().join(file), outcome)
                .err()
                .map(|why| format!("{file}: {why}"))
        })
        .collect();
    assert!(failures.is_empty(), "\n{}", failures.join("\n"));
}

#[test]
fn from_urdf_str_refuses_the_same_way_and_names_the_string() {
    for (file, outcome) in expectations() {
        let Ok(text) = std::fs::read_to_string(corpus_dir().join(file)) else {
            continue; // not UTF-8: only a file can hold it
        };
        match (Model::from_urdf_str(&text), outcome) {
            (Err(e), Outcome::Refused { check, variant, .. }) => {
                assert!(
                    check(&e.kind),
                    "{file}: expected {variant}, got {:?}",
                    e.kind
                );
                assert_eq!(e.file, "<string>", "{file}");
                assert!(e.to_string().starts_with("<string>: "), "{file}: {e}");
            }
            (Ok(model), Outcome::Loads { check, nv, .. }) => {
                assert_eq!(model.nv(), nv, "{file}");
                match check {
                    Some(check) => assert!(model.warnings().iter().any(check), "{file}"),
                    None => assert!(model.warnings().is_empty(), "{file}"),
                }
            }
            (Err(e), _) => panic!("{file}: unexpected error {e}"),
            (Ok(_), _) => panic!("{file}: loaded from a string but not from the file"),
        }
    }
}

#[test]
fn every_file_in_the_folder_has_an_expectation_and_a_readme_line() {
    let table: BTreeSet<&str> = expectations().iter().map(|(f, _)| *f).collect();
    assert_eq!(
        table.len(),
        expectations().len(),
        "a file appears twice in the table"
    );
    let on_disk: BTreeSet<String> = std::fs::read_dir(corpus_dir())
        .expect("tests/urdf-malformed exists")
        .map(|entry| {
            entry
                .expect("readable entry")
                .file_name()
                .to_string_lossy()
                .into_owned()
        })
        .filter(|name| name != "README.md" && name != "several-errors")
        .collect();
    let on_disk: BTreeSet<&str> = on_disk.iter().map(String::as_str).collect();
    let untested: Vec<_> = on_disk.difference(&table).collect();
    let missing: Vec<_> = table.difference(&on_disk).collect();
    assert!(
        untested.is_empty(),
        "files without an expectation: {untested:?}"
    );
    assert!(
        missing.is_empty(),
        "expectations without a file: {missing:?}"
    );
    assert!(on_disk.len() >= 30, "only {} files", on_disk.len());
    let readme = std::fs::read_to_string(corpus_dir().join("README.md")).expect("README.md");
    let undocumented: Vec<_> = table
        .iter()
        .filter(|f| !readme.contains(&format!("`{f}`")))
        .collect();
    assert!(
        undocumented.is_empty(),
        "not in README.md: {undocumented:?}"
    );
}

#[test]
fn the_shipped_robots_load_without_errors() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("robots");
    let mut count = 0;
    for entry in std::fs::read_dir(dir).expect("robots/") {
        let path = entry.expect("entry").path();
        if path.extension().is_some_and(|e| e == "urdf") {
            let model = Model::from_urdf_file(&path).unwrap_or_else(|e| panic!("{e}"));
            assert!(model.nv() >= 3, "{}", path.display());
            count += 1;
        }
    }
    assert!(count >= 5);
}

/// A serial chain of `n` revolute joints, each moving a 1 kg link.
fn chain(n: usize) -> String {
    let mut s = String::from("<robot name=\"chain\">\n<link name=\"l0\"/>\n");
    for i in 1..=n {
        s.push_str(&format!(
            "<link name=\"l{i}\"><inertial><origin xyz=\"0.05 0 0\"/><mass value=\"1\"/>\
             <inertia ixx=\"1e-3\" ixy=\"0\" ixz=\"0\" iyy=\"1e-3\" iyz=\"0\" izz=\"1e-3\"/>\
             </inertial></link>\n<joint name=\"j{i}\" type=\"revolute\"><parent link=\"l{}\"/>\
             <child link=\"l{i}\"/><origin xyz=\"0.1 0 0\"/><axis xyz=\"0 0 1\"/>\
             <limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>\n",
            i - 1
        ));
    }
    s.push_str("</robot>\n");
    s
}

#[test]
fn a_chain_of_10000_links_loads() {
    let model = Model::from_urdf_str(&chain(10_000)).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(model.nv(), 10_000);
    assert_eq!(model.frames().len(), 10_001);
    assert_eq!(model.parent(10_000), 9_999);
    assert!(model.warnings().is_empty(), "{:?}", model.warnings());
}

/// A valid two-link robot with `inner` inserted inside its base link.
fn with_nesting(inner: &str) -> String {
    format!(
        "<robot name=\"deep\"><link name=\"base\">{inner}</link><link name=\"l1\"/>\
         <joint name=\"j1\" type=\"continuous\"><parent link=\"base\"/><child link=\"l1\"/>\
         </joint></robot>"
    )
}

fn nested(depth: usize, open: &str, close: &str) -> String {
    let mut s = String::with_capacity(depth * (open.len() + close.len()));
    for _ in 0..depth {
        s.push_str(open);
    }
    for _ in 0..depth {
        s.push_str(close);
    }
    s
}

#[test]
fn nesting_100000_deep_loads_without_stack_overflow() {
    // Unknown elements are skipped unread; neither the parser nor the reader recurses.
    for text in [
        with_nesting(&nested(100_000, "<a>", "</a>")),
        with_nesting(&nested(100_000, "<a><b/>", "</a>")),
    ] {
        let model = Model::from_urdf_str(&text).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(model.nv(), 1);
    }
    // and an unclosed one is a parse error at the end of the text
    let unclosed = with_nesting(&nested(100_000, "<a>", "")).replace("</link>", "");
    let e = Model::from_urdf_str(&unclosed).expect_err("refused");
    assert!(
        matches!(*e.kind, UrdfErrorKind::Parse { line: 1, .. }),
        "{e}"
    );
}

#[test]
fn markup_that_standard_xml_allows_still_loads() {
    // Comments, CDATA, a doctype, a processing instruction, entities, a `>` in an attribute
    // value, single quotes and a byte-order mark.
    let text = "\u{feff}<?xml version='1.0'?>\n<!DOCTYPE robot>\n<!-- a <fake> tag -->\n\
        <robot name='odd &amp; fine' version='1.0'>\
        <link name='base'><![CDATA[<not><a><tag>]]></link>\
        <link name=\"l&#49;\"><inertial><mass value=' 2 '/>\
        <inertia ixx='1' ixy='0' ixz='0' iyy='1' iyz='0' izz='1'/></inertial></link>\
        <joint name='j&gt;1' type='prismatic'><parent link='base'/><child link='l1'/>\
        <origin xyz='0 0 &#49;' rpy='0 0 0'/><axis xyz='1 0 0'/>\
        <limit lower='-1' upper='1' effort='1' velocity='1'/></joint>\
        <gazebo><anything xyz='not numbers'/></gazebo></robot>\n<!-- trailing comment -->\n";
    let model = Model::from_urdf_str(text).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(model.joint_names().collect::<Vec<_>>(), ["j>1"]);
    assert_eq!(model.total_mass(), 2.0);
    assert_eq!(model.name(), "odd & fine");
}

#[test]
fn a_parse_error_says_where_what_was_expected_and_what_was_found() {
    let text = "<robot name='r'>\n  <link name='a'/>\n  <joint name='j' type='fixed'>\n    \
                <parent link='a'/>\n  </jiont>\n</robot>\n";
    let e = Model::from_urdf_str(text).expect_err("refused");
    match &*e.kind {
        UrdfErrorKind::Parse {
            line,
            column,
            expected,
            found,
        } => {
            assert_eq!((*line, *column), (5, 3), "{e}");
            assert_eq!(
                (expected.as_str(), found.as_str()),
                ("</joint>", "</jiont>")
            );
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(
        e.to_string(),
        "<string>: line 5, column 3: expected </joint>, found </jiont>"
    );
}

#[test]
fn only_urdf_1_0_and_1_1_are_read() {
    let robot = |version: &str| {
        format!(
            "<robot name='r'{version}><link name='a'/><link name='b'/>\
             <joint name='j' type='continuous'><parent link='a'/><child link='b'/></joint></robot>"
        )
    };
    for version in ["", " version='1.0'", " version='1.1'"] {
        assert!(Model::from_urdf_str(&robot(version)).is_ok(), "{version}");
    }
    // urdfdom refuses these too ("1.2" is urdf-rs's, not urdfdom's)
    for version in [
        "2", "foo", "1.0.0", "1.2", " 1.0", "1.", "", "1", ".1", "-1.0",
    ] {
        let e = Model::from_urdf_str(&robot(&format!(" version='{version}'"))).expect_err(version);
        assert!(
            matches!(&*e.kind, UrdfErrorKind::UnsupportedVersion { found } if found == version),
            "{version}: {e}"
        );
        assert!(
            e.to_string()
                .contains("only URDF versions 1.0 and 1.1 are supported"),
            "{e}"
        );
    }
}

fn several_errors(file: &str) -> rbd_core::UrdfError {
    let path = corpus_dir().join("several-errors").join(file);
    Model::from_urdf_file(&path).expect_err(file)
}

#[test]
fn every_independent_error_is_reported_one_line_each() {
    let e = several_errors("seven-errors.urdf");
    let kinds: Vec<&UrdfErrorKind> = e.kinds().collect();
    type Check = fn(&UrdfErrorKind) -> bool;
    let expected: [(&str, Check); 7] = [
        (
            "link1 negative mass",
            |k| matches!(k, K::NegativeMass { link, .. } if link == "link1"),
        ),
        (
            "link2 heavy",
            |k| matches!(k, K::InvalidValue { element, found, .. } if element.contains("link2") && found == "heavy"),
        ),
        (
            "link3 indefinite",
            |k| matches!(k, K::InertiaNotPsd { link, .. } if link == "link3"),
        ),
        (
            "j1 NaN origin",
            |k| matches!(k, K::NonFinite { element, .. } if element.contains("j1")),
        ),
        (
            "j2 hinge",
            |k| matches!(k, K::UnsupportedJoint { joint, kind } if joint == "j2" && kind == "hinge"),
        ),
        (
            "j3 without limit",
            |k| matches!(k, K::MissingLimit(j, _) if j == "j3"),
        ),
        (
            "j4 lower above upper",
            |k| matches!(k, K::InvalidLimit { joint, .. } if joint == "j4"),
        ),
    ];
    assert_eq!(kinds.len(), expected.len(), "{e}");
    for (what, check) in expected {
        assert_eq!(
            kinds.iter().filter(|k| check(k)).count(),
            1,
            "{what} not reported once: {e}"
        );
    }
    assert_eq!(e.omitted, 0);
    let message = e.to_string();
    let lines: Vec<&str> = message.split('\n').collect();
    assert_eq!(lines.len(), 7, "{message}");
    let file = e.file.clone();
    for (line, kind) in lines.iter().zip(e.kinds()) {
        assert_eq!(*line, format!("{file}: {kind}"));
    }

    let e = several_errors("three-name-errors.urdf");
    let kinds: Vec<&UrdfErrorKind> = e.kinds().collect();
    assert!(
        matches!(
            kinds.as_slice(),
            [K::DuplicateLink(l), K::DuplicateJoint(j), K::UnknownLink { joint, link, .. }]
                if l == "link1" && j == "j1" && joint == "j3" && link == "nowhere"
        ),
        "{e}"
    );
    assert_eq!(e.to_string().lines().count(), 3, "{e}");
}

#[test]
fn errors_past_the_cap_are_counted_in_one_last_line() {
    let n = MAX_ERRORS + 10;
    let mut text = String::from("<robot name='r'><link name='base'/>");
    for i in 0..n {
        text.push_str(&format!(
            "<link name='l{i}'><inertial><mass value='-1'/>\
             <inertia ixx='1' ixy='0' ixz='0' iyy='1' iyz='0' izz='1'/></inertial></link>\
             <joint name='j{i}' type='fixed'><parent link='base'/><child link='l{i}'/></joint>"
        ));
    }
    text.push_str("</robot>");
    let e = Model::from_urdf_str(&text).expect_err("refused");
    assert_eq!(e.kinds().count(), MAX_ERRORS);
    assert_eq!(e.omitted, 10);
    let message = e.to_string();
    assert_eq!(message.lines().count(), MAX_ERRORS + 1);
    assert_eq!(
        message.lines().last(),
        Some("<string>: 10 more errors not listed")
    );
}

#[test]
fn warnings_are_grouped_and_tiny_axis_rounding_is_silent() {
    let path = corpus_dir().join("repeated-warnings.urdf");
    let model = Model::from_urdf_file(path).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(model.warnings().len(), 1, "{:?}", model.warnings());
    let line = model.warnings()[0].to_string();
    assert_eq!(
        line,
        "links 'link1' (1e-2, 1e-2, 1e0 kg·m²), 'link2' (1e-2, 1e-2, 1e0 kg·m²), \
         'link3' (1e-2, 1e-2, 1e0 kg·m²), 'link4' (1e-2, 1e-2, 1e0 kg·m²), \
         'link5' (1e-2, 1e-2, 1e0 kg·m²): principal moments break the triangle inequality a + b ≥ c"
    );
    // the axes, 2e-7 off unit length, are normalised all the same
    for joint in model.joints() {
        assert_eq!(joint.axis, nalgebra::Vector3::z());
    }
}

#[test]
fn an_all_zero_limit_means_no_limits() {
    let model = Model::from_urdf_file(corpus_dir().join("zero-limit-revolute.urdf"))
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(model.joints()[0].limits, JointLimits::NONE);
    let warning = model.warnings()[0].to_string();
    assert!(
        warning.starts_with(
            "joint 'j1': <limit lower='0' upper='0' effort='0' velocity='0'> read as no limits"
        ),
        "{warning}"
    );
}
