add_executable(analysis_tests
  cell_folders_test.cpp
  system_analysis_test.cpp
)
target_link_libraries(analysis_tests PRIVATE cellstress::analysis GTest::gtest_main)
gtest_discover_tests(analysis_tests WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
