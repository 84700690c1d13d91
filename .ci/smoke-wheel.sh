#!/usr/bin/env bash
# The Python package as a packager or an index gets it: maturin builds the abi3 wheel and the
# sdist of python/; a fresh venv outside the checkout builds the package from the sdist alone
# (pip, with maturin as the PEP 517 backend), installs it, loads a URDF and runs one RNEA.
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

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
python3 -m venv "$work/venv"
# the build from the sdist compiles everything from the sdist's own crates, in a target
# directory of its own (a shared one would take the checkout's artifacts for the sdist's crates,
# whose paths relative to the workspace are the same), and no pip cache gives an older wheel.
# The dev profile: this checks that the sdist is complete and builds (fat LTO would double
# this step).
MATURIN_PEP517_ARGS="--profile dev" CARGO_TARGET_DIR="$work/target" "$work/venv/bin/pip" install --quiet --disable-pip-version-check --no-cache-dir \
    --no-binary rbd "$sdist"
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
print(f"rbd {rbd.__version__} from its sdist, outside the checkout: tau = {tau}")
PY
echo "wheel smoke test passed"
