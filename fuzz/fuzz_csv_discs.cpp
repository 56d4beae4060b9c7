// Fuzzes read_csv_discs and read_csv_contacts: the input is a CSV of discs,
// optionally followed by a line "%%" and a CSV of contacts for them. Any
// input must either parse or throw InputError, and what parses must be a
// valid packing: discs inside the bounded box, contacts and wall contacts
// naming existing discs and walls.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>

#include "cellstress/io/csv_discs.hpp"
#include "cellstress/io/input_error.hpp"

using namespace cellstress::io;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::size_t split = text.find("\n%%\n");
  std::istringstream discs(text.substr(0, split));
  try {
    Packing packing = read_csv_discs(discs, "fuzz");
    const cellstress::mechanics::Box& box = packing.box;
    if (!(box.lx() > 0 && box.ly() > 0 && std::isfinite(box.lx()) && std::isfinite(box.ly()))) std::abort();
    if (box.periodic_x() || box.periodic_y()) std::abort();
    for (const Disc& disc : packing.discs)
      if (!(disc.x >= 0 && disc.x <= box.lx() && disc.y >= 0 && disc.y <= box.ly() && disc.r > 0)) std::abort();
    if (!packing.body_forces.empty() && packing.body_forces.size() != packing.discs.size()) std::abort();
    if (split == std::string::npos) return 0;
    std::istringstream contacts(text.substr(split + 4));
    read_csv_contacts(contacts, "fuzz contacts", parse_contact_columns(default_csv_contact_columns), ForceOn::i, packing);
    for (const Contact& contact : packing.contacts)
      if (contact.i >= packing.discs.size() || contact.j >= packing.discs.size() || contact.image.x != 0 ||
          contact.image.y != 0)
        std::abort();
    for (const WallContact& contact : packing.wall_contacts)
      if (contact.disc >= packing.discs.size() || contact.wall >= packing.walls.size()) std::abort();
  } catch (const InputError&) {
  }
  return 0;
}
