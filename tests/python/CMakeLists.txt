# pytest on the Python module from the build tree, with the programs it is compared against.
add_test(NAME python_tests
  COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(python_tests PROPERTIES
  ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;CELLSTRESS_BIN=${CMAKE_BINARY_DIR}/bin;CELLSTRESS_DATA=${PROJECT_SOURCE_DIR}/data;PYTHONDONTWRITEBYTECODE=1")
