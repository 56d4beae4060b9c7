#!/usr/bin/env bash
# Installs the dependencies, builds (Release) and runs the main job: the
# whole study on its `quick` preset, into out/study-quick (REPORT.md there).
# Extra arguments go to `study`, e.g. `--preset tiny` or `--preset paper`.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)"
out=out/study-quick
for arg in "$@"; do
  case "$arg" in --preset=*) out="out/study-${arg#--preset=}" ;; esac
done
prev=""
for arg in "$@"; do
  [ "$prev" = "--preset" ] && out="out/study-$arg"
  prev="$arg"
done
exec build/release/bin/study -o "$out" "$@"
