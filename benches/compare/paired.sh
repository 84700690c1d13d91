#!/usr/bin/env bash
# rbd against dynibo and Pinocchio in many short back-to-back rounds, for a host whose speed
# drifts.
# Developer tool, not CI. Reuses the binaries and URDFs `run.sh` built (run it once first).
#
#   benches/compare/paired.sh                  # 12 rounds on the iiwa
#   PAIRS=20 ROBOT=panda_arm benches/compare/paired.sh
#
# Why: on a shared host the speed of the core moves by up to 1.6x over minutes (no steal time
# shows it; rbd's RNEA read 390-640 ns within one hour), and `run.sh` times each library for
# tens of seconds in turn, so a round can set a slow phase of one library against a fast phase
# of the other. Here each pair is one `rbd-sim bench` (21 x 2000 calls per algorithm), one
# dynibo run (3 x 20,000 calls) and one Pinocchio run (3 x 20,000 calls), seconds apart, in
# rotating order; rbd / the faster peer is taken per pair and the median over the pairs
# reported, with the spread of the middle half.
set -euo pipefail
HERE=$(cd "$(dirname "$0")" && pwd)
WORK=${WORK:-/work/pin-bench}
PAIRS=${PAIRS:-12}
ROBOT=${ROBOT:-iiwa}
CPU=${CPU:-1}
declare -A FRAME=([panda_arm]=panda_hand_tcp [iiwa]=lbr_iiwa_link_7 [ur5]=tool0)
RBD_BIN=${RBD_BIN:-$WORK/bin/rbd-sim}  # or any rbd-sim build, e.g. target/release/rbd-sim
DYN_BIN=$WORK/bin/dynibo_bench
PIN_BIN=$WORK/build/bench_generic
for b in "$RBD_BIN" "$DYN_BIN" "$PIN_BIN"; do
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
run_pin() {
  BENCH_ITERS=20000 taskset -c "$CPU" "$PIN_BIN" generic "$OUT/pin_$1.json" \
    "$WORK/fixtures/$ROBOT.json" > /dev/null
}
for p in $(seq 1 "$PAIRS"); do
  case $(( p % 3 )) in
    1) run_rbd "$p"; run_dyn "$p"; run_pin "$p" ;;
    2) run_dyn "$p"; run_pin "$p"; run_rbd "$p" ;;
    0) run_pin "$p"; run_rbd "$p"; run_dyn "$p" ;;
  esac
done
python3 - "$OUT" "$PAIRS" "$ROBOT" <<'PY'
import json, statistics as st, sys
out, pairs, robot = sys.argv[1], int(sys.argv[2]), sys.argv[3]
# the rows of report.py that both peers have: label, rbd key, Pinocchio key, dynibo key
rows = [("fk", "fk", "fk_pos", "fk_all"), ("rnea", "rnea", "rnea", "rnea"),
        ("crba", "crba", "crba", "crba"), ("aba", "aba", "aba", "aba"),
        ("nle", "nle", "nle", "nle"), ("jacobian", "jacobian", "jac_frame", "jac"),
        ("jdot_qdot ↔ J̇q̇", "jdot_qdot", "dJv_frame", "dJv")]
ps = range(1, pairs + 1)
rbd = [json.load(open(f"{out}/rbd_{p}.json"))["results"] for p in ps]
dyn = [json.load(open(f"{out}/dyn_{p}.json"))["robots"][0]["timings"] for p in ps]
pin = [json.load(open(f"{out}/pin_{p}.json"))["robots"][robot]["median_ns"] for p in ps]
print("| algorithm | rbd ns | Pinocchio ns | dynibo ns | rbd / faster peer, per round: median | middle half |")
print("|---|---:|---:|---:|---:|---:|")
for label, rk, pk, dk in rows:
    r = [x[rk] for x in rbd]
    pn = [x[pk] for x in pin]
    d = [x[dk]["median_ns"] for x in dyn]
    ratios = sorted(a / min(b, c) for a, b, c in zip(r, pn, d))
    q = st.quantiles(ratios, n=4)
    print(f"| {label} | {st.median(r):,.0f} | {st.median(pn):,.0f} | {st.median(d):,.0f} | "
          f"{st.median(ratios):.2f} | {q[0]:.2f}–{q[2]:.2f} |")
PY
