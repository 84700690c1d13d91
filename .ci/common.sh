# Sourced by .ci/run and the smoke scripts: where the build goes, and the packages CI packages.
# shellcheck shell=bash

# The workspace's target directory as cargo resolves it (CARGO_TARGET_DIR, build.target-dir in a
# cargo config, or ./target), so that CI passes wherever a CI cache or a user puts the build.
ci_target_dir() {
    cargo metadata --format-version 1 --no-deps --locked \
        | python3 -c 'import json, sys; print(json.load(sys.stdin)["target_directory"])'
}

# The workspace's published packages: `.ci/run` clears their compiled artifacts before
# `cargo package` (so that packaging verifies against this commit's packages), and
# `.ci/smoke-crate.sh` patches the smoke project's crates-io dependencies to their packages. A
# new published crate joins this list (`.ci/run` checks it against `cargo metadata`).
CI_PACKAGES=(rbd rbd-core rbd-dense rbd-jacobian rbd-resolve rbd-batch rbd-control rbd-sim rbd-cli)

# The published packages per `cargo metadata` (publish not false), one per line, sorted.
ci_published_packages() {
    cargo metadata --format-version 1 --no-deps --locked | python3 -c '
import json, sys
names = [p["name"] for p in json.load(sys.stdin)["packages"] if p["publish"] != []]
print("\n".join(sorted(names)))'
}
