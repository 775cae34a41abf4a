#!/usr/bin/env bash
# Counts the instructions of one energy+force evaluation of the 1024-cell benchmark tissue under
# valgrind's callgrind (deterministic, unlike wall time on shared machines) and fails when it
# exceeds the committed budget in benches/callgrind_budget.txt by more than 10%.
# Per evaluation = (Ir of 11 evaluations - Ir of 1 evaluation) / 10, so setup cost cancels.
# The AVX2 path is measured: valgrind does not emulate AVX-512.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --example kernel_loop --quiet
count() {
  local out
  out=$(mktemp)
  MONOLAYER_SIMD=avx2 valgrind --tool=callgrind --callgrind-out-file="$out" \
    target/release/examples/kernel_loop "$1" >/dev/null 2>&1
  awk '/^summary:/ {print $2}' "$out"
  rm -f "$out"
}
ir1=$(count 1)
ir11=$(count 11)
per_eval=$(( (ir11 - ir1) / 10 ))
budget=$(grep -v '^#' benches/callgrind_budget.txt | head -n 1 | tr -d '[:space:]')
limit=$(( budget + budget / 10 ))
echo "kernel budget: ${per_eval} instructions per 1024-cell evaluation (budget ${budget}, limit ${limit})"
if (( per_eval > limit )); then
  echo "kernel budget exceeded: ${per_eval} > ${limit}; if the increase is deliberate, re-measure and update benches/callgrind_budget.txt" >&2
  exit 1
fi
if (( per_eval * 10 < budget * 9 )); then
  echo "note: the kernel is more than 10% below its budget; lower benches/callgrind_budget.txt to ${per_eval} to keep the guard tight"
fi
