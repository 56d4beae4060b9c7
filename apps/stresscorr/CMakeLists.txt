add_executable(stresscorr
  main.cpp
  cell_tables.cpp
  analysis.cpp
  report.cpp
  figures.cpp
)
target_link_libraries(stresscorr PRIVATE cellstress::stats cellstress::io cellstress_version
  Boost::program_options nlohmann_json::nlohmann_json Threads::Threads)
