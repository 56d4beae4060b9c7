#!/usr/bin/env bash
# Runs the study's twelve systems (iso/aniso x mu 0.01 0.1 0.2 0.5 1 10) to
# the stop criteria at one N and prints one Markdown table row per system:
# wall time, steps, final phi, driven stress / kn, backbone z (from the
# rigidity analysis), residual after the polish, polish attempts and failed
# confirmations, floppy modes, stop reason.
# Usage: bench/solver_twelve.sh [N] [SEED] [BUILD_DIR] [compress options...]
# e.g.   bench/solver_twelve.sh 500 1 build/release --polish-at-ek-over-kn 1e-13
set -euo pipefail
n=${1:-500}
seed=${2:-1}
build=${3:-build/release}
shift $(( $# < 3 ? $# : 3 ))
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
echo "| protocol | mu | N | wall s | steps | phi | S/kn | backbone z | residual after | attempts | failed conf. | floppy | stop |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|"
for protocol in iso aniso; do
  for mu in 0.01 0.1 0.2 0.5 1 10; do
    file="$out/$protocol-$mu.packing"
    "$build/bin/compress" --protocol "$protocol" --mu "$mu" -N "$n" --seed "$seed" -o "$file" "$@" 2>/dev/null
    meta() { awk -v k="$1" '$1 == "meta" && $2 == k { print $3 }' "$file"; }
    z=$(awk '$1 == "meta" && $2 == "rigidity-contacts" { c = $3 } $1 == "meta" && $2 == "rigidity-backbone-discs" { d = $3 }
             END { if (d > 0) printf "%.3f", 2 * c / d; else print "-" }' "$file")
    printf "| %s | %s | %s | %.1f | %s | %.4f | %.3g | %s | %s | %s | %s | %s | %s |\n" "$protocol" "$mu" "$n" \
      "$(meta wall-seconds)" "$(meta steps)" "$(meta final-phi)" "$(meta Sigma-over-kn-driven)" "$z" \
      "$(meta residual-force-after | xargs -r printf '%.1e')" "$(meta polish-attempts)" \
      "$(meta failed-confirmations)" "$(meta floppy-modes)" "$(meta stop-reason)"
  done
done
