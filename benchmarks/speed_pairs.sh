#!/usr/bin/env bash
# The solver-speed measurements in one run: whole commands interleaved (after, before, ...), then the
# Newton-iteration anchors interleaved per size (before, after, DOLFINx, FElupe), rounds 1-2 with
# default threads and round 3 with one thread per library. See docs/performance.md.
#   bash benchmarks/speed_pairs.sh BEFORE_TREE AFTER_TREE [DOLFINX_PYTHON]
# Each tree has its own .venv (python -m venv .venv && .venv/bin/pip install -e .); the
# anchor script of AFTER_TREE is used for both trees (it imports the core by two names).
# DOLFINX_PYTHON: a Python 3.12 with dolfinx-solver-real (../shared/bench/README.md);
# FElupe runs in AFTER_TREE's venv if it has felupe. About 25 minutes on 2 cores.
set -euo pipefail
B=$(cd "$1" && pwd); A=$(cd "$2" && pwd); DX=${3:-}
BENCH=$(cd "$(dirname "$0")/../../shared/bench" 2>/dev/null && pwd || true)
OUT=$(mktemp -d); echo "outputs in $OUT"
t() { /usr/bin/time -f "%e s wall, %U s user, %S s sys" "$@"; }
for i in 1 2 3; do
  for tree in "$A" "$B"; do
    echo "== simulate --quick, $tree, pair $i"
    (cd "$OUT" && t "$tree/.venv/bin/sulcasym" simulate --support sliding --L 2 --quick --out "$OUT/sim" > "$OUT/sim_$(basename "$tree")_$i.out")
  done
done
for i in 1 2 3; do
  for tree in "$A" "$B"; do
    echo "== inner --recompute --quick, $tree, pair $i"
    (cd "$OUT" && t "$tree/.venv/bin/sulcasym" inner --recompute --quick > "$OUT/inner_$(basename "$tree")_$i.out")
  done
done
anchors() {
  for n in 33 75 135; do
    for tree in "$B" "$A"; do "$tree/.venv/bin/python" "$A/benchmarks/newton_iteration.py" --n $n --json || true; done
    if [ -n "$DX" ] && [ -n "$BENCH" ]; then "$DX" "$BENCH/dolfinx_newton.py" $n mumps q2p1disc | grep RESULT || true; fi
    if [ -n "$BENCH" ]; then "$A/.venv/bin/python" "$BENCH/felupe_newton.py" $n pardiso | grep RESULT || true; fi
  done
}
echo "== anchors, default threads"; anchors; anchors
echo "== anchors, one thread per library"
OMP_NUM_THREADS=1 MKL_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 anchors
