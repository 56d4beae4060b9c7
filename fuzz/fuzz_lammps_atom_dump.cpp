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
    if (!(packing.lx > 0 && packing.ly > 0) || !std::isfinite(packing.lx) || !std::isfinite(packing.ly)) std::abort();
    for (const Disc& disc : packing.discs)
      if (!(disc.x >= 0 && disc.x < packing.lx && disc.y >= 0 && disc.y < packing.ly && disc.r > 0)) std::abort();
  } catch (const InputError&) {
  }
  return 0;
}
