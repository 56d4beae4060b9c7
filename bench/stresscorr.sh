#!/usr/bin/env bash
# Benchmark of stresscorr: twelve synthetic systems ({iso, aniso} x six mu)
# of CELLS cells each (default 25,000: about 300,000 cells, the size of the
# study's twelve packings of 50,000 discs), fits and figures included.
# Prints each wall time and the median of RUNS runs.
#
#   bench/stresscorr.sh [BUILD_DIR] [RUNS] [CELLS]
set -euo pipefail
build=${1:-build/release}
runs=${2:-5}
cells=${3:-25000}
work=$(mktemp -d /tmp/stresscorr_bench.XXXXXX)
trap 'rm -rf "$work"' EXIT

seed=1
for protocol in iso aniso; do
  for mu in 0.01 0.1 0.2 0.5 1 10; do
    "$build/bin/synthetic_cell_folders" "$work/in/${protocol}_mu$mu" --cells "$cells" \
      --protocol "$protocol" --mu "$mu" --seed $seed
    seed=$((seed + 1))
  done
done
du -sh "$work/in" | sed 's/^/input: /'

# Wall time and CPU time (user + sys, gnuplot included): the machine is
# shared, so the load average is printed too.
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
walls=()
for run in $(seq "$runs"); do
  /usr/bin/time -f "%e %U %S" -o "$work/time" \
    "$build/bin/stresscorr" "$work"/in/* -o "$work/out" --require-figures > /dev/null 2>&1
  read -r wall user sys < "$work/time"
  walls+=("$wall")
  echo "run $run: wall ${wall}s, cpu $(echo "$user + $sys" | bc)s"
done
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
printf '%s\n' "${walls[@]}" | sort -n | awk '{a[NR]=$1} END {print "median wall: " a[int((NR+1)/2)] "s over " NR " runs"}'
