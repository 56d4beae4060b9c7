# Throughput of the solver on the benchmark compression (bench/solver_vs_lammps.sh; results in bench/solver.md).
add_executable(solver_bench solver_bench.cpp)
target_link_libraries(solver_bench PRIVATE cellstress::solver_io)
