#!/usr/bin/env bash
# The packaged crates as a user gets them: every .crate file `cargo package --workspace
# --no-verify` wrote to target/package is unpacked outside the checkout into one workspace (the
# packages' crates-io dependencies on each other patched to the unpacked packages), which builds
# every package from its packaged files alone (libraries and the `rbd-sim` binary), once; then a
# new project in it that depends on `rbd` loads a URDF and runs one RNEA, and the packaged
# binary runs. A file a package leaves out, or a dependency it does not declare, fails the build.
# The workspace root carries the repository's profiles (only a root manifest's profiles apply),
# so that the third-party dependencies mostly are those `cargo test` compiled.
# Usage: .ci/smoke-crate.sh (after `cargo package --workspace --no-verify --locked`).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
# shellcheck source=.ci/common.sh
. "$root/.ci/common.sh"
target="$(cd "$root" && ci_target_dir)"
packages="$target/package"
version="$(sed -n 's/^version = "\(.*\)"/\1/p' "$root/Cargo.toml" | head -1)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

# --touch: cargo names the artifacts of a path package by its path inside the workspace (the
# same in every run) and takes them as fresh unless a source file is newer; the files' times
# of extraction make every package build from the sources of this run
members=('"rbd-smoke"')
patches=()
for p in "${CI_PACKAGES[@]}"; do
    tar -xzf "$packages/$p-$version.crate" -C "$work" --touch
    members+=("\"$p-$version\"")
    patches+=("$p = { path = \"$p-$version\" }")
done
{
    echo '[workspace]'
    echo 'resolver = "3"'
    echo "members = [$(IFS=,; echo "${members[*]}")]"
    echo
    echo '[patch.crates-io]'
    printf '%s\n' "${patches[@]}"
    echo
    # the repository's [profile.*] tables (tomllib reads them; they hold only scalars)
    python3 - "$root/Cargo.toml" <<'PY'
import sys, tomllib

def emit(path, table):
    scalars = {k: v for k, v in table.items() if not isinstance(v, dict)}
    if scalars:
        print(f"[{'.'.join(path)}]")
        for k, v in scalars.items():
            print(f"{k} = {v!r}".replace("True", "true").replace("False", "false").replace("'", '"'))
        print()
    for k, v in table.items():
        if isinstance(v, dict):
            emit(path + [k if k.replace("-", "").replace("_", "").isalnum() else f'"{k}"'], v)

with open(sys.argv[1], "rb") as f:
    emit(["profile"], tomllib.load(f).get("profile", {}))
PY
} > "$work/Cargo.toml"

mkdir -p "$work/rbd-smoke/src"
cat > "$work/rbd-smoke/Cargo.toml" <<TOML
[package]
name = "rbd-smoke"
version = "0.0.0"
edition = "2024"
publish = false

[dependencies]
rbd = "=$version"
TOML
cp "$work/rbd-$version/robots/planar3.urdf" "$work/planar3.urdf"
cat > "$work/rbd-smoke/src/main.rs" <<'RUST'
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
# target directory, so that most third-party dependencies are not compiled again (a few are:
# without dev-dependencies their features unify differently; 151 s warm, 231 s fresh; the packaged
# `rbd-sim` lands in target/debug, where `cargo test` put the checkout's: CI copied that one)
cp "$root/Cargo.lock" Cargo.lock
export CARGO_TARGET_DIR="$target"
cargo build --workspace --offline --quiet
# the binary as built above (`cargo run -p rbd-smoke` would unify the features of rbd-smoke's
# dependencies alone, and compile the packages once more)
"$target/debug/rbd-smoke"
"$target/debug/rbd-sim" --version
echo "smoke test passed: rbd $version built from its packages (every package, once), outside the checkout"
