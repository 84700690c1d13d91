#!/usr/bin/env bash
# rbd vs Pinocchio 4.1 (C++/Eigen) vs dynibo 0.5.3 (Rust): same URDFs, interleaved, one run.
# Developer tool, not CI (see README.md). Idempotent: every step is skipped when already done.
#
#   benches/compare/run.sh                # set up + build what is missing, 3 rounds, write results.md
#   ROUNDS=3 ROBOTS="panda_arm ur5" benches/compare/run.sh
#   SKIP_BUILD=1 benches/compare/run.sh   # reuse the binaries of the last run (no cargo, no g++)
#
# Everything built or downloaded goes outside the repository:
#   WORK           (default /work/pin-bench)     .venv with PyPI pin, urdf/, fixtures/, build/, bin/, raw/
#   DYNIBO_TARGET  (default /work/dynibo-target) cargo target dir of the dynibo harness
#   RBD_TARGET     (default $WORK/rbd-target)    cargo target dir of rbd
# rbd is built from RBD_SRC:
#   head (default): a clean `git archive HEAD` in $WORK/rbd-src (re-extracted when HEAD moves), so
#                   the timing is of a known commit even while others edit the working tree;
#   tree          : the working tree itself, uncommitted edits included (RBD_TARGET default <repo>/target).
set -euo pipefail
HERE=$(cd "$(dirname "$0")" && pwd)
REPO=$(cd "$HERE/../.." && pwd)
WORK=${WORK:-/work/pin-bench}
DYNIBO_TARGET=${DYNIBO_TARGET:-/work/dynibo-target}
RBD_SRC=${RBD_SRC:-head}
case $RBD_SRC in
  head) RBD_TARGET=${RBD_TARGET:-$WORK/rbd-target} ;;
  tree) RBD_TARGET=${RBD_TARGET:-$REPO/target} ;;
  *) echo "RBD_SRC must be head or tree" >&2; exit 2 ;;
esac
ROUNDS=${ROUNDS:-5}
ROBOTS=${ROBOTS:-"panda_arm iiwa ur5 planar3"}
# floating-base robots (free flyer, Pinocchio's joint order): rbd and Pinocchio only (dynibo's
# harness has no floating base); "" to skip
FLOATING=${FLOATING-"solo12 talos"}
PIN_ITERS=${PIN_ITERS:-50000}      # Pinocchio: median of 5 x PIN_ITERS calls per algorithm
FL_PIN_ITERS=${FL_PIN_ITERS:-5000} # the same on the floating bases (TALOS: ~0.1 ms a derivative call)
DYN_CALLS=${DYN_CALLS:-50000}      # dynibo: median of DYN_REPS x DYN_CALLS calls per algorithm
DYN_REPS=${DYN_REPS:-5}
RBD_REPEAT=${RBD_REPEAT:-3}        # rbd-sim bench runs per round (each 21 x 2000 calls; median taken)
WAIT_IDLE_S=${WAIT_IDLE_S:-20}     # before each timed process: wait up to this long for a quiet machine
OUT=${OUT:-$HERE/results.md}
CPU=${CPU:-1}                      # core the timed processes are pinned to

declare -A FRAME=([panda_arm]=panda_hand_tcp [iiwa]=lbr_iiwa_link_7 [ur5]=tool0 [planar3]=tip)
# URDF of each robot, the same file for all three libraries. planar3: the revolute (+-pi) copy in
# tests/fixtures: robots/planar3.urdf has `continuous` joints, which Pinocchio models as a
# (cos, sin) pair (nq = 2 per joint) that the benchmark harness does not sample; dynamics identical.
declare -A URDF=([panda_arm]=robots/panda_arm.urdf [iiwa]=robots/iiwa.urdf [ur5]=robots/ur5.urdf
                 [planar3]=tests/fixtures/urdf/planar3.urdf)
# floating-base robots: URDF, frame and Pinocchio fixture (tests/fixtures/<fixture>.json, which
# pin/bench.cpp --floating-base cross-checks against; it reads the URDF from urdf/ beside it)
declare -A FL_URDF=([solo12]=solo12.urdf [talos]=talos_reduced.urdf)
declare -A FL_FRAME=([solo12]=FL_FOOT [talos]=left_sole_link)
declare -A FL_FIXTURE=([solo12]=solo12_floating [talos]=talos_floating)

T0=$(date +%s)
log() { printf '[%4ds] %s\n' $(( $(date +%s) - T0 )) "$*"; }
mkdir -p "$WORK"/{urdf,fixtures,build,bin,raw}
PIN_BIN=$WORK/build/bench_generic
DYN_BIN=$WORK/bin/dynibo_bench
RBD_BIN=$WORK/bin/rbd-sim
STEPS=$WORK/raw/steps.tsv
: > "$STEPS"
step() { echo -e "$1\t$2" >> "$STEPS"; }   # name, seconds

# ---- 1. Python venv with Pinocchio 4.1.0 (PyPI `pin`) + the header-only cmeel deps ------------
t=$(date +%s)
if ! "$WORK/.venv/bin/python" -c 'import pinocchio, sys; sys.exit(pinocchio.__version__ != "4.1.0")' 2>/dev/null; then
  log "creating $WORK/.venv (PyPI pin 4.1.0, ~1.5 min)"
  [ -x "$WORK/.venv/bin/python" ] || "${PYTHON:-python3}" -m venv "$WORK/.venv"
  "$WORK/.venv/bin/pip" install -q --upgrade pip
  "$WORK/.venv/bin/pip" install -q "pin==4.1.0" "cmeel-eigen==3.4.1" "cmeel-urdfdom-headers==3.0.0"
fi
step venv $(( $(date +%s) - t ))

# ---- 2. URDFs + Pinocchio fixtures (the cross-check of both peer harnesses) ------------------
for r in $ROBOTS; do
  [ -n "${FRAME[$r]:-}" ] || { echo "unknown robot $r (known: ${!FRAME[*]})" >&2; exit 2; }
  cp "$REPO/${URDF[$r]}" "$WORK/urdf/$r.urdf"
done
mkdir -p "$WORK/floating/urdf"
for r in $FLOATING; do
  [ -n "${FL_FRAME[$r]:-}" ] || { echo "unknown floating robot $r (known: ${!FL_FRAME[*]})" >&2; exit 2; }
  cp "$REPO/tests/fixtures/urdf/${FL_URDF[$r]}" "$WORK/floating/urdf/"
  cp "$REPO/tests/fixtures/${FL_FIXTURE[$r]}.json" "$WORK/floating/"
done
log "fixtures: $WORK/fixtures (Pinocchio ground truth, checked against closed forms / finite differences)"
"$WORK/.venv/bin/python" "$HERE/pin/gen_fixtures.py" "$WORK" > "$WORK/raw/gen_fixtures.log"

# ---- 3. builds ------------------------------------------------------------------------------
if [ "${SKIP_BUILD:-0}" != 1 ]; then
  pids=()
  t=$(date +%s)
  if [ ! -x "$PIN_BIN" ] || [ "$HERE/pin/bench.cpp" -nt "$PIN_BIN" ] || [ "$HERE/pin/build.sh" -nt "$PIN_BIN" ]; then
    log "building Pinocchio bench (g++ -O3, generic x86-64; ~4-5 min of one core) -> $WORK/build/pin-build.log"
    ( "$HERE/pin/build.sh" "$WORK/.venv" "$PIN_BIN" > "$WORK/build/pin-build.log" 2>&1 \
      && echo "pin_build	$(( $(date +%s) - t ))" >> "$STEPS" ) &
    pids+=($!)
  fi
  # dynibo harness: standalone cargo project (empty [workspace] table), fat LTO, own target dir
  log "building dynibo harness (cargo --release, fat LTO) -> $WORK/build/dynibo-build.log"
  ( cd "$HERE/dynibo" && CARGO_TARGET_DIR=$DYNIBO_TARGET cargo build --release --locked > "$WORK/build/dynibo-build.log" 2>&1 \
    && cp "$DYNIBO_TARGET/release/dynibo_bench" "$DYN_BIN" && echo "dynibo_build	$(( $(date +%s) - t ))" >> "$STEPS" ) &
  pids+=($!)
  # rbd: the release profile of the workspace (fat LTO, codegen-units = 1)
  REV=$(git -C "$REPO" rev-parse HEAD)
  if [ "$RBD_SRC" = head ]; then
    RBD_DIR=$WORK/rbd-src
    if [ "$(cat "$RBD_DIR/.rbd-compare-rev" 2>/dev/null)" != "$REV" ]; then
      log "exporting rbd $(git -C "$REPO" rev-parse --short HEAD) (git archive HEAD) -> $RBD_DIR"
      rm -rf "$RBD_DIR" && mkdir -p "$RBD_DIR"
      git -C "$REPO" archive --format=tar "$REV" | tar -x -C "$RBD_DIR"
      echo "$REV" > "$RBD_DIR/.rbd-compare-rev"
    fi
    DIRTY=0
  else
    RBD_DIR=$REPO
    DIRTY=$(git -C "$REPO" status --porcelain -- crates Cargo.toml Cargo.lock | wc -l)
  fi
  printf 'rbd_src=%s\nrbd_git=%s\nrbd_dirty_files=%s\n' "$RBD_SRC" "$(git -C "$REPO" rev-parse --short "$REV")" "$DIRTY" > "$WORK/bin/rbd-sim.info.new"
  log "building rbd-sim from $RBD_DIR (cargo build --release -p rbd-cli, fat LTO; 1-4 min, ~6 min from scratch) -> $WORK/build/rbd-build.log"
  ( cd "$RBD_DIR" && CARGO_TARGET_DIR=$RBD_TARGET cargo build --release -p rbd-cli > "$WORK/build/rbd-build.log" 2>&1 \
    && cp "$RBD_TARGET/release/rbd-sim" "$RBD_BIN" && mv "$WORK/bin/rbd-sim.info.new" "$WORK/bin/rbd-sim.info" \
    && echo "rbd_build	$(( $(date +%s) - t ))" >> "$STEPS" ) &
  pids+=($!)
  rc=0
  for p in "${pids[@]}"; do wait "$p" || rc=1; done
  if [ $rc != 0 ]; then
    echo "a build failed; logs in $WORK/build/*-build.log:" >&2
    tail -n 15 "$WORK"/build/*-build.log >&2
    exit 1
  fi
  log "builds done"
fi
for b in "$PIN_BIN" "$DYN_BIN" "$RBD_BIN"; do [ -x "$b" ] || { echo "missing $b (run without SKIP_BUILD=1)" >&2; exit 1; }; done
# (the binaries are copied to $WORK/bin so that a rebuild by someone else during the timing
#  cannot swap them mid-run)

# ---- 4. interleaved timing -------------------------------------------------------------------
PIN=(); command -v taskset >/dev/null && PIN=(taskset -c "$CPU")
RAW=$WORK/raw
rm -f "$RAW"/{rbd,pin,dyn}_*.json "$RAW"/*.log.txt
LOADS=$RAW/loadavg.tsv
echo -e "round\trobot\tpeer\tloadavg_1_5_15\tbusy_fraction_before\twaited_s" > "$LOADS"

# busy fraction of all CPUs over 1 s, from /proc/stat
busy() {
  local a b
  read -r _ a1 a2 a3 a4 a5 a6 a7 _ < /proc/stat; sleep 1
  read -r _ b1 b2 b3 b4 b5 b6 b7 _ < /proc/stat
  local tot=$(( (b1+b2+b3+b4+b5+b6+b7) - (a1+a2+a3+a4+a5+a6+a7) )) idle=$(( (b4+b5) - (a4+a5) ))
  echo "$(( 1000 - 1000 * idle / (tot > 0 ? tot : 1) ))"   # per mille
}
# wait up to WAIT_IDLE_S for < 30 % busy (i.e. nobody else is using a whole core), log it either way
quiet() {
  local start=$(date +%s) b
  while :; do
    b=$(busy)
    if (( b < 300 )) || (( $(date +%s) - start >= WAIT_IDLE_S )); then break; fi
  done
  printf '%s\t%s\t%s\t%s\t0.%03d\t%d\n' "$1" "$2" "$3" "$(cut -d' ' -f1-3 /proc/loadavg)" "$b" $(( $(date +%s) - start )) >> "$LOADS"
}
run_rbd() {
  # rbd-sim bench times 21 x 2000 calls per algorithm (~10x fewer than the peers' 5 x 50 000);
  # RBD_REPEAT back-to-back runs give it a comparable time window (report: median of the runs)
  quiet "$1" "$2" rbd
  for i in $(seq 1 "$RBD_REPEAT"); do
    "${PIN[@]}" "$RBD_BIN" bench --urdf "$WORK/urdf/$2.urdf" --frame "${FRAME[$2]}" --json > "$RAW/rbd_$2_$1.$i.json"
  done
}
run_pin() {
  quiet "$1" "$2" pinocchio
  BENCH_ITERS=$PIN_ITERS "${PIN[@]}" "$PIN_BIN" generic "$RAW/pin_$2_$1.json" "$WORK/fixtures/$2.json" >> "$RAW/pin.log.txt"
}
run_dyn() {
  quiet "$1" "$2" dynibo
  "${PIN[@]}" "$DYN_BIN" bench --urdf-dir "$WORK/urdf" --fixtures-dir "$WORK/fixtures" --robots "$2" \
    --calls "$DYN_CALLS" --reps "$DYN_REPS" --warmup 5000 --out "$RAW/dyn_$2_$1.json" >> "$RAW/dyn.log.txt"
}
# floating bases: `rbd-sim bench --floating-base --joint-order pinocchio` (Pinocchio's order, so
# that the free flyer's and the joints' coordinates mean the same) against bench.cpp
# --floating-base (JointModelFreeFlyer); raw files rbd_<robot>-floating_<round>.*.json
run_rbd_floating() {
  quiet "$1" "$2-floating" rbd
  for i in $(seq 1 "$RBD_REPEAT"); do
    "${PIN[@]}" "$RBD_BIN" bench --urdf "$WORK/floating/urdf/${FL_URDF[$2]}" --frame "${FL_FRAME[$2]}" \
      --floating-base --joint-order pinocchio --json > "$RAW/rbd_$2-floating_$1.$i.json"
  done
}
run_pin_floating() {
  quiet "$1" "$2-floating" pinocchio
  BENCH_ITERS=$FL_PIN_ITERS "${PIN[@]}" "$PIN_BIN" --floating-base floating "$RAW/pin_$2-floating_$1.json" \
    "$WORK/floating/${FL_FIXTURE[$2]}.json" >> "$RAW/pin.log.txt"
}
t=$(date +%s)
LOAD_START=$(cut -d' ' -f1-3 /proc/loadavg)
for round in $(seq 1 "$ROUNDS"); do
  for robot in $ROBOTS; do
    # rotate the order every round so no library always runs first (or right after a build)
    case $(( round % 3 )) in
      1) order="rbd pin dyn" ;; 2) order="pin dyn rbd" ;; 0) order="dyn rbd pin" ;;
    esac
    log "round $round/$ROUNDS $robot: $order (load $(cut -d' ' -f1-3 /proc/loadavg))"
    for p in $order; do "run_$p" "$round" "$robot"; done
  done
  for robot in $FLOATING; do
    case $(( round % 2 )) in 1) order="rbd pin" ;; 0) order="pin rbd" ;; esac
    log "round $round/$ROUNDS $robot (floating base): $order (load $(cut -d' ' -f1-3 /proc/loadavg))"
    for p in $order; do "run_${p}_floating" "$round" "$robot"; done
  done
done
LOAD_END=$(cut -d' ' -f1-3 /proc/loadavg)
step timing $(( $(date +%s) - t ))

# ---- 5. report ------------------------------------------------------------------------------
{
  echo "cpu_model=$(lscpu | sed -n 's/^Model name: *//p' | head -1)"
  echo "nproc=$(nproc)"
  echo "date=$(date -u +%Y-%m-%dT%H:%M:%SZ)"
  echo "load_start=$LOAD_START"
  echo "load_end=$LOAD_END"
  echo "rustc=$(rustc -V)"
  echo "gxx=$(g++ --version | head -1)"
  echo "pinocchio=$("$WORK/.venv/bin/python" -c 'import pinocchio; print(pinocchio.__version__)')"
  echo "pin_flags=$(cat "$PIN_BIN.flags" 2>/dev/null || echo '?')"
  echo "dynibo=$(sed -n '/^name = "dynibo"$/{n;s/version = "\(.*\)"/\1/p}' "$HERE/dynibo/Cargo.lock")"
  cat "$WORK/bin/rbd-sim.info"   # rbd_src, rbd_git, rbd_dirty_files: recorded when rbd-sim was built
  echo "rounds=$ROUNDS"
  echo "pin_iters=$PIN_ITERS"
  echo "fl_pin_iters=$FL_PIN_ITERS"
  echo "dyn_calls=$DYN_CALLS"
  echo "dyn_reps=$DYN_REPS"
  echo "rbd_repeat=$RBD_REPEAT"
  echo "taskset=${PIN[*]:-none}"
  echo "wall_s=$(( $(date +%s) - T0 ))"
} > "$RAW/meta.env"
python3 "$HERE/report.py" "$RAW" $ROBOTS $(for r in $FLOATING; do echo "$r-floating"; done) > "$OUT"
log "wrote $OUT"
cat "$OUT"
