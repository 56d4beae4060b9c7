#include "cellstress/io/csv_discs.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <sstream>
#include <unordered_map>

#include "column_sum.hpp"
#include "packing_checks.hpp"
#include "text_input.hpp"

namespace cellstress::io {
namespace {

using detail::LineReader;
using detail::quoted;
using detail::trim;

// Splits a CSV line on commas, each field trimmed of blanks.
void split_csv(std::string_view line, std::vector<std::string_view>& fields) {
  fields.clear();
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
    if (comma == std::string_view::npos) return;
    start = comma + 1;
  }
}

// What the lines "# cellstress ..." before the header say.
struct Directives {
  std::optional<std::array<double, 4>> box;  // xlo, xhi, ylo, yhi
  std::vector<Wall> walls;
};

constexpr std::string_view directive_word = "cellstress";

// A comment line's text after '#': a directive when it starts with
// "cellstress", otherwise nothing.
void read_directive(const LineReader& reader, std::string_view comment, Directives& directives) {
  const auto words = detail::split_fields(comment);
  if (words.empty() || words[0] != directive_word) return;
  if (words.size() >= 2 && words[1] == "box") {
    if (directives.box) reader.fail("a second '# cellstress box' line");
    if (words.size() != 6) reader.fail("the box line must be '# cellstress box XLO XHI YLO YHI'");
    std::array<double, 4> bounds{};
    const char* names[] = {"box XLO", "box XHI", "box YLO", "box YHI"};
    for (int k = 0; k < 4; ++k) bounds[k] = detail::parse_real(reader, words[2 + k], names[k]);
    if (!(bounds[1] > bounds[0] && bounds[3] > bounds[2] && std::isfinite(bounds[1] - bounds[0]) &&
          std::isfinite(bounds[3] - bounds[2])))
      reader.fail("box: XHI must be above XLO and YHI above YLO");
    directives.box = bounds;
  } else if (words.size() >= 2 && words[1] == "walls") {
    if (words.size() < 3) reader.fail("the walls line must name at least one face: '# cellstress walls FACE...'");
    for (std::size_t k = 2; k < words.size(); ++k) {
      const auto face = face_named(words[k]);
      if (!face) reader.fail("walls: " + quoted(words[k]) + " is not a face (xlo, xhi, ylo or yhi)");
      directives.walls.push_back({*face, reader.line_number()});
    }
  } else {
    reader.fail("unknown directive " + quoted(trim(comment)) + " (known: '# cellstress box XLO XHI YLO YHI', "
                "'# cellstress walls FACE...')");
  }
}

bool is_directive(std::string_view comment_text) {
  const auto words = detail::split_fields(comment_text);
  return !words.empty() && words[0] == directive_word;
}

std::string_view strip_byte_order_mark(std::string_view text) {
  return text.substr(0, 3) == "\xEF\xBB\xBF" ? text.substr(3) : text;
}

// Reads lines up to the header (the first line that is neither blank nor
// a comment), applying directives; comments after it are plain comments,
// except a directive, which is an error.
std::vector<std::string> read_header(LineReader& reader, std::string& line, Directives* directives,
                                     const std::string& expected) {
  while (reader.next(line)) {
    std::string_view text = trim(reader.line_number() == 1 ? strip_byte_order_mark(line) : std::string_view(line));
    if (text.empty()) continue;
    if (text.front() == '#') {
      if (directives) read_directive(reader, text.substr(1), *directives);
      continue;
    }
    std::vector<std::string_view> fields;
    split_csv(text, fields);
    std::vector<std::string> names(fields.begin(), fields.end());
    for (std::size_t k = 0; k < names.size(); ++k)
      for (std::size_t other = 0; other < k; ++other)
        if (!names[k].empty() && names[k] == names[other]) reader.fail("column " + quoted(names[k]) + " named twice");
    return names;
  }
  throw InputError(reader.name(), "empty file: no header line (expected " + expected + ")");
}

std::optional<std::size_t> column_of(const std::vector<std::string>& names, const std::string& name) {
  for (std::size_t k = 0; k < names.size(); ++k)
    if (names[k] == name) return k;
  return std::nullopt;
}

// A data row split into exactly `columns` fields, none empty.
void split_row(const LineReader& reader, const std::string& line, std::size_t columns,
               std::vector<std::string_view>& fields) {
  split_csv(line, fields);
  if (fields.size() != columns)
    reader.fail("row has " + std::to_string(fields.size()) + " fields, the header names " + std::to_string(columns));
}

// Rows until the end; a directive among them is an error.
bool next_data_line(LineReader& reader, std::string& line) {
  while (reader.next(line)) {
    const std::string_view text = trim(line);
    if (text.empty()) continue;
    if (text.front() == '#') {
      if (is_directive(text.substr(1))) reader.fail("a '# cellstress' line goes before the header");
      continue;
    }
    return true;
  }
  return false;
}

}  // namespace

Packing read_csv_discs(std::istream& in, const std::string& name) {
  LineReader reader(in, name);
  Packing packing;
  packing.source = name;
  std::string line;
  Directives directives;
  const std::vector<std::string> header = read_header(reader, line, &directives, "'id,x,y,r'");
  const long header_line = reader.line_number();
  for (const char* refused : {"fx", "fy"})
    if (column_of(header, refused))
      throw InputError(name, header_line,
                       std::string("column '") + refused +
                           "': a net force per disc is not a contact list; give the contacts in a CSV of their own "
                           "(i,j,fx,fy: the force on disc i from disc j)");
  std::array<std::size_t, 4> required{};
  const char* required_names[] = {"id", "x", "y", "r"};
  for (int k = 0; k < 4; ++k) {
    const auto column = column_of(header, required_names[k]);
    if (!column) throw InputError(name, header_line, std::string("required column '") + required_names[k] + "' is missing");
    required[k] = *column;
  }
  const auto mass_column = column_of(header, "mass");
  const auto bx_column = column_of(header, "bx"), by_column = column_of(header, "by");
  if (bx_column.has_value() != by_column.has_value()) throw InputError(name, header_line, "columns 'bx' and 'by' go together");
  std::string ignored;
  for (const std::string& column : header)
    if (!std::count(std::begin(required_names), std::end(required_names), column) && column != "mass" && column != "bx" &&
        column != "by")
      ignored += (ignored.empty() ? "" : ", ") + (column.empty() ? std::string("(unnamed)") : column);

  std::unordered_map<std::int64_t, long> line_of_id;
  std::vector<std::string_view> fields;
  while (next_data_line(reader, line)) {
    split_row(reader, line, header.size(), fields);
    Disc disc;
    disc.line = reader.line_number();
    disc.id = detail::parse_id(reader, fields[required[0]], "id");
    disc.x = detail::parse_real(reader, fields[required[1]], "x");
    disc.y = detail::parse_real(reader, fields[required[2]], "y");
    disc.r = detail::parse_real(reader, fields[required[3]], "r");
    if (!(disc.r > 0)) reader.fail("disc " + std::to_string(disc.id) + ": radius must be > 0");
    if (mass_column) {
      disc.mass = detail::parse_real(reader, fields[*mass_column], "mass");
      if (!(disc.mass > 0)) reader.fail("disc " + std::to_string(disc.id) + ": mass must be > 0");
    }
    if (bx_column)
      packing.body_forces.push_back(
          {detail::parse_real(reader, fields[*bx_column], "bx"), detail::parse_real(reader, fields[*by_column], "by")});
    auto [where, inserted] = line_of_id.emplace(disc.id, disc.line);
    if (!inserted)
      reader.fail("duplicate disc id " + std::to_string(disc.id) + " (first at line " + std::to_string(where->second) + ")");
    packing.discs.push_back(disc);
  }

  detail::check_radii_resolved(packing, name);
  std::array<double, 4> bounds{};  // xlo, xhi, ylo, yhi
  if (directives.box) {
    bounds = *directives.box;
  } else {
    if (packing.discs.empty()) throw InputError(name, "no discs, and no '# cellstress box' line: the box is unknown");
    bounds = {packing.discs[0].x, packing.discs[0].x, packing.discs[0].y, packing.discs[0].y};
    for (const Disc& disc : packing.discs) {
      bounds[0] = std::min(bounds[0], disc.x - disc.r), bounds[1] = std::max(bounds[1], disc.x + disc.r);
      bounds[2] = std::min(bounds[2], disc.y - disc.r), bounds[3] = std::max(bounds[3], disc.y + disc.r);
    }
    if (!(std::isfinite(bounds[1] - bounds[0]) && std::isfinite(bounds[3] - bounds[2])))
      throw InputError(name, "the discs span more than a double can hold");
  }
  for (Disc& disc : packing.discs) disc.x -= bounds[0], disc.y -= bounds[2];
  packing.box = mechanics::Box(bounds[1] - bounds[0], bounds[3] - bounds[2], 0, false, false);
  packing.walls = directives.walls;
  detail::check_walls(packing, name);
  detail::check_discs_inside_bounded_box(packing, name);
  if (bounds[0] != 0 || bounds[2] != 0) {
    std::ostringstream note;
    note.precision(17);
    note << "coordinates of " << name << " shifted by (" << -bounds[0] << ", " << -bounds[2]
         << "): the box's lower corner is the origin";
    packing.notes.push_back(note.str());
  }
  if (!ignored.empty()) packing.notes.push_back("columns of " + name + " not read: " + ignored);
  return packing;
}

void read_csv_contacts(std::istream& in, const std::string& name, const ContactColumns& columns, ForceOn force_on,
                       Packing& packing) {
  if (!columns.dx.empty())
    throw InputError(name, "dx,dy are not used with a CSV of discs: its box is bounded, so a contact has no image to pick");
  LineReader reader(in, name);
  std::string line;
  const std::vector<std::string> header = read_header(reader, line, nullptr, "'i,j,fx,fy'");
  const long header_line = reader.line_number();
  auto resolve = [&](const std::string& expression, const char* key) {
    std::vector<std::pair<double, std::size_t>> terms;
    for (const detail::SumTerm& term : detail::parse_sum(expression, key)) {
      const auto column = column_of(header, term.column);
      if (!column)
        throw InputError(name, header_line,
                         "column " + quoted(term.column) + " of the contact columns (" + key + "=" + expression +
                             ") is not in the header");
      terms.emplace_back(term.negative ? -1.0 : 1.0, *column);
    }
    return terms;
  };
  const std::size_t i_column = resolve(columns.i, "i")[0].second, j_column = resolve(columns.j, "j")[0].second;
  const auto fx_sum = resolve(columns.fx, "fx"), fy_sum = resolve(columns.fy, "fy");
  const double sign = force_on == ForceOn::i ? 1.0 : -1.0;

  std::unordered_map<std::int64_t, std::size_t> index_of_id;
  for (std::size_t k = 0; k < packing.discs.size(); ++k) index_of_id.emplace(packing.discs[k].id, k);
  std::vector<std::string_view> fields;
  auto disc_index = [&](std::string_view token, const char* which) {
    const std::int64_t id = detail::parse_id(reader, token, which);
    const auto found = index_of_id.find(id);
    if (found == index_of_id.end())
      reader.fail(std::string(which) + " = " + std::to_string(id) + " is not among the discs of " + packing.source);
    return found->second;
  };
  auto sum = [&](const std::vector<std::pair<double, std::size_t>>& terms, const char* key) {
    double value = 0;
    for (auto [term_sign, column] : terms) value += term_sign * detail::parse_real(reader, fields[column], header[column]);
    if (!std::isfinite(value)) reader.fail(std::string(key) + ": the sum of its columns overflows");
    return sign * value;
  };
  std::vector<Contact> contacts;
  std::vector<WallContact> wall_contacts;
  std::unordered_map<std::size_t, long> line_of_wall_contact;  // by disc * 4 + wall
  while (next_data_line(reader, line)) {
    split_row(reader, line, header.size(), fields);
    const std::size_t i = disc_index(fields[i_column], "i");
    if (const auto face = face_named(fields[j_column])) {
      const auto wall = std::find_if(packing.walls.begin(), packing.walls.end(), [&](const Wall& w) { return w.face == *face; });
      if (wall == packing.walls.end())
        reader.fail("j = " + std::string(fields[j_column]) + " names a face without a wall (add '# cellstress walls " +
                    std::string(fields[j_column]) + "' to " + packing.source + ")");
      WallContact contact{i, static_cast<std::size_t>(wall - packing.walls.begin()), sum(fx_sum, "fx"), sum(fy_sum, "fy"),
                          reader.line_number()};
      auto [earlier, inserted] = line_of_wall_contact.emplace(contact.disc * 4 + contact.wall, contact.line);
      if (!inserted)
        reader.fail("wall contact of disc " + std::to_string(packing.discs[i].id) + " with the wall at " +
                    std::string(fields[j_column]) + " is listed twice (first at line " + std::to_string(earlier->second) +
                    ")");
      wall_contacts.push_back(contact);
      continue;
    }
    Contact contact;
    contact.line = reader.line_number();
    contact.i = i;
    contact.j = disc_index(fields[j_column], "j");
    contact.fx = sum(fx_sum, "fx");
    contact.fy = sum(fy_sum, "fy");
    if (contact.i == contact.j)
      reader.fail("disc " + std::to_string(packing.discs[i].id) + " is paired with itself (a bounded box has no images)");
    contacts.push_back(contact);
  }
  if (auto repeated = detail::find_repeated_contact(contacts)) {
    const Contact& again = contacts[repeated->second];
    throw InputError(name, again.line,
                     detail::describe_contact(packing, again) + " is listed twice (first at line " +
                         std::to_string(contacts[repeated->first].line) + ")");
  }
  packing.contacts = std::move(contacts);
  packing.has_forces = true;
  packing.contacts_source = name;
  if (!wall_contacts.empty()) {
    packing.wall_contacts = std::move(wall_contacts);
    packing.has_wall_forces = true;
    detail::check_walls(packing, name);
  }
}

}  // namespace cellstress::io
