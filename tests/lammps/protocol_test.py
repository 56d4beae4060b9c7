"""The study's protocol on LAMMPS with MPI, end to end (examples/lammps/in.compress).

compress writes the start state (N = 2,000, mu = 0.5, seed 1, phi0 0.8),
`mpirun -np 2 lmp` runs the input to its stop, and the test checks:
- both stop criteria were met: the run record says `stop stable`, Ek per
  disc < 1e-17 kn and the driven stress >= Sigma_c, and the LAMMPS log has
  the halt message;
- cellify reads the dumps (file names with '.', '/' and '-');
- z-bar of the backbone and the order distribution Q(n) lie within the
  seed-to-seed spread of compress at the same N, mu and protocol;
- compress --from the atom dump --contacts the contact dump --polish-only
  reaches the static equilibrium.

The spread, measured with compress 0.1.0 (the commit of this test), seeds
1-5, N = 2,000, mu = 0.5, phi0 0.8, defaults otherwise, cellify's defaults:
mean and standard deviation over the seeds of z-bar (backbone) and of Q(n),
the fraction of cells of order n, in REFERENCE below; per seed:

  iso    seed  z-bar   Q3     Q4     Q5     Q6     Q7     Q8
         1     3.1538  0.1503 0.2201 0.1958 0.1640 0.1280 0.0593
         2     3.1729  0.1708 0.2229 0.1719 0.1677 0.1104 0.0917
         3     3.1544  0.1588 0.2090 0.2090 0.1641 0.1087 0.0669
         4     3.1416  0.1654 0.1970 0.2078 0.1491 0.1197 0.0653
         5     3.1636  0.1616 0.2246 0.1899 0.1626 0.1133 0.0672
  aniso  1     3.1600  0.1546 0.2282 0.1795 0.1691 0.1203 0.0685
         2     3.1702  0.1812 0.1905 0.1863 0.1843 0.1139 0.0673
         3     3.1499  0.1472 0.2250 0.2103 0.1546 0.1041 0.0726
         4     3.1621  0.1735 0.2079 0.1891 0.1546 0.1191 0.0784
         5     3.1432  0.1620 0.2004 0.1951 0.1631 0.1194 0.0853

(compress 55-130 s each on one thread, loaded machine.) This test with
--ranks 1 (the machine was too loaded for two ranks to finish): iso seed 1
stopped stable at step 212,610 (compress: 225,913), z-bar 3.1475, Q3-Q8
0.1544 0.2041 0.2052 0.1771 0.1123 0.0626; aniso seed 1 at step 235,070,
z-bar 3.1460, Q3-Q8 0.1681 0.2099 0.1863 0.1499 0.1242 0.0771; both
polished in 2 iterations. As registered (mpirun -np 2), iso: stable at
step 348,840, z-bar 3.1681, Q3-Q8 0.1752 0.2117 0.1773 0.1606 0.1324
0.0667, polished in 2 iterations; 1,270 s wall at load 8-10 (two ranks
meet about six times a step and wait for each other on a loaded machine).
A value passes within 3 standard deviations of
compress's mean (and at least 0.01 for Q(n): five seeds estimate a spread
only roughly).
"""

import argparse
import json
import os
import re
import shutil
import subprocess
import sys

# protocol -> quantity -> (mean, standard deviation) over compress seeds 1-5
REFERENCE = {
    "iso": {"z_mean": (3.1573, 0.0117), "Q3": (0.1614, 0.0077), "Q4": (0.2147, 0.0116), "Q5": (0.1949, 0.0152),
            "Q6": (0.1615, 0.0072), "Q7": (0.1160, 0.0079), "Q8": (0.0700, 0.0125)},
    "aniso": {"z_mean": (3.1571, 0.0106), "Q3": (0.1637, 0.0138), "Q4": (0.2104, 0.0161), "Q5": (0.1921, 0.0116),
              "Q6": (0.1651, 0.0123), "Q7": (0.1154, 0.0068), "Q8": (0.0744, 0.0075)},
}
Q_FLOOR = 0.01
# The start's area fraction: 0.8 instead of the study's 0.7 halves the steps
# (compress: 0.23 M instead of 0.47 M at iso, N = 2,000, seed 1), all of the
# saving in the load phase; the reference is measured from the same start.
PHI0 = "0.8"


def run(command, log, cwd):
    print("+", " ".join(command), flush=True)
    with open(log, "w") as out:
        result = subprocess.run(command, cwd=cwd, stdout=out, stderr=subprocess.STDOUT)
    if result.returncode != 0:
        with open(log) as text:
            sys.stdout.write(text.read()[-4000:])
        sys.exit(f"FAILED: {command[0]} exited with {result.returncode} (log {log})")


def read_record(path):
    record = {}
    with open(path) as text:
        for line in text:
            key, _, value = line.strip().partition(" ")
            record[key] = value
    return record


def measures(summary):
    histogram = {int(n): count for n, count in summary["order_histogram"].items()}
    cells = sum(histogram.values())
    values = {"z_mean": summary["z_mean"]}
    for n in range(3, 9):
        values[f"Q{n}"] = histogram.get(n, 0) / cells
    return values


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--protocol", required=True, choices=["iso", "aniso"])
    parser.add_argument("--bin", required=True)
    parser.add_argument("--source", required=True)
    parser.add_argument("--work", required=True)
    parser.add_argument("-N", type=int, default=2000)
    parser.add_argument("--ranks", type=int, default=2, help="MPI ranks of the LAMMPS run")
    args = parser.parse_args()
    for program in ("lmp", "mpirun"):
        if shutil.which(program) is None:
            sys.exit(f"FAILED: {program} not found: install Debian's lammps and openmpi-bin (scripts/install-deps.sh)")

    work = args.work
    shutil.rmtree(work, ignore_errors=True)
    out = os.path.join(work, "run-1.out")  # names with '.', '/' and '-' on purpose
    os.makedirs(out)
    compress = os.path.join(args.bin, "compress")
    cellify = os.path.join(args.bin, "cellify")
    run([compress, "--protocol", args.protocol, "--mu", "0.5", "-N", str(args.N), "--seed", "1", "--phi0", PHI0,
         "--write-lammps-data", "start-1.data"], os.path.join(work, "start.log"), work)

    atoms, contacts, record = (f"run-1.out/final.{args.protocol}-1.{kind}" for kind in ("atoms", "contacts", "record"))
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1", OMP_NUM_THREADS="1")
    command = ["mpirun", "--oversubscribe", "-np", str(args.ranks), "lmp", "-in",
               os.path.join(args.source, "examples/lammps/in.compress"), "-log", "run-1.out/log.lammps",
               "-var", "protocol", args.protocol, "-var", "mu", "0.5", "-var", "data", "start-1.data",
               "-var", "atoms", atoms, "-var", "contacts", contacts, "-var", "record", record,
               "-var", "max_steps", "4000000"]
    print("+", " ".join(command), flush=True)
    with open(os.path.join(work, "lammps.screen"), "w") as screen:
        result = subprocess.run(command, cwd=work, env=env, stdout=screen, stderr=subprocess.STDOUT)
    if result.returncode != 0:
        with open(os.path.join(work, "lammps.screen")) as text:
            sys.stdout.write(text.read()[-4000:])
        sys.exit(f"FAILED: mpirun lmp exited with {result.returncode}")

    failures = []
    rec = read_record(os.path.join(work, record))
    print("run record:", rec)
    if rec.get("stop") != "stable":
        failures.append(f"stop is {rec.get('stop')}, not stable")
    if not float(rec["ek_per_disc_over_kn"]) < 1e-17:
        failures.append(f"Ek per disc / kn {rec['ek_per_disc_over_kn']} is not below 1e-17")
    if not float(rec["driven_over_sigma_c"]) >= 1:
        failures.append(f"S / Sigma_c {rec['driven_over_sigma_c']} is below 1")
    with open(os.path.join(work, "run-1.out/log.lammps")) as log:
        if not re.search(r"Fix halt condition for fix-id stop met on step \d+", log.read()):
            failures.append("the LAMMPS log has no halt message of fix stop")

    run([cellify, atoms, "--contacts", contacts, "-o", "cells"], os.path.join(work, "cellify.log"), work)
    with open(os.path.join(work, "cells/summary.json")) as text:
        got = measures(json.load(text))
    for name, value in got.items():
        mean, sd = REFERENCE[args.protocol][name]
        allowed = 3 * sd if name == "z_mean" else max(3 * sd, Q_FLOOR)
        verdict = "ok" if abs(value - mean) <= allowed else "OUT"
        print(f"{name}: LAMMPS {value:.4f}, compress {mean:.4f} +- {sd:.4f} (allowed {allowed:.4f}) {verdict}")
        if verdict != "ok":
            failures.append(f"{name} {value:.4f} is outside compress's {mean:.4f} +- {allowed:.4f}")

    # The static polish from the LAMMPS state, its tangential forces from the contact dump.
    run([compress, "--protocol", args.protocol, "--mu", "0.5", "--from", atoms, "--contacts", contacts,
         "--polish-only", "-o", "polished.packing"], os.path.join(work, "polish.log"), work)
    with open(os.path.join(work, "polish.log")) as text:
        polish = [line for line in text if line.startswith("polish: ")]
    print(polish[0].strip() if polish else "no polish line")
    if not polish or not polish[0].startswith("polish: converged"):
        failures.append("compress --polish-only did not converge")

    if failures:
        sys.exit("FAILED:\n  " + "\n  ".join(failures))
    print("passed")


if __name__ == "__main__":
    main()
