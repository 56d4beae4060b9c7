add_executable(study_tests job_runner_test.cpp study_plan_test.cpp)
target_link_libraries(study_tests PRIVATE cellstress_study GTest::gtest_main)
gtest_discover_tests(study_tests WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
