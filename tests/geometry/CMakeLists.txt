add_executable(geometry_tests
  lattices.cpp
  lattice_test.cpp
  invariants_test.cpp
  handmade_test.cpp
  contact_network_test.cpp
  tensor_measures_test.cpp
  cellify_app_test.cpp
  cellify_output_folder_test.cpp
  solver_sample_test.cpp
  parallel_test.cpp
  embedding_test.cpp
  tilted_box_test.cpp
  bounded_test.cpp
  lammps_bounded_test.cpp
)
target_link_libraries(geometry_tests PRIVATE cellstress::geometry nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX GTest::gtest_main)
target_compile_definitions(geometry_tests PRIVATE
  CELLSTRESS_HANDMADE_DIR="${PROJECT_SOURCE_DIR}/data/handmade"
  CELLSTRESS_SAMPLES_DIR="${PROJECT_SOURCE_DIR}/data/samples"
  CELLSTRESS_LAMMPS_DIR="${PROJECT_SOURCE_DIR}/data/lammps"
  CELLIFY_PROGRAM="$<TARGET_FILE:cellify>"
  WRITE_FAULT_LIBRARY="$<TARGET_FILE:write_fault>")
add_dependencies(geometry_tests cellify write_fault)
gtest_discover_tests(geometry_tests WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
