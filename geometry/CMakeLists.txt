# CGAL is included by src/build_embedding.cpp and src/check_planarity.cpp only.
add_library(cellstress_geometry
  src/analyse_packing.cpp
  src/backbone.cpp
  src/build_embedding.cpp
  src/check_planarity.cpp
  src/contact_network.cpp
  src/measure_cells.cpp
  src/tensor_measures.cpp
  src/trace_faces.cpp
  src/write_cell_tables.cpp
  src/write_svg.cpp
)
target_include_directories(cellstress_geometry PUBLIC include)
target_link_libraries(cellstress_geometry
  PUBLIC cellstress::io Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE CGAL::CGAL Boost::graph cellstress_version)
add_library(cellstress::geometry ALIAS cellstress_geometry)
