# Stage timings of cellify on generated packings; results in bench/cellify.md.
add_executable(cellify_bench cellify_bench.cpp)
target_link_libraries(cellify_bench PRIVATE cellstress::geometry cellstress::io)
