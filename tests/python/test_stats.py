"""stresscorr's statistics on tables in memory: the numbers stresscorr writes."""
import json
import subprocess

import pytest

import cellstress
from conftest import BIN, DATA


def test_fits_equal_stresscorr(tmp_path):
    packing = DATA / "samples" / "aniso_mu0.5_N1000.packing"
    result = cellstress.cellify(packing, output=tmp_path / "cells")
    subprocess.run([str(BIN / "stresscorr"), str(tmp_path / "cells"), "-o", str(tmp_path / "stats")], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    fits = json.loads((tmp_path / "stats" / "fits.json").read_text())["systems"]["aniso mu=0.5"]
    stats = cellstress.stats(result)
    assert stats["label"] == "aniso mu=0.5" and stats["n_cells"] == fits["n_cells"]
    assert stats["z"]["mean"] == fits["z_mean"]
    assert stats["kgamma"]["k"] == fits["kgamma"]["k"] and stats["kgamma"]["k_error"] == fits["kgamma"]["k_err"]
    assert stats["hbar_slope"]["slope"] == fits["hbar_slope"]["value"]
    assert stats["hbar_slope"]["slope_error"] == fits["hbar_slope"]["err"]
    for key in ("lambda", "m"):
        assert stats["weibull"][key] == fits["weibull"][key]
        assert stats["weibull"][key + "_error"] == fits["weibull"][key + "_err"]
    assert stats["rayleigh"]["p"] == fits["rayleigh"]["p"]
    by_order = {c["n"]: c for c in stats["classes"]}
    for n, phi in fits["phi"].items():
        assert by_order[int(n)]["angles"][""]["phi"]["value"] == phi["value"]


def test_folders_read_back_give_the_same_statistics(tmp_path):
    packing = DATA / "samples" / "aniso_mu0.5_N1000.packing"
    in_memory = cellstress.stats(cellstress.cellify(packing, output=tmp_path / "cells"))
    from_folder = cellstress.stats(cellstress.read_cell_tables(tmp_path / "cells"))
    assert in_memory["weibull"] == from_folder["weibull"] and in_memory["hbar_slope"] == from_folder["hbar_slope"]


def test_small_tables_are_notes_not_errors():
    stats = cellstress.stats(cellstress.cellify(DATA / "handmade" / "square.packing"), min_cells=50)
    assert stats["classes"] == [] and stats["hbar_slope"] is None
    assert any(note["kind"] == "order_class_skipped" and note["order"] == 4 for note in stats["notes"])


def test_bad_options():
    result = cellstress.cellify(DATA / "handmade" / "square.packing")
    with pytest.raises(ValueError, match="min_cells must be >= 3"):
        cellstress.stats(result, min_cells=1)
    with pytest.raises(ValueError, match="no tables"):
        cellstress.stats([])
