add_executable(stresscorr
  main.cpp
  report.cpp
  figures.cpp
)
target_link_libraries(stresscorr PRIVATE cellstress::analysis cellstress::stats cellstress::io cellstress_version
  cellstress::cli nlohmann_json::nlohmann_json)
