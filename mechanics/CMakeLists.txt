add_library(cellstress_mechanics
  src/backbone.cpp
  src/cell_grid.cpp
  src/net_force.cpp
)
target_include_directories(cellstress_mechanics PUBLIC include)
add_library(cellstress::mechanics ALIAS cellstress_mechanics)
