# What every program shares on its command line: exit codes, usage errors,
# option parsing (cellstress/cli/cli.hpp).
add_library(cellstress_cli src/cli.cpp)
target_include_directories(cellstress_cli PUBLIC include)
target_link_libraries(cellstress_cli PUBLIC Boost::program_options PRIVATE cellstress::io)
add_library(cellstress::cli ALIAS cellstress_cli)
