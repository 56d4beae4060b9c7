"""cellify from Python against the program: the same tables, number for number."""
import json
import math
import subprocess

import numpy as np
import pytest

import cellstress
from conftest import BIN, DATA

# Every hand-made packing with an answer that cellify takes without options (the
# columns under gravity need theirs), the samples, a LAMMPS dump with its contacts.
GOOD = [DATA / "handmade" / name for name in (
    "hexagonal.packing", "square.packing", "hexagonal_vacancy.packing", "hexagonal_two_vacancies.packing",
    "square_triangle.packing", "centred_rectangular.packing", "hexagonal_shifted.packing", "self_contact.packing",
    "hexagonal_loaded.packing", "hexagonal_patch_open.packing", "square_between_walls.packing",
    "square_between_walls_loaded.packing", "square_between_walls_disc_forces.packing",
    "hexagonal_between_walls.packing")] + [DATA / "samples" / name for name in (
    "aniso_mu0.5_N1000.packing", "lammps_discs40.packing")]


def run_program(path, folder, *options):
    subprocess.run([str(BIN / "cellify"), str(path), "-o", str(folder), *options], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def read_csv(path):
    """Header and columns of a cellify CSV file, each field as Python reads it."""
    lines = path.read_text().splitlines()
    header = lines[0].split(",")
    rows = [line.split(",") for line in lines[1:]]
    return header, {name: [row[k] for row in rows] for k, name in enumerate(header)}


def same_number(text, value):
    expected = float(text)
    return (math.isnan(expected) and math.isnan(value)) or expected == value


def assert_table_matches_file(table, path):
    header, columns = read_csv(path)
    assert table.columns == header
    for name in header:
        if name == "discs":
            got = [" ".join(str(i) for i in ids) for ids in table["discs"]]
            assert got == columns[name]
            continue
        if name == "kind":
            assert list(table["kind"]) == columns[name]
            continue
        values = table[name]
        assert len(values) == len(columns[name])
        bad = [k for k, (text, v) in enumerate(zip(columns[name], values)) if not same_number(text, float(v))]
        assert not bad, f"{path.name} column {name}: rows {bad[:5]} differ"


@pytest.mark.parametrize("path", GOOD, ids=lambda p: p.name)
def test_tables_equal_the_programs(path, tmp_path):
    run_program(path, tmp_path / "program")
    result = cellstress.cellify(cellstress.read_packing(path))
    assert_table_matches_file(result.cells, tmp_path / "program" / "cells.csv")
    assert_table_matches_file(result.discs, tmp_path / "program" / "discs.csv")
    assert_table_matches_file(result.neighbours, tmp_path / "program" / "cell_neighbours.csv")
    written = json.loads((tmp_path / "program" / "summary.json").read_text())
    assert "tables" in written and "tables" not in result.summary  # the files' row counts and hashes
    del written["tables"]
    assert result.summary == written


@pytest.mark.parametrize("options,program_options", [
    (dict(cell_shape="conic", cell_stress="boundary"), ["--cell-shape", "conic", "--cell-stress", "boundary"]),
    (dict(kn=3.0, disc_weighting="occurrence"), ["--kn", "3", "--disc-weighting", "occurrence"]),
    (dict(kn=2.0, contact_law="hertz"), ["--kn", "2", "--contact-law", "hertz"]),
    (dict(rattler_threshold=1, gap_tolerance=0.01), ["--rattler-threshold", "1", "--gap-tolerance", "0.01"]),
])
def test_options_as_the_programs(options, program_options, tmp_path):
    path = DATA / "samples" / "aniso_mu0.5_N1000.packing"
    run_program(path, tmp_path / "program", *program_options)
    result = cellstress.cellify(path, output=tmp_path / "module", **options)
    assert_table_matches_file(result.cells, tmp_path / "program" / "cells.csv")
    for name in ("cells.csv", "discs.csv", "cell_neighbours.csv", "summary.json"):
        assert (tmp_path / "module" / name).read_bytes() == (tmp_path / "program" / name).read_bytes()


def test_lammps_dump_with_contacts(tmp_path):
    atoms, contacts = DATA / "lammps" / "discs.atoms", DATA / "lammps" / "discs.contacts"
    run_program(atoms, tmp_path / "program", "--contacts", str(contacts))
    result = cellstress.cellify(cellstress.read_packing(atoms, contacts=contacts))
    assert_table_matches_file(result.cells, tmp_path / "program" / "cells.csv")
    assert result.summary["contacts_from"] == "listed"


def test_known_answers():
    square = cellstress.cellify(DATA / "handmade" / "square.packing")
    assert len(square.cells) == 20 and set(square.cells["order"]) == {4}
    assert square.summary["z_mean"] == 4 and square.summary["euler"] == 0
    vacancy = cellstress.cellify(DATA / "handmade" / "hexagonal_vacancy.packing")
    assert vacancy.summary["order_histogram"] == {"3": 66, "6": 1}
    hexagon = np.flatnonzero(vacancy.cells["order"] == 6)[0]
    assert vacancy.cells["area"][hexagon] == pytest.approx(6 * math.sqrt(3) / 4 * 0.99 ** 2, rel=1e-12)
    assert len(vacancy.cells["discs"][hexagon]) == 6


def test_columns_are_views_and_read_only():
    result = cellstress.cellify(DATA / "handmade" / "hexagonal.packing")
    h = result.cells["h"]
    assert not h.flags.writeable and not h.flags.owndata
    with pytest.raises(ValueError):
        h[0] = 1.0
    del result
    assert np.all(np.isfinite(h))  # the view keeps the rows alive


def test_to_pandas():
    pandas = pytest.importorskip("pandas")
    result = cellstress.cellify(DATA / "handmade" / "square.packing")
    frame = result.cells.to_pandas()
    assert isinstance(frame, pandas.DataFrame)
    assert list(frame.columns) == result.cells.columns and len(frame) == 20
    assert list(result.discs.to_pandas()["z"]) == [4] * 20
