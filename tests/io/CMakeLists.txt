add_executable(io_tests
  atomic_file_test.cpp
  output_folder_test.cpp
  progress_test.cpp
  native_format_test.cpp
  native_format_v2_test.cpp
  lammps_dump_test.cpp
  lammps_box_test.cpp
  lammps_data_test.cpp
  read_packing_test.cpp
  csv_test.cpp
  csv_discs_test.cpp
  number_text_test.cpp
  cell_tables_test.cpp
  content_hash_test.cpp
  text_input_test.cpp
)
target_link_libraries(io_tests PRIVATE cellstress::io GTest::gtest_main)
# text_input_test tests a reader helper of io's own (io/src/text_input.hpp).
target_include_directories(io_tests PRIVATE ${PROJECT_SOURCE_DIR}/io/src)
target_compile_definitions(io_tests PRIVATE CELLSTRESS_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
gtest_discover_tests(io_tests WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

# Preloaded into the programs by the output folder fault-injection tests
# (tests/geometry, tests/stats): makes a chosen file's write fail.
add_library(write_fault MODULE write_fault.cpp)
target_link_libraries(write_fault PRIVATE ${CMAKE_DL_LIBS})
