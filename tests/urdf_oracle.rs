//! The loader's URDF reader against `urdf-rs`, its oracle: every URDF shipped in `robots/`, the
//! Pinocchio fixtures, the malformed corpus and a table of hand-written edge cases are read by
//! both (`common::oracle::compare`), and each must give the same values on every field the
//! model is built from, be refused by both, or differ in one of the named ways that
//! docs/urdf-support.md explains. `tests/urdf_fuzz.rs` runs the same comparison on its mutants.

mod common;

use std::path::PathBuf;

use common::oracle::{Verdict, compare};

/// What `compare` must give: the verdict, and for a named difference a word of its reason.
#[derive(Debug, Clone, Copy)]
enum Expect {
    Same,
    BothRefuse,
    WeRefuse(&'static str),
    UrdfRsRefuses(&'static str),
}

fn matches(verdict: Verdict, expect: Expect) -> bool {
    match (verdict, expect) {
        (Verdict::Same, Expect::Same) | (Verdict::BothRefuse, Expect::BothRefuse) => true,
        (Verdict::WeRefuse(why), Expect::WeRefuse(word))
        | (Verdict::UrdfRsRefuses(why), Expect::UrdfRsRefuses(word)) => why.contains(word),
        _ => false,
    }
}

fn urdf_files(dir: &str) -> Vec<(String, String)> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(dir);
    let mut files: Vec<(String, String)> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .filter_map(|entry| {
            let path = entry.ok()?.path();
            let name = path.file_name()?.to_str()?.to_owned();
            // not UTF-8 (binary-garbage.urdf): neither reader gets to see it
            let text = std::fs::read_to_string(&path).ok()?;
            path.extension()
                .is_some_and(|e| e == "urdf")
                .then_some((name, text))
        })
        .collect();
    files.sort();
    files
}

#[test]
fn the_shipped_robots_and_the_fixtures_read_the_same() {
    let mut count = 0;
    for dir in ["robots", "tests/fixtures/urdf"] {
        for (name, text) in urdf_files(dir) {
            assert_eq!(compare(&text), Ok(Verdict::Same), "{dir}/{name}");
            count += 1;
        }
    }
    assert!(count >= 10, "only {count} files");
}

#[test]
fn the_malformed_corpus_agrees_or_differs_in_a_named_way() {
    // The files one reads and the other refuses; every other file is read to the same values
    // by both, or refused by both.
    use Expect::{UrdfRsRefuses, WeRefuse};
    let named = [
        ("binary-garbage.urdf", WeRefuse("malformed XML")),
        ("deep-nesting-quote-in-name.urdf", WeRefuse("malformed XML")),
        ("empty.urdf", WeRefuse("malformed XML")),
        (
            "end-tag-after-self-closed-robot.urdf",
            WeRefuse("malformed XML"),
        ),
        ("junk-word-in-xyz.urdf", WeRefuse("not a number")),
        (
            "malformed-after-self-closed-robot.urdf",
            WeRefuse("malformed XML"),
        ),
        ("malformed-robot-end-tag.urdf", WeRefuse("malformed XML")),
        ("mismatched-end-tag.urdf", WeRefuse("malformed XML")),
        (
            "nameless-processing-instruction.urdf",
            WeRefuse("malformed XML"),
        ),
        ("not-robot-root.urdf", WeRefuse("root element")),
        (
            "robot-link-attribute.urdf",
            UrdfRsRefuses("named like a list"),
        ),
        ("trailing-content.urdf", WeRefuse("malformed XML")),
        ("truncated.urdf", WeRefuse("malformed XML")),
        ("version-1.0.0.urdf", WeRefuse("version")),
        ("version-2.urdf", WeRefuse("version")),
        ("version-foo.urdf", WeRefuse("version")),
        ("whitespace-only.urdf", WeRefuse("malformed XML")),
        ("xml-declaration-inside.urdf", WeRefuse("malformed XML")),
    ];
    let files = urdf_files("tests/urdf-malformed");
    assert!(files.len() >= 60, "only {} files", files.len());
    let failures: Vec<String> = files
        .iter()
        .filter_map(|(name, text)| {
            let expect = named
                .iter()
                .find(|(file, _)| file == name)
                .map_or(Expect::Same, |&(_, expect)| expect);
            let verdict = compare(text);
            let ok = match (&verdict, expect) {
                (Ok(v), Expect::Same) => matches!(v, Verdict::Same | Verdict::BothRefuse),
                (Ok(v), expect) => matches(*v, expect),
                (Err(_), _) => false,
            };
            (!ok).then(|| format!("{name}: expected {expect:?}, got {verdict:?}"))
        })
        .collect();
    assert!(failures.is_empty(), "\n{}", failures.join("\n"));
}

/// A robot of two links `a`, `b` and a revolute joint `j` between them, with `link` inside
/// link `b`, `joint` inside the joint (a `<limit>` unless it holds one) and `version` on
/// `<robot>`.
fn robot(version: &str, link: &str, joint: &str) -> String {
    let limit = if joint.contains("<limit") {
        ""
    } else {
        "<limit lower='-1' upper='1' effort='1' velocity='1'/>"
    };
    let version = if version.is_empty() {
        String::new()
    } else {
        format!(" version='{version}'")
    };
    format!(
        "<robot name='r'{version}><link name='a'/><link name='b'>{link}</link>\
         <joint name='j' type='revolute'><parent link='a'/><child link='b'/>{joint}{limit}\
         </joint></robot>"
    )
}

const INERTIAL: &str = "<inertial><origin xyz='0 0 0.1' rpy='0 0.5 0'/><mass value='2'/>\
    <inertia ixx='1' ixy='0' ixz='0' iyy='1' iyz='0' izz='1'/></inertial>";
const VISUAL: &str = "<visual><geometry><box size='1 1 1'/></geometry></visual>";

/// Hand-written texts for every default, every rule and every named difference.
fn cases() -> Vec<(&'static str, String, Expect)> {
    use Expect::*;
    let r = robot;
    vec![
        // defaults
        ("nothing optional given", r("", "", ""), Same),
        ("no robot name", "<robot><link name='a'/></robot>".into(), Same),
        ("inertial with origin", r("", INERTIAL, ""), Same),
        (
            "inertial without origin",
            r("", "<inertial><mass value='2'/><inertia ixx='1' ixy='0' ixz='0' iyy='1' iyz='0' izz='1'/></inertial>", ""),
            Same,
        ),
        ("origin with xyz only", r("", "", "<origin xyz='1 2 3'/>"), Same),
        ("origin with rpy only", r("", "", "<origin rpy='1 2 3'/>"), Same),
        ("axis", r("", "", "<axis xyz='0 1 0'/>"), Same),
        ("limit with only velocity", r("", "", "<limit velocity='2'/>"), Same),
        ("mimic without multiplier and offset", r("", "", "<mimic joint='j'/>"), Same),
        ("mimic with both, padded", r("", "", "<mimic joint='j' multiplier=' 2 ' offset='\t-1\n'/>"), Same),
        (
            "calibration, dynamics, safety controller",
            r("", "", "<calibration rising='1'/><dynamics damping='0.5'/><safety_controller k_velocity='3' soft_lower_limit='-1'/>"),
            Same,
        ),
        ("every joint type word", "<robot name='r'><link name='a'/><link name='b'/><link name='c'/><joint name='f' type='fixed'><parent link='a'/><child link='b'/></joint><joint name='p' type='planar'><parent link='b'/><child link='c'/></joint></robot>".into(), Same),
        ("version 1.0", r("1.0", "", ""), Same),
        // what the reader skips, read as urdf-rs reads the rest
        ("text, comments, CDATA and a PI in a joint", r("", "", "text<!-- c --><![CDATA[x]]><?pi x?>"), Same),
        ("unknown elements", r("", "<foo/><joint name='x'/>", "<link name='z'/><bar><baz/></bar>"), Same),
        ("an element named like a field, in a link", "<robot name='r'><link name='a'><name>x</name></link></robot>".into(), Same),
        ("links and joints interleaved", "<robot name='r'><link name='a'/><joint name='j' type='fixed'><parent link='a'/><child link='b'/></joint><material name='m'/><link name='b'/></robot>".into(), Same),
        ("collision, visual, collision", r("", &format!("<collision><geometry><sphere radius='1'/></geometry></collision>{VISUAL}<collision><geometry><sphere radius='1'/></geometry></collision>"), ""), Same),
        ("visual, inertial, visual", r("", &format!("{VISUAL}{INERTIAL}{VISUAL}"), ""), Same),
        ("a namespaced link is not a link", "<robot name='r' xmlns:x='u'><link name='a'/><x:link name='b'/></robot>".into(), Same),
        ("namespace declarations on <robot>", "<robot name='r' xmlns:joint='u' xmlns:xacro='v'><link name='a'/><gazebo><joint:hinge name='h'/></gazebo></robot>".into(), Same),
        ("gazebo and transmission", "<robot name='r'><gazebo><link name='zz'/></gazebo><link name='a'/><transmission name='t'><joint name='j'/></transmission></robot>".into(), Same),
        ("an unknown attribute", "<robot name='r' version='1.0' units='m'><link name='a' mass='3'/></robot>".into(), Same),
        ("visual without geometry", r("", "<visual/>", ""), Same),
        ("geometry with two shapes", r("", "<visual><geometry><box size='1 1 1'/><sphere radius='1'/></geometry></visual>", ""), Same),
        ("mesh without filename", r("", "<visual><geometry><mesh/></geometry></visual>", ""), Same),
        ("material without name, empty texture", r("", "", "").replace("</robot>", "<material><texture/></material></robot>"), Same),
        ("an attribute field given as a child element", r("", "", "<origin><xyz>1 2 3</xyz></origin>"), Same),
        // names and entities
        ("white space around names", "<robot name=' r '><link name=' a '/></robot>".into(), Same),
        ("newline, tab in names (XML reads them as spaces)", "<robot name='r\nx\ty'><link name='a\nb'/></robot>".into(), Same),
        ("entities in names and numbers", "<robot name='&amp;&quot;&apos;&lt;&gt;&#65;&#x42;'><link name='a&#10;b'><inertial><mass value='&#49;'/><inertia ixx='1' ixy='0' ixz='0' iyy='1' iyz='0' izz='1'/></inertial></link></robot>".into(), Same),
        // ambiguous: both refuse
        ("two origins in a joint", r("", "", "<origin xyz='1 0 0'/><origin xyz='2 0 0'/>"), BothRefuse),
        ("two inertials", r("", &format!("{INERTIAL}{INERTIAL}"), ""), BothRefuse),
        ("two origins in an inertial", r("", "<inertial><origin/><origin/><mass value='1'/><inertia ixx='1' ixy='0' ixz='0' iyy='1' iyz='0' izz='1'/></inertial>", ""), BothRefuse),
        ("two masses", r("", "<inertial><mass value='1'/><mass value='2'/><inertia ixx='1' ixy='0' ixz='0' iyy='1' iyz='0' izz='1'/></inertial>", ""), BothRefuse),
        ("two parents", r("", "", "<parent link='b'/>"), BothRefuse),
        ("two axes", r("", "", "<axis xyz='0 0 1'/><axis xyz='0 1 0'/>"), BothRefuse),
        ("two limits", r("", "", "<limit velocity='1'/><limit velocity='2'/>"), BothRefuse),
        ("two mimics", r("", "", "<mimic joint='j'/><mimic joint='j'/>"), BothRefuse),
        ("two dynamics", r("", "", "<dynamics/><dynamics/>"), BothRefuse),
        ("safety controller without k_velocity", r("", "", "<safety_controller/>"), BothRefuse),
        ("inertia without izz", r("", "<inertial><mass value='1'/><inertia ixx='1' ixy='0' ixz='0' iyy='1' iyz='0'/></inertial>", ""), BothRefuse),
        // named differences: the loader refuses, urdf-rs reads
        ("a junk word in xyz", r("", "", "<origin xyz='1 junk 0 0'/>"), WeRefuse("not a number")),
        ("velocity as an element", r("", "", "<limit><velocity>3</velocity></limit>"), BothRefuse),
        ("version 2", r("2", "", ""), WeRefuse("version")),
        ("version 1.2", r("1.2", "", "<limit/>"), WeRefuse("version")),
        ("version 1.0.0", r("1.0.0", "", ""), WeRefuse("version")),
        ("a root that is not <robot>", "<model name='r'><link name='a'/></model>".into(), WeRefuse("root element")),
        // named differences: urdf-rs refuses, the loader reads
        ("an attribute named like a list", "<robot name='r' link='a'><link name='a'/></robot>".into(), UrdfRsRefuses("named like a list")),
        // not well-formed XML: refused with line and column, urdf-rs not asked
        ("text before <robot>", format!("x{}", r("", "", "")), WeRefuse("malformed XML")),
        ("a second robot", format!("{0}{0}", r("", "", "")), WeRefuse("malformed XML")),
        ("an unbound prefix", "<robot name='r'><x:link name='a'/></robot>".into(), WeRefuse("malformed XML")),
        ("an invalid entity", "<robot name='r'><link name='a&bogus;'/></robot>".into(), WeRefuse("malformed XML")),
        ("a repeated attribute", "<robot name='r'><link name='a' name='b'/></robot>".into(), WeRefuse("malformed XML")),
        ("a quote in an attribute name", r("", "", "<limit \"effort='1' velocity='1'/>"), WeRefuse("malformed XML")),
        ("a NUL in a joint name", "<robot name='r'><link name='a'/><link name='b'/><joint name='j\0' type='fixed'><parent link='a'/><child link='b'/></joint></robot>".into(), WeRefuse("malformed XML")),
        ("a NUL in a comment", r("", "<!-- \0 -->", ""), WeRefuse("malformed XML")),
        ("an end tag under another prefix of the same namespace", "<robot name='r' xmlns:x='u' xmlns:y='u'><x:link name='a'></y:link></robot>".into(), WeRefuse("malformed XML")),
    ]
}

#[test]
fn hand_written_cases_agree_or_differ_in_a_named_way() {
    let failures: Vec<String> = cases()
        .into_iter()
        .filter_map(|(what, text, expect)| {
            let verdict = compare(&text);
            let ok = verdict.as_ref().is_ok_and(|v| matches(*v, expect));
            (!ok).then(|| format!("{what}: expected {expect:?}, got {verdict:?}"))
        })
        .collect();
    assert!(failures.is_empty(), "\n{}", failures.join("\n"));
}

#[test]
fn a_generated_chain_reads_the_same() {
    let mut text = String::from("<robot name='chain' version='1.0'><link name='l0'/>");
    for i in 1..=300 {
        text.push_str(&format!(
            "<link name='l{i}'><inertial><origin xyz='0.05 0 {}'/><mass value='{}'/>\
             <inertia ixx='1e-3' ixy='1e-5' ixz='0' iyy='2e-3' iyz='0' izz='3e-3'/></inertial>\
             </link><joint name='j{i}' type='{}'><parent link='l{}'/><child link='l{i}'/>\
             <origin xyz='0.1 0 0' rpy='0 0 {}'/><axis xyz='0 0 1'/>\
             <limit lower='-1' upper='1' effort='1' velocity='2'/></joint>",
            i as f64 * 1e-3,
            1.0 + i as f64 / 7.0,
            ["revolute", "prismatic", "continuous", "fixed"][i % 4],
            i - 1,
            0.1 * i as f64
        ));
    }
    text.push_str("</robot>");
    assert_eq!(compare(&text), Ok(Verdict::Same));
}
