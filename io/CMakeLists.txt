add_library(cellstress_io
  src/packing.cpp
  src/input_error.cpp
  src/atomic_file.cpp
  src/output_folder.cpp
  src/temporary_paths.cpp
  src/progress.cpp
  src/text_input.cpp
  src/packing_checks.cpp
  src/native_format.cpp
  src/column_sum.cpp
  src/lammps_dump.cpp
  src/csv_discs.cpp
  src/lammps_data.cpp
  src/read_packing.cpp
  src/csv.cpp
  src/number_text.cpp
  src/cell_tables.cpp
  src/content_hash.cpp
)
target_include_directories(cellstress_io PUBLIC include)
target_link_libraries(cellstress_io PUBLIC cellstress::mechanics cellstress_version Boost::headers
  PRIVATE cellstress_xxhash fmt::fmt-header-only nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)
add_library(cellstress::io ALIAS cellstress_io)
