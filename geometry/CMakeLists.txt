# The CGAL code (exact predicates) lives in its own two translation units:
# they are slow to compile, and CGAL's -frounding-math must not slow down
# the rest of the library.
add_library(cellstress_geometry_exact OBJECT
  src/build_embedding.cpp
  src/check_planarity.cpp
)
target_include_directories(cellstress_geometry_exact PUBLIC include)
target_link_libraries(cellstress_geometry_exact PUBLIC cellstress::io cellstress::mechanics Eigen3::Eigen PRIVATE CGAL::CGAL OpenMP::OpenMP_CXX)

add_library(cellstress_geometry
  src/analyse_packing.cpp
  src/contact_network.cpp
  src/measure_cells.cpp
  src/tensor_measures.cpp
  src/trace_faces.cpp
  src/walls.cpp
  src/write_cell_tables.cpp
  src/write_svg.cpp
)
target_include_directories(cellstress_geometry PUBLIC include)
target_link_libraries(cellstress_geometry
  PUBLIC cellstress::io cellstress::mechanics Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE cellstress_geometry_exact cellstress_version OpenMP::OpenMP_CXX)
add_library(cellstress::geometry ALIAS cellstress_geometry)
