add_executable(geometry_tests
  lattices.cpp
  lattice_test.cpp
  invariants_test.cpp
)
target_link_libraries(geometry_tests PRIVATE cellstress::geometry GTest::gtest_main)
gtest_discover_tests(geometry_tests WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
