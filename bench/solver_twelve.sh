#!/usr/bin/env bash
# Runs the study's twelve systems (iso/aniso x mu 0.01 0.1 0.2 0.5 1 10) to
# the stop criteria at one N and prints one Markdown table row per system:
# wall time, steps, final phi, driven stress / kn, stop reason.
# Usage: bench/solver_twelve.sh [N] [SEED] [BUILD_DIR]
set -euo pipefail
n=${1:-500}
seed=${2:-1}
build=${3:-build/release}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
echo "| protocol | mu | N | wall s | steps | phi | S/kn | stop |"
echo "|---|---|---|---|---|---|---|---|"
for protocol in iso aniso; do
  for mu in 0.01 0.1 0.2 0.5 1 10; do
    file="$out/$protocol-$mu.packing"
    "$build/bin/compress" --protocol "$protocol" --mu "$mu" -N "$n" --seed "$seed" -o "$file" 2>/dev/null
    meta() { awk -v k="$1" '$1 == "meta" && $2 == k { print $3 }' "$file"; }
    printf "| %s | %s | %s | %.1f | %s | %.4f | %.3g | %s |\n" "$protocol" "$mu" "$n" "$(meta wall-seconds)" \
      "$(meta steps)" "$(meta final-phi)" "$(meta Sigma-over-kn-driven)" "$(meta stop-reason)"
  done
done
