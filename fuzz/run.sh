#!/usr/bin/env bash
# fuzz/run.sh TARGET SECONDS: run one cargo-fuzz target, seeded with the shipped inputs.
set -euo pipefail
target=${1:?usage: fuzz/run.sh urdf|scenario SECONDS}
seconds=${2:-300}
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
case $target in
  urdf) seeds=(robots tests/urdf-malformed tests/fixtures/urdf); max_len=65536 ;;
  scenario) seeds=(scenarios); max_len=4096 ;;
  *) echo "unknown target $target (urdf or scenario)" >&2; exit 2 ;;
esac
mkdir -p "fuzz/corpus/$target"
exec cargo +nightly fuzz run "$target" "fuzz/corpus/$target" "${seeds[@]}" -- \
  -dict="fuzz/$target.dict" -max_total_time="$seconds" -max_len="$max_len" \
  -timeout=10 -rss_limit_mb=4096
