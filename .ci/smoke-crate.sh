#!/usr/bin/env bash
# The packaged crates as a user gets them: a new project outside the checkout depends on `rbd`
# from the packages `cargo package --workspace` wrote to target/package (the unpublished
# rbd-* dependencies patched to their packages too), loads a URDF and runs one RNEA.
# Usage: .ci/smoke-crate.sh (after `cargo package --workspace --locked`).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
packages="$root/target/package"
version="$(sed -n 's/^version = "\(.*\)"/\1/p' "$root/Cargo.toml" | head -1)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

mkdir -p "$work/src"
cat > "$work/Cargo.toml" <<TOML
[package]
name = "rbd-smoke"
version = "0.0.0"
edition = "2024"
publish = false

[dependencies]
rbd = "=$version"

[patch.crates-io]
rbd = { path = "$packages/rbd-$version" }
rbd-core = { path = "$packages/rbd-core-$version" }
rbd-dense = { path = "$packages/rbd-dense-$version" }
rbd-jacobian = { path = "$packages/rbd-jacobian-$version" }
rbd-batch = { path = "$packages/rbd-batch-$version" }
rbd-resolve = { path = "$packages/rbd-resolve-$version" }
rbd-control = { path = "$packages/rbd-control-$version" }
TOML
cp "$packages/rbd-$version/robots/planar3.urdf" "$work/planar3.urdf"
cat > "$work/src/main.rs" <<'RUST'
use rbd::core::{Data, Model, rnea};

fn main() {
    let model = Model::from_urdf_file("planar3.urdf").expect("the packaged robot loads");
    let mut data = Data::new(&model);
    let q = [std::f64::consts::PI, -std::f64::consts::FRAC_PI_2, 0.0];
    let tau = rnea(&model, &mut data, &q, &[0.5; 3], &[1.0; 3]);
    // the README's example: tau = [106.25, 56.6667, 18.75] N m
    let expected = [106.25, 56.666_666_666_666_67, 18.75];
    for (t, e) in tau.iter().zip(expected) {
        assert!((t - e).abs() < 1e-9, "tau = {tau:?}");
    }
    println!("tau = {tau:?}");
}
RUST
cd "$work"
# the versions the workspace was tested with, already in the local cargo cache; the workspace's
# target directory, so that the third-party dependencies are not compiled again
cp "$root/Cargo.lock" Cargo.lock
CARGO_TARGET_DIR="$root/target" cargo run --quiet --offline
echo "smoke test passed: rbd $version from its packages, outside the checkout"
