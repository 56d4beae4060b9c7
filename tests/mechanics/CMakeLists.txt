add_executable(mechanics_tests
  box_test.cpp
  pair_geometry_test.cpp
  contact_law_test.cpp
  backbone_test.cpp
  net_force_test.cpp
  cell_grid_test.cpp
  overlap_force_test.cpp
)
target_link_libraries(mechanics_tests PRIVATE cellstress::mechanics GTest::gtest_main)
gtest_discover_tests(mechanics_tests WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
