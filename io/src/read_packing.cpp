#include "cellstress/io/read_packing.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "cellstress/io/content_hash.hpp"
#include "cellstress/io/input_error.hpp"
#include "cellstress/io/native_format.hpp"

namespace cellstress::io {
namespace {

std::ifstream open_input(const std::string& path) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) throw InputError(path, "is a directory, not a packing file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, std::string("cannot open: ") + std::strerror(errno));
  return in;
}

enum class Format { native, lammps };

void rewind(std::istream& in, const std::string& path) {
  in.clear();
  if (!in.seekg(0)) throw InputError(path, "cannot read it twice (not a regular file?)");
}

// The hash of the whole file, then back to its start: a pass over bytes
// the parser is about to read from the page cache again, a few percent
// of the parsing's time.
std::uint64_t hash_and_rewind(std::istream& in, const std::string& path) {
  const std::uint64_t hash = content_hash(in, path);
  rewind(in, path);
  return hash;
}

Format recognise(std::istream& in, const std::string& path) {
  std::string first;
  if (!std::getline(in, first)) throw InputError(path, "empty file");
  rewind(in, path);
  if (first.rfind("\xEF\xBB\xBF", 0) == 0) first.erase(0, 3);
  const std::size_t start = first.find_first_not_of(" \t");
  if (start != std::string::npos) first.erase(0, start);
  if (first.rfind("cellstress-packing", 0) == 0) return Format::native;
  if (first.rfind("ITEM:", 0) == 0) return Format::lammps;
  throw InputError(path, 1,
                   "unknown format: the first line is neither 'cellstress-packing VERSION' (native packing) nor a "
                   "LAMMPS dump's 'ITEM: TIMESTEP'");
}

}  // namespace

Packing read_packing_file(const std::string& path, const ReadOptions& options) {
  std::ifstream in = open_input(path);
  const std::uint64_t hash = hash_and_rewind(in, path);
  const Format format = recognise(in, path);
  if (format == Format::native) {
    if (!options.contacts_path.empty())
      throw InputError(options.contacts_path,
                       "a contacts file goes with a LAMMPS atom dump only; the native packing " + path +
                           " carries its own contacts");
    Packing packing = read_native_packing(in, path);
    packing.source_hash = hash;
    return packing;
  }
  Packing packing = read_lammps_atom_dump(in, path, options.wall_contact_fixes);
  packing.source_hash = hash;
  if (!options.contacts_path.empty()) {
    ContactColumns columns;
    try {
      columns = parse_contact_columns(options.contact_columns);
    } catch (const std::invalid_argument& error) {
      throw InputError(options.contacts_path, error.what());
    }
    std::ifstream contacts = open_input(options.contacts_path);
    packing.contacts_source_hash = hash_and_rewind(contacts, options.contacts_path);
    read_lammps_contact_dump(contacts, options.contacts_path, columns, options.force_on, packing);
  }
  return packing;
}

}  // namespace cellstress::io
