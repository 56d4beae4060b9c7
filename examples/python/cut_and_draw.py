"""Makes a packing with compress, cuts it into cells, and draws the cells
coloured by order and the h-bar(n) figure (matplotlib).

    PYTHONPATH=build/release/python /usr/bin/python3 examples/python/cut_and_draw.py [-N 1000] [--mu 0.5] [-o OUT]

Writes OUT/cells.png and OUT/hbar.png (OUT defaults to the current folder);
--packing FILE cuts that packing instead of making one.
"""
import argparse
import pathlib

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.collections import PolyCollection

import cellstress


def cell_polygons(packing, result):
    """Each contractible cell's polygon through its boundary disc centres,
    unwrapped: each centre at the image nearest the previous one (exact but
    for boxes only a few discs wide)."""
    lx, ly = packing.box
    index_of = {int(i): k for k, i in enumerate(packing.ids)}
    x, y = np.asarray(packing.x), np.asarray(packing.y)
    ids, start = result.cell_discs()
    contractible = np.asarray(result.cells["contractible"])
    polygons, kept = [], []
    for c in np.flatnonzero(contractible):
        walk = [index_of[int(i)] for i in ids[start[c]:start[c + 1]]]
        points = [(x[walk[0]], y[walk[0]])]
        for k in walk[1:]:
            px, py = points[-1]
            dx = x[k] - px - lx * np.round((x[k] - px) / lx)
            dy = y[k] - py - ly * np.round((y[k] - py) / ly)
            points.append((px + dx, py + dy))
        polygons.append(points)
        kept.append(c)
    return polygons, np.array(kept)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("-N", type=int, default=1000)
    parser.add_argument("--mu", type=float, default=0.5)
    parser.add_argument("--protocol", default="iso")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--packing", help="cut this packing file instead of making one")
    parser.add_argument("-o", "--output", default=".")
    args = parser.parse_args()
    out = pathlib.Path(args.output)
    out.mkdir(parents=True, exist_ok=True)

    if args.packing:
        packing = cellstress.read_packing(args.packing)
    else:
        def report(record):
            print(f"step {record['step']}: {record['phase']}, phi {record['phi']:.4f}, "
                  f"Ek per disc {record['ek_per_disc']:.2e} (stop below {record['ek_threshold']:.2e})")
        packing = cellstress.compress(protocol=args.protocol, mu=args.mu, N=args.N, seed=args.seed,
                                      progress=report, progress_interval=20000)
    result = cellstress.cellify(packing)
    print(result)

    polygons, kept = cell_polygons(packing, result)
    order = np.asarray(result.cells["order"])[kept]
    fig, ax = plt.subplots(figsize=(7, 7))
    cells = PolyCollection(polygons, array=np.minimum(order, 10), cmap="viridis", edgecolors="k", linewidths=0.2)
    ax.add_collection(cells)
    rattler = np.asarray(result.discs["rattler"], dtype=bool)
    ax.scatter(np.asarray(packing.x)[rattler], np.asarray(packing.y)[rattler], s=2, c="red", label="rattlers")
    lx, ly = packing.box
    ax.set_xlim(0, lx)
    ax.set_ylim(0, ly)
    ax.set_aspect("equal")
    fig.colorbar(cells, ax=ax, label="cell order n (10: 10 or more)")
    ax.legend(loc="upper right")
    fig.savefig(out / "cells.png", dpi=150)

    fits = cellstress.stats(result, min_cells=20)
    n = np.array([c["n"] for c in fits["classes"]])
    hbar = np.array([c["h"]["mean"] for c in fits["classes"]])
    error = np.array([c["h"]["error"] for c in fits["classes"]])
    fig, ax = plt.subplots(figsize=(5, 4))
    ax.errorbar(n, hbar, yerr=error, fmt="o", capsize=3, label="cells")
    slope = fits["hbar_slope"]
    if slope:
        ax.plot(n, slope["intercept"] + slope["slope"] * n, "-",
                label=f"slope {slope['slope']:.4f} ± {slope['bootstrap_error']:.4f} (bootstrap)")
    ax.set_xlabel("cell order n")
    ax.set_ylabel("h-bar(n)")
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "hbar.png", dpi=150)
    print(f"wrote {out / 'cells.png'} and {out / 'hbar.png'}")


if __name__ == "__main__":
    main()
