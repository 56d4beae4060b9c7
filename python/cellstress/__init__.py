"""cellstress from Python: packings from numpy arrays or files, cellify's cell
tables as numpy arrays, compress driven from a script, stresscorr's statistics
on tables in memory.

    import cellstress
    packing = cellstress.read_packing("data/samples/aniso_mu0.5_N1000.packing")
    result = cellstress.cellify(packing)          # same options and defaults as the program
    result.cells["h"], result.summary["z_mean"]
    result.cells.to_pandas()

The C++ libraries do the work (module _cellstress); docs/python.md describes
every function, and the columns are those of docs/cell-tables.md. Bad input
raises ValueError (cellstress.InputError, a ValueError, for what the file
readers and the analysis reject) with the programs' messages.
"""

import json

from . import _cellstress
from ._cellstress import InputError, Packing

__all__ = ["Packing", "InputError", "read_packing", "cellify", "read_cell_tables", "CellifyResult", "Table",
           "compress", "stats", "version", "default_contact_columns"]

version = _cellstress.version
default_contact_columns = _cellstress.default_contact_columns  # cellify's --contact-columns default

Packing.__doc__ = """A packing of discs (the data model of data/FORMATS.md).

Packing(x, y, r, box, *, ids=None, contacts=None, images=None, forces=None,
        periodic=(True, True), walls=(), masses=None, body_forces=None,
        wall_contacts=None, wall_forces=None, metadata={}, name="arrays")

x, y, r: one entry per disc (any array-like of numbers, converted to float64);
box: (lx, ly), or (lx, ly, xy) for a tilted box (box vectors (lx, 0) and
(xy, ly), xy a length as in LAMMPS). periodic: (x, y), which directions are
periodic; along a bounded one the box is [0, l] and every centre must lie in
it. walls: faces ("xlo", "xhi", "ylo", "yhi") of bounded directions that
carry a flat wall. masses: one per disc (for gravity); body_forces: (N, 2),
a force on each disc's centre. wall_contacts: (K, 2) (disc index, index into
walls) with wall_forces (K, 2), the wall's force on the disc; without them
the analysis finds the wall contacts and their forces (docs/geometry.md).
ids: distinct integer ids (default 0..N-1). contacts: (M, 2) disc indices
(i, j) into these arrays; images: (M, 2) image shift of j (default (0, 0));
forces: (M, 2) total force on i from j. Without forces the analysis takes
contacts from overlaps. Without contacts, centres outside the box along a
periodic direction are wrapped in (a note says how many); with contacts
they must lie in the box.
Raises ValueError for wrong lengths or shapes, non-finite numbers, radii or
masses <= 0, repeated ids, contacts naming a disc that does not exist or a
disc with itself at image (0, 0), an unknown face; InputError (a ValueError)
for what a packing file's reader refuses: a wall on a periodic face, a
centre outside a bounded direction, a contact image along it, a wall
contact on a disc that does not touch its wall.

Attributes (read-only numpy views into the packing, no copies): x, y, r, ids,
vx, vy, omega, masses, contacts, images, forces, body_forces, wall_contacts,
wall_forces; box (lx, ly), tilt, periodic, walls, has_forces, source,
metadata, notes. write(path) saves it in the native format.
"""


def read_packing(path, *, contacts=None, contact_columns=default_contact_columns, force_on="i", wall_fixes=(),
                 fixed_faces="wall"):
    """Reads a packing file, every format cellify reads: a native packing, a
    LAMMPS atom dump (its last snapshot), or a CSV of discs, with its contacts
    from `contacts` (a LAMMPS local dump or a CSV of contacts).
    contact_columns, force_on, wall_fixes and fixed_faces are cellify's
    --contact-columns, --force-on, --wall-fixes (the IDs of the `fix
    wall/gran ... contacts` whose per-atom wall forces the atom dump
    carries) and --fixed-faces ("wall"|"open": what a LAMMPS face with
    boundary flag f is). Raises InputError naming the file and line."""
    return _cellstress.read_packing(str(path), contacts=None if contacts is None else str(contacts),
                                    contact_columns=contact_columns, force_on=force_on, wall_fixes=list(wall_fixes),
                                    fixed_faces=fixed_faces)


class Table:
    """One cell table: columns by name (numpy arrays, read-only views into the
    rows the analysis filled), in the order of docs/cell-tables.md.

    table["h"], table.columns, len(table), table.to_pandas()."""

    def __init__(self, columns, extra=None):
        self._columns = columns
        self._extra = extra or {}

    @property
    def columns(self):
        return list(self._columns) + list(self._extra)

    def __getitem__(self, name):
        if name in self._columns:
            return self._columns[name]
        if name in self._extra:
            return self._extra[name]()
        raise KeyError(f"no column '{name}'; the columns are {', '.join(self.columns)}")

    def __contains__(self, name):
        return name in self._columns or name in self._extra

    def __len__(self):
        return len(next(iter(self._columns.values())))

    def __repr__(self):
        return f"<cellstress.Table of {len(self)} rows: {', '.join(self.columns)}>"

    def to_pandas(self):
        """A pandas DataFrame of every column (needs pandas; copies the data)."""
        import pandas
        return pandas.DataFrame({name: self[name] for name in self.columns})


class CellifyResult:
    """What cellify computes: cells, discs and neighbours (Table, the columns of
    cells.csv, discs.csv and cell_neighbours.csv) and summary (dict, the keys
    of summary.json but the tables' row counts and hashes, which belong to
    written files). cells["discs"] gives each cell's boundary disc ids (a
    list of arrays); cell_discs() gives them flat with each cell's start;
    cells["kind"] each cell's kind (interior, wall, open)."""

    def __init__(self, tables, name=""):
        self._tables = tables
        self.name = name
        self.cells = Table(tables.cell_columns(), {"discs": self._discs_lists, "kind": tables.cell_kinds})
        self.discs = Table(tables.disc_columns())
        self.neighbours = Table(tables.neighbour_columns())
        self.summary = json.loads(tables.summary_json())

    def cell_discs(self):
        """(ids, start): cell c's boundary discs, in walk order, are ids[start[c]:start[c + 1]]."""
        return self._tables.cell_discs()

    def _discs_lists(self):
        ids, start = self.cell_discs()
        return [ids[start[c]:start[c + 1]] for c in range(len(start) - 1)]

    def __repr__(self):
        return (f"<cellstress.CellifyResult: {len(self.cells)} cells, {len(self.discs)} discs, "
                f"z = {self.summary['z_mean']:.4f}>")


def cellify(packing, *, kn=None, contact_law=None, gravity=None, density=None, accept_unbalanced=False, gap_tolerance=None, rattler_threshold=2, cell_stress="discs",
            disc_weighting="distinct", cell_shape="centres", output=None, svg=None, svg_fill="order",
            progress=False):
    """Cuts a packing into cells (the program cellify, in memory).

    packing: a Packing, or a path (read with read_packing's defaults).
    The options are the program's, with dashes as underscores, and the same
    defaults: kn (contacts from overlaps with this stiffness; a packing of
    positions only needs it, or a `kn` metadata record), contact_law
    ("linear"|"hertz", with kn), gravity ((gx, gy): each disc carries m g,
    m its mass or density * pi r^2), accept_unbalanced (listed forces that leave
    discs unbalanced, recorded in the summary), gap_tolerance (default 1e-3
    mean radii), rattler_threshold, cell_stress
    ("discs"|"boundary"), disc_weighting ("distinct"|"occurrence"),
    cell_shape ("centres"|"contacts"|"conic"). output: also write the
    folder cellify writes; svg, svg_fill: also draw it. progress: stage
    lines on stderr. Returns a CellifyResult. Raises InputError (a
    ValueError) for what the program rejects, with its message."""
    if not isinstance(packing, Packing):
        packing = read_packing(packing)
    tables = _cellstress.cellify(packing, kn=kn, contact_law=contact_law,
                                 gravity=None if gravity is None else tuple(gravity), density=density,
                                 accept_unbalanced=accept_unbalanced,
                                 gap_tolerance=gap_tolerance, rattler_threshold=rattler_threshold,
                                 cell_stress=cell_stress, disc_weighting=disc_weighting, cell_shape=cell_shape,
                                 output=None if output is None else str(output), svg=None if svg is None else str(svg),
                                 svg_fill=svg_fill, progress=progress)
    return CellifyResult(tables, packing.source)


def read_cell_tables(folder):
    """The tables of a folder cellify wrote, as a CellifyResult (checked as
    stresscorr checks them; InputError names the file and line)."""
    return CellifyResult(_cellstress.read_cell_tables(str(folder)), str(folder))


def compress(*, start=None, progress=None, progress_interval=2000, **options):
    """Makes a jammed packing by compress's protocol and returns it as a Packing.

    options: compress's options, dashes as underscores, with its defaults
    (cellstress.compress.defaults): protocol ("iso"|"aniso"), mu, N, seed,
    max_steps, threads, polish (bool), rigidity (bool), and the physical
    parameters (kn, kt_over_kn, restitution, drag, phi0, ...). start: a
    Packing to start from instead of a random one (compress --from).
    progress: called as progress(record) every progress_interval steps, with
    record a dict (step, phase, phi, driven_stress, pressure, ek_per_disc,
    ek_threshold, mean_contacts, polish_attempts); an exception it raises
    ends the run and propagates. Ctrl-C raises KeyboardInterrupt within about
    a hundred steps. Raises ValueError for impossible parameters, TypeError
    for an unknown option."""
    return _cellstress.compress(options, start, progress, progress_interval)


compress.defaults = _cellstress.compress_defaults()


def stats(tables, *, label=None, min_cells=50, bins=0, angle_bins=0, bootstrap=200, seed=1, keep_wall_cells=False):
    """stresscorr's statistics of one system, its seeds pooled.

    tables: a CellifyResult or a list of them (seeds of one system). The
    options are stresscorr's, with its defaults. Returns a dict: z and
    stress_ratio (mean, error), order and neighbour_order (Q(n), Q(n | n')
    with errors), kgamma (k, k_error), classes (per order n: cells, h mean
    and error, Weibull fit of h / hbar(n), angle correlations), hbar_slope
    (slope, slope_error, bootstrap_error, ...), weibull (the collapse:
    lambda, m with errors, KS), rayleigh (test of m = 2), hazard, notes (what
    was left out and why: open cells always, wall cells unless
    keep_wall_cells)."""
    if isinstance(tables, CellifyResult):
        tables = [tables]
    tables = list(tables)
    names = [t.name or f"tables {k}" for k, t in enumerate(tables)]
    if label is None:
        summary = tables[0].summary if tables else {}
        label = (f"{summary['protocol']} mu={summary['mu']}" if "protocol" in summary and "mu" in summary
                 else names[0] if tables else "")
    return _cellstress.system_statistics([t._tables for t in tables], names, label, min_cells, bins, angle_bins,
                                         bootstrap, seed, keep_wall_cells)
