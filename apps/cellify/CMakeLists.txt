add_executable(cellify main.cpp)
target_link_libraries(cellify PRIVATE cellstress::geometry cellstress::io cellstress_version cellstress::cli OpenMP::OpenMP_CXX)
