//! Criterion bench of URDF loading: `Model::from_urdf_str` on a generated serial chain of
//! 10,000 revolute joints (3.4 MB, the `chain()` of `tests/urdf_errors.rs`), the whole load
//! (XML parse, reading into `urdf_rs::Robot`, validation, tree walk) and the reader alone
//! (`rbd_core::urdf::read_robot`), and the XML parse under it (`roxmltree`). The target is under 50 ms for the whole load
//! (docs/urdf-support.md has the measured numbers).
//!
//! `cargo bench --bench urdf_load`; `URDF_CHAIN_OUT=FILE cargo bench --bench urdf_load` also
//! writes the chain to FILE, for timing `rbd-sim info --urdf FILE`.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use rbd_core::Model;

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

fn bench_load(c: &mut Criterion) {
    let text = chain(10_000);
    if let Ok(path) = std::env::var("URDF_CHAIN_OUT") {
        std::fs::write(&path, &text).expect("URDF_CHAIN_OUT is writable");
    }
    let mut group = c.benchmark_group("urdf_load_chain_10000");
    group
        .sample_size(20)
        .measurement_time(Duration::from_secs(5));
    group.bench_function("from_urdf_str", |b| {
        b.iter(|| {
            let model = Model::from_urdf_str(black_box(&text)).expect("the chain loads");
            black_box(model.nv())
        })
    });
    group.bench_function("read_robot", |b| {
        b.iter(|| {
            let robot = rbd_core::urdf::read_robot(black_box(&text)).expect("the chain reads");
            black_box(robot.links.len())
        })
    });
    group.bench_function("roxmltree_parse", |b| {
        b.iter(|| {
            let document = roxmltree::Document::parse(black_box(&text)).expect("the chain parses");
            black_box(document.root_element().children().count())
        })
    });
    group.finish();
}

criterion_group!(benches, bench_load);
criterion_main!(benches);
