#!/usr/bin/python3
"""Writes the hand-made cellify output folders of the stresscorr end-to-end
tests (format version 1, docs/cell-tables.md). Their answers are known by
hand; the test (tests/stats/stresscorr_test.cpp) states them. Run once from
this folder: /usr/bin/python3 make_data.py
"""
import json
import math
import os
import shutil

HEADER = ("cell,order,cx,cy,area,aspect,theta_c,sxx,sxy,syy,s1,s2,p,q,h,theta_s,dtheta,tau_over_p,simple,"
          "contractible,theta_c_centres,aspect_centres,theta_c_contacts,aspect_contacts,theta_s_discs,h_discs,"
          "theta_s_boundary,h_boundary,discs")


def g(x):
    return "nan" if isinstance(x, float) and math.isnan(x) else repr(float(x))


def wrap_delta(d):
    while d >= math.pi / 2:
        d -= math.pi
    while d < -math.pi / 2:
        d += math.pi
    return d


def tiny_cells():
    """12 cells: five triangles (h 0.1..0.5, stress axis = cell axis), five
    squares (h 0.2..0.6, stress axis perpendicular), two pentagons."""
    rows = []
    for i in range(12):
        if i < 5:
            n, h, tc = 3, 0.1 * (i + 1), 0.3 + 0.5 * i
            ts = tc
        elif i < 10:
            n, h, tc = 4, 0.1 * (i - 5 + 2), 0.2 + 0.55 * (i - 5)
            ts = (tc + math.pi / 2) % math.pi
        else:
            n, h, tc, ts = 5, 0.25, 1.0, 1.1
        d = wrap_delta(ts - tc)
        p, q = 1.0, h
        rows.append(dict(cell=i, order=n, cx=i, cy=0, area=1, aspect=1.2, theta_c=tc, sxx=1, sxy=0, syy=1, s1=p + q,
                         s2=p - q, p=p, q=q, h=h, theta_s=ts, dtheta=d, tau_over_p=h * math.sin(2 * d), simple=1,
                         contractible=1, theta_c_centres=tc, aspect_centres=1.2, theta_c_contacts=tc,
                         aspect_contacts=1.1, theta_s_discs=ts, h_discs=h, theta_s_boundary=tc, h_boundary=h,
                         discs=" ".join(str(k) for k in range(n))))
    return rows


def write_folder(name, cells, summary, neighbours=None, discs=None, header=HEADER, cells_text=None):
    shutil.rmtree(name, ignore_errors=True)
    os.makedirs(name)
    with open(os.path.join(name, "cells.csv"), "w") as f:
        if cells_text is not None:
            f.write(cells_text)
        else:
            cols = HEADER.split(",")
            f.write(header + "\n")
            for row in cells:
                f.write(",".join(row[c] if isinstance(row[c], str) else
                                 (str(row[c]) if isinstance(row[c], int) else g(row[c])) for c in cols) + "\n")
    if neighbours is not None:
        with open(os.path.join(name, "cell_neighbours.csv"), "w") as f:
            f.write("cell_a,cell_b\n")
            for a, b in neighbours:
                f.write(f"{a},{b}\n")
    if discs is not None:
        with open(os.path.join(name, "discs.csv"), "w") as f:
            f.write("disc,x,y,r,z,rattler,area,sxx,sxy,syx,syy\n")
            for k, (z, rattler) in enumerate(discs):
                f.write(f"{k},{k},0,1,{z},{rattler},{0 if rattler else 2},1,0,0,1\n")
    with open(os.path.join(name, "summary.json"), "w") as f:
        json.dump(summary, f, indent=1)


def summary(protocol="iso", mu=0.5, seed=1, xx=0.5):
    s = {"format": "cellstress-cells", "format_version": 1, "program_version": "hand-made", "input": "hand-made",
         "seed": seed, "n_cells": 12, "system_stress": {"xx": xx, "xy": 0.0, "yy": 1.0},
         "system_stress_backbone": {"xx": xx, "xy": 0.0, "yy": 1.0}, "lx": 10, "ly": 10,
         "cell_shape": "centres", "cell_stress": "discs", "notes": []}
    if protocol is not None:
        s["protocol"] = protocol
    if mu is not None:
        s["mu"] = mu
    return s


# Neighbours: each triangle touches two squares, square 5 touches itself once
# (an edge with the same cell on both sides), pentagons touch triangles.
NEIGHBOURS = [(i, 5 + i) for i in range(5)] + [(i, 5 + (i + 1) % 5) for i in range(5)] + [(5, 5), (10, 0), (11, 1)]
# Backbone z: 3, 4, 4, 5 (mean 4, sample std sqrt(2/3)); two rattlers.
DISCS = [(3, 0), (4, 0), (4, 0), (5, 0), (1, 1), (0, 1)]

write_folder("tiny_iso", tiny_cells(), summary(), NEIGHBOURS, DISCS)
write_folder("tiny_iso_seed2", tiny_cells(), summary(seed=2), NEIGHBOURS, DISCS)
write_folder("tiny_no_protocol", tiny_cells(), summary(protocol=None, mu=None), NEIGHBOURS, DISCS)
write_folder("bad_missing_column", tiny_cells(), summary(), NEIGHBOURS, DISCS,
             header=HEADER.replace(",h,", ",hh,"))
bad = tiny_cells()
bad[2]["h"] = "abc"
write_folder("bad_number", bad, summary(), NEIGHBOURS, DISCS)
write_folder("bad_no_cells", [], summary(), NEIGHBOURS, DISCS)
write_folder("bad_missing_file", tiny_cells(), summary(), None, DISCS)
write_folder("bad_neighbour", tiny_cells(), summary(), NEIGHBOURS + [(3, 40)], DISCS)
os.makedirs("bad_empty_folder", exist_ok=True)
open(os.path.join("bad_empty_folder", ".keep"), "w").close()
