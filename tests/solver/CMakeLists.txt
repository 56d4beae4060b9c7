add_executable(solver_tests
  engine_test.cpp
  compression_test.cpp
  lammps_input_test.cpp
  compress_app_test.cpp
  equilibrium_test.cpp
  rigidity_test.cpp
  trace_test.cpp
)
target_link_libraries(solver_tests PRIVATE cellstress::solver_io Eigen3::Eigen GTest::gtest_main)
target_compile_definitions(solver_tests PRIVATE
  COMPRESS_EXE="$<TARGET_FILE:compress>"
  SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(solver_tests compress)
# A timeout: a synchronisation bug in the engine shows as a hang.
gtest_discover_tests(solver_tests WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 900)
