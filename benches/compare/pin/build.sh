#!/usr/bin/env bash
# Build bench.cpp (generic x86-64, -O3 -DNDEBUG: the project's reference Pinocchio variant) against
# the Pinocchio/Eigen/Boost/urdfdom headers and libraries of the PyPI `pin` wheel (cmeel packages).
#   build.sh VENV OUT_BINARY     (~4-5 min of one core: heavy templates)
# Adapted from the project's Pinocchio recipe (its build.sh, `generic` variant only).
set -euo pipefail
VENV=$1; OUT=$2
SRC="$(cd "$(dirname "$0")" && pwd)/bench.cpp"
P=$("$VENV/bin/python" -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')/cmeel.prefix
CXX=${CXX:-g++}
FLAGS=(-O3 -DNDEBUG)
COMMON=(-std=c++17 -I"$P/include" -I"$P/include/eigen3" -I"$P/include/urdfdom" -I"$P/include/urdfdom_headers"
  -DPINOCCHIO_WITH_URDFDOM -DPINOCCHIO_URDFDOM_HEADERS_MAJOR_VERSION=3
  -DPINOCCHIO_URDFDOM_HEADERS_MINOR_VERSION=0 -DPINOCCHIO_URDFDOM_HEADERS_PATCH_VERSION=0
  -DBOOST_MPL_LIMIT_LIST_SIZE=30 -DBOOST_MPL_LIMIT_VECTOR_SIZE=30
  -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS -DBOOST_FUSION_INVOKE_MAX_ARITY=12
  -Wno-deprecated-declarations -Wno-stringop-overread -Wno-array-bounds -Wno-stringop-overflow)
LIBS=(-L"$P/lib" -Wl,-rpath,"$P/lib" -lpinocchio_parsers -lpinocchio_default -lurdfdom_model)
mkdir -p "$(dirname "$OUT")"
rm -f "$OUT" "$OUT.flags"
"$CXX" "${FLAGS[@]}" "${COMMON[@]}" "$SRC" -o "$OUT.tmp" "${LIBS[@]}"
mv "$OUT.tmp" "$OUT"
echo "$CXX ${FLAGS[*]} ($("$CXX" --version | head -1))" > "$OUT.flags"
