add_executable(study_tests job_runner_test.cpp study_plan_test.cpp verdict_test.cpp)
target_link_libraries(study_tests PRIVATE cellstress_study GTest::gtest_main)
gtest_discover_tests(study_tests WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

# The tiny study end to end, with the real programs.
add_executable(study_end_to_end_tests study_end_to_end_test.cpp)
target_link_libraries(study_end_to_end_tests PRIVATE cellstress::io nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(study_end_to_end_tests PRIVATE CELLSTRESS_BIN_DIR="$<TARGET_FILE_DIR:study>")
add_dependencies(study_end_to_end_tests study compress cellify stresscorr)
gtest_discover_tests(study_end_to_end_tests WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  PROPERTIES LABELS end_to_end TIMEOUT 1800)
