add_executable(cli_tests cli_test.cpp)
target_link_libraries(cli_tests PRIVATE cellstress::cli cellstress::io GTest::gtest_main)
gtest_discover_tests(cli_tests WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
