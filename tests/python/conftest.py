"""Where the tests find the programs and the data (set by tests/python/CMakeLists.txt under ctest)."""
import os
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
DATA = pathlib.Path(os.environ.get("CELLSTRESS_DATA", ROOT / "data"))
BIN = pathlib.Path(os.environ.get("CELLSTRESS_BIN", ROOT / "build" / "release" / "bin"))


@pytest.fixture
def data():
    return DATA


@pytest.fixture
def bin_dir():
    return BIN
