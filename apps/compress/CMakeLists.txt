add_executable(compress main.cpp)
target_link_libraries(compress PRIVATE cellstress::solver_io Boost::program_options)
