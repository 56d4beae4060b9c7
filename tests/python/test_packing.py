"""Packings from numpy arrays: the same as from files, and bad arrays refused with ValueError."""
import math

import numpy as np
import pytest

import cellstress
from conftest import DATA


def arrays_of(packing):
    return dict(x=np.array(packing.x), y=np.array(packing.y), r=np.array(packing.r), box=packing.box,
                ids=np.array(packing.ids), metadata=packing.metadata)


def assert_same_tables(a, b):
    for table in ("cells", "discs", "neighbours"):
        ta, tb = getattr(a, table), getattr(b, table)
        assert ta.columns == tb.columns
        for name in ta.columns:
            if name != "discs":
                np.testing.assert_array_equal(ta[name], tb[name])


def test_positions_only_equal_the_file():
    read = cellstress.read_packing(DATA / "handmade" / "hexagonal_vacancy.packing")
    made = cellstress.Packing(**arrays_of(read))
    np.testing.assert_array_equal(made.x, read.x)
    np.testing.assert_array_equal(made.ids, read.ids)
    assert made.box == read.box and not made.has_forces
    assert_same_tables(cellstress.cellify(made), cellstress.cellify(read))


def test_contacts_and_forces_equal_the_file():
    read = cellstress.read_packing(DATA / "samples" / "aniso_mu0.5_N1000.packing")
    assert read.has_forces and len(read.contacts) > 0
    made = cellstress.Packing(**arrays_of(read), contacts=np.array(read.contacts), images=np.array(read.images),
                              forces=np.array(read.forces))
    np.testing.assert_array_equal(made.contacts, read.contacts)
    np.testing.assert_array_equal(made.images, read.images)
    np.testing.assert_array_equal(made.forces, read.forces)
    made_result, read_result = cellstress.cellify(made), cellstress.cellify(read)
    assert_same_tables(made_result, read_result)
    assert made_result.summary["n_cells"] == read_result.summary["n_cells"]


def test_written_packing_reads_back(tmp_path):
    read = cellstress.read_packing(DATA / "handmade" / "hexagonal_loaded.packing")
    read.write(tmp_path / "copy.packing")
    again = cellstress.read_packing(tmp_path / "copy.packing")
    np.testing.assert_array_equal(again.forces, read.forces)
    np.testing.assert_array_equal(again.x, read.x)


def test_positions_outside_the_box_are_wrapped_without_contacts():
    packing = cellstress.Packing([-0.25, 1.5], [0.5, 2.25], [0.1, 0.1], (1.0, 2.0))
    assert list(packing.x) == [0.75, 0.5] and list(packing.y) == [0.5, 0.25]
    assert packing.notes == ["2 discs wrapped into the box"]


def square():
    """The 2 x 2 square lattice of hand-made square.packing's spacing, positions only."""
    return dict(x=[0, 0.99, 0, 0.99], y=[0, 0, 0.99, 0.99], r=[0.5] * 4, box=(1.98, 1.98))


@pytest.mark.parametrize("change,message", [
    (dict(y=[0, 0, 0.99]), "y must be a 1-D array of one entry per disc"),
    (dict(x=[0, math.nan, 0, 0.99]), r"x\[1\] is not a finite number"),
    (dict(r=[0.5, -0.5, 0.5, 0.5]), r"r\[1\] = -0.500000 is not positive"),
    (dict(r=[0.5, 0.5, 0, 0.5]), r"r\[2\] = 0.000000 is not positive"),
    (dict(box=(1.98, 0)), "the box lengths must be positive and finite"),
    (dict(x=[]), "no discs"),
    (dict(ids=[1, 2, 3, 1]), r"ids\[3\] repeats the id 1"),
    (dict(contacts=[[0, 1], [1, 4]]), "contact 1 joins discs 1 and 4, but disc indices run from 0 to 3"),
    (dict(contacts=[[0, 1], [-1, 2]]), "contact 1 joins discs -1 and 2"),
    (dict(contacts=[[2, 2]]), "contact 0 joins disc 2 to itself at the same image"),
    (dict(contacts=[[0, 1]], forces=[[1.0, 0.0], [0.0, 1.0]]), r"forces must be an array of shape \(1, 2\)"),
    (dict(contacts=[0, 1]), r"contacts must be an array of shape"),
    (dict(forces=[[1.0, 0.0]]), "give contacts too"),
    (dict(contacts=[[0, 1]], forces=[[math.inf, 0.0]]), r"forces\[0\] is not finite"),
    (dict(x=[0, 0.99, 0, 2.5], contacts=[[0, 1]]), "lies outside the box"),
])
def test_bad_arrays_raise_value_error(change, message):
    with pytest.raises(ValueError, match=message):
        cellstress.Packing(**{**square(), **change})


def test_bad_files_raise_input_error_with_file_and_line():
    with pytest.raises(cellstress.InputError, match=r"apart_contact.packing:101: listed contact between discs 0 and 14"):
        cellstress.cellify(DATA / "handmade" / "apart_contact.packing")
    with pytest.raises(ValueError, match="no load-bearing backbone"):
        cellstress.cellify(DATA / "handmade" / "all_rattlers.packing")
    with pytest.raises(cellstress.InputError, match="missing.packing"):
        cellstress.read_packing(DATA / "missing.packing")


def test_repeated_contact_raises():
    packing = cellstress.Packing(**square(), contacts=[[0, 1], [1, 0]], forces=[[-1.0, 0.0], [1.0, 0.0]])
    with pytest.raises(cellstress.InputError, match="listed twice"):
        cellstress.cellify(packing)


@pytest.mark.parametrize("options,message", [
    (dict(cell_shape="ellipse"), "cell_shape must be one of centres, contacts, conic, got 'ellipse'"),
    (dict(kn=-1.0), "kn must be positive"),
    (dict(rattler_threshold=-1), "rattler_threshold must be >= 0"),
    (dict(gap_tolerance=-1e-3), "gap_tolerance must be >= 0"),
    (dict(contact_law="hertz"), "contact_law needs kn"),
    (dict(kn=1.0, contact_law="cubic"), "contact_law must be one of linear, hertz, got 'cubic'"),
])
def test_bad_options_raise_value_error(options, message):
    with pytest.raises(ValueError, match=message):
        cellstress.cellify(DATA / "handmade" / "square.packing", **options)


def test_positions_only_need_a_stiffness():
    packing = cellstress.Packing(**square())
    with pytest.raises(cellstress.InputError, match="kn"):
        cellstress.cellify(packing)
    assert len(cellstress.cellify(packing, kn=1.0).cells) == 4
    assert len(cellstress.cellify(cellstress.Packing(**square(), metadata={"kn": "1"})).cells) == 4
