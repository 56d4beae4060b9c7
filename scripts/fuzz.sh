#!/usr/bin/env bash
# Fuzzes every packing reader (native, LAMMPS atom and contact dumps, CSV
# of discs) and the cell-table readers: builds the libFuzzer targets (CMake
# preset `fuzz`, clang) and runs each for SECONDS (default 20), seeded with the
# matching files under data/ (and, for the cell tables, the test folders of
# tests/stats/data) (copied to a temporary corpus; data/ is never
# written). Exits non-zero if a target crashes, hangs, leaks or allocates
# too much; the input that did it is kept in build/fuzz/artifacts/.
#   usage: scripts/fuzz.sh [SECONDS]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-20}"

cmake --preset fuzz >/dev/null
cmake --build --preset fuzz -j 2

corpus_root="$(mktemp -d)"
trap 'rm -rf "$corpus_root"' EXIT
artifacts="build/fuzz/artifacts"
mkdir -p "$artifacts"

# Seeds: data files whose content says which reader they are for.
seed() {  # seed TARGET GREP_PATTERN [FOLDER...]
  local target="$1" pattern="$2"
  shift 2
  mkdir -p "$corpus_root/$target"
  grep -rlE --binary-files=without-match --exclude='*.md' "$pattern" "${@:-data}" | while read -r file; do
    cp "$file" "$corpus_root/$target/$(echo "$file" | tr '/' '_')"
  done
}
seed fuzz_native_packing '^cellstress-packing'
seed fuzz_lammps_atom_dump '^ITEM: NUMBER OF ATOMS'
seed fuzz_lammps_contact_dump '^ITEM: NUMBER OF ENTRIES'
seed fuzz_csv_discs '^(id,|# cellstress )'
seed fuzz_cell_tables '^(cell,order,|disc,x,|cell_a,cell_b)|"format": "cellstress-cells"' data tests/stats/data

status=0
run() {  # run TARGET DICTIONARY
  local target="$1" dict="$2"
  echo "== $target: $(ls "$corpus_root/$target" | wc -l) seeds, ${seconds}s"
  # -timeout: an input taking over 10 s is a hang; -malloc_limit_mb: a
  # reader must not trust a claimed count with its memory.
  if ! "build/fuzz/bin/$target" "$corpus_root/$target" \
      -dict="fuzz/$dict" -max_total_time="$seconds" -max_len=16384 \
      -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=256 \
      -artifact_prefix="$artifacts/$target-" -print_final_stats=1 2>"$corpus_root/$target.log"; then
    tail -n 60 "$corpus_root/$target.log"
    echo "== $target FAILED (input kept in $artifacts/)"
    status=1
  else
    grep -E '^(stat::number_of_executed_units|Done)' "$corpus_root/$target.log" || true
  fi
}
run fuzz_native_packing native.dict
run fuzz_lammps_atom_dump lammps.dict
run fuzz_lammps_contact_dump lammps.dict
run fuzz_csv_discs csv_discs.dict
run fuzz_cell_tables cell_tables.dict
exit "$status"
