"""compress from Python: the program's protocol, progress, and Ctrl-C."""
import os
import signal
import threading
import time

import numpy as np
import pytest

import cellstress


def test_short_run_returns_a_packing_with_the_programs_records(tmp_path, bin_dir):
    records = []
    packing = cellstress.compress(N=60, seed=3, max_steps=400, progress=records.append, progress_interval=100)
    assert len(packing) == 60 and packing.has_forces
    assert [r["step"] for r in records] == [100, 200, 300]
    assert records[0]["phase"] in ("disperse", "load", "hold")
    metadata = packing.metadata
    assert metadata["protocol"] == "iso" and metadata["N"] == "60" and metadata["stop-reason"] == "max-steps"
    # The same bits as the program with the same options.
    import subprocess
    subprocess.run([str(bin_dir / "compress"), "-N", "60", "--seed", "3", "--max-steps", "400", "-o",
                    str(tmp_path / "program.packing")], check=True, stderr=subprocess.DEVNULL)
    program = cellstress.read_packing(tmp_path / "program.packing")
    np.testing.assert_array_equal(packing.x, program.x)
    np.testing.assert_array_equal(packing.forces, program.forces)


def test_start_from_a_packing():
    first = cellstress.compress(N=40, max_steps=200, rigidity=False)
    second = cellstress.compress(start=first, max_steps=100, rigidity=False)
    assert len(second) == 40 and second.metadata["N"] == "40"


def test_bad_options():
    with pytest.raises(ValueError, match="mu"):
        cellstress.compress(mu=-1, max_steps=1)
    with pytest.raises(TypeError, match="unknown option 'frobnicate'"):
        cellstress.compress(frobnicate=1)
    with pytest.raises(ValueError, match="protocol"):
        cellstress.compress(protocol="shear", max_steps=1)


def test_progress_exception_ends_the_run():
    def stop(record):
        raise StopIteration(record["step"])
    with pytest.raises(StopIteration):
        cellstress.compress(N=40, progress=stop, progress_interval=50)


def test_ctrl_c_raises_keyboard_interrupt_and_the_interpreter_goes_on():
    timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    started = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        cellstress.compress(N=2000, seed=5)  # runs for minutes unless interrupted
    assert time.monotonic() - started < 30
    # Usable afterwards: another run and an analysis.
    assert len(cellstress.compress(N=40, max_steps=50, rigidity=False)) == 40
    assert len(cellstress.cellify(cellstress.Packing([0, 0.99, 0, 0.99], [0, 0, 0.99, 0.99], [0.5] * 4,
                                                     (1.98, 1.98)), kn=1.0).cells) == 4


def test_option_of_the_wrong_type():
    with pytest.raises(TypeError, match="option 'N' cannot take 'many'"):
        cellstress.compress(N="many")
