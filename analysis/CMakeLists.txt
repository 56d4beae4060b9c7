add_library(cellstress_analysis
  src/cell_folders.cpp
  src/system_analysis.cpp
)
target_include_directories(cellstress_analysis PUBLIC include)
target_link_libraries(cellstress_analysis PUBLIC cellstress::stats cellstress::io PRIVATE Threads::Threads)
add_library(cellstress::analysis ALIAS cellstress_analysis)
