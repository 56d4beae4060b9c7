#include "cellstress/io/lammps_dump.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <stdexcept>
#include <unordered_map>

#include "column_sum.hpp"
#include "packing_checks.hpp"
#include "text_input.hpp"

namespace cellstress::io {
namespace {

using detail::LineReader;
using detail::quoted;
using detail::parse_sum;
using detail::SumTerm;
using detail::trim;

// A column expression resolved against an ITEM: ENTRIES line.
struct ResolvedSum {
  std::vector<std::pair<double, std::size_t>> terms;  // (sign, field index)
};

// ---------------------------------------------------------------------------
// Snapshots: ITEM: TIMESTEP, NUMBER OF ATOMS|ENTRIES, BOX BOUNDS, ATOMS|ENTRIES.

enum class DumpKind { atoms, entries };

struct SnapshotHeader {
  std::int64_t timestep = 0;
  long timestep_line = 0;
  std::int64_t count = 0;
  double xlo = 0, xhi = 0, ylo = 0, yhi = 0;  // the untilted box: its lower edge runs from xlo to xhi
  double xy = 0;                              // tilt, a length (LAMMPS's xy)
  char face_flags[4] = {'p', 'p', 'p', 'p'};  // xlo, xhi, ylo, yhi: p, f, s or m
  long box_line = 0;                          // the x bounds line; y follows
  bool periodic_x() const { return face_flags[0] == 'p'; }
  bool periodic_y() const { return face_flags[2] == 'p'; }
  std::vector<std::string> columns;
  long columns_line = 0;
};

bool starts_with(std::string_view text, std::string_view prefix) { return text.substr(0, prefix.size()) == prefix; }

class DumpSnapshots {
 public:
  DumpSnapshots(std::istream& in, const std::string& name, DumpKind kind) : reader_(in, name), kind_(kind) {}

  // Reads the header of the next snapshot, up to and including its
  // ITEM: ATOMS / ITEM: ENTRIES line. Returns false at the end of the input.
  bool next_header(SnapshotHeader& header) {
    if (!reader_.next_content(line_)) return false;
    bool have_timestep = false, have_count = false, have_box = false;
    while (true) {
      std::string_view text = trim(line_);
      if (reader_.line_number() == 1 && starts_with(text, "\xEF\xBB\xBF")) text.remove_prefix(3);
      if (!starts_with(text, "ITEM:"))
        reader_.fail("expected an 'ITEM:' line, found " + quoted(text) +
                     (have_count ? " (the snapshot has more rows than its count says?)" : ""));
      std::string_view item = trim(text.substr(5));
      if (item == "TIMESTEP") {
        if (have_timestep) reader_.fail("ITEM: TIMESTEP twice in one snapshot header");
        header.timestep = detail::parse_int(reader_, value_line(item), "timestep");
        header.timestep_line = reader_.line_number();
        have_timestep = true;
      } else if (item == "UNITS" || item == "TIME") {
        value_line(item);
      } else if (item == count_item()) {
        if (have_count) reader_.fail("ITEM: " + std::string(item) + " twice in one snapshot header");
        header.count = detail::parse_count(reader_, value_line(item), std::string(row_word()) + " count",
                                           detail::max_count);
        have_count = true;
      } else if (item == other_count_item()) {
        reader_.fail(kind_ == DumpKind::atoms
                         ? "this is a local dump (ITEM: NUMBER OF ENTRIES); an atom dump (dump custom) is expected here"
                         : "this is an atom dump (ITEM: NUMBER OF ATOMS); a local dump of contacts is expected here");
      } else if (starts_with(item, "BOX BOUNDS")) {
        if (have_box) reader_.fail("ITEM: BOX BOUNDS twice in one snapshot header");
        read_box(item.substr(10), header);
        have_box = true;
      } else if (item == body_item() || starts_with(item, std::string(body_item()) + " ")) {
        if (!have_timestep || !have_count || !have_box)
          reader_.fail("ITEM: " + std::string(body_item()) + " comes before the snapshot's " +
                       (!have_timestep ? "ITEM: TIMESTEP" : !have_count ? "ITEM: " + std::string(count_item()) : "ITEM: BOX BOUNDS"));
        header.columns.clear();
        for (auto field : detail::split_fields(item.substr(std::string_view(body_item()).size())))
          header.columns.emplace_back(field);
        if (header.columns.empty()) reader_.fail("ITEM: " + std::string(body_item()) + " names no columns");
        header.columns_line = reader_.line_number();
        return true;
      } else {
        reader_.fail("unknown item 'ITEM: " + std::string(item) + "'");
      }
      if (!reader_.next_content(line_))
        throw InputError(reader_.name(), reader_.line_number(),
                         "file ends inside a snapshot header, before ITEM: " + std::string(body_item()) + " (truncated?)");
    }
  }

  // Reads row `index` (0-based) of the snapshot into `fields`.
  void next_row(const SnapshotHeader& header, std::int64_t index, std::vector<std::string_view>& fields) {
    if (!reader_.next_content(line_))
      throw InputError(reader_.name(), reader_.line_number(),
                       "file ends after " + std::to_string(index) + " of the " + std::to_string(header.count) + " " +
                           row_word() + " rows of the snapshot at timestep " + std::to_string(header.timestep) +
                           " (truncated?)");
    if (starts_with(trim(line_), "ITEM:"))
      reader_.fail("the snapshot at timestep " + std::to_string(header.timestep) + " has " + std::to_string(index) +
                   " " + row_word() + " rows, its count says " + std::to_string(header.count));
    detail::split_fields(line_, fields);
    if (fields.size() != header.columns.size())
      reader_.fail(std::string(row_word()) + " row has " + std::to_string(fields.size()) + " fields, ITEM: " +
                   body_item() + " names " + std::to_string(header.columns.size()));
  }

  const LineReader& reader() const { return reader_; }
  const char* row_word() const { return kind_ == DumpKind::atoms ? "atom" : "entry"; }

 private:
  const char* count_item() const { return kind_ == DumpKind::atoms ? "NUMBER OF ATOMS" : "NUMBER OF ENTRIES"; }
  const char* other_count_item() const { return kind_ == DumpKind::atoms ? "NUMBER OF ENTRIES" : "NUMBER OF ATOMS"; }
  const char* body_item() const { return kind_ == DumpKind::atoms ? "ATOMS" : "ENTRIES"; }

  // The single value on the line after "ITEM: item".
  std::string_view value_line(std::string_view item) {
    const std::string what(item);
    if (!reader_.next(line_))
      throw InputError(reader_.name(), reader_.line_number(), "file ends after ITEM: " + what + " (truncated?)");
    auto fields = detail::split_fields(line_);
    if (fields.size() != 1) reader_.fail("the line after ITEM: " + what + " must hold one value");
    return fields[0];
  }

  // ITEM: BOX BOUNDS [xy xz yz] XX YY ZZ: one boundary flag per face (p
  // periodic; f fixed, s and m shrink-wrapped: bounded) and three bounds
  // lines, each "lo hi" or, in a triclinic box, "lo_bound hi_bound tilt".
  void read_box(std::string_view flag_text, SnapshotHeader& header) {
    auto flags = detail::split_fields(flag_text);
    const bool triclinic = !flags.empty() && flags[0] == "xy";
    if (triclinic) {
      if (flags.size() < 3 || flags[1] != "xz" || flags[2] != "yz")
        reader_.fail("a triclinic ITEM: BOX BOUNDS names its tilts 'xy xz yz', as in 'ITEM: BOX BOUNDS xy xz yz pp pp pp'");
      flags.erase(flags.begin(), flags.begin() + 3);
    }
    for (auto flag : flags)
      if (flag == "xy" || flag == "xz" || flag == "yz" || flag == "abc" || flag == "origin")
        reader_.fail("a general triclinic box (ITEM: BOX BOUNDS " + std::string(trim(flag_text)) +
                     ") is not supported: the box must have the restricted form 'xy xz yz pp pp pp'");
    if (flags.size() != 3)
      reader_.fail("ITEM: BOX BOUNDS must name the three boundary flags, as in 'ITEM: BOX BOUNDS pp pp pp'");
    for (int a = 0; a < 2; ++a) {
      const std::string_view flag = flags[a];
      const bool known = flag.size() == 2 && std::string_view("pfsm").find(flag[0]) != std::string_view::npos &&
                         std::string_view("pfsm").find(flag[1]) != std::string_view::npos;
      if (!known) reader_.fail("boundary flags " + quoted(flag) + ": expected two of p, f, s, m (as in 'pp' or 'fm')");
      if ((flag[0] == 'p') != (flag[1] == 'p'))
        reader_.fail("boundary flags " + quoted(flag) + ": a direction is periodic at both faces or at neither");
      header.face_flags[2 * a] = flag[0];
      header.face_flags[2 * a + 1] = flag[1];
    }
    double bounds[3][3] = {};
    const char* axis = "xyz";
    const char* tilt_names[] = {"xy", "xz", "yz"};
    for (int a = 0; a < 3; ++a) {
      const std::string what = std::string(1, axis[a]) + " bounds";
      if (!reader_.next(line_))
        throw InputError(reader_.name(), reader_.line_number(), "file ends inside ITEM: BOX BOUNDS (truncated?)");
      if (a == 0) header.box_line = reader_.line_number();
      auto fields = detail::split_fields(line_);
      if (fields.size() != (triclinic ? 3u : 2u))
        reader_.fail(triclinic ? "a triclinic box bounds line must hold three values, lo_bound hi_bound tilt"
                               : "a box bounds line must hold two values, lo and hi");
      for (std::size_t k = 0; k < fields.size(); ++k)
        bounds[a][k] = detail::parse_real(reader_, fields[k], k < 2 ? what : std::string(tilt_names[a]));
      if (a == 1 && bounds[1][2] != 0) reader_.fail("xz tilt " + quoted(fields[2]) + ": a 2D box has xz = 0");
      if (a == 2 && bounds[2][2] != 0) reader_.fail("yz tilt " + quoted(fields[2]) + ": a 2D box has yz = 0");
      if (a == 0 && triclinic) {
        // The bounds line holds the extent of the tilted box; its lower
        // edge runs from xlo to xhi (LAMMPS Howto triclinic).
        const double xy = bounds[0][2];
        bounds[0][0] -= std::min(0.0, xy);
        bounds[0][1] -= std::max(0.0, xy);
      }
      if (a < 2 && !(bounds[a][1] > bounds[a][0] && std::isfinite(bounds[a][1] - bounds[a][0])))
        reader_.fail(what + ": hi must be above lo" + (triclinic && a == 0 ? " (after removing the tilt xy)" : ""));
    }
    header.xlo = bounds[0][0], header.xhi = bounds[0][1];
    header.ylo = bounds[1][0], header.yhi = bounds[1][1];
    header.xy = bounds[0][2];
    if (!(std::fabs(header.xy) <= detail::max_wrap_box_lengths * (header.xhi - header.xlo)))
      reader_.fail("tilt xy = " + std::to_string(header.xy) + " is beyond 1e6 box lengths");
    if (header.xy != 0 && !(header.periodic_x() && header.periodic_y()))
      reader_.fail("a tilted box (xy = " + std::to_string(header.xy) + ") must be periodic in x and y");
  }

  LineReader reader_;
  DumpKind kind_;
  std::string line_;
};

// Index of the first column called `name`, if any.
std::optional<std::size_t> find_column(const SnapshotHeader& header, const std::string& name) {
  for (std::size_t k = 0; k < header.columns.size(); ++k)
    if (header.columns[k] == name) return k;
  return std::nullopt;
}

// ---------------------------------------------------------------------------
// Atom dumps.

struct CoordinateColumn {
  std::size_t index = 0;
  bool scaled = false;
};

CoordinateColumn find_coordinate(const SnapshotHeader& header, const std::string& axis, const std::string& file) {
  for (const char* suffix : {"", "u", "s", "su"}) {
    if (auto index = find_column(header, axis + suffix)) return {*index, suffix[0] == 's'};
  }
  throw InputError(file, header.columns_line,
                   "ITEM: ATOMS has no " + axis + " coordinate (one of " + axis + ", " + axis + "u, " + axis + "s, " +
                       axis + "su)");
}

// The columns of `fix ID wall/gran ... contacts` dumped as f_ID[1..8]: a
// contact flag, the wall's force on the atom (2-4) and the contact point
// on the wall (5-7).
struct WallFixColumns {
  std::string fix;
  std::size_t flag = 0, fx = 0, fy = 0, px = 0, py = 0;
};

WallFixColumns find_wall_fix_columns(const SnapshotHeader& header, const std::string& fix, const std::string& file) {
  auto column = [&](int k) {
    const std::string name = "f_" + fix + "[" + std::to_string(k) + "]";
    auto index = find_column(header, name);
    if (!index)
      throw InputError(file, header.columns_line,
                       "ITEM: ATOMS has no column " + name + " of the wall contacts of fix " + fix +
                           " (dump f_" + fix + "[1] to f_" + fix + "[8] of 'fix " + fix + " ... wall/gran ... contacts')");
    return *index;
  };
  return {fix, column(1), column(2), column(3), column(5), column(6)};
}

// A wall contact as read, before its wall is known.
struct WallContactRow {
  std::size_t disc = 0;
  double fx = 0, fy = 0, px = 0, py = 0;  // the point relative to the box's lower corner
  long line = 0;
  const std::string* fix = nullptr;
};

// Moves the shrink-wrapped (s, m) faces of the bounded directions out to
// the outermost centres: LAMMPS resets them only when it rebuilds its
// neighbour lists, and atoms drift past them in between.
void extend_shrink_wrapped_faces(const SnapshotHeader& header, Packing& packing, std::vector<WallContactRow>& wall_rows,
                                 double& lx, double& ly) {
  if (packing.discs.empty()) return;
  double low[2] = {0, 0}, high[2] = {lx, ly};
  for (const Disc& disc : packing.discs) {
    low[0] = std::min(low[0], disc.x), high[0] = std::max(high[0], disc.x);
    low[1] = std::min(low[1], disc.y), high[1] = std::max(high[1], disc.y);
  }
  std::size_t moved_faces = 0;
  double shift[2] = {0, 0};
  double* length[2] = {&lx, &ly};
  for (int a = 0; a < 2; ++a) {
    const char lo_flag = header.face_flags[2 * a], hi_flag = header.face_flags[2 * a + 1];
    const bool lo_open = lo_flag == 's' || lo_flag == 'm', hi_open = hi_flag == 's' || hi_flag == 'm';
    if (lo_open && low[a] < 0) shift[a] = -low[a], *length[a] += shift[a], ++moved_faces;
    if (hi_open && high[a] > *length[a] - shift[a]) *length[a] = high[a] + shift[a], ++moved_faces;
  }
  if (moved_faces == 0) return;
  for (Disc& disc : packing.discs) disc.x += shift[0], disc.y += shift[1];
  for (WallContactRow& row : wall_rows) row.px += shift[0], row.py += shift[1];
  packing.notes.push_back("atoms lay beyond " + std::string(moved_faces == 1 ? "a shrink-wrapped face" : "shrink-wrapped faces") +
                          " of the box in " + packing.source + "; the box was extended to their centres");
}

// The walls of a LAMMPS box: one on each face with boundary flag f, where
// `fix wall/gran` walls sit.
void add_walls_on_fixed_faces(const SnapshotHeader& header, Packing& packing) {
  const BoxFace faces[] = {BoxFace::xlo, BoxFace::xhi, BoxFace::ylo, BoxFace::yhi};
  for (int f = 0; f < 4; ++f)
    if (header.face_flags[f] == 'f') packing.walls.push_back({faces[f], header.box_line + f / 2});
}

// Gives each wall contact row the wall its contact point lies on.
void attach_wall_contacts(const std::vector<WallContactRow>& rows, Packing& packing, const std::string& file) {
  const double tolerance = 1e-9 * (packing.box.lx() + packing.box.ly());
  for (const WallContactRow& row : rows) {
    std::optional<std::size_t> wall;
    for (std::size_t w = 0; w < packing.walls.size(); ++w)
      if (std::fabs(distance_inside(packing.box, packing.walls[w].face, row.px, row.py)) <= tolerance) wall = w;
    if (!wall)
      throw InputError(file, row.line,
                       "wall contact of atom " + std::to_string(packing.discs[row.disc].id) + " (fix " + *row.fix +
                           "): its contact point lies on no wall; walls are taken at the box faces with boundary flag f, "
                           "so a fix wall/gran plane must sit on such a face");
    packing.wall_contacts.push_back({row.disc, *wall, row.fx, row.fy, row.line});
  }
  packing.has_wall_forces = true;
}

Packing read_atom_snapshot(DumpSnapshots& dump, const SnapshotHeader& header, const std::string& file,
                           const std::vector<std::string>& wall_contact_fixes, FixedFaces fixed_faces) {
  const CoordinateColumn x_column = find_coordinate(header, "x", file);
  const CoordinateColumn y_column = find_coordinate(header, "y", file);
  const auto id_column = find_column(header, "id");
  if (!id_column) throw InputError(file, header.columns_line, "ITEM: ATOMS has no id column");
  auto size_column = find_column(header, "radius");
  const bool diameter = !size_column;
  if (diameter) size_column = find_column(header, "diameter");
  if (!size_column) throw InputError(file, header.columns_line, "ITEM: ATOMS has neither a radius nor a diameter column");
  const auto vx_column = find_column(header, "vx"), vy_column = find_column(header, "vy");
  const auto omega_column = find_column(header, "omegaz");
  const auto mass_column = find_column(header, "mass");
  if (fixed_faces == FixedFaces::open && !wall_contact_fixes.empty())
    throw InputError(file, "wall contacts of fix " + wall_contact_fixes.front() +
                               " asked for, but the f faces are read as open: there is no wall for them to touch");
  std::vector<WallFixColumns> wall_fixes;
  for (const std::string& fix : wall_contact_fixes) wall_fixes.push_back(find_wall_fix_columns(header, fix, file));

  Packing packing;
  packing.source = file;
  double lx = header.xhi - header.xlo, ly = header.yhi - header.ylo;
  const bool tilted = header.xy != 0;
  packing.has_velocities = vx_column && vy_column;
  packing.metadata.emplace_back("lammps_timestep", std::to_string(header.timestep));
  packing.discs.reserve(detail::reserve_for_count(header.count));
  std::unordered_map<std::int64_t, long> line_of_id;
  std::vector<std::string_view> fields;
  std::vector<WallContactRow> wall_rows;
  const LineReader& reader = dump.reader();
  int position_digits = 0;
  for (std::int64_t k = 0; k < header.count; ++k) {
    dump.next_row(header, k, fields);
    Disc disc;
    disc.line = reader.line_number();
    disc.id = detail::parse_id(reader, fields[*id_column], "atom id");
    const double x = detail::parse_real(reader, fields[x_column.index], header.columns[x_column.index]);
    const double y = detail::parse_real(reader, fields[y_column.index], header.columns[y_column.index]);
    disc.y = y_column.scaled ? y * ly : y - header.ylo;
    if (!x_column.scaled)
      disc.x = x - header.xlo;
    else if (!tilted)
      disc.x = x * lx;
    else  // x = xlo + xs lx + ys xy
      disc.x = x * lx + (y_column.scaled ? y : disc.y / ly) * header.xy;
    if (!std::isfinite(disc.x) || !std::isfinite(disc.y)) reader.fail("atom position overflows");
    position_digits = std::max({position_digits, detail::significant_digits(fields[x_column.index]),
                                detail::significant_digits(fields[y_column.index])});
    const double size = detail::parse_real(reader, fields[*size_column], header.columns[*size_column]);
    disc.r = diameter ? size / 2 : size;
    if (!(disc.r > 0)) reader.fail("atom " + std::to_string(disc.id) + ": radius must be > 0");
    if (packing.has_velocities) {
      disc.vx = detail::parse_real(reader, fields[*vx_column], "vx");
      disc.vy = detail::parse_real(reader, fields[*vy_column], "vy");
    }
    if (omega_column) disc.omega = detail::parse_real(reader, fields[*omega_column], "omegaz");
    if (mass_column) {
      disc.mass = detail::parse_real(reader, fields[*mass_column], "mass");
      if (!(disc.mass > 0)) reader.fail("atom " + std::to_string(disc.id) + ": mass must be > 0");
    }
    for (const WallFixColumns& fix : wall_fixes) {
      if (detail::parse_real(reader, fields[fix.flag], header.columns[fix.flag]) == 0) continue;
      WallContactRow row{packing.discs.size(),
                         detail::parse_real(reader, fields[fix.fx], header.columns[fix.fx]),
                         detail::parse_real(reader, fields[fix.fy], header.columns[fix.fy]),
                         detail::parse_real(reader, fields[fix.px], header.columns[fix.px]) - header.xlo,
                         detail::parse_real(reader, fields[fix.py], header.columns[fix.py]) - header.ylo,
                         disc.line, &fix.fix};
      wall_rows.push_back(row);
    }
    auto [where, inserted] = line_of_id.emplace(disc.id, disc.line);
    if (!inserted)
      reader.fail("duplicate atom id " + std::to_string(disc.id) + " (first at line " + std::to_string(where->second) + ")");
    packing.discs.push_back(disc);
  }
  extend_shrink_wrapped_faces(header, packing, wall_rows, lx, ly);
  try {
    packing.box = mechanics::Box(lx, ly, header.xy, header.periodic_x(), header.periodic_y());
  } catch (const std::invalid_argument& error) {
    throw InputError(file, header.box_line, error.what());
  }
  if (fixed_faces == FixedFaces::walls) add_walls_on_fixed_faces(header, packing);
  detail::check_discs_inside_bounded_box(packing, file);
  detail::wrap_discs_into_box(packing, file);
  detail::check_radii_resolved(packing, file);
  detail::check_disc_sizes(packing, file);
  if (!wall_fixes.empty()) attach_wall_contacts(wall_rows, packing, file);
  detail::check_walls(packing, file);
  // Default dump formats print 6 digits: overlaps of ~1e-5 radii are lost.
  if (!packing.discs.empty() && position_digits < 10)
    packing.notes.push_back("positions in " + file + " have at most " + std::to_string(position_digits) +
                            " significant digits; small overlaps may be lost (use dump_modify format float %.17g)");
  return packing;
}

// ---------------------------------------------------------------------------
// Contact dumps.

ResolvedSum resolve(const std::string& expression, const std::string& key, const SnapshotHeader& header,
                    const std::string& file) {
  ResolvedSum sum;
  for (const SumTerm& term : parse_sum(expression, key)) {
    auto index = find_column(header, term.column);
    if (!index) {
      std::string present;
      for (const auto& column : header.columns) present += " " + column;
      throw InputError(file, header.columns_line,
                       "column " + quoted(term.column) + " of the contact columns (" + key + "=" + expression +
                           ") is not on the ITEM: ENTRIES line, which has:" + present);
    }
    sum.terms.emplace_back(term.negative ? -1.0 : 1.0, *index);
  }
  return sum;
}

double evaluate(const ResolvedSum& sum, const std::vector<std::string_view>& fields, const SnapshotHeader& header,
                const LineReader& reader, const char* key) {
  double value = 0;
  for (auto [sign, index] : sum.terms) value += sign * detail::parse_real(reader, fields[index], header.columns[index]);
  if (!std::isfinite(value)) reader.fail(std::string(key) + ": the sum of its columns overflows");
  return value;
}

std::optional<std::int64_t> wanted_timestep(const Packing& packing) {
  const std::string* text = find_metadata(packing, "lammps_timestep");
  if (!text) return std::nullopt;
  try {
    std::size_t used = 0;
    long long value = std::stoll(*text, &used);
    if (used == text->size()) return value;
  } catch (const std::exception&) {
  }
  throw InputError(packing.source, "metadata lammps_timestep " + quoted(*text) + " is not an integer");
}

struct ContactSnapshot {
  std::vector<Contact> contacts;
  std::size_t zero_force_rows = 0;
  SnapshotHeader header;
};

// The image whose translation is closest to (tx, ty): whole periods along
// b first, then along a; 0 along a bounded direction. False when it lies
// beyond 1e6 box lengths.
bool nearest_image(const mechanics::Box& box, double tx, double ty, mechanics::Image& image) {
  const double sy = box.periodic_y() ? std::round(ty / box.ly()) : 0;
  const double sx = box.periodic_x() ? std::round((tx - sy * box.xy()) / box.lx()) : 0;
  if (!(std::fabs(sx) <= detail::max_wrap_box_lengths && std::fabs(sy) <= detail::max_wrap_box_lengths)) return false;
  image = {static_cast<int>(sx), static_cast<int>(sy)};
  return true;
}

// Images s for which |offset + translation(s)| < reach; along a bounded
// direction only 0. For a disc and its own images (`self`, offset zero)
// s != 0, one of each pair +-s. Fails when reach exceeds 10 box widths.
std::vector<mechanics::Image> images_within(double offset_x, double offset_y, double reach, bool self,
                                               const Packing& packing, const LineReader& reader,
                                               const std::string& what) {
  const mechanics::Box& box = packing.box;
  if ((box.periodic_x() && reach > 10 * box.width_x()) || (box.periodic_y() && reach > 10 * box.width_y()))
    reader.fail(what + " span more than 10 box lengths: map dx,dy in the contact columns");
  std::vector<mechanics::Image> images;
  const int lo_y = box.periodic_y() ? static_cast<int>(std::ceil((-reach - offset_y) / box.ly())) : 0;
  const int hi_y = box.periodic_y() ? static_cast<int>(std::floor((reach - offset_y) / box.ly())) : 0;
  for (int sy = lo_y; sy <= hi_y; ++sy) {
    const double row_offset_x = offset_x + sy * box.xy();  // where this row of images starts along a
    const int lo_x = box.periodic_x() ? static_cast<int>(std::ceil((-reach - row_offset_x) / box.lx())) : 0;
    const int hi_x = box.periodic_x() ? static_cast<int>(std::floor((reach - row_offset_x) / box.lx())) : 0;
    for (int sx = lo_x; sx <= hi_x; ++sx) {
      const mechanics::Image image{sx, sy};
      if (self && !(mechanics::Image{} < image)) continue;
      const mechanics::Vector2 t = box.translation(image);
      if (std::hypot(offset_x + t.x, offset_y + t.y) < reach) images.push_back(image);
    }
  }
  return images;
}

// The periodic image of a contact row without branch-vector columns. For
// two atoms: the minimum image, unless they overlap through several images
// (a tiny box), which only dx,dy can tell apart. For an atom and its own
// image: the one image it overlaps (up to sign), the sign chosen so that
// the normal force is repulsive (the tangential part is perpendicular to
// the branch vector, so f . d = -fn |d|).
void image_without_branch(const Packing& packing, Contact& contact, const LineReader& reader) {
  const Disc& a = packing.discs[contact.i];
  const Disc& b = packing.discs[contact.j];
  const double reach = a.r + b.r;
  const double offset_x = b.x - a.x, offset_y = b.y - a.y;
  if (contact.i != contact.j) {
    nearest_image(packing.box, -offset_x, -offset_y, contact.image);
    // In a rectangular box, beyond half a period no second image can be
    // within reach.
    const mechanics::Box& box = packing.box;
    if (!box.tilted() && (!box.periodic_x() || 2 * reach < box.lx()) && (!box.periodic_y() || 2 * reach < box.ly()))
      return;
    const std::string pair = "atoms " + std::to_string(a.id) + " and " + std::to_string(b.id);
    const auto images = images_within(offset_x, offset_y, reach, false, packing, reader, pair);
    if (images.size() > 1)
      reader.fail(pair + " overlap through " + std::to_string(images.size()) +
                  " periodic images: map dx,dy in the contact columns to tell which one each row is");
    if (images.size() == 1) contact.image = images[0];
    return;
  }
  const std::string atom = "atom " + std::to_string(a.id);
  const auto images = images_within(0, 0, reach, true, packing, reader, atom);
  if (images.empty()) reader.fail(atom + " is paired with itself but overlaps none of its periodic images");
  if (images.size() > 1)
    reader.fail(atom + " overlaps " + std::to_string(images.size()) +
                " of its own periodic images: map dx,dy in the contact columns to tell which one each row is");
  const mechanics::Vector2 t = packing.box.translation(images[0]);
  const bool repulsive = contact.fx * t.x + contact.fy * t.y < 0;
  contact.image = repulsive ? images[0] : -images[0];
}

ContactSnapshot read_contact_snapshot(DumpSnapshots& dump, const SnapshotHeader& header, const ContactColumns& columns,
                                      ForceOn force_on, const Packing& packing,
                                      const std::unordered_map<std::int64_t, std::size_t>& index_of_id,
                                      const std::string& file) {
  const ResolvedSum i_column = resolve(columns.i, "i", header, file);
  const ResolvedSum j_column = resolve(columns.j, "j", header, file);
  const ResolvedSum fx_sum = resolve(columns.fx, "fx", header, file);
  const ResolvedSum fy_sum = resolve(columns.fy, "fy", header, file);
  const bool has_branch = !columns.dx.empty();
  ResolvedSum dx_sum, dy_sum;
  if (has_branch) {
    dx_sum = resolve(columns.dx, "dx", header, file);
    dy_sum = resolve(columns.dy, "dy", header, file);
  }
  const double force_sign = force_on == ForceOn::i ? 1.0 : -1.0;

  ContactSnapshot snapshot;
  snapshot.header = header;
  snapshot.contacts.reserve(detail::reserve_for_count(header.count));
  std::vector<std::string_view> fields;
  const LineReader& reader = dump.reader();
  auto disc_index = [&](const ResolvedSum& column, const char* which) {
    const std::size_t field = column.terms[0].second;
    std::int64_t id = detail::parse_id(reader, fields[field], std::string("atom id ") + which);
    auto found = index_of_id.find(id);
    if (found == index_of_id.end())
      reader.fail(std::string("atom ") + which + " = " + std::to_string(id) + " (column " + header.columns[field] +
                  ") is not in the atom dump");
    return found->second;
  };
  for (std::int64_t k = 0; k < header.count; ++k) {
    dump.next_row(header, k, fields);
    Contact contact;
    contact.line = reader.line_number();
    contact.i = disc_index(i_column, "i");
    contact.j = disc_index(j_column, "j");
    contact.fx = force_sign * evaluate(fx_sum, fields, header, reader, "fx");
    contact.fy = force_sign * evaluate(fy_sum, fields, header, reader, "fy");
    if (contact.fx == 0 && contact.fy == 0) {
      ++snapshot.zero_force_rows;
      continue;
    }
    const Disc& a = packing.discs[contact.i];
    const Disc& b = packing.discs[contact.j];
    auto pair = [&] { return "atoms " + std::to_string(a.id) + " and " + std::to_string(b.id); };
    const double offset_x = b.x - a.x, offset_y = b.y - a.y;
    if (has_branch) {
      const double dx = evaluate(dx_sum, fields, header, reader, "dx");
      const double dy = evaluate(dy_sum, fields, header, reader, "dy");
      if (!nearest_image(packing.box, dx - offset_x, dy - offset_y, contact.image))
        reader.fail("branch vector of " + pair() + " is far beyond the box");
      const mechanics::Vector2 t = packing.box.translation(contact.image);
      const double miss = std::hypot(offset_x + t.x - dx, offset_y + t.y - dy);
      if (miss > 0.1 * (a.r + b.r))
        reader.fail("branch vector (" + std::to_string(dx) + ", " + std::to_string(dy) + ") matches no periodic image of " +
                    pair() + " (off by " + std::to_string(miss) +
                    "): dx,dy must map to the vector from atom i to atom j (check the sign; along a bounded "
                    "direction only image 0 exists)");
    } else {
      image_without_branch(packing, contact, reader);
    }
    if (contact.i == contact.j && contact.image == mechanics::Image{})
      reader.fail("atom " + std::to_string(a.id) + " is paired with itself with a zero branch vector");
    snapshot.contacts.push_back(contact);
  }
  if (auto repeated = detail::find_repeated_contact(snapshot.contacts)) {
    const Contact& again = snapshot.contacts[repeated->second];
    throw InputError(file, again.line,
                     detail::describe_contact(packing, again) + " is listed twice (first at line " +
                         std::to_string(snapshot.contacts[repeated->first].line) + ")");
  }
  return snapshot;
}

bool same_length(double a, double b) { return std::fabs(a - b) <= 1e-9 * std::max(std::fabs(a), std::fabs(b)); }

}  // namespace

ContactColumns parse_contact_columns(const std::string& spec) {
  ContactColumns columns;
  std::map<std::string, std::string*> slots{{"i", &columns.i},   {"j", &columns.j},   {"fx", &columns.fx},
                                            {"fy", &columns.fy}, {"dx", &columns.dx}, {"dy", &columns.dy}};
  const std::string context = "contact columns " + quoted(spec) + ": ";
  std::string_view rest = spec;
  while (true) {
    std::size_t comma = rest.find(',');
    std::string_view item = trim(rest.substr(0, comma));
    std::size_t equals = item.find('=');
    if (equals == std::string_view::npos)
      throw std::invalid_argument(context + quoted(item) + " is not KEY=COLUMNS (keys: i, j, fx, fy, dx, dy)");
    const std::string key(trim(item.substr(0, equals)));
    auto slot = slots.find(key);
    if (slot == slots.end())
      throw std::invalid_argument(context + "unknown key " + quoted(key) + " (keys: i, j, fx, fy, dx, dy)");
    if (!slot->second->empty()) throw std::invalid_argument(context + "key '" + key + "' given twice");
    const std::string_view value = trim(item.substr(equals + 1));
    try {
      auto terms = parse_sum(value, key);
      if ((key == "i" || key == "j") && (terms.size() != 1 || terms[0].negative))
        throw std::invalid_argument("'" + key + "' must name one column (an atom id)");
    } catch (const std::invalid_argument& error) {
      throw std::invalid_argument(context + error.what());
    }
    *slot->second = std::string(value);
    if (comma == std::string_view::npos) break;
    rest.remove_prefix(comma + 1);
  }
  for (const char* key : {"i", "j", "fx", "fy"})
    if (slots[key]->empty()) throw std::invalid_argument(context + "key '" + key + "' is missing");
  if (columns.dx.empty() != columns.dy.empty())
    throw std::invalid_argument(context + "dx and dy go together");
  return columns;
}

Packing read_lammps_atom_dump(std::istream& in, const std::string& name,
                              const std::vector<std::string>& wall_contact_fixes, FixedFaces fixed_faces) {
  DumpSnapshots dump(in, name, DumpKind::atoms);
  SnapshotHeader header;
  Packing last;
  std::size_t snapshots = 0;
  while (dump.next_header(header)) {
    last = read_atom_snapshot(dump, header, name, wall_contact_fixes, fixed_faces);
    ++snapshots;
  }
  if (snapshots == 0) throw InputError(name, "empty file: no snapshot (expected 'ITEM: TIMESTEP')");
  if (snapshots > 1)
    last.notes.push_back("read the last of " + std::to_string(snapshots) + " snapshots in " + name + " (timestep " +
                         std::to_string(header.timestep) + ")");
  return last;
}

void read_lammps_contact_dump(std::istream& in, const std::string& name, const ContactColumns& columns,
                              ForceOn force_on, Packing& packing) {
  const std::optional<std::int64_t> timestep = wanted_timestep(packing);
  std::unordered_map<std::int64_t, std::size_t> index_of_id;
  for (std::size_t k = 0; k < packing.discs.size(); ++k) index_of_id.emplace(packing.discs[k].id, k);

  DumpSnapshots dump(in, name, DumpKind::entries);
  SnapshotHeader header;
  std::optional<ContactSnapshot> chosen;
  std::size_t snapshots = 0;
  std::vector<std::string_view> skipped;
  while (dump.next_header(header)) {
    ++snapshots;
    if (!timestep || header.timestep == *timestep) {
      chosen = read_contact_snapshot(dump, header, columns, force_on, packing, index_of_id, name);
    } else {
      for (std::int64_t k = 0; k < header.count; ++k) dump.next_row(header, k, skipped);
    }
  }
  if (snapshots == 0) throw InputError(name, "empty file: no snapshot (expected 'ITEM: TIMESTEP')");
  if (!chosen)
    throw InputError(name, "no snapshot at timestep " + std::to_string(*timestep) + " (the atom dump's); the last one is at timestep " +
                               std::to_string(header.timestep));
  const SnapshotHeader& used = chosen->header;
  const mechanics::Box& box = packing.box;
  // Along a bounded direction the atom dump's box may have been extended
  // to its atoms; the periods and the tilt must agree.
  const bool same_box =
      used.periodic_x() == box.periodic_x() && used.periodic_y() == box.periodic_y() &&
      (!box.periodic_x() || same_length(used.xhi - used.xlo, box.lx())) &&
      (!box.periodic_y() || same_length(used.yhi - used.ylo, box.ly())) &&
      std::fabs(used.xy - box.xy()) <= 1e-9 * box.lx();
  if (!same_box)
    throw InputError(name, used.box_line,
                     "the box (" + std::to_string(used.xhi - used.xlo) + " x " + std::to_string(used.yhi - used.ylo) +
                         (used.xy != 0 ? ", tilt " + std::to_string(used.xy) : std::string()) +
                         (used.periodic_x() && used.periodic_y() ? "" : ", not periodic in both directions") +
                         ") differs from the atom dump's (" + std::to_string(box.lx()) + " x " +
                         std::to_string(box.ly()) + (box.tilted() ? ", tilt " + std::to_string(box.xy()) : std::string()) +
                         (box.fully_periodic() ? "" : ", not periodic in both directions") + ")");
  packing.contacts = std::move(chosen->contacts);
  packing.has_forces = true;
  packing.contacts_source = name;
  if (chosen->zero_force_rows > 0)
    packing.notes.push_back(std::to_string(chosen->zero_force_rows) + (chosen->zero_force_rows == 1 ? " row" : " rows") +
                            " of " + name + " with zero force (pairs within the cutoff, not touching) skipped");
}

}  // namespace cellstress::io
