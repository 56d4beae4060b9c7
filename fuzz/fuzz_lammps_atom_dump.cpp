// Fuzzes read_lammps_atom_dump: any input must either parse or throw
// InputError, and what parses must be a valid packing.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>

#include "cellstress/io/input_error.hpp"
#include "cellstress/io/lammps_dump.hpp"

using namespace cellstress::io;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  try {
    const Packing packing = read_lammps_atom_dump(in, "fuzz");
    if (!(packing.box.lx() > 0 && packing.box.ly() > 0) || !std::isfinite(packing.box.lx()) || !std::isfinite(packing.box.ly())) std::abort();
    for (const Disc& disc : packing.discs)
      if (!(disc.x >= 0 && disc.x < packing.box.lx() && disc.y >= 0 && disc.y < packing.box.ly() && disc.r > 0)) std::abort();
  } catch (const InputError&) {
  }
  return 0;
}
