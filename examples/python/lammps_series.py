"""Reads a series of LAMMPS dumps (one atom dump per snapshot, as `dump custom`
writes with a * in the file name, each with its local dump of contacts) and
tracks the mean contact number z-bar and the order distribution Q(n) over
the snapshots.

    PYTHONPATH=build/release/python /usr/bin/python3 examples/python/lammps_series.py \\
        'dump/discs.*.atoms' [--contacts 'dump/discs.*.contacts'] [--kn KN] [-o series.png]

The contacts file of a snapshot is the --contacts pattern with its * replaced
by the atom dump's; without --contacts, contacts come from overlaps (--kn,
default 1). The recipe for the dumps is in data/lammps/README.md. Prints a
table (timestep, discs, cells, z-bar, Q(3..8)) and draws both against the
timestep.
"""
import argparse
import glob
import re

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

import cellstress


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("atoms", help="atom dumps, a glob pattern with one *")
    parser.add_argument("--contacts", help="contact dumps, the same pattern's * for each snapshot")
    parser.add_argument("--contact-columns", default=cellstress.default_contact_columns)
    parser.add_argument("--kn", type=float, default=1.0)
    parser.add_argument("-o", "--output", default="series.png")
    args = parser.parse_args()

    prefix, suffix = args.atoms.split("*", 1) if "*" in args.atoms else (args.atoms, "")
    files = glob.glob(args.atoms)
    if not files:
        parser.error(f"no file matches {args.atoms}")
    wildcard = lambda path: path[len(prefix):len(path) - len(suffix)] if suffix else path[len(prefix):]
    files.sort(key=lambda path: [int(t) if t.isdigit() else t for t in re.split(r"(\d+)", wildcard(path))])

    rows = []
    for path in files:
        if args.contacts:
            packing = cellstress.read_packing(path, contacts=args.contacts.replace("*", wildcard(path)),
                                              contact_columns=args.contact_columns)
            result = cellstress.cellify(packing)
        else:
            packing = cellstress.read_packing(path)
            result = cellstress.cellify(packing, kn=args.kn)
        summary = result.summary
        histogram = {int(n): count for n, count in summary["order_histogram"].items()}
        cells = sum(histogram.values())
        rows.append(dict(timestep=int(packing.metadata.get("lammps_timestep", len(rows))), discs=len(packing),
                         cells=cells, z=summary["z_mean"], q={n: histogram.get(n, 0) / cells for n in range(3, 9)}))

    print("timestep  discs  cells   z-bar  " + "  ".join(f"Q({n})" for n in range(3, 9)))
    for r in rows:
        print(f"{r['timestep']:8d} {r['discs']:6d} {r['cells']:6d} {r['z']:7.4f}  " +
              "  ".join(f"{r['q'][n]:.3f}" for n in range(3, 9)))

    steps = [r["timestep"] for r in rows]
    fig, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(6, 6))
    top.plot(steps, [r["z"] for r in rows], "o-")
    top.set_ylabel("z-bar (backbone)")
    for n in range(3, 9):
        bottom.plot(steps, [r["q"][n] for r in rows], "o-", label=f"n = {n}")
    bottom.set_ylabel("Q(n)")
    bottom.set_xlabel("timestep")
    bottom.legend(ncol=3, fontsize="small")
    fig.tight_layout()
    fig.savefig(args.output, dpi=150)
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
