# Determinism pinned against history: hashes of what compress and cellify
# write for fixed inputs. A change of a hash needs its reason in the commit.
add_executable(determinism_tests determinism_test.cpp)
target_link_libraries(determinism_tests PRIVATE cellstress_xxhash GTest::gtest_main)
target_compile_definitions(determinism_tests PRIVATE
  COMPRESS_EXE="$<TARGET_FILE:compress>"
  CELLIFY_EXE="$<TARGET_FILE:cellify>"
  SAMPLES_DIR="${PROJECT_SOURCE_DIR}/data/samples")
add_dependencies(determinism_tests compress cellify)
gtest_discover_tests(determinism_tests WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} PROPERTIES TIMEOUT 300)
