#!/usr/bin/env bash
# Protocol sensitivity of the published quantities: iso, mu 0.5 and 10,
# N = 5,000, 3 seeds, under the default protocol and one change at a time
# of the compression rate (inertial number 1e-2, 1e-4; default 1e-3) and
# of the restitution (0.14, 0.5; default 0.2: the cut dashpot reaches no
# lower than exp(-2) = 0.135, critical damping). Five studies, one after the
# other (each resumable: rerun the same command), then the table:
#
#   scripts/protocol-study.sh OUTDIR [TABLE] [BIN_DIR]
#
# OUTDIR/base, OUTDIR/inertial1e-2, ... are ordinary study folders; TABLE
# (default OUTDIR/protocol.md) is `study --compare` over them. About four
# hours on one core of a 2-core machine.
set -euo pipefail

if [[ $# -lt 1 || $# -gt 3 ]]; then
  echo "usage: $0 OUTDIR [TABLE] [BIN_DIR]" >&2
  exit 2
fi
out=$1
table=${2:-$out/protocol.md}
bin=${3:-$(cd "$(dirname "$0")/.." && pwd)/build/release/bin}

names=(base inertial1e-2 inertial1e-4 restitution0.14 restitution0.5)
options=("" --inertial-number=1e-2 --inertial-number=1e-4 --restitution=0.14 --restitution=0.5)
mkdir -p "$out"
for k in "${!names[@]}"; do
  extra=()
  [[ -n "${options[$k]}" ]] && extra=(--compress-option="${options[$k]}")
  echo "[protocol] ${names[$k]}: study into $out/${names[$k]} (log $out/${names[$k]}.log)" >&2
  "$bin/study" -N 5000 --seeds 3 --protocols iso --mu 0.5,10 --jobs 1 --bin-dir "$bin" \
    -o "$out/${names[$k]}" "${extra[@]}" >> "$out/${names[$k]}.log" 2>&1
done
dirs=()
for name in "${names[@]}"; do dirs+=("$out/$name"); done
"$bin/study" --compare "${dirs[@]}" --table "$table"
