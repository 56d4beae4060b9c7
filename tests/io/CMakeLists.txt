add_executable(io_tests
  atomic_file_test.cpp
  progress_test.cpp
  csv_test.cpp
)
target_link_libraries(io_tests PRIVATE cellstress::io GTest::gtest_main)
gtest_discover_tests(io_tests WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
