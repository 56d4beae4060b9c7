# Benchmarks of the solver (Google Benchmark); results in bench/solver.md.
