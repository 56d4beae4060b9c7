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


def pyramid_arrays():
    """data/samples/pyramid_discs.csv as arrays: three discs in a frame (walls
    xlo, xhi, ylo) under gravity, with the listed forces of pyramid_contacts.csv."""
    f = 0.28867513459481287  # 1 / (2 sqrt 3): the side walls' push
    return dict(x=[0.5, 1.6, 1.05], y=[0.5, 0.5, 1.4526279441628827], r=[0.5, 0.5, 0.6], box=(2.1, 2.1),
                ids=[1, 2, 3], periodic=(False, False), walls=["xlo", "xhi", "ylo"], masses=[1, 1, 1],
                contacts=[[2, 0], [2, 1]], forces=[[f, 0.5], [-f, 0.5]],
                wall_contacts=[[0, 2], [0, 0], [1, 2], [1, 1]], wall_forces=[[0, 1.5], [f, 0], [0, 1.5], [-f, 0]])


def test_a_bounded_packing_from_arrays_equals_the_csv_files():
    read = cellstress.read_packing(DATA / "samples" / "pyramid_discs.csv",
                                   contacts=DATA / "samples" / "pyramid_contacts.csv")
    assert read.periodic == (False, False) and read.walls == ["xlo", "xhi", "ylo"] and read.tilt == 0
    np.testing.assert_array_equal(read.masses, [1, 1, 1])
    np.testing.assert_array_equal(read.body_forces, [[0, -1]] * 3)
    made = cellstress.Packing(**pyramid_arrays(), body_forces=[[0, -1]] * 3)
    np.testing.assert_array_equal(made.wall_contacts, read.wall_contacts)
    np.testing.assert_array_equal(made.wall_forces, read.wall_forces)
    from_file, from_arrays = cellstress.cellify(read), cellstress.cellify(made)
    assert_same_tables(from_file, from_arrays)
    s = from_arrays.summary
    assert s["wall_forces"] == "listed" and s["body_forces"] == "listed"
    assert s["euler"] == s["euler_expected"] == 2
    assert s["max_net_force_ratio"] < 1e-12 and s["virial_sum_residual"] < 1e-12
    # Under disc 3 between discs 1, 2 and the floor, and in each bottom corner.
    assert s["n_wall_cells"] == 3 and list(from_arrays.cells["kind"]).count("wall") == 3


def test_a_bounded_packing_written_reads_back(tmp_path):
    made = cellstress.Packing(**pyramid_arrays(), body_forces=[[0, -1]] * 3)
    made.write(tmp_path / "pyramid.packing")
    back = cellstress.read_packing(tmp_path / "pyramid.packing")
    assert back.periodic == made.periodic and back.walls == made.walls and back.box == made.box
    for name in ("x", "y", "r", "masses", "body_forces", "contacts", "forces", "wall_contacts", "wall_forces"):
        np.testing.assert_array_equal(getattr(back, name), getattr(made, name))


def test_gravity_with_the_masses_balances_as_the_listed_body_forces():
    made = cellstress.Packing(**pyramid_arrays())
    assert len(made.body_forces) == 0
    without = cellstress.cellify(made, accept_unbalanced=True).summary
    assert without["max_net_force_ratio"] > 0.1  # the weights are missing
    s = cellstress.cellify(made, gravity=(0, -1)).summary
    assert s["body_forces"] == "gravity" and s["max_net_force_ratio"] < 1e-12 and s["virial_sum_residual"] < 1e-12
    no_masses = {**pyramid_arrays(), "masses": None}
    # density * pi r^2 for the bottom discs is 1: only disc 3 (r = 0.6) is then off.
    s = cellstress.cellify(cellstress.Packing(**no_masses), gravity=(0, -1), density=1 / math.pi,
                           accept_unbalanced=True).summary
    assert s["max_net_force_ratio"] > 0.01
    with pytest.raises(ValueError, match="density gives masses for gravity"):
        cellstress.cellify(made, density=1)


def test_a_tilted_box_from_arrays():
    # A 2 x 2 square lattice in a box sheared by one spacing: the same
    # lattice, the same cells as in the rectangle.
    spacing = 0.99
    rect = cellstress.Packing(**square())
    tilted = cellstress.Packing(x=[0, spacing, spacing, 2 * spacing], y=[0, 0, spacing, spacing], r=[0.5] * 4,
                                box=(2 * spacing, 2 * spacing, spacing))
    assert tilted.tilt == spacing
    a, b = cellstress.cellify(rect, kn=1).summary, cellstress.cellify(tilted, kn=1).summary
    assert a["order_histogram"] == b["order_histogram"] == {"4": 4}
    assert b["xy"] == spacing and b["euler"] == 0


@pytest.mark.parametrize("change,message", [
    (dict(walls=["left"]), "walls must be one of xlo, xhi, ylo, yhi, got 'left'"),
    (dict(box=(2.1, 2.1, 0.5)), "a tilted box must be periodic in x and y"),
    (dict(box=(2.1,)), r"box must be \(lx, ly\) or \(lx, ly, xy\)"),
    (dict(masses=[1, 0, 1]), r"masses\[1\] = 0.000000 is not positive"),
    (dict(body_forces=[[0, -1]] * 2), r"body_forces must be an array of shape \(3, 2\), one row per disc"),
    (dict(wall_forces=None), "wall_contacts need wall_forces"),
    (dict(wall_contacts=[[0, 3]] * 4), "wall contact 0 joins disc 0 to wall 3, but there are 3 discs and 3 walls"),
])
def test_bad_bounded_arrays_raise_value_error(change, message):
    with pytest.raises(ValueError, match=message):
        cellstress.Packing(**{**pyramid_arrays(), **change})


@pytest.mark.parametrize("change,message", [
    (dict(periodic=(True, False)), "a wall at xlo, but the box is periodic in x"),
    (dict(x=[0.5, 1.6, 2.2]), r"^arrays: disc 3 crosses the wall at xhi: its centre \(2.2000000000000002\) lies beyond"),
    (dict(y=[0.5, 0.5, 2.2]), "disc 3 lies outside the box: its centre .* is beyond the bounded face yhi"),
    (dict(wall_contacts=[[2, 2], [0, 0], [1, 2], [1, 1]]), "wall contact of disc 3 with the wall at ylo: the disc does not touch"),
])
def test_what_a_reader_refuses_raises_input_error(change, message):
    with pytest.raises(cellstress.InputError, match=message):
        cellstress.Packing(**{**pyramid_arrays(), **change})
