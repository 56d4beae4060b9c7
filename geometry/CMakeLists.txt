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
)
target_include_directories(cellstress_geometry PUBLIC include)
target_link_libraries(cellstress_geometry
  PUBLIC cellstress::io Eigen3::Eigen
  PRIVATE CGAL::CGAL Boost::graph)
add_library(cellstress::geometry ALIAS cellstress_geometry)
