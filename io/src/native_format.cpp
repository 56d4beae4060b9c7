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
constexpr int format_version = 1;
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

constexpr ColumnSet<7> disc_columns{{"id", "x", "y", "r", "vx", "vy", "omega"}, 4, {0, 0, 0, 0, 1, 1, 1}};
enum DiscColumn { d_id, d_x, d_y, d_r, d_vx, d_vy, d_omega };
constexpr ColumnSet<8> contact_columns{{"i", "j", "sx", "sy", "fx", "fy", "px", "py"}, 6, {0, 0, 0, 0, 0, 0, 1, 1}};
enum ContactColumn { c_i, c_j, c_sx, c_sy, c_fx, c_fy, c_px, c_py };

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
  for (const char* keyword : {"meta", "box", "discs", "contacts", "end"})
    if (fields[0] == keyword)
      reader.fail(std::string("the ") + section + "s section has " + std::to_string(index) + " rows, its header says " +
                  std::to_string(count));
  if (fields.size() != columns)
    reader.fail(std::string(section) + " row has " + std::to_string(fields.size()) + " fields, the header names " +
                std::to_string(columns) + " columns (the file has fewer rows than its count says, or a broken row)");
}

void read_discs(LineReader& reader, std::string& line, const std::vector<std::string_view>& header,
                Packing& packing, std::unordered_map<std::int64_t, std::size_t>& index_of_id) {
  std::array<int, 7> at{};
  const std::int64_t count = parse_section_header(reader, header, disc_columns, at);
  const std::size_t columns = header.size() - 2;
  packing.has_velocities = at[d_vx] >= 0;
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
    auto [where, inserted] = index_of_id.emplace(disc.id, packing.discs.size());
    if (!inserted)
      reader.fail("duplicate disc id " + std::to_string(disc.id) + " (first at line " +
                  std::to_string(packing.discs[where->second].line) + ")");
    packing.discs.push_back(disc);
  }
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

void read_version_line(LineReader& reader, std::string& line) {
  if (!reader.next(line))
    throw InputError(reader.name(), "empty file (expected a first line 'cellstress-packing 1')");
  std::string_view first = line;
  if (first.substr(0, 3) == "\xEF\xBB\xBF") first.remove_prefix(3);  // UTF-8 byte order mark
  auto fields = detail::split_fields(first);
  if (fields.empty() || fields[0] != magic)
    reader.fail("not a cellstress packing: the first line must be 'cellstress-packing 1'");
  if (fields.size() != 2) reader.fail("the first line must be 'cellstress-packing VERSION'");
  if (fields[1] != std::to_string(format_version))
    reader.fail("cellstress-packing format version " + quoted(fields[1]) +
                " is not supported; this reader knows version " + std::to_string(format_version));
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

}  // namespace

Packing read_native_packing(std::istream& in, const std::string& name) {
  LineReader reader(in, name);
  Packing packing;
  packing.source = name;
  std::string line;
  read_version_line(reader, line);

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
  packing.box = mechanics::Box(detail::parse_real(reader, fields[1], "box LX"), detail::parse_real(reader, fields[2], "box LY"));
  if (!(packing.box.lx() > 0 && packing.box.ly() > 0)) reader.fail("box lengths must be > 0");

  fields = next_section(reader, line, "the 'discs' line");
  if (fields[0] != "discs") unexpected_section(reader, fields[0], "'discs COUNT " + list_names(disc_columns) + "'");
  std::unordered_map<std::int64_t, std::size_t> index_of_id;
  {
    std::vector<std::string> header(fields.begin(), fields.end());  // `line` is reused by the rows
    std::vector<std::string_view> views(header.begin(), header.end());
    read_discs(reader, line, views, packing, index_of_id);
  }

  fields = next_section(reader, line, "the 'end' line");
  if (fields[0] == "contacts") {
    std::vector<std::string> header(fields.begin(), fields.end());
    std::vector<std::string_view> views(header.begin(), header.end());
    read_contacts(reader, line, views, packing, index_of_id);
    fields = next_section(reader, line, "the 'end' line");
  }
  if (fields[0] == "end" && fields.size() != 1) reader.fail("the 'end' line takes no values");
  if (fields[0] != "end")
    unexpected_section(reader, fields[0], "'contacts COUNT " + list_names(contact_columns) + "' or 'end'");
  if (reader.next_content(line)) reader.fail("content after the 'end' line");

  detail::wrap_discs_into_box(packing, name);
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
  for (const Disc& d : packing.discs) {
    const std::string which = "disc " + std::to_string(d.id);
    for (double v : {d.x, d.y, d.r, d.vx, d.vy, d.omega}) require_finite(v, which + " data");
    if (!(d.r > 0)) throw std::invalid_argument("cannot write a packing: " + which + " radius must be > 0");
  }
  for (const Contact& c : packing.contacts) {
    if (c.i >= packing.discs.size() || c.j >= packing.discs.size())
      throw std::invalid_argument("cannot write a packing: contact names a disc index out of range");
    for (double v : {c.fx, c.fy, c.px, c.py}) require_finite(v, "contact data");
  }
}

}  // namespace

void write_native_packing(const Packing& packing, std::ostream& out) {
  check_writable(packing);
  out << magic << ' ' << format_version << '\n';
  for (const auto& [key, value] : packing.metadata) out << "meta " << key << (value.empty() ? "" : " ") << value << '\n';
  RowWriter row(out);
  out << "box ";
  row.real(packing.box.lx()).real(packing.box.ly()).end_row();

  out << "discs " << packing.discs.size() << " id x y r" << (packing.has_velocities ? " vx vy omega" : "") << '\n';
  for (const Disc& d : packing.discs) {
    row.integer(d.id).real(d.x).real(d.y).real(d.r);
    if (packing.has_velocities) row.real(d.vx).real(d.vy).real(d.omega);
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
  out << "end\n";
}

void save_native_packing(const Packing& packing, const std::string& path) {
  write_file_atomically(path, [&](std::ostream& out) { write_native_packing(packing, out); });
}

}  // namespace cellstress::io
