"""Times cellstress.cellify from Python on a packing file, in memory (no files
written): CPU seconds of the process (all threads; on one thread the
steadier figure on a shared machine), median of RUNS. The file is read once,
outside the timing. The C++ analysis of the same file is timed by
cellify_bench (its stages contacts to measures); bench/python.md compares
the two.

    OMP_NUM_THREADS=1 PYTHONPATH=build/release/python /usr/bin/python3 bench/python/cellify_python.py FILE [RUNS]
"""
import statistics
import sys
import time

import cellstress


def cpu_seconds(work):
    start = time.process_time()
    result = work()
    return time.process_time() - start, result


def main():
    path = sys.argv[1]
    runs = int(sys.argv[2]) if len(sys.argv) > 2 else 5
    packing = cellstress.read_packing(path)
    times = []
    for _ in range(runs):
        # accept_unbalanced: cellify_bench's packings carry forces that do not balance (fn = overlap).
        seconds, result = cpu_seconds(lambda: cellstress.cellify(packing, accept_unbalanced=True))
        times.append(seconds)
    print(f"{len(packing)} discs, {len(result.cells)} cells: cellify from Python {statistics.median(times):.4f} s CPU "
          f"(median of {runs}; min {min(times):.4f}, max {max(times):.4f})")


if __name__ == "__main__":
    main()
