"""The examples of examples/python run and write their figures."""
import subprocess
import sys

import pytest

from conftest import DATA, ROOT

pytest.importorskip("matplotlib")


def run_example(name, *args):
    return subprocess.run([sys.executable, str(ROOT / "examples" / "python" / name), *args], check=True,
                          capture_output=True, text=True).stdout


def test_cut_and_draw(tmp_path):
    out = run_example("cut_and_draw.py", "--packing", str(DATA / "samples" / "aniso_mu0.5_N1000.packing"),
                      "-o", str(tmp_path))
    assert "467 cells" in out
    assert (tmp_path / "cells.png").stat().st_size > 0 and (tmp_path / "hbar.png").stat().st_size > 0


def test_lammps_series(tmp_path):
    out = run_example("lammps_series.py", str(DATA / "lammps" / "discs*.atoms"),
                      "--contacts", str(DATA / "lammps" / "discs*.contacts"), "-o", str(tmp_path / "series.png"))
    assert "40000     40     55  4.7500" in out
    assert (tmp_path / "series.png").stat().st_size > 0
