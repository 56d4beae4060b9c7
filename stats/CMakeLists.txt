add_library(cellstress_stats
  src/histogram.cpp
  src/estimators.cpp
  src/fits.cpp
  src/angles.cpp
)
target_include_directories(cellstress_stats PUBLIC include)
target_link_libraries(cellstress_stats PRIVATE Eigen3::Eigen Boost::headers)
add_library(cellstress::stats ALIAS cellstress_stats)
