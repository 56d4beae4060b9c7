add_executable(compress main.cpp)
target_link_libraries(compress PRIVATE cellstress::solver_io cellstress::cli)
