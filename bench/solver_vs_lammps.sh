#!/usr/bin/env bash
# The same dense compression in compress's engine and in LAMMPS, one after
# the other, on this machine: throughput in disc-steps/s for 1 and 2 cores
# (LAMMPS: 1 and 2 MPI ranks, its Debian build has no OpenMP pair styles)
# and the ratio (medians of REPEATS=3 alternating runs). Installs Debian's
# lammps if missing.
#
# Usage: bench/solver_vs_lammps.sh [N] [STEPS] [BUILD_DIR]
# The start: compress's random start at phi0 = 0.80 (N discs, mu 0.5) with
# its overlaps relaxed for 20000 steps; then STEPS steps of iso compression
# at true strain rate 1e-3 per time unit, kn 1e7, compress's default
# timestep and damping (examples/lammps/in.compress).
set -euo pipefail
# OpenMP threads wait at barriers as libgomp does by default (spin briefly,
# then sleep) unless OMP_WAIT_POLICY is set. On a machine whose cores are
# taken by other work, OMP_WAIT_POLICY=passive (sleep at once) is better:
# a spinning thread whose partner was descheduled wastes whole time slices.
n=${1:-10000}
steps=${2:-5000}
build=${3:-build/release}
here=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

if ! command -v lmp > /dev/null; then
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq lammps > /dev/null
fi
lmp -h > /dev/null || { echo "lmp does not run" >&2; exit 1; }

"$build/bin/compress" --protocol iso --mu 0.5 -N "$n" --seed 1 --phi0 0.80 --max-steps 20000 \
  -o "$work/start.packing" 2> /dev/null
"$build/bin/solver_bench" --lammps-data "$work/start.packing" "$work/start.data"

erate=1e-3
repeats=${REPEATS:-3}
median() { sort -g | awk '{ v[NR] = $1 } END { print v[int((NR + 1) / 2)] }'; }
declare -A rate
for threads in 1 2; do
  solver_runs="" lammps_runs=""
  for ((k = 0; k < repeats; ++k)); do  # alternate the two programs, keep the medians
    solver_runs+="$("$build/bin/solver_bench" "$work/start.packing" "$steps" "$erate" "$threads" | awk '{ print $2 }')"$'\n'
    (cd "$work" && mpirun --allow-run-as-root --oversubscribe -np "$threads" lmp -in "$here/examples/lammps/in.compress" \
      -var data start.data -var erate "$erate" -var steps "$steps" -log lammps.log > /dev/null)
    lammps_runs+="$(awk '/^Loop time of/ { print $9 * $12 / $4 }' "$work/lammps.log")"$'\n'
  done
  rate[solver$threads]=$(printf "%s" "$solver_runs" | median)
  rate[lammps$threads]=$(printf "%s" "$lammps_runs" | median)
done
printf "N %s, %s steps, OMP_WAIT_POLICY %s, machine: %s (%s cores), load average %s\n" "$n" "$steps" "${OMP_WAIT_POLICY:-default}" "$(lscpu | awk -F: '/Model name/ { gsub(/^ +/, "", $2); print $2 }')" "$(nproc)" "$(cut -d" " -f1 /proc/loadavg)"
printf "| cores | compress disc-steps/s | LAMMPS disc-steps/s | ratio |\n|---|---|---|---|\n"
for threads in 1 2; do
  awk -v t="$threads" -v s="${rate[solver$threads]}" -v l="${rate[lammps$threads]}" \
    'BEGIN { printf "| %s | %.3g | %.3g | %.2f |\n", t, s, l, s / l }'
done
awk -v s1="${rate[solver1]}" -v s2="${rate[solver2]}" -v l1="${rate[lammps1]}" -v l2="${rate[lammps2]}" \
  'BEGIN { printf "speed-up on 2 cores: compress %.2f, LAMMPS %.2f\n", s2 / s1, l2 / l1 }'
