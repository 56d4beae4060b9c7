#!/usr/bin/env bash
# The same dense compression in compress's engine and in LAMMPS, one after
# the other, on this machine: throughput in disc-steps/s for 1 and 2 cores
# (LAMMPS: 1 and 2 MPI ranks, its Debian build has no OpenMP pair styles),
# the ratios (medians of REPEATS=3 rounds of the four runs), and the
# machine's own two-core ceiling: two independent one-core runs at once.
# Installs Debian's lammps if missing.
#
# Usage: bench/solver_vs_lammps.sh [N] [STEPS] [BUILD_DIR] [START]
# The start: compress's random start at phi0 = 0.80 (N discs, mu 0.5) with
# its overlaps relaxed for 20000 steps with the drag of 0.01 (the start of
# every measurement in bench/solver.md: a dense gas, about 0.26 contacts
# per disc at N = 10,000), or the packing START (N is then its size; for
# example a jammed packing of compress, 1.3 contacts per disc); then STEPS
# steps of iso compression at true strain rate 1e-3 per time unit, kn 1e7,
# compress's default timestep and damping (examples/lammps/in.fixed-rate).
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

if [ -n "${4:-}" ]; then
  cp "$4" "$work/start.packing"
else
  "$build/bin/compress" --protocol iso --mu 0.5 -N "$n" --seed 1 --phi0 0.80 --max-steps 20000 --drag 0.01 \
    -o "$work/start.packing" 2> /dev/null
fi
"$build/bin/solver_bench" --lammps-data "$work/start.packing" "$work/start.data"

erate=1e-3
repeats=${REPEATS:-3}
median() { sort -g | awk '{ v[NR] = $1 } END { print v[int((NR + 1) / 2)] }'; }
solver_rate() { "$build/bin/solver_bench" "$work/start.packing" "$steps" "$erate" "$1" | tee "$work/solver.$BASHPID" | awk '{ print $2 }'; }
lammps_rate() {
  (cd "$work" && mpirun --allow-run-as-root --oversubscribe -np "$1" lmp -in "$here/examples/lammps/in.fixed-rate" \
    -var data start.data -var erate "$erate" -var steps "$steps" -log lammps.log > /dev/null)
  awk '/^Loop time of/ { print $9 * $12 / $4 }' "$work/lammps.log"
}
# Each repeat runs the four cases back to back (the two programs alternate,
# one core then two), so that the ratios compare runs seconds apart: the
# speed of a shared machine drifts over minutes.
# Also, in each repeat, two one-core runs of compress's engine at once, one
# on each core: their summed rate over the one-core rate is the most that
# two cores of this machine give for work that shares nothing.
declare -A runs
for ((k = 0; k < repeats; ++k)); do
  for threads in 1 2; do
    runs[solver$threads]+="$(solver_rate "$threads") "
    runs[lammps$threads]+="$(lammps_rate "$threads") "
  done
  solver_rate 1 > "$work/other.rate" &
  other=$!
  mine=$(solver_rate 1)
  wait "$other"
  runs[independent]+="$(awk -v a="$mine" '{ print a + $1 }' "$work/other.rate") "
done
column_median() { printf "%s\n" ${runs[$1]} | median; }
ratio_median() {  # median over the repeats of the ratio of two cases
  paste <(printf "%s\n" ${runs[$1]}) <(printf "%s\n" ${runs[$2]}) | awk '{ print $1 / $2 }' | median
}
# N and the contacts per disc after the steps (the same in every run: the
# same bits on any thread count)
read -r n contacts < <(awk '{ for (k = 1; k < NF; ++k) v[$k] = $(k + 1) } END { print v["N"], v["contacts/disc"] }' "$work"/solver.*)
printf "N %s (%s contacts per disc), %s steps, %s repeats, OMP_WAIT_POLICY %s, machine: %s (%s cores), load average %s\n" "$n" "$contacts" "$steps" "$repeats" "${OMP_WAIT_POLICY:-default}" "$(lscpu | awk -F: '/Model name/ { gsub(/^ +/, "", $2); print $2 }')" "$(nproc)" "$(cut -d" " -f1 /proc/loadavg)"
printf "| cores | compress disc-steps/s | LAMMPS disc-steps/s | ratio |\n|---|---|---|---|\n"
for threads in 1 2; do
  printf "| %s | %.3g | %.3g | %.2f |\n" "$threads" "$(column_median solver$threads)" "$(column_median lammps$threads)" \
    "$(ratio_median solver$threads lammps$threads)"
done
printf "speed-up on 2 cores: compress %.2f, LAMMPS %.2f; two independent one-core runs at once: %.2f\n" \
  "$(ratio_median solver2 solver1)" "$(ratio_median lammps2 lammps1)" "$(ratio_median independent solver1)"
printf "(medians over the repeats: rates, and ratios taken within each repeat)\n"
