#include "cellstress/io/native_format.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <map>
#include <stdexcept>
#include <unordered_map>

#include "packing_checks.hpp"
#include "cellstress/io/atomic_file.hpp"
#include "cellstress/io/number_text.hpp"
#include "text_input.hpp"

namespace cellstress::io {
namespace {

using detail::LineReader;
using detail::quoted;

constexpr const char* magic = "cellstress-packing";
// Version 1: a doubly periodic rectangle. Version 2 adds the boundary, the
// tilt, walls, wall contacts, masses and body forces; the writer uses it
// only when a packing has one of those.
constexpr int oldest_version = 1, newest_version = 2;
// Image shifts beyond this many box lengths are corrupt input.
constexpr std::int64_t max_image_shift = 1000000;

// The columns a section header may name, in the order the writer uses.
// `required` columns must appear; the others come in all-or-none groups.
template <std::size_t N>
struct ColumnSet {
  std::array<const char*, N> names;
  std::size_t required;  // names[0, required) are required
  std::array<int, N> group;  // optional columns with the same group number go together
};

constexpr ColumnSet<7> disc_columns_v1{{"id", "x", "y", "r", "vx", "vy", "omega"}, 4, {0, 0, 0, 0, 1, 1, 1}};
constexpr ColumnSet<10> disc_columns_v2{
    {"id", "x", "y", "r", "vx", "vy", "omega", "mass", "bx", "by"}, 4, {0, 0, 0, 0, 1, 1, 1, 2, 3, 3}};
enum DiscColumn { d_id, d_x, d_y, d_r, d_vx, d_vy, d_omega, d_mass, d_bx, d_by };
constexpr ColumnSet<8> contact_columns{{"i", "j", "sx", "sy", "fx", "fy", "px", "py"}, 6, {0, 0, 0, 0, 0, 0, 1, 1}};
enum ContactColumn { c_i, c_j, c_sx, c_sy, c_fx, c_fy, c_px, c_py };
constexpr ColumnSet<4> wall_contact_columns{{"id", "face", "fx", "fy"}, 4, {0, 0, 0, 0}};
enum WallContactColumn { w_id, w_face, w_fx, w_fy };

constexpr const char* section_keywords[] = {"meta",  "box",      "boundary", "tilt",          "walls",
                                            "discs", "contacts", "wall-contacts", "end"};

template <std::size_t N>
std::string list_names(const ColumnSet<N>& set) {
  std::string text;
  for (std::size_t k = 0; k < N; ++k) text += (k ? " " : "") + std::string(set.names[k]);
  return text;
}

// Reads a section header "NAME COUNT COLUMN...": returns the count and, for
// each known column, its position in a row (-1 when absent).
template <std::size_t N>
std::int64_t parse_section_header(const LineReader& reader, const std::vector<std::string_view>& fields,
                                  const ColumnSet<N>& set, std::array<int, N>& position) {
  const std::string section(fields[0]);
  if (fields.size() < 2) reader.fail("'" + section + "' line: the count is missing");
  std::int64_t count = detail::parse_count(reader, fields[1], section + " count", detail::max_count);
  position.fill(-1);
  for (std::size_t f = 2; f < fields.size(); ++f) {
    std::size_t k = 0;
    while (k < N && fields[f] != set.names[k]) ++k;
    if (k == N)
      reader.fail("'" + section + "' line: unknown column " + quoted(fields[f]) + " (known: " + list_names(set) + ")");
    if (position[k] >= 0) reader.fail("'" + section + "' line: column " + quoted(fields[f]) + " named twice");
    position[k] = static_cast<int>(f - 2);
  }
  for (std::size_t k = 0; k < N; ++k) {
    if (k < set.required && position[k] < 0)
      reader.fail("'" + section + "' line: required column '" + set.names[k] + "' is missing");
    if (k >= set.required)
      for (std::size_t other = set.required; other < N; ++other)
        if (set.group[other] == set.group[k] && (position[other] < 0) != (position[k] < 0))
          reader.fail("'" + section + "' line: columns '" + set.names[k] + "' and '" + set.names[other] +
                      "' go together");
  }
  return count;
}

void next_row(LineReader& reader, std::string& line, const char* section, std::int64_t index, std::int64_t count,
              std::size_t columns, std::vector<std::string_view>& fields) {
  if (!reader.next_content(line))
    throw InputError(reader.name(), reader.line_number(),
                     "file ends after " + std::to_string(index) + " of the " + std::to_string(count) + " " +
                         section + " rows (truncated?)");
  detail::split_fields(line, fields);
  for (const char* keyword : section_keywords)
    if (fields[0] == keyword)
      reader.fail(std::string("the ") + section + "s section has " + std::to_string(index) + " rows, its header says " +
                  std::to_string(count));
  if (fields.size() != columns)
    reader.fail(std::string(section) + " row has " + std::to_string(fields.size()) + " fields, the header names " +
                std::to_string(columns) + " columns (the file has fewer rows than its count says, or a broken row)");
}

void read_disc_rows(LineReader& reader, std::string& line, std::int64_t count, std::size_t columns,
                    const std::array<int, 10>& at, Packing& packing,
                    std::unordered_map<std::int64_t, std::size_t>& index_of_id) {
  packing.has_velocities = at[d_vx] >= 0;
  const bool has_mass = at[d_mass] >= 0, has_body_force = at[d_bx] >= 0;
  packing.discs.reserve(detail::reserve_for_count(count, reader.remaining_bytes()));
  std::vector<std::string_view> fields;
  for (std::int64_t k = 0; k < count; ++k) {
    next_row(reader, line, "disc", k, count, columns, fields);
    Disc disc;
    disc.line = reader.line_number();
    disc.id = detail::parse_int(reader, fields[at[d_id]], "disc id");
    disc.x = detail::parse_real(reader, fields[at[d_x]], "disc x");
    disc.y = detail::parse_real(reader, fields[at[d_y]], "disc y");
    disc.r = detail::parse_real(reader, fields[at[d_r]], "disc radius");
    if (!(disc.r > 0)) reader.fail("disc " + std::to_string(disc.id) + ": radius must be > 0");
    if (packing.has_velocities) {
      disc.vx = detail::parse_real(reader, fields[at[d_vx]], "disc vx");
      disc.vy = detail::parse_real(reader, fields[at[d_vy]], "disc vy");
      disc.omega = detail::parse_real(reader, fields[at[d_omega]], "disc omega");
    }
    if (has_mass) {
      disc.mass = detail::parse_real(reader, fields[at[d_mass]], "disc mass");
      if (!(disc.mass > 0)) reader.fail("disc " + std::to_string(disc.id) + ": mass must be > 0");
    }
    if (has_body_force)
      packing.body_forces.push_back({detail::parse_real(reader, fields[at[d_bx]], "disc bx"),
                                     detail::parse_real(reader, fields[at[d_by]], "disc by")});
    auto [where, inserted] = index_of_id.emplace(disc.id, packing.discs.size());
    if (!inserted)
      reader.fail("duplicate disc id " + std::to_string(disc.id) + " (first at line " +
                  std::to_string(packing.discs[where->second].line) + ")");
    packing.discs.push_back(disc);
  }
}

// The discs section, with the columns `set` allows (the version's).
template <std::size_t N>
void read_discs(LineReader& reader, std::string& line, const std::vector<std::string_view>& header,
                const ColumnSet<N>& set, Packing& packing, std::unordered_map<std::int64_t, std::size_t>& index_of_id) {
  std::array<int, N> found{};
  const std::int64_t count = parse_section_header(reader, header, set, found);
  std::array<int, 10> at{};
  at.fill(-1);
  std::copy(found.begin(), found.end(), at.begin());
  read_disc_rows(reader, line, count, header.size() - 2, at, packing, index_of_id);
}

std::int64_t parse_image_shift(const LineReader& reader, std::string_view token, const std::string& what) {
  std::int64_t shift = detail::parse_int(reader, token, what);
  if (shift < -max_image_shift || shift > max_image_shift)
    reader.fail(what + ": " + quoted(token) + " is beyond " + std::to_string(max_image_shift) + " box lengths");
  return shift;
}

void read_contacts(LineReader& reader, std::string& line, const std::vector<std::string_view>& header,
                   Packing& packing, const std::unordered_map<std::int64_t, std::size_t>& index_of_id) {
  std::array<int, 8> at{};
  const std::int64_t count = parse_section_header(reader, header, contact_columns, at);
  const std::size_t columns = header.size() - 2;
  const bool has_points = at[c_px] >= 0;
  packing.has_forces = true;
  packing.contacts.reserve(detail::reserve_for_count(count, reader.remaining_bytes()));
  std::vector<std::string_view> fields;
  auto disc_index = [&](std::string_view token, const char* which) {
    std::int64_t id = detail::parse_int(reader, token, std::string("contact ") + which);
    auto found = index_of_id.find(id);
    if (found == index_of_id.end())
      reader.fail(std::string("contact ") + which + " names disc id " + std::to_string(id) +
                  ", which is not among the discs");
    return found->second;
  };
  for (std::int64_t k = 0; k < count; ++k) {
    next_row(reader, line, "contact", k, count, columns, fields);
    Contact contact;
    contact.line = reader.line_number();
    contact.i = disc_index(fields[at[c_i]], "i");
    contact.j = disc_index(fields[at[c_j]], "j");
    contact.image.x = static_cast<int>(parse_image_shift(reader, fields[at[c_sx]], "contact sx"));
    contact.image.y = static_cast<int>(parse_image_shift(reader, fields[at[c_sy]], "contact sy"));
    contact.fx = detail::parse_real(reader, fields[at[c_fx]], "contact fx");
    contact.fy = detail::parse_real(reader, fields[at[c_fy]], "contact fy");
    if (has_points) {
      contact.has_point = true;
      contact.px = detail::parse_real(reader, fields[at[c_px]], "contact px");
      contact.py = detail::parse_real(reader, fields[at[c_py]], "contact py");
    }
    if (contact.i == contact.j && contact.image == mechanics::Image{})
      reader.fail(detail::describe_contact(packing, contact) + " joins a disc to itself without an image shift");
    packing.contacts.push_back(contact);
  }
  if (auto repeated = detail::find_repeated_contact(packing.contacts)) {
    const Contact& again = packing.contacts[repeated->second];
    throw InputError(reader.name(), again.line,
                     detail::describe_contact(packing, again) + " is listed twice (first at line " +
                         std::to_string(packing.contacts[repeated->first].line) + ")");
  }
}

BoxFace parse_face(const LineReader& reader, std::string_view token, const std::string& what) {
  if (const auto face = face_named(token)) return *face;
  reader.fail(what + ": " + quoted(token) + " is not a face (xlo, xhi, ylo or yhi)");
}

void read_wall_contacts(LineReader& reader, std::string& line, const std::vector<std::string_view>& header,
                        Packing& packing, const std::unordered_map<std::int64_t, std::size_t>& index_of_id) {
  std::array<int, 4> at{};
  const std::int64_t count = parse_section_header(reader, header, wall_contact_columns, at);
  const std::size_t columns = header.size() - 2;
  packing.has_wall_forces = true;
  packing.wall_contacts.reserve(detail::reserve_for_count(count, reader.remaining_bytes()));
  std::unordered_map<std::size_t, long> line_of_contact;  // by disc * 4 + wall (at most 4 walls)
  std::vector<std::string_view> fields;
  for (std::int64_t k = 0; k < count; ++k) {
    next_row(reader, line, "wall contact", k, count, columns, fields);
    WallContact contact;
    contact.line = reader.line_number();
    const std::int64_t id = detail::parse_int(reader, fields[at[w_id]], "wall contact id");
    auto found = index_of_id.find(id);
    if (found == index_of_id.end())
      reader.fail("wall contact names disc id " + std::to_string(id) + ", which is not among the discs");
    contact.disc = found->second;
    const BoxFace face = parse_face(reader, fields[at[w_face]], "wall contact face");
    std::size_t wall = 0;
    while (wall < packing.walls.size() && packing.walls[wall].face != face) ++wall;
    if (wall == packing.walls.size())
      reader.fail("wall contact of disc " + std::to_string(id) + " with face " + face_name(face) +
                  ", which has no wall (see the 'walls' line)");
    contact.wall = wall;
    contact.fx = detail::parse_real(reader, fields[at[w_fx]], "wall contact fx");
    contact.fy = detail::parse_real(reader, fields[at[w_fy]], "wall contact fy");
    auto [earlier, inserted] = line_of_contact.emplace(contact.disc * 4 + wall, contact.line);
    if (!inserted)
      reader.fail("wall contact of disc " + std::to_string(id) + " with the wall at " + face_name(face) +
                  " is listed twice (first at line " + std::to_string(earlier->second) + ")");
    packing.wall_contacts.push_back(contact);
  }
}

// The version the first line names.
int read_version_line(LineReader& reader, std::string& line) {
  if (!reader.next(line))
    throw InputError(reader.name(), "empty file (expected a first line 'cellstress-packing VERSION')");
  std::string_view first = line;
  if (first.substr(0, 3) == "\xEF\xBB\xBF") first.remove_prefix(3);  // UTF-8 byte order mark
  auto fields = detail::split_fields(first);
  if (fields.empty() || fields[0] != magic)
    reader.fail("not a cellstress packing: the first line must be 'cellstress-packing VERSION'");
  if (fields.size() != 2) reader.fail("the first line must be 'cellstress-packing VERSION'");
  for (int version = oldest_version; version <= newest_version; ++version)
    if (fields[1] == std::to_string(version)) return version;
  reader.fail("cellstress-packing format version " + quoted(fields[1]) +
              " is not supported; this reader knows versions 1 and 2");
}

// The next content line, split; fails with `expected` at the end of the file.
std::vector<std::string_view> next_section(LineReader& reader, std::string& line, const std::string& expected) {
  if (!reader.next_content(line))
    throw InputError(reader.name(), reader.line_number(), "file ends before " + expected + " (truncated?)");
  return detail::split_fields(line);
}

// Metadata is plain text: no control characters but tabs (a stray '\r'
// or NUL would not survive writing and reading back).
bool has_control_character(std::string_view text) {
  for (unsigned char c : text)
    if ((c < 0x20 && c != '\t') || c == 0x7f) return true;
  return false;
}

[[noreturn]] void unexpected_section(const LineReader& reader, std::string_view found, const std::string& expected) {
  reader.fail("unexpected line starting " + quoted(found) + ": expected " + expected);
}

// The lines of version 2 between 'box' and 'discs', each optional, in
// this order: 'boundary X Y', 'tilt XY', 'walls FACE...'. Returns the
// first line after them, split.
std::vector<std::string_view> read_box_details(LineReader& reader, std::string& line, double lx, double ly,
                                               Packing& packing) {
  const std::string expected = "the 'discs' line";
  auto fields = next_section(reader, line, expected);
  bool periodic[2] = {true, true};
  if (fields[0] == "boundary") {
    if (fields.size() != 3) reader.fail("the boundary line must be 'boundary X Y', each periodic or bounded");
    for (int a = 0; a < 2; ++a) {
      if (fields[1 + a] != "periodic" && fields[1 + a] != "bounded")
        reader.fail(std::string("boundary ") + "xy"[a] + ": " + quoted(fields[1 + a]) + " is neither periodic nor bounded");
      periodic[a] = fields[1 + a] == "periodic";
    }
    fields = next_section(reader, line, expected);
  }
  double xy = 0;
  if (fields[0] == "tilt") {
    if (fields.size() != 2) reader.fail("the tilt line must be 'tilt XY'");
    xy = detail::parse_real(reader, fields[1], "tilt XY");
    if (!(std::fabs(xy) <= detail::max_wrap_box_lengths * lx))
      reader.fail("tilt XY: " + quoted(fields[1]) + " is beyond 1e6 box lengths");
    if (xy != 0 && !(periodic[0] && periodic[1])) reader.fail("a tilted box must be periodic in x and y");
    fields = next_section(reader, line, expected);
  }
  packing.box = mechanics::Box(lx, ly, xy, periodic[0], periodic[1]);
  if (fields[0] == "walls") {
    if (fields.size() < 2) reader.fail("the walls line must name at least one face: 'walls FACE...'");
    for (std::size_t f = 1; f < fields.size(); ++f)
      packing.walls.push_back({parse_face(reader, fields[f], "walls"), reader.line_number()});
    fields = next_section(reader, line, expected);
  }
  return fields;
}

}  // namespace

Packing read_native_packing(std::istream& in, const std::string& name) {
  LineReader reader(in, name);
  Packing packing;
  packing.source = name;
  std::string line;
  const int version = read_version_line(reader, line);

  auto fields = next_section(reader, line, "the 'box' line");
  std::map<std::string, long> line_of_key;
  while (fields[0] == "meta") {
    std::string_view rest = detail::trim(std::string_view(line).substr(line.find("meta") + 4));
    if (rest.empty()) reader.fail("'meta' line without a key");
    if (has_control_character(rest)) reader.fail("'meta' line with a control character");
    std::size_t key_end = rest.find_first_of(" \t");
    std::string key(rest.substr(0, key_end));
    std::string value(key_end == std::string_view::npos ? std::string_view() : detail::trim(rest.substr(key_end)));
    auto [where, inserted] = line_of_key.emplace(key, reader.line_number());
    if (!inserted) reader.fail("meta key " + quoted(key) + " given twice (first at line " + std::to_string(where->second) + ")");
    packing.metadata.emplace_back(std::move(key), std::move(value));
    fields = next_section(reader, line, "the 'box' line");
  }

  if (fields[0] != "box") unexpected_section(reader, fields[0], "'meta KEY VALUE' or 'box LX LY'");
  if (fields.size() != 3) reader.fail("the box line must be 'box LX LY'");
  const double lx = detail::parse_real(reader, fields[1], "box LX"), ly = detail::parse_real(reader, fields[2], "box LY");
  if (!(lx > 0 && ly > 0)) reader.fail("box lengths must be > 0");
  packing.box = mechanics::Box(lx, ly);

  if (version == 1) {
    fields = next_section(reader, line, "the 'discs' line");
  } else {
    fields = read_box_details(reader, line, lx, ly, packing);
  }
  const std::string disc_header = version == 1 ? "'discs COUNT " + list_names(disc_columns_v1) + "'"
                                               : "'boundary', 'tilt', 'walls' or 'discs COUNT " +
                                                     list_names(disc_columns_v2) + "'";
  if (fields[0] != "discs") unexpected_section(reader, fields[0], disc_header);
  std::unordered_map<std::int64_t, std::size_t> index_of_id;
  {
    std::vector<std::string> header(fields.begin(), fields.end());  // `line` is reused by the rows
    std::vector<std::string_view> views(header.begin(), header.end());
    if (version == 1)
      read_discs(reader, line, views, disc_columns_v1, packing, index_of_id);
    else
      read_discs(reader, line, views, disc_columns_v2, packing, index_of_id);
  }

  fields = next_section(reader, line, "the 'end' line");
  if (fields[0] == "contacts") {
    std::vector<std::string> header(fields.begin(), fields.end());
    std::vector<std::string_view> views(header.begin(), header.end());
    read_contacts(reader, line, views, packing, index_of_id);
    fields = next_section(reader, line, "the 'end' line");
  }
  if (version >= 2 && fields[0] == "wall-contacts") {
    std::vector<std::string> header(fields.begin(), fields.end());
    std::vector<std::string_view> views(header.begin(), header.end());
    read_wall_contacts(reader, line, views, packing, index_of_id);
    fields = next_section(reader, line, "the 'end' line");
  }
  if (fields[0] == "end" && fields.size() != 1) reader.fail("the 'end' line takes no values");
  if (fields[0] != "end")
    unexpected_section(reader, fields[0],
                       "'contacts COUNT " + list_names(contact_columns) + "'" +
                           (version >= 2 ? ", 'wall-contacts COUNT " + list_names(wall_contact_columns) + "'" : "") +
                           " or 'end'");
  if (reader.next_content(line)) reader.fail("content after the 'end' line");

  detail::check_walls(packing, name);
  detail::check_discs_inside_bounded_box(packing, name);
  detail::check_contact_images(packing, name);
  detail::wrap_discs_into_box(packing, name);
  detail::check_radii_resolved(packing, name);
  detail::check_disc_sizes(packing, name);
  return packing;
}

namespace {

// Builds one row of reals (17 significant digits) and integers, space
// separated, and writes it in one piece.
class RowWriter {
 public:
  explicit RowWriter(std::ostream& out) : out_(out) {}
  RowWriter& real(double value) {
    char buffer[32];
    return put(buffer, std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::general, 17).ptr);
  }
  RowWriter& integer(std::int64_t value) {
    char buffer[number_text_room];
    return put(buffer, write_integer(buffer, value));
  }
  void end_row() {
    row_ += '\n';
    out_.write(row_.data(), static_cast<std::streamsize>(row_.size()));
    row_.clear();
  }

 private:
  RowWriter& put(const char* begin, const char* end) {
    if (!row_.empty()) row_ += ' ';
    row_.append(begin, end);
    return *this;
  }
  std::ostream& out_;
  std::string row_;
};

void require_finite(double value, const std::string& what) {
  if (!std::isfinite(value)) throw std::invalid_argument("cannot write a packing: " + what + " is not finite");
}

bool any_mass(const Packing& packing) {
  for (const Disc& d : packing.discs)
    if (d.mass != 0) return true;
  return false;
}

// Version 1 holds exactly the doubly periodic rectangle with nothing more:
// the files of such packings stay as they always were.
bool needs_version_2(const Packing& packing) {
  return !packing.box.fully_periodic() || packing.box.tilted() || !packing.walls.empty() ||
         !packing.wall_contacts.empty() || packing.has_wall_forces || !packing.body_forces.empty() || any_mass(packing);
}

void check_writable(const Packing& packing) {
  for (const auto& [key, value] : packing.metadata) {
    if (key.empty() || key.find_first_of(" \t") != std::string::npos || has_control_character(key))
      throw std::invalid_argument("cannot write a packing: metadata key " + quoted(key) +
                                  " is empty or has blanks or control characters");
    if (has_control_character(value))
      throw std::invalid_argument("cannot write a packing: metadata value of " + quoted(key) + " has a control character");
  }
  if (!(packing.box.lx() > 0 && packing.box.ly() > 0)) throw std::invalid_argument("cannot write a packing: box lengths must be > 0");
  require_finite(packing.box.lx(), "box lx");
  require_finite(packing.box.ly(), "box ly");
  require_finite(packing.box.xy(), "box tilt");
  const bool masses = any_mass(packing);
  for (const Disc& d : packing.discs) {
    const std::string which = "disc " + std::to_string(d.id);
    for (double v : {d.x, d.y, d.r, d.vx, d.vy, d.omega, d.mass}) require_finite(v, which + " data");
    if (!(d.r > 0)) throw std::invalid_argument("cannot write a packing: " + which + " radius must be > 0");
    if (masses && !(d.mass > 0))
      throw std::invalid_argument("cannot write a packing: " + which + " has no mass where others have one");
  }
  if (!packing.body_forces.empty() && packing.body_forces.size() != packing.discs.size())
    throw std::invalid_argument("cannot write a packing: body forces given for some discs only");
  for (const mechanics::Vector2& b : packing.body_forces) {
    require_finite(b.x, "body force");
    require_finite(b.y, "body force");
  }
  for (const Contact& c : packing.contacts) {
    if (c.i >= packing.discs.size() || c.j >= packing.discs.size())
      throw std::invalid_argument("cannot write a packing: contact names a disc index out of range");
    for (double v : {c.fx, c.fy, c.px, c.py}) require_finite(v, "contact data");
  }
  for (const WallContact& c : packing.wall_contacts) {
    if (c.disc >= packing.discs.size() || c.wall >= packing.walls.size())
      throw std::invalid_argument("cannot write a packing: wall contact names a disc or wall index out of range");
    for (double v : {c.fx, c.fy}) require_finite(v, "wall contact data");
  }
}

}  // namespace

void write_native_packing(const Packing& packing, std::ostream& out) {
  check_writable(packing);
  const bool version_2 = needs_version_2(packing);
  out << magic << ' ' << (version_2 ? 2 : 1) << '\n';
  for (const auto& [key, value] : packing.metadata) out << "meta " << key << (value.empty() ? "" : " ") << value << '\n';
  RowWriter row(out);
  out << "box ";
  row.real(packing.box.lx()).real(packing.box.ly()).end_row();
  if (version_2) {
    const mechanics::Box& box = packing.box;
    out << "boundary " << (box.periodic_x() ? "periodic" : "bounded") << ' ' << (box.periodic_y() ? "periodic" : "bounded")
        << '\n';
    if (box.tilted()) {
      out << "tilt ";
      row.real(box.xy()).end_row();
    }
    if (!packing.walls.empty()) {
      out << "walls";
      for (const Wall& wall : packing.walls) out << ' ' << face_name(wall.face);
      out << '\n';
    }
  }

  const bool masses = any_mass(packing), body_forces = !packing.body_forces.empty();
  out << "discs " << packing.discs.size() << " id x y r" << (packing.has_velocities ? " vx vy omega" : "")
      << (masses ? " mass" : "") << (body_forces ? " bx by" : "") << '\n';
  for (std::size_t k = 0; k < packing.discs.size(); ++k) {
    const Disc& d = packing.discs[k];
    row.integer(d.id).real(d.x).real(d.y).real(d.r);
    if (packing.has_velocities) row.real(d.vx).real(d.vy).real(d.omega);
    if (masses) row.real(d.mass);
    if (body_forces) row.real(packing.body_forces[k].x).real(packing.body_forces[k].y);
    row.end_row();
  }

  if (packing.has_forces || !packing.contacts.empty()) {
    bool all_points = !packing.contacts.empty();
    for (const Contact& c : packing.contacts) all_points = all_points && c.has_point;
    out << "contacts " << packing.contacts.size() << " i j sx sy fx fy" << (all_points ? " px py" : "") << '\n';
    for (const Contact& c : packing.contacts) {
      row.integer(packing.discs[c.i].id).integer(packing.discs[c.j].id).integer(c.image.x).integer(c.image.y);
      row.real(c.fx).real(c.fy);
      if (all_points) row.real(c.px).real(c.py);
      row.end_row();
    }
  }
  if (packing.has_wall_forces || !packing.wall_contacts.empty()) {
    out << "wall-contacts " << packing.wall_contacts.size() << " id face fx fy\n";
    for (const WallContact& c : packing.wall_contacts) {
      out << packing.discs[c.disc].id << ' ' << face_name(packing.walls[c.wall].face) << ' ';
      row.real(c.fx).real(c.fy).end_row();
    }
  }
  out << "end\n";
}

void save_native_packing(const Packing& packing, const std::string& path) {
  write_file_atomically(path, [&](std::ostream& out) { write_native_packing(packing, out); });
}

}  // namespace cellstress::io
