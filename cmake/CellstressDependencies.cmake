# Finds every third-party dependency, as installed by scripts/install-deps.sh
# from Debian 12 packages, and exposes each as an imported target.

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED COMPONENTS program_options graph)
find_package(nlohmann_json 3.10 REQUIRED)
# fmt: only its shortest-digit generation (Dragonbox), header-only, in io/src/number_text.cpp.
find_package(fmt 9 REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Threads REQUIRED)
if(CELLSTRESS_TESTS)
  find_package(GTest REQUIRED)
endif()
# xxHash (XXH3): stable content hashes of files.
find_package(PkgConfig REQUIRED)
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)
add_library(cellstress_xxhash INTERFACE)
target_link_libraries(cellstress_xxhash INTERFACE PkgConfig::XXHASH)
if(CELLSTRESS_BENCH)
  find_package(benchmark REQUIRED)
endif()

# CGAL: only the exact-predicates kernel and the 2D data structures are used.
# Keep CGAL code in few translation units: each one costs ~1 GB and tens of
# seconds to compile.
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)
find_package(CGAL 5.5 REQUIRED)

# SuiteSparse 5.12 on Debian ships no CMake config; CGAL's FindSuiteSparse
# links only CHOLMOD in Release builds, so find the libraries directly.
find_path(SUITESPARSE_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
find_library(SPQR_LIBRARY spqr REQUIRED)
find_library(SUITESPARSECONFIG_LIBRARY suitesparseconfig REQUIRED)
add_library(cellstress_suitesparse INTERFACE)
target_include_directories(cellstress_suitesparse SYSTEM INTERFACE ${SUITESPARSE_INCLUDE_DIR})
target_link_libraries(cellstress_suitesparse INTERFACE
  ${SPQR_LIBRARY} ${CHOLMOD_LIBRARY} ${SUITESPARSECONFIG_LIBRARY})
