//! Malformed URDFs: every file under `tests/urdf-malformed/` is refused with the expected
//! [`UrdfErrorKind`] (a one-line message naming the file and the element at fault) or loads with
//! the expected [`Warning`]. Plus the size limits: a 10,000-link chain loads, a 100,000-deep
//! nesting is refused without overflowing the stack.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use rbd_core::urdf::MAX_XML_DEPTH;
use rbd_core::{Model, UrdfErrorKind, Warning};

/// What loading one file must give.
enum Outcome {
    /// `Err(e)` with `check(&e.kind)`; the message names every string in `names`.
    Refused {
        check: fn(&UrdfErrorKind) -> bool,
        variant: &'static str,
        names: &'static [&'static str],
    },
    /// `Ok(model)` with `nv` DOF and a warning for which `check` holds.
    Loads {
        check: fn(&Warning) -> bool,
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
                check: |warning| matches!(warning, $pattern $(if $guard)?),
                warning: stringify!($pattern $(if $guard)?),
                nv: $nv,
            },
        )
    };
}

use UrdfErrorKind as K;

/// One row per file in `tests/urdf-malformed/`.
fn expectations() -> Vec<(&'static str, Outcome)> {
    vec![
        // not a URDF document at all
        refused!("empty.urdf", K::Parse(_), []),
        refused!("whitespace-only.urdf", K::Parse(_), []),
        refused!("binary-garbage.urdf", K::Parse(m) if m.contains("UTF-8"), []),
        refused!("truncated.urdf", K::Parse(m) if m.contains("ends inside <joint>"), []),
        refused!("not-robot-root.urdf", K::Parse(m) if m.contains("<model>"), ["<model>"]),
        refused!("mismatched-end-tag.urdf", K::Parse(m) if m.contains("</jiont>"), ["</jiont>"]),
        refused!("trailing-content.urdf", K::Parse(m) if m.contains("after </robot>"), []),
        refused!("end-tag-after-self-closed-robot.urdf", K::Parse(m) if m.contains("</link> after </robot>"), []),
        refused!("nameless-processing-instruction.urdf", K::Parse(m) if m.contains("processing instruction target '' is not an XML name"), []),
        refused!("robot-link-attribute.urdf", K::Parse(m) if m.contains("'link' is an element in URDF"), ["<robot>"]),
        refused!("xml-declaration-inside.urdf", K::Parse(m) if m.contains("<?xml …?> after the start"), []),
        refused!("malformed-robot-end-tag.urdf", K::Parse(m) if m.contains("malformed end tag in <robot>"), []),
        refused!("malformed-after-self-closed-robot.urdf", K::Parse(m) if m.contains("malformed XML after </robot>"), []),
        refused!("deep-nesting.urdf", K::TooDeep { limit } if *limit == MAX_XML_DEPTH, []),
        refused!("deep-nesting-after-pi.urdf", K::TooDeep { .. }, []),
        refused!("deep-nesting-quote-in-name.urdf", K::TooDeep { .. }, []),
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
            K::InertiaNotPsd { link, min_eigenvalue } if link == "link1" && *min_eigenvalue < 0.0,
            ["link1"]
        ),
        refused!("zero-axis.urdf", K::ZeroAxis(j) if j == "j1", ["j1"]),
        // joint types
        refused!("floating-joint.urdf", K::UnsupportedJoint { joint, kind } if joint == "j1" && kind == "floating", ["j1", "floating"]),
        refused!("planar-joint.urdf", K::UnsupportedJoint { joint, kind } if joint == "j1" && kind == "planar", ["j1", "planar"]),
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
        refused!(
            "mimic-unknown-joint.urdf",
            K::MimicUnknownJoint { joint, target } if joint == "j2" && target == "ghost",
            ["j2", "ghost"]
        ),
        // odd but loadable
        loads!(
            "triangle-inequality.urdf",
            Warning::TriangleInequality { link, moments } if link == "link1" && moments[2] == 1.0,
            nv = 1
        ),
        loads!("massless-leaf.urdf", Warning::MasslessBody { joint, link } if joint == "j2" && link == "link2", nv = 2),
        loads!(
            "mimic.urdf",
            Warning::MimicIgnored { joint, mimicked } if joint == "j2" && mimicked == "j1",
            nv = 2
        ),
        loads!(
            "non-unit-axis.urdf",
            Warning::AxisNormalized { joint, norm } if joint == "j1" && *norm == 2.0,
            nv = 1
        ),
        loads!(
            "huge-axis.urdf",
            Warning::AxisNormalized { joint, norm } if joint == "j1" && (norm / 1e200 - 2f64.sqrt()).abs() < 1e-12,
            nv = 1
        ),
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
            if !check(&e.kind) {
                return Err(format!("expected {variant}, got {:?}", e.kind));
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
            if !model.warnings().iter().any(check) {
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
                assert!(model.warnings().iter().any(check), "{file}");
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
        .filter(|name| name != "README.md")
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
fn nesting_100000_deep_is_refused_without_stack_overflow() {
    let plain = with_nesting(&nested(100_000, "<a>", "</a>"));
    // The same behind the two ways RustyXML reads markup differently from standard XML: a
    // processing instruction ends at the first `>` after a `?`, and a quote in a tag name is
    // part of the name. A depth count that skipped to `?>` or to the closing quote saw none of
    // the nesting, and RustyXML built it (and urdf-rs overflowed the stack walking it).
    let after_pi = with_nesting(&format!("<?x ? y>{}<?z ?>", nested(100_000, "<a>", "</a>")));
    let quote_in_name = with_nesting(&format!("<q\">{}</q\">", nested(100_000, "<a>", "</a>")));
    let self_closing_inside = with_nesting(&nested(100_000, "<a><b/>", "</a>"));
    for text in [plain, after_pi, quote_in_name, self_closing_inside] {
        match Model::from_urdf_str(&text) {
            Err(e) => assert!(
                matches!(e.kind, UrdfErrorKind::TooDeep { limit } if limit == MAX_XML_DEPTH),
                "{e}"
            ),
            Ok(_) => panic!("a 100,000-deep document loaded"),
        }
    }
}

#[test]
fn nesting_up_to_the_limit_loads_and_one_more_is_refused() {
    // <robot> and <link> are two levels
    let at_limit = with_nesting(&nested(MAX_XML_DEPTH - 2, "<a>", "</a>"));
    let model = Model::from_urdf_str(&at_limit).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(model.nv(), 1);
    let over = with_nesting(&nested(MAX_XML_DEPTH - 1, "<a>", "</a>"));
    let err = Model::from_urdf_str(&over).expect_err("refused");
    assert!(matches!(err.kind, UrdfErrorKind::TooDeep { .. }), "{err}");
}

#[test]
fn markup_that_standard_xml_allows_still_loads() {
    // Comments, CDATA, a doctype, a processing instruction, entities, a `>` in an attribute
    // value, single quotes and a byte-order mark: the pre-parse check must not refuse them.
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
fn urdf_1_2_limit_without_velocity_loads() {
    let text = "<robot name='r' version='1.2'><link name='base'/><link name='l1'/>\
        <joint name='j1' type='revolute'><parent link='base'/><child link='l1'/>\
        <limit lower='-1' upper='1'/></joint></robot>";
    let model = Model::from_urdf_str(text).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(model.joints()[0].limits.velocity, f64::INFINITY);
}
