#!/usr/bin/env bash
# rbd against dynibo in many short back-to-back pairs, for a host whose speed drifts.
# Developer tool, not CI. Reuses the binaries and URDFs `run.sh` built (run it once first).
#
#   benches/compare/paired.sh                  # 12 pairs on the iiwa
#   PAIRS=20 ROBOT=panda_arm benches/compare/paired.sh
#
# Why: on a shared host the speed of the core moves by up to 1.6x over minutes (no steal time
# shows it; rbd's RNEA read 390-640 ns within one hour), and `run.sh` times each library for
# tens of seconds in turn, so a round can set a slow phase of one library against a fast phase
# of the other. Here each pair is one `rbd-sim bench` (21 x 2000 calls per algorithm) and one
# dynibo run (3 x 20,000 calls), seconds apart, in alternating order; the ratio is taken per
# pair and the median over the pairs reported, with the spread of the middle half.
set -euo pipefail
HERE=$(cd "$(dirname "$0")" && pwd)
WORK=${WORK:-/work/pin-bench}
PAIRS=${PAIRS:-12}
ROBOT=${ROBOT:-iiwa}
CPU=${CPU:-1}
declare -A FRAME=([panda_arm]=panda_hand_tcp [iiwa]=lbr_iiwa_link_7 [ur5]=tool0)
RBD_BIN=${RBD_BIN:-$WORK/bin/rbd-sim}  # or any rbd-sim build, e.g. target/release/rbd-sim
DYN_BIN=$WORK/bin/dynibo_bench
for b in "$RBD_BIN" "$DYN_BIN"; do
  [ -x "$b" ] || { echo "missing $b: run benches/compare/run.sh first" >&2; exit 1; }
done
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
echo "rbd: $("$RBD_BIN" --version); dynibo harness: $DYN_BIN; $ROBOT, $PAIRS pairs, core $CPU; load $(cut -d' ' -f1-3 /proc/loadavg)"
run_rbd() {
  taskset -c "$CPU" "$RBD_BIN" bench --urdf "$WORK/urdf/$ROBOT.urdf" --frame "${FRAME[$ROBOT]}" \
    --json > "$OUT/rbd_$1.json"
}
run_dyn() {
  taskset -c "$CPU" "$DYN_BIN" bench --urdf-dir "$WORK/urdf" --fixtures-dir "$WORK/fixtures" \
    --robots "$ROBOT" --calls 20000 --reps 3 --warmup 2000 --out "$OUT/dyn_$1.json" > /dev/null
}
for p in $(seq 1 "$PAIRS"); do
  if (( p % 2 )); then run_rbd "$p"; run_dyn "$p"; else run_dyn "$p"; run_rbd "$p"; fi
done
python3 - "$OUT" "$PAIRS" <<'PY'
import json, statistics as st, sys
out, pairs = sys.argv[1], int(sys.argv[2])
# the rows of report.py that dynibo has: label, rbd key, dynibo key
rows = [("fk", "fk", "fk_all"), ("rnea", "rnea", "rnea"), ("crba", "crba", "crba"),
        ("aba", "aba", "aba"), ("nle", "nle", "nle"), ("jacobian", "jacobian", "jac"),
        ("jdot_qdot ↔ J̇q̇", "jdot_qdot", "dJv")]
rbd = [json.load(open(f"{out}/rbd_{p}.json"))["results"] for p in range(1, pairs + 1)]
dyn = [json.load(open(f"{out}/dyn_{p}.json"))["robots"][0]["timings"] for p in range(1, pairs + 1)]
print("| algorithm | rbd ns (median) | dynibo ns (median) | rbd/dynibo per pair: median | middle half |")
print("|---|---:|---:|---:|---:|")
for label, rk, dk in rows:
    r = [x[rk] for x in rbd]
    d = [x[dk]["median_ns"] for x in dyn]
    ratios = sorted(a / b for a, b in zip(r, d))
    q = st.quantiles(ratios, n=4)
    print(f"| {label} | {st.median(r):,.0f} | {st.median(d):,.0f} | {st.median(ratios):.2f} | {q[0]:.2f}–{q[2]:.2f} |")
PY
