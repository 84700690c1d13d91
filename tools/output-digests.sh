#!/usr/bin/env bash
# Runs the rbd-sim binary over every shipped scenario (compare with files, compare --json, run
# --json, the bare paper command), every robot's info, three evals, two failing commands and a
# 192-run sweep, and writes one md5 line per output file (paths relative to the run folder) to
# OUT_FILE: diff two of them to prove a change left every output byte-identical. Parquet rows
# are left out (their wall_time column differs between runs) and so is the manifest's
# git_commit line. The sweep manifest's spec_hash depends on REPO_DIR's absolute path.
# Usage: tools/output-digests.sh RBD_SIM_BINARY REPO_DIR OUT_FILE (the run folder is kept and
# named on the last line; delete it after looking).
set -uo pipefail
bin=$(realpath "$1"); repo=$(realpath "$2"); out=$(realpath -m "$3")
work=$(mktemp -d); cd "$repo"
run() { local name="$1"; shift; "$bin" "$@" > "$work/$name.stdout" 2> "$work/$name.stderr"; echo "$?" > "$work/$name.rc"; }
for s in scenarios/*.json; do n=$(basename "$s" .json); run "compare-$n" compare --scenario "$s" --out "$work/compare-$n"; run "comparejson-$n" compare --scenario "$s" --json --no-csv --out "$work/cj-$n"; done
run paper --urdf robots/planar3.urdf --out "$work/paper"
run runjson run --scenario scenarios/paper.json --method norm-switching --alpha 50 --json --out "$work/runjson"
for r in robots/*.urdf; do n=$(basename "$r" .urdf); run "info-$n" info --urdf "$r"; done
run eval-iiwa eval --urdf robots/iiwa.urdf --q 0,0.5,0,-1,0,1,0 --v 0.1,0,0,0,0,0,0 --json
run eval-panda eval --urdf robots/panda_arm.urdf --q 0,0.5,0,-1,0,1,0 --v 0.1,0,0,0,0,0,0 --a 1,1,1,1,1,1,1
run eval-planar eval --urdf robots/planar3.urdf --q 0.1,0.2,0.3
run err-q eval --urdf robots/iiwa.urdf --q 0,0.5
run err-scenario compare --scenario /nonexistent.json
cat > "$work/sweep.json" <<JSON
{ "name": "digest", "scenario": "$repo/scenarios/paper.json", "samples": 24, "seed": 7,
  "q0": { "around_deg": [180, -90, 0], "spread_deg": 20 }, "path": { "length": [0.2, 2.0] } }
JSON
run sweep sweep --spec "$work/sweep.json" --out "$work/sweep" --threads 2 --json
( cd "$work" && find . -type f ! -name 'sweep.json' | sort | while read -r f; do
    case "$f" in *.parquet) ;; *) echo "$(sed "s#$work#WORK#g; s#$repo#REPO#g; /\"git_commit\"/d" "$f" | md5sum | cut -c1-32) $f";; esac
  done ) > "$out"
echo "$(wc -l < "$out") files; kept in $work"
