# The study's planning, job running and report, as a library so that the
# tests can drive them; main.cpp only parses options.
add_library(cellstress_study STATIC study_plan.cpp job_runner.cpp study_report.cpp verdict.cpp read_text.cpp)
target_include_directories(cellstress_study PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cellstress_study PUBLIC cellstress::io cellstress_version PRIVATE nlohmann_json::nlohmann_json Boost::headers)

add_executable(study main.cpp)
target_link_libraries(study PRIVATE cellstress_study cellstress::cli)
