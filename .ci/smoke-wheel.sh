#!/usr/bin/env bash
# The Python package as a packager or an index gets it: maturin builds the abi3 wheel and the
# sdist of python/; the sdist must hold every tracked source file; a fresh venv outside the
# checkout installs the wheel, loads a URDF and runs one RNEA.
# Usage: .ci/smoke-wheel.sh VENV (a venv with maturin installed).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
tools="$(cd "$1" && pwd)"
# shellcheck source=.ci/common.sh
. "$root/.ci/common.sh"
dist="$(cd "$root" && ci_target_dir)/dist"
rm -rf "$dist"

# The wheel in the dev profile (numeric crates optimised, Cargo.toml): it reuses the artifacts of
# `pip install ./python` above in seconds, where the release profile's fat LTO took ≈ 4 minutes
# of CI's 30; what this step checks is the packaging (an abi3 wheel, a complete sdist), and the
# release profile differs only in optimisation settings.
(cd "$root/python" && "$tools/bin/maturin" build --profile dev --quiet --out "$dist")
(cd "$root/python" && "$tools/bin/maturin" sdist --out "$dist")
wheel="$(ls "$dist"/rbd-*.whl)"
sdist="$(ls "$dist"/rbd-*.tar.gz)"
case "$wheel" in
*-abi3-*) echo "wheel: $(basename "$wheel")" ;;
*) echo "not an abi3 wheel: $wheel" >&2; exit 1 ;;
esac
echo "sdist: $(basename "$sdist")"

# The sdist is complete when it holds every tracked file the package's crates compile from
# (sources, manifests, the report's vendored three.js that include_str! reads). Building the
# package from it, as this step did until 2026-12-24, compiled every dependency again from
# scratch (≈ 4 of CI's 30 minutes); the file list catches what that build caught, a file the
# sdist leaves out.
python3 - "$sdist" "$root" <<'PY'
import subprocess, sys, tarfile

sdist, root = sys.argv[1], sys.argv[2]
with tarfile.open(sdist) as tar:
    names = {n.split("/", 1)[1] for n in tar.getnames() if "/" in n}
tracked = subprocess.run(
    ["git", "ls-files", "Cargo.toml", "Cargo.lock", "crates/*/Cargo.toml", "crates/*/src/*",
     "crates/*/vendor/*", "python/Cargo.toml", "python/pyproject.toml", "python/src/*", "python/rbd/*"],
    cwd=root, check=True, capture_output=True, text=True,
).stdout.split()
# maturin puts python/'s project at the sdist's root; the CLI and the test support are no
# dependency of the package
def in_sdist(f):
    if f.startswith("python/") and not f.startswith(("python/src/", "python/Cargo.toml")):
        f = f[len("python/"):]
    return f in names
skipped = ("crates/cli/", "crates/test-support/")
missing = [f for f in tracked if not f.startswith(skipped) and not in_sdist(f)]
if missing:
    sys.exit(f"the sdist leaves out {len(missing)} tracked files: {missing[:10]}")
print(f"sdist holds all {len(tracked)} tracked source files")
PY

# the wheel, installed into a fresh venv outside the checkout
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
python3 -m venv "$work/venv"
"$work/venv/bin/pip" install --quiet --disable-pip-version-check --no-cache-dir "$wheel"
cp "$root/robots/planar3.urdf" "$work/planar3.urdf"
cd "$work"
"$work/venv/bin/python" - <<'PY'
import math
import numpy as np
import rbd

model = rbd.Model.from_urdf("planar3.urdf")
data = model.create_data()
q = np.array([math.pi, -math.pi / 2, 0.0])
tau = rbd.rnea(model, data, q, np.full(3, 0.5), np.ones(3))
expected = [106.25, 56.666666666666664, 18.75]  # the README's example, N m
assert np.allclose(tau, expected, rtol=0, atol=1e-9), tau
assert "site-packages" in rbd.__file__, rbd.__file__
print(f"rbd {rbd.__version__} from its wheel, outside the checkout: tau = {tau}")
PY
echo "wheel smoke test passed"
