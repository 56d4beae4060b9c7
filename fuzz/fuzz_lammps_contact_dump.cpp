// Fuzzes read_lammps_contact_dump against fixed packings (atom ids 1..40
// in an 11.4 x 11.4 box as in data/lammps/discs.atoms; a 4 x 2 box with the
// ids of data/lammps/tiny.atoms and self.atoms), with the column mappings
// of the shipped samples.
// Any input must either parse or throw InputError.
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>

#include "cellstress/io/input_error.hpp"
#include "cellstress/io/lammps_dump.hpp"

using namespace cellstress::io;

namespace {

Packing ids_1_to_40() {
  Packing packing;
  packing.box = cellstress::mechanics::Box(11.4, 11.4);
  for (int id = 1; id <= 40; ++id) {
    Disc disc;
    disc.id = id;
    disc.x = 0.3 + (id % 7) * 1.6;
    disc.y = 0.2 + (id / 7) * 1.9;
    disc.r = 0.7 + 0.01 * id;
    packing.discs.push_back(disc);
  }
  return packing;
}

// A box so small that discs overlap their own images (as data/lammps/tiny.atoms).
Packing tiny_box() {
  Packing packing;
  packing.box = cellstress::mechanics::Box(4, 2);
  packing.discs = {{5, 0.5, 1, 1.05}, {7, 2, 1, 0.5}, {9, 3.45, 1, 0.5}, {1, 0.5, 1, 1.05}, {2, 2, 1, 2.1}};
  return packing;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const Packing packings[] = {ids_1_to_40(), tiny_box()};
  static const ContactColumns mappings[] = {
      parse_contact_columns(default_contact_columns),
      parse_contact_columns("i=c_pa[1],j=c_pa[2],fx=c_f[1]+c_t[1],fy=c_f[2]+c_t[2],dx=-c_d[1],dy=-c_d[2]"),
  };
  const std::string text(reinterpret_cast<const char*>(data), size);
  for (const Packing& base : packings) {
    for (const ContactColumns& columns : mappings) {
      Packing packing = base;
      std::istringstream in(text);
      try {
        read_lammps_contact_dump(in, "fuzz", columns, &columns == mappings ? ForceOn::i : ForceOn::j, packing);
        for (const Contact& contact : packing.contacts)
          if (contact.i >= packing.discs.size() || contact.j >= packing.discs.size()) std::abort();
      } catch (const InputError&) {
      }
    }
  }
  // The column specification parser, on the first line of the input.
  try {
    parse_contact_columns(text.substr(0, text.find('\n')));
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
