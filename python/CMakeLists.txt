# The cellstress Python package: the C++ module _cellstress (one translation
# unit, no CGAL headers) beside the package's Python code, assembled in
# build/<preset>/python/cellstress so that PYTHONPATH=build/<preset>/python
# imports it from the build tree. `cmake --install BUILD --component python`
# copies the package into CELLSTRESS_PYTHON_INSTALL_DIR (default: the
# interpreter's site-packages).
pybind11_add_module(_cellstress MODULE src/module.cpp)
target_link_libraries(_cellstress PRIVATE
  cellstress::geometry cellstress::io cellstress::solver_io cellstress::analysis cellstress::stats
  OpenMP::OpenMP_CXX)
set(package_dir ${CMAKE_BINARY_DIR}/python/cellstress)
set_target_properties(_cellstress PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${package_dir})
set(package_sources __init__.py)
foreach(source ${package_sources})
  configure_file(cellstress/${source} ${package_dir}/${source} COPYONLY)
endforeach()

set(CELLSTRESS_PYTHON_INSTALL_DIR ${Python_SITEARCH} CACHE PATH "Where `cmake --install` puts the cellstress package")
install(TARGETS _cellstress LIBRARY DESTINATION ${CELLSTRESS_PYTHON_INSTALL_DIR}/cellstress COMPONENT python)
list(TRANSFORM package_sources PREPEND cellstress/)
install(FILES ${package_sources} DESTINATION ${CELLSTRESS_PYTHON_INSTALL_DIR}/cellstress COMPONENT python)
