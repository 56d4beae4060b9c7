#include "cellstress/io/read_packing.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "cellstress/io/content_hash.hpp"
#include "cellstress/io/csv_discs.hpp"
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

enum class Format { native, lammps, csv };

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

// Whether a header line names the columns of a CSV of discs.
bool is_csv_of_discs_header(const std::string& line) {
  if (line.find(',') == std::string::npos) return false;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    std::string name = line.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    name.erase(0, name.find_first_not_of(" \t"));
    name.erase(name.find_last_not_of(" \t\r") + 1);
    if (name == "id") return true;
    if (comma == std::string::npos) return false;
    start = comma + 1;
  }
}

Format recognise(std::istream& in, const std::string& path) {
  std::string first;
  if (!std::getline(in, first)) throw InputError(path, "empty file");
  if (first.rfind("\xEF\xBB\xBF", 0) == 0) first.erase(0, 3);
  std::size_t start = first.find_first_not_of(" \t");
  if (start != std::string::npos) first.erase(0, start);
  Format format = Format::native;
  if (first.rfind("cellstress-packing", 0) == 0) {
    format = Format::native;
  } else if (first.rfind("ITEM:", 0) == 0) {
    format = Format::lammps;
  } else {
    // A CSV of discs: its header, after any blank and comment lines.
    std::string line = first;
    while ((line.find_first_not_of(" \t\r") == std::string::npos || line[line.find_first_not_of(" \t")] == '#') &&
           std::getline(in, line)) {
    }
    if (!is_csv_of_discs_header(line))
      throw InputError(path, 1,
                       "unknown format: the first line is neither 'cellstress-packing VERSION' (native packing) nor a "
                       "LAMMPS dump's 'ITEM: TIMESTEP', and no CSV header 'id,x,y,r' follows the comments");
    format = Format::csv;
  }
  rewind(in, path);
  return format;
}

ContactColumns contact_columns_of(const ReadOptions& options, Format format) {
  // The LAMMPS default names no column a CSV of contacts has.
  const std::string spec =
      format == Format::csv && options.contact_columns == default_contact_columns ? default_csv_contact_columns
                                                                                  : options.contact_columns;
  try {
    return parse_contact_columns(spec);
  } catch (const std::invalid_argument& error) {
    throw InputError(options.contacts_path, error.what());
  }
}

}  // namespace

Packing read_packing_file(const std::string& path, const ReadOptions& options) {
  std::ifstream in = open_input(path);
  const std::uint64_t hash = hash_and_rewind(in, path);
  const Format format = recognise(in, path);
  if (format == Format::native) {
    if (!options.contacts_path.empty())
      throw InputError(options.contacts_path,
                       "a contacts file goes with a LAMMPS atom dump or a CSV of discs only; the native packing " + path +
                           " carries its own contacts");
    Packing packing = read_native_packing(in, path);
    packing.source_hash = hash;
    return packing;
  }
  Packing packing = format == Format::lammps ? read_lammps_atom_dump(in, path, options.wall_contact_fixes, options.fixed_faces)
                                             : read_csv_discs(in, path);
  packing.source_hash = hash;
  if (!options.contacts_path.empty()) {
    const ContactColumns columns = contact_columns_of(options, format);
    std::ifstream contacts = open_input(options.contacts_path);
    packing.contacts_source_hash = hash_and_rewind(contacts, options.contacts_path);
    if (format == Format::lammps)
      read_lammps_contact_dump(contacts, options.contacts_path, columns, options.force_on, packing);
    else
      read_csv_contacts(contacts, options.contacts_path, columns, options.force_on, packing);
  }
  return packing;
}

}  // namespace cellstress::io
