add_executable(stats_tests
  histogram_test.cpp
  estimators_test.cpp
  fits_test.cpp
  angles_test.cpp
)
target_link_libraries(stats_tests PRIVATE cellstress::stats nlohmann_json::nlohmann_json Boost::headers GTest::gtest_main)
target_compile_definitions(stats_tests PRIVATE CELLSTRESS_STATS_FIXTURES="${CMAKE_CURRENT_SOURCE_DIR}/fixtures")
gtest_discover_tests(stats_tests WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

# Synthetic cellify folders with known statistics, for the end-to-end tests
# and the benchmark.
add_executable(synthetic_cell_folders synthetic_cell_folders.cpp)
target_link_libraries(synthetic_cell_folders PRIVATE cellstress::io)

add_executable(stresscorr_tests stresscorr_test.cpp stresscorr_output_folder_test.cpp)
target_link_libraries(stresscorr_tests PRIVATE cellstress::stats cellstress::io nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(stresscorr_tests PRIVATE
  CELLSTRESS_STATS_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  STRESSCORR_EXE="$<TARGET_FILE:stresscorr>"
  SYNTHETIC_EXE="$<TARGET_FILE:synthetic_cell_folders>"
  CELLIFY_EXE="$<TARGET_FILE:cellify>"
  HANDMADE_DIR="${PROJECT_SOURCE_DIR}/data/handmade"
  WRITE_FAULT_LIBRARY="$<TARGET_FILE:write_fault>")
add_dependencies(stresscorr_tests stresscorr synthetic_cell_folders cellify write_fault)
gtest_discover_tests(stresscorr_tests WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
