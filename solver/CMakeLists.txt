add_library(cellstress_solver
  src/params.cpp
  src/engine.cpp
  src/compression.cpp
  src/equilibrium.cpp
  src/rigidity.cpp
)
target_include_directories(cellstress_solver PUBLIC include)
target_link_libraries(cellstress_solver PUBLIC cellstress::mechanics OpenMP::OpenMP_CXX PRIVATE cellstress_suitesparse)
target_compile_options(cellstress_solver PRIVATE -O3)
add_library(cellstress::solver ALIAS cellstress_solver)

# The adapter to the io data model and the checkpoints (atomic files, input errors).
add_library(cellstress_solver_io
  src/packing_adapter.cpp
  src/checkpoint.cpp
  src/trace.cpp
)
target_link_libraries(cellstress_solver_io PUBLIC cellstress_solver cellstress::io cellstress_version)
add_library(cellstress::solver_io ALIAS cellstress_solver_io)
