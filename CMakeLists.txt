cmake_minimum_required(VERSION 3.22)
project(cellstress VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Every program lands in build/<preset>/bin, so that `study` finds its siblings.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CELLSTRESS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CELLSTRESS_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(CELLSTRESS_TESTS "Build the tests" ON)
option(CELLSTRESS_BENCH "Build the benchmarks" ON)
option(CELLSTRESS_PYTHON "Build the Python module (when Python's headers and pybind11 are found)" ON)
option(CELLSTRESS_PORTABLE_SIMD "The engine's hot loop without x86 builtins or run-time clones (same bits)" OFF)
if(CELLSTRESS_PORTABLE_SIMD)
  add_compile_definitions(CELLSTRESS_PORTABLE_SIMD)
endif()

if(CELLSTRESS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
add_compile_options(-Wall -Wextra)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(CellstressDependencies)

# The Python module links the static libraries into a shared object, so
# they are built position-independent when it is built (python/CMakeLists.txt).
if(CELLSTRESS_PYTHON AND NOT CELLSTRESS_FUZZ)
  include(CellstressPython)
endif()

configure_file(cmake/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/cellstress/version.hpp @ONLY)
add_library(cellstress_version INTERFACE)
target_include_directories(cellstress_version INTERFACE ${CMAKE_CURRENT_BINARY_DIR}/generated)

if(CELLSTRESS_TESTS)
  enable_testing()
  include(GoogleTest)
endif()

# mechanics: the core of the method shared by every stage (box and images,
# pair geometry, the contact law, backbone, equilibrium residual, cell grid).
add_subdirectory(mechanics)
if(CELLSTRESS_TESTS)
  add_subdirectory(tests/mechanics)
endif()

# io: the files between stages (packing formats, LAMMPS dumps, atomic writes, progress).
add_subdirectory(io)
if(CELLSTRESS_TESTS)
  add_subdirectory(tests/io)
endif()
if(CELLSTRESS_BENCH)
  add_subdirectory(bench/io)
endif()

# fuzz: libFuzzer targets for the readers (preset `fuzz`, clang). In this
# mode only io and the fuzz targets are built.
if(CELLSTRESS_FUZZ)
  add_subdirectory(fuzz)
  return()
endif()

# cli: what every program shares on its command line (exit codes, usage errors).
add_subdirectory(apps/cli)
if(CELLSTRESS_TESTS)
  add_subdirectory(tests/cli)
endif()

# solver: the DEM engine, the compression protocol and the compress program.
add_subdirectory(solver)
add_subdirectory(apps/compress)
if(CELLSTRESS_TESTS)
  add_subdirectory(tests/solver)
endif()
if(CELLSTRESS_BENCH)
  add_subdirectory(bench/solver)
endif()

# geometry: contact network, backbone, cells on the torus, disc and cell
# stresses and shapes; the cellify program.
add_subdirectory(geometry)
add_subdirectory(apps/cellify)
if(CELLSTRESS_TESTS)
  add_subdirectory(tests/geometry)
endif()
if(CELLSTRESS_BENCH)
  add_subdirectory(bench/cellify)
endif()

# stats: histograms, maximum-likelihood fits, angle correlations (knows nothing of discs).
add_subdirectory(stats)
if(CELLSTRESS_TESTS)
  add_subdirectory(tests/stats)
endif()

# analysis: the study's statistics of cellify output folders (per system,
# pooled, the collapse and its bootstrap), used by stresscorr.
add_subdirectory(analysis)
add_subdirectory(apps/stresscorr)
if(CELLSTRESS_TESTS)
  add_subdirectory(tests/analysis)
endif()

# Determinism pinned against history (hashes of the programs' outputs).
if(CELLSTRESS_TESTS)
  add_subdirectory(tests/determinism)
endif()

# The study's protocol on LAMMPS with MPI, end to end (label lammps).
if(CELLSTRESS_TESTS)
  add_subdirectory(tests/lammps)
endif()

# python: the cellstress Python module on the libraries above; its tests (pytest) run under ctest.
if(CELLSTRESS_PYTHON_FOUND)
  add_subdirectory(python)
  if(CELLSTRESS_TESTS)
    add_subdirectory(tests/python)
  endif()
endif()

# study: the end-to-end job (compress -> cellify -> stresscorr -> REPORT.md).
add_subdirectory(apps/study)
if(CELLSTRESS_TESTS)
  add_subdirectory(tests/study)
endif()
