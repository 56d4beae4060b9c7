# The study's protocol on LAMMPS with MPI (examples/lammps/in.compress), end
# to end: compress writes the start, `mpirun -np 2 lmp` runs it to both stop
# criteria, cellify reads its dumps, z-bar and Q(n) are compared with
# compress's seed-to-seed spread (protocol_test.py). Needs lmp and mpirun
# (scripts/install-deps.sh installs Debian's lammps and openmpi-bin). Label
# `lammps`: minutes per protocol, so CI runs it in the release pass only
# (.ci/run).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
foreach(protocol iso aniso)
  add_test(NAME lammps_protocol_${protocol}
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/protocol_test.py --protocol ${protocol}
      --bin $<TARGET_FILE_DIR:compress> --source ${PROJECT_SOURCE_DIR} --work ${CMAKE_CURRENT_BINARY_DIR}/${protocol})
  set_tests_properties(lammps_protocol_${protocol} PROPERTIES LABELS lammps TIMEOUT 1800 PROCESSORS 2)
endforeach()
