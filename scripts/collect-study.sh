#!/usr/bin/env bash
# Copies what a reader of a finished study needs into DEST (for results/):
# REPORT.md, packings.csv (per-packing run times and checks), study.json, and
# stresscorr's tables, fits.json and SVG figures. Leaves out the packings, the
# cell tables, the PNG copies of the figures and the job bookkeeping, which
# are large or only of use to a rerun.
#
#   scripts/collect-study.sh STUDY_DIR DEST
set -euo pipefail

if [[ $# -ne 2 ]]; then
  echo "usage: $0 STUDY_DIR DEST" >&2
  exit 2
fi
study=$1
dest=$2
for file in REPORT.md packings.csv study.json stats/fits.json stats/tables.md; do
  if [[ ! -f "$study/$file" ]]; then
    echo "$0: $study/$file is missing: not a finished study folder" >&2
    exit 1
  fi
done

rm -rf "$dest"
mkdir -p "$dest/stats/figures"
cp "$study/REPORT.md" "$study/packings.csv" "$study/study.json" "$dest/"
cp "$study"/stats/*.csv "$study/stats/fits.json" "$study/stats/tables.md" "$dest/stats/"
cp "$study"/stats/figures/*.svg "$dest/stats/figures/"
echo "$0: $(du -sh "$dest" | cut -f1) in $dest"
