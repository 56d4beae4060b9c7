# libFuzzer targets, one per reader. Built only with CELLSTRESS_FUZZ=ON and
# clang (preset `fuzz`); run them with scripts/fuzz.sh.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "CELLSTRESS_FUZZ needs clang (libFuzzer): configure with the 'fuzz' preset")
endif()

set(CELLSTRESS_FUZZ_SANITIZERS address,undefined)
# The library is instrumented for coverage and checked by the sanitizers too.
target_compile_options(cellstress_io PRIVATE -fsanitize=fuzzer-no-link,${CELLSTRESS_FUZZ_SANITIZERS}
  -fno-sanitize-recover=undefined -fno-omit-frame-pointer)

foreach(target fuzz_native_packing fuzz_lammps_atom_dump fuzz_lammps_contact_dump fuzz_csv_discs fuzz_cell_tables)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE cellstress::io)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer,${CELLSTRESS_FUZZ_SANITIZERS}
    -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer,${CELLSTRESS_FUZZ_SANITIZERS})
endforeach()
