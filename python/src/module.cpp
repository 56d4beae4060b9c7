// _cellstress: the C++ side of the Python package `cellstress` (python/cellstress/__init__.py
// wraps it; docs/python.md documents both).
//
// Inputs: numpy arrays or file paths from Python. Outputs: Packing objects,
// cell tables whose columns are numpy views into the rows C++ filled (no
// copies), summaries as JSON text, statistics as dicts.
// Errors: io::InputError becomes cellstress.InputError (a ValueError),
// std::invalid_argument ValueError, other std::exception RuntimeError, each
// with the C++ message. Long work (analysis, compression, statistics) runs
// without the GIL; compression takes Ctrl-C and the progress callback
// between steps.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <type_traits>
#include <unordered_set>
#include <utility>
#include <vector>

#include "cellstress/analysis/cell_folders.hpp"
#include "cellstress/analysis/system_analysis.hpp"
#include "cellstress/geometry/analyse_packing.hpp"
#include "cellstress/geometry/write_cell_tables.hpp"
#include "cellstress/geometry/write_svg.hpp"
#include "cellstress/io/cell_tables.hpp"
#include "cellstress/io/check_packing.hpp"
#include "cellstress/io/input_error.hpp"
#include "cellstress/io/native_format.hpp"
#include "cellstress/io/output_folder.hpp"
#include "cellstress/io/read_packing.hpp"
#include "cellstress/mechanics/box.hpp"
#include "cellstress/solver/compression.hpp"
#include "cellstress/solver/packing_adapter.hpp"
#include "cellstress/solver/params.hpp"
#include "cellstress/solver/rigidity.hpp"
#include "cellstress/version.hpp"

namespace py = pybind11;
using namespace cellstress;

namespace {

// A value of a fixed set of names, as the programs take them (cli::pick);
// a ValueError naming the option and the choices otherwise.
template <class T>
T pick(const char* option, const std::string& value, const std::vector<std::pair<const char*, T>>& choices) {
  std::string names;
  for (const auto& [name, choice] : choices) {
    if (value == name) return choice;
    names += names.empty() ? name : std::string(", ") + name;
  }
  throw py::value_error(std::string(option) + " must be one of " + names + ", got '" + value + "'");
}

// ---------------------------------------------------------------- arrays

// A read-only 1-D numpy view of `field` in each element of `rows`, kept
// alive by `owner` (the Python object holding the rows).
template <class Row, class Field>
py::array strided_view(const std::vector<Row>& rows, Field Row::*field, const py::object& owner) {
  static_assert(std::is_arithmetic_v<Field>);
  const Field* first = rows.empty() ? nullptr : &(rows.front().*field);
  py::array view(py::dtype::of<Field>(), {static_cast<py::ssize_t>(rows.size())},
                 {static_cast<py::ssize_t>(sizeof(Row))}, first, owner);
  py::detail::array_proxy(view.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return view;
}

// Two adjacent values of type T in each row, the first at `first` in
// rows[0], as a read-only (rows, 2) view.
template <class T, class Row>
py::array pair_view(const std::vector<Row>& rows, const void* first, const py::object& owner) {
  py::array view(py::dtype::of<T>(), {static_cast<py::ssize_t>(rows.size()), py::ssize_t{2}},
                 {static_cast<py::ssize_t>(sizeof(Row)), static_cast<py::ssize_t>(sizeof(T))},
                 rows.empty() ? nullptr : static_cast<const T*>(first), owner);
  py::detail::array_proxy(view.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return view;
}

// "(3, 2)": an array's shape, for messages.
std::string shape_text(const py::array& values) {
  std::string text = "(";
  for (py::ssize_t d = 0; d < values.ndim(); ++d)
    text += (d > 0 ? ", " : "") + std::to_string(values.shape(d));
  return text + (values.ndim() == 1 ? ",)" : ")");
}

using Doubles = py::array_t<double, py::array::c_style | py::array::forcecast>;
using Integers = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>;

// `name` as a 1-D array of n entries, every one finite.
Doubles per_disc(const char* name, const Doubles& values, py::ssize_t n) {
  if (values.ndim() != 1 || values.shape(0) != n)
    throw py::value_error(std::string("Packing: ") + name + " must be a 1-D array of one entry per disc (" +
                          std::to_string(n) + " from x), got shape " + shape_text(values));
  for (py::ssize_t k = 0; k < n; ++k)
    if (!std::isfinite(values.at(k)))
      throw py::value_error(std::string("Packing: ") + name + "[" + std::to_string(k) + "] is not a finite number");
  return values;
}

// `name` as an (m, 2) array, one row per `row` (contact, disc, ...); m < 0
// takes any number of rows.
template <class Array>
Array rows_of_two(const char* name, const Array& values, py::ssize_t m, const char* row) {
  if (values.ndim() != 2 || (m >= 0 && values.shape(0) != m) || values.shape(1) != 2)
    throw py::value_error(std::string("Packing: ") + name + " must be an array of shape (" +
                          (m >= 0 ? std::to_string(m) : std::string("M")) + ", 2), one row per " + row +
                          ", got shape " + shape_text(values));
  return values;
}

// ---------------------------------------------------------------- packings

// The face of a wall from its name (io::face_named), or a ValueError.
io::BoxFace face_named(const std::string& name) {
  if (const auto face = io::face_named(name)) return *face;
  throw py::value_error("walls must be one of xlo, xhi, ylo, yhi, got '" + name + "'");
}

io::Packing packing_from_arrays(const Doubles& x_in, const Doubles& y_in, const Doubles& r_in,
                                const std::vector<double>& box, const std::optional<Integers>& ids_in,
                                const std::optional<Integers>& contacts_in, const std::optional<Integers>& images_in,
                                const std::optional<Doubles>& forces_in, std::pair<bool, bool> periodic,
                                const std::vector<std::string>& walls, const std::optional<Doubles>& masses_in,
                                const std::optional<Doubles>& body_forces_in,
                                const std::optional<Integers>& wall_contacts_in,
                                const std::optional<Doubles>& wall_forces_in,
                                const std::map<std::string, std::string>& metadata, const std::string& name) {
  if (x_in.ndim() != 1) throw py::value_error("Packing: x must be a 1-D array, one entry per disc");
  const py::ssize_t n = x_in.shape(0);
  if (n == 0) throw py::value_error("Packing: no discs (x is empty)");
  const Doubles x = per_disc("x", x_in, n), y = per_disc("y", y_in, n), r = per_disc("r", r_in, n);
  if (box.size() != 2 && box.size() != 3)
    throw py::value_error("Packing: box must be (lx, ly) or (lx, ly, xy), got " + std::to_string(box.size()) +
                          " numbers");
  const double lx = box[0], ly = box[1], xy = box.size() == 3 ? box[2] : 0.0;
  if (!(lx > 0 && ly > 0 && std::isfinite(lx) && std::isfinite(ly) && std::isfinite(xy)))
    throw py::value_error("Packing: the box lengths must be positive and finite and the tilt finite, got (" +
                          std::to_string(lx) + ", " + std::to_string(ly) + ", " + std::to_string(xy) + ")");
  io::Packing p;
  p.source = name;
  try {
    p.box = mechanics::Box(lx, ly, xy, periodic.first, periodic.second);
  } catch (const std::invalid_argument& error) {
    throw py::value_error(std::string("Packing: ") + error.what());
  }
  for (const std::string& face : walls) p.walls.push_back({face_named(face), 0});
  p.discs.resize(static_cast<std::size_t>(n));
  std::unordered_set<std::int64_t> seen_ids;
  if (ids_in) {
    if (ids_in->ndim() != 1 || ids_in->shape(0) != n)
      throw py::value_error("Packing: ids must be a 1-D array of one entry per disc (" + std::to_string(n) + ")");
    seen_ids.reserve(static_cast<std::size_t>(n));
  }
  std::optional<Doubles> masses;
  if (masses_in) masses = per_disc("masses", *masses_in, n);
  for (py::ssize_t k = 0; k < n; ++k) {
    io::Disc& d = p.discs[static_cast<std::size_t>(k)];
    d.id = ids_in ? ids_in->at(k) : k;
    if (ids_in && !seen_ids.insert(d.id).second)
      throw py::value_error("Packing: ids[" + std::to_string(k) + "] repeats the id " + std::to_string(d.id));
    d.x = x.at(k);
    d.y = y.at(k);
    d.r = r.at(k);
    if (!(d.r > 0))
      throw py::value_error("Packing: r[" + std::to_string(k) + "] = " + std::to_string(d.r) + " is not positive");
    if (masses) {
      d.mass = masses->at(k);
      if (!(d.mass > 0))
        throw py::value_error("Packing: masses[" + std::to_string(k) + "] = " + std::to_string(d.mass) +
                              " is not positive");
    }
  }
  if (body_forces_in) {
    const Doubles body = rows_of_two("body_forces", *body_forces_in, n, "disc");
    for (py::ssize_t k = 0; k < n; ++k) {
      if (!(std::isfinite(body.at(k, 0)) && std::isfinite(body.at(k, 1))))
        throw py::value_error("Packing: body_forces[" + std::to_string(k) + "] is not finite");
      p.body_forces.push_back({body.at(k, 0), body.at(k, 1)});
    }
  }
  const bool has_contacts = contacts_in.has_value();
  if (!has_contacts && (images_in || forces_in))
    throw py::value_error("Packing: images and forces describe contacts: give contacts too");
  if (has_contacts) {
    const py::ssize_t m = contacts_in->ndim() == 2 ? contacts_in->shape(0) : -1;
    const Integers contacts = rows_of_two("contacts", *contacts_in, m, "contact");
    std::optional<Integers> images;
    if (images_in) images = rows_of_two("images", *images_in, m, "contact");
    std::optional<Doubles> forces;
    if (forces_in) forces = rows_of_two("forces", *forces_in, m, "contact");
    p.contacts.resize(static_cast<std::size_t>(m));
    for (py::ssize_t c = 0; c < m; ++c) {
      io::Contact& k = p.contacts[static_cast<std::size_t>(c)];
      const std::int64_t i = contacts.at(c, 0), j = contacts.at(c, 1);
      if (i < 0 || i >= n || j < 0 || j >= n)
        throw py::value_error("Packing: contact " + std::to_string(c) + " joins discs " + std::to_string(i) + " and " +
                              std::to_string(j) + ", but disc indices run from 0 to " + std::to_string(n - 1));
      k.i = static_cast<std::size_t>(i);
      k.j = static_cast<std::size_t>(j);
      if (images) {
        const std::int64_t sx = images->at(c, 0), sy = images->at(c, 1);
        k.image = {static_cast<int>(sx), static_cast<int>(sy)};
      }
      if (i == j && k.image == mechanics::Image{})
        throw py::value_error("Packing: contact " + std::to_string(c) + " joins disc " + std::to_string(i) +
                              " to itself at the same image");
      if (forces) {
        k.fx = forces->at(c, 0);
        k.fy = forces->at(c, 1);
        if (!(std::isfinite(k.fx) && std::isfinite(k.fy)))
          throw py::value_error("Packing: forces[" + std::to_string(c) + "] is not finite");
      }
    }
    p.has_forces = forces.has_value();
  }
  if (!wall_contacts_in && wall_forces_in) throw py::value_error("Packing: wall_forces need wall_contacts");
  if (wall_contacts_in) {
    if (!wall_forces_in)
      throw py::value_error("Packing: wall_contacts need wall_forces (without both, the analysis finds the wall "
                            "contacts and their forces itself)");
    const py::ssize_t m = wall_contacts_in->ndim() == 2 ? wall_contacts_in->shape(0) : -1;
    const Integers wall_contacts = rows_of_two("wall_contacts", *wall_contacts_in, m, "wall contact");
    const Doubles wall_forces = rows_of_two("wall_forces", *wall_forces_in, m, "wall contact");
    for (py::ssize_t c = 0; c < m; ++c) {
      const std::int64_t disc = wall_contacts.at(c, 0), wall = wall_contacts.at(c, 1);
      if (disc < 0 || disc >= n || wall < 0 || wall >= static_cast<std::int64_t>(p.walls.size()))
        throw py::value_error("Packing: wall contact " + std::to_string(c) + " joins disc " + std::to_string(disc) +
                              " to wall " + std::to_string(wall) + ", but there are " + std::to_string(n) +
                              " discs and " + std::to_string(p.walls.size()) + " walls");
      const double fx = wall_forces.at(c, 0), fy = wall_forces.at(c, 1);
      if (!(std::isfinite(fx) && std::isfinite(fy)))
        throw py::value_error("Packing: wall_forces[" + std::to_string(c) + "] is not finite");
      p.wall_contacts.push_back({static_cast<std::size_t>(disc), static_cast<std::size_t>(wall), fx, fy, 0});
    }
    p.has_wall_forces = true;
  }
  // Centres into the box along its periodic directions: with contacts,
  // moving a disc would change their images, so the caller wraps (and
  // shifts the images); without, the one wrap.
  std::size_t wrapped = 0;
  for (std::size_t k = 0; k < p.discs.size(); ++k) {
    io::Disc& d = p.discs[k];
    const mechanics::WrappedPoint w = p.box.wrap(d.x, d.y);
    if (w.image == mechanics::Image{}) continue;
    if (has_contacts)
      throw py::value_error("Packing: disc " + std::to_string(k) + " at (" + std::to_string(d.x) + ", " +
                            std::to_string(d.y) + ") lies outside the box along a periodic direction; with contacts, "
                            "wrap the centres yourself and shift the contacts' images to match");
    d.x = w.position.x;
    d.y = w.position.y;
    ++wrapped;
  }
  if (wrapped > 0) p.notes.push_back(std::to_string(wrapped) + " discs wrapped into the box");
  io::check_packing(p, name);
  for (const auto& [key, value] : metadata) p.metadata.emplace_back(key, value);
  return p;
}

// ---------------------------------------------------------------- cellify

// The three tables and the summary of one analysis, owned by the Python
// object whose columns view them.
struct CellTablesHolder {
  io::CellTables tables;
};

// The rows of one table from a row source, in blocks on the OpenMP threads
// as the writer fills them (the source allows disjoint ranges at once).
template <class Row>
std::vector<Row> fill_rows(std::size_t n, const io::RowSource<Row>& source) {
  std::vector<Row> rows(n);
  constexpr std::size_t block = 4096;
  const auto blocks = static_cast<std::int64_t>((n + block - 1) / block);
#pragma omp parallel
  {
    std::vector<Row> buffer;
#pragma omp for schedule(static)
    for (std::int64_t b = 0; b < blocks; ++b) {
      const std::size_t first = static_cast<std::size_t>(b) * block, last = std::min(n, first + block);
      buffer.resize(last - first);
      source(first, last, buffer);
      std::move(buffer.begin(), buffer.end(), rows.begin() + static_cast<std::ptrdiff_t>(first));
    }
  }
  return rows;
}

CellTablesHolder cellify(const io::Packing& packing, std::optional<double> kn, const std::optional<std::string>& contact_law,
                         const std::optional<std::pair<double, double>>& gravity, std::optional<double> density,
                         bool accept_unbalanced, std::optional<double> gap_tolerance, int rattler_threshold, const std::string& cell_stress, const std::string& disc_weighting,
                         const std::string& cell_shape, const std::optional<std::string>& output,
                         const std::optional<std::string>& svg, const std::string& svg_fill, bool progress) {
  geometry::Options options;
  options.show_progress = progress;
  if (kn) {
    if (!(*kn > 0 && std::isfinite(*kn))) throw py::value_error("kn must be positive");
    options.contacts_from_overlaps = true;
    options.kn = *kn;
  }
  if (contact_law) {
    if (!kn) throw py::value_error("contact_law needs kn, its stiffness");
    options.contact_law = pick<mechanics::OverlapLaw>(
        "contact_law", *contact_law, {{"linear", mechanics::OverlapLaw::linear}, {"hertz", mechanics::OverlapLaw::hertz}});
  }
  if (gravity) {
    if (!(std::isfinite(gravity->first) && std::isfinite(gravity->second)))
      throw py::value_error("gravity must be two finite numbers (gx, gy)");
    options.gravity = mechanics::Vector2{gravity->first, gravity->second};
  }
  if (density) {
    if (!(*density > 0 && std::isfinite(*density))) throw py::value_error("density must be positive");
    if (!gravity) throw py::value_error("density gives masses for gravity, which is not given");
    options.density = *density;
  }
  options.accept_unbalanced = accept_unbalanced;
  if (gap_tolerance) {
    if (!(*gap_tolerance >= 0)) throw py::value_error("gap_tolerance must be >= 0");
    options.gap_tolerance = gap_tolerance;
  }
  if (rattler_threshold < 0) throw py::value_error("rattler_threshold must be >= 0");
  options.rattler_threshold = rattler_threshold;
  options.cell_stress = pick<geometry::CellStress>(
      "cell_stress", cell_stress, {{"discs", geometry::CellStress::discs}, {"boundary", geometry::CellStress::boundary}});
  options.cell_shape = pick<geometry::CellShape>("cell_shape", cell_shape,
                                                 {{"centres", geometry::CellShape::centres},
                                                  {"contacts", geometry::CellShape::contacts},
                                                  {"conic", geometry::CellShape::conic}});
  options.disc_weighting = pick<geometry::DiscWeighting>(
      "disc_weighting", disc_weighting,
      {{"distinct", geometry::DiscWeighting::distinct}, {"occurrence", geometry::DiscWeighting::per_occurrence}});
  const geometry::SvgFill fill =
      pick<geometry::SvgFill>("svg_fill", svg_fill, {{"order", geometry::SvgFill::order}, {"h", geometry::SvgFill::h}});

  py::gil_scoped_release release;
  const geometry::CellDecomposition decomposition = geometry::analyse_packing(packing, options);
  const io::CellTablesSource source = geometry::cell_tables_source(packing, decomposition);
  // As the program: the folder is one unit, with an SVG inside it (docs/cell-tables.md).
  if (output) {
    io::OutputFolder folder(*output);
    io::write_cell_tables(folder.path(), source);
    if (svg) {
      const std::filesystem::path svg_path = folder.staged_path_of(*svg);
      if (svg_path != *svg) std::filesystem::create_directories(svg_path.parent_path());
      geometry::write_svg(packing, decomposition, svg_path.string(), fill);
    }
    folder.commit();
  } else if (svg) {
    geometry::write_svg(packing, decomposition, *svg, fill);
  }
  CellTablesHolder out;
  out.tables.cells = fill_rows(source.n_cells, source.cells);
  out.tables.discs = fill_rows(source.n_discs, source.discs);
  out.tables.neighbours = fill_rows(source.n_neighbours, source.neighbours);
  out.tables.summary = source.summary;
  return out;
}

// Columns of cells.csv, discs.csv and cell_neighbours.csv in file order
// (docs/cell-tables.md); tests/python checks them against the files'
// headers. cells.csv's `discs` lists come from cell_discs(), its `kind`
// names from cell_kinds().
template <class Row>
void add_column(py::dict& columns, const char* name, const std::vector<Row>& rows, const py::object& owner,
                double Row::*field) {
  columns[name] = strided_view(rows, field, owner);
}
template <class Row>
void add_column(py::dict& columns, const char* name, const std::vector<Row>& rows, const py::object& owner,
                std::int64_t Row::*field) {
  columns[name] = strided_view(rows, field, owner);
}
template <class Row>
void add_column(py::dict& columns, const char* name, const std::vector<Row>& rows, const py::object& owner,
                bool Row::*field) {
  columns[name] = strided_view(rows, field, owner);
}

py::dict cell_columns(const py::object& self) {
  const auto& rows = self.cast<const CellTablesHolder&>().tables.cells;
  py::dict c;
  using R = io::CellRow;
  add_column(c, "cell", rows, self, &R::cell);
  add_column(c, "order", rows, self, &R::order);
  add_column(c, "cx", rows, self, &R::cx);
  add_column(c, "cy", rows, self, &R::cy);
  add_column(c, "area", rows, self, &R::area);
  add_column(c, "aspect", rows, self, &R::aspect);
  add_column(c, "theta_c", rows, self, &R::theta_c);
  add_column(c, "sxx", rows, self, &R::sxx);
  add_column(c, "sxy", rows, self, &R::sxy);
  add_column(c, "syy", rows, self, &R::syy);
  add_column(c, "s1", rows, self, &R::s1);
  add_column(c, "s2", rows, self, &R::s2);
  add_column(c, "p", rows, self, &R::p);
  add_column(c, "q", rows, self, &R::q);
  add_column(c, "h", rows, self, &R::h);
  add_column(c, "theta_s", rows, self, &R::theta_s);
  add_column(c, "dtheta", rows, self, &R::dtheta);
  add_column(c, "tau_over_p", rows, self, &R::tau_over_p);
  add_column(c, "simple", rows, self, &R::simple);
  add_column(c, "contractible", rows, self, &R::contractible);
  add_column(c, "theta_c_centres", rows, self, &R::theta_c_centres);
  add_column(c, "aspect_centres", rows, self, &R::aspect_centres);
  add_column(c, "theta_c_contacts", rows, self, &R::theta_c_contacts);
  add_column(c, "aspect_contacts", rows, self, &R::aspect_contacts);
  add_column(c, "theta_s_discs", rows, self, &R::theta_s_discs);
  add_column(c, "h_discs", rows, self, &R::h_discs);
  add_column(c, "theta_s_boundary", rows, self, &R::theta_s_boundary);
  add_column(c, "h_boundary", rows, self, &R::h_boundary);
  return c;
}

py::dict disc_columns(const py::object& self) {
  const auto& rows = self.cast<const CellTablesHolder&>().tables.discs;
  py::dict c;
  using R = io::DiscRow;
  add_column(c, "disc", rows, self, &R::disc);
  add_column(c, "x", rows, self, &R::x);
  add_column(c, "y", rows, self, &R::y);
  add_column(c, "r", rows, self, &R::r);
  add_column(c, "z", rows, self, &R::z);
  add_column(c, "rattler", rows, self, &R::rattler);
  add_column(c, "area", rows, self, &R::area);
  add_column(c, "sxx", rows, self, &R::sxx);
  add_column(c, "sxy", rows, self, &R::sxy);
  add_column(c, "syx", rows, self, &R::syx);
  add_column(c, "syy", rows, self, &R::syy);
  add_column(c, "outline", rows, self, &R::outline);
  return c;
}

py::dict neighbour_columns(const py::object& self) {
  const auto& rows = self.cast<const CellTablesHolder&>().tables.neighbours;
  py::dict c;
  using R = io::NeighbourRow;
  add_column(c, "cell_a", rows, self, &R::cell_a);
  add_column(c, "cell_b", rows, self, &R::cell_b);
  return c;
}

// cells.csv's `kind` column: the names (a copy; numpy has no view of an enum as text).
py::object cell_kinds(const CellTablesHolder& holder) {
  py::list kinds;
  for (const auto& row : holder.tables.cells) kinds.append(py::str(std::string(io::cell_kind_name(row.kind))));
  return py::module_::import("numpy").attr("array")(kinds);
}

// cells.csv's `discs` column as (flat ids, start of each cell's ids; one more than cells).
std::pair<py::array_t<std::int64_t>, py::array_t<std::int64_t>> cell_discs(const CellTablesHolder& holder) {
  const auto& rows = holder.tables.cells;
  py::array_t<std::int64_t> start(static_cast<py::ssize_t>(rows.size() + 1));
  auto s = start.mutable_unchecked<1>();
  s(0) = 0;
  for (std::size_t c = 0; c < rows.size(); ++c)
    s(static_cast<py::ssize_t>(c + 1)) = s(static_cast<py::ssize_t>(c)) + static_cast<std::int64_t>(rows[c].discs.size());
  py::array_t<std::int64_t> flat(static_cast<py::ssize_t>(s(static_cast<py::ssize_t>(rows.size()))));
  auto f = flat.mutable_unchecked<1>();
  py::ssize_t k = 0;
  for (const auto& row : rows)
    for (const std::int64_t id : row.discs) f(k++) = id;
  return {flat, start};
}

// ---------------------------------------------------------------- compress

// Every parameter of solver::Params by its compress option name (dashes as
// underscores), so that compress(**options) takes what the program takes.
// Each entry reads a Python value into the field.
using ParamSetter = std::function<void(solver::Params&, const py::handle&)>;
template <class T>
std::pair<const char*, ParamSetter> param(const char* name, T solver::Params::*field) {
  return {name, [field](solver::Params& p, const py::handle& value) { p.*field = value.cast<T>(); }};
}
const std::vector<std::pair<const char*, ParamSetter>>& param_setters() {
  using P = solver::Params;
  static const std::vector<std::pair<const char*, ParamSetter>> setters{
      param("mu", &P::mu),
      param("N", &P::n_discs),
      param("seed", &P::seed),
      param("max_steps", &P::max_steps),
      param("strain_rate", &P::strain_rate),
      param("kn", &P::kn),
      param("kt_over_kn", &P::kt_over_kn),
      param("restitution", &P::restitution),
      param("local_damping", &P::local_damping),
      param("drag", &P::drag),
      param("density", &P::density),
      param("phi0", &P::phi0),
      param("r_min", &P::r_min),
      param("r_max", &P::r_max),
      param("dt_fraction", &P::dt_fraction),
      param("skin", &P::skin),
      param("max_strain_per_step", &P::max_strain_per_step),
      param("inertial_number", &P::inertial_number),
      param("hold_target", &P::hold_target),
      param("hold_band", &P::hold_band),
      param("sigma_c_over_kn", &P::sigma_c_over_kn),
      param("ek_over_kn", &P::ek_over_kn),
      param("polish", &P::polish),
      param("polish_tolerance", &P::polish_tolerance),
      param("polish_at_ek_over_kn", &P::polish_at_ek_over_kn),
      param("confirm_crossings", &P::confirm_crossings),
      param("polish_attempts_at_rest", &P::polish_attempts_at_rest),
      param("polish_max_iterations", &P::polish_max_iterations),
  };
  return setters;
}

// The defaults of every compress option, as a dict (for the Python signature and docs).
py::dict compress_defaults() {
  const solver::Params p;
  py::dict d;
  d["protocol"] = solver::to_string(p.protocol);
  d["mu"] = p.mu;
  d["N"] = p.n_discs;
  d["seed"] = p.seed;
  d["max_steps"] = p.max_steps;
  d["strain_rate"] = p.strain_rate;
  d["kn"] = p.kn;
  d["kt_over_kn"] = p.kt_over_kn;
  d["restitution"] = p.restitution;
  d["local_damping"] = p.local_damping;
  d["drag"] = p.drag;
  d["density"] = p.density;
  d["phi0"] = p.phi0;
  d["r_min"] = p.r_min;
  d["r_max"] = p.r_max;
  d["dt_fraction"] = p.dt_fraction;
  d["skin"] = p.skin;
  d["max_strain_per_step"] = p.max_strain_per_step;
  d["inertial_number"] = p.inertial_number;
  d["hold_target"] = p.hold_target;
  d["hold_band"] = p.hold_band;
  d["sigma_c_over_kn"] = p.sigma_c_over_kn;
  d["ek_over_kn"] = p.ek_over_kn;
  d["polish"] = p.polish;
  d["polish_tolerance"] = p.polish_tolerance;
  d["polish_at_ek_over_kn"] = p.polish_at_ek_over_kn;
  d["confirm_crossings"] = p.confirm_crossings;
  d["polish_attempts_at_rest"] = p.polish_attempts_at_rest;
  d["polish_max_iterations"] = p.polish_max_iterations;
  d["rigidity"] = true;
  d["threads"] = 1;
  return d;
}

py::dict progress_record(const solver::Compression& run) {
  py::dict d;
  d["step"] = run.state().step;
  d["phase"] = solver::to_string(run.state().phase);
  d["phi"] = run.phi();
  d["driven_stress"] = run.driven_stress();
  d["pressure"] = run.pressure();
  d["ek_per_disc"] = run.ek_per_disc();
  d["ek_threshold"] = run.ek_threshold();
  d["mean_contacts"] = run.mean_contacts();
  d["polish_attempts"] = run.state().polish_attempts;
  return d;
}

// Runs compress's protocol. `options`: compress's options by name (see
// param_setters), plus protocol, rigidity and threads. The GIL is taken
// back every `check_every` steps to look for Ctrl-C (KeyboardInterrupt:
// the run is dropped) and, every progress_interval steps, to call
// progress(record).
io::Packing compress(const py::dict& options, const io::Packing* start, const py::object& progress,
                     long progress_interval) {
  solver::Params params;
  std::string protocol = solver::to_string(params.protocol);
  bool rigidity = true;
  int threads = 1;
  for (const auto& [key_handle, value] : options) {
    const std::string key = key_handle.cast<std::string>();
    if (key == "protocol") { protocol = value.cast<std::string>(); continue; }
    if (key == "rigidity") { rigidity = value.cast<bool>(); continue; }
    if (key == "threads") { threads = value.cast<int>(); continue; }
    const auto& setters = param_setters();
    const auto setter = std::find_if(setters.begin(), setters.end(), [&](const auto& s) { return key == s.first; });
    if (setter == setters.end()) throw py::type_error("compress() got an unknown option '" + key + "'");
    try {
      setter->second(params, value);
    } catch (const py::cast_error&) {
      throw py::type_error("compress(): option '" + key + "' cannot take " + py::repr(value).cast<std::string>());
    }
  }
  if (threads < 1) throw py::value_error("threads must be >= 1");
  if (progress_interval < 1) throw py::value_error("progress_interval must be >= 1");
  params.protocol = solver::protocol_from_string(protocol);
  solver::validate(params);
  const bool report = !progress.is_none();

  const int threads_before = omp_get_max_threads();
  omp_set_num_threads(threads);
  struct RestoreThreads {
    int threads;
    ~RestoreThreads() { omp_set_num_threads(threads); }
  } restore{threads_before};

  std::optional<solver::Compression> run;
  {
    py::gil_scoped_release release;
    if (start) run.emplace(params, solver::start_from_packing(*start));
    else run.emplace(params);
  }
  const auto t0 = std::chrono::steady_clock::now();
  constexpr long check_every = 100;
  bool running = true;
  while (running) {
    {
      py::gil_scoped_release release;
      for (long k = 0; k < check_every && running; ++k) {
        running = run->advance();
        if (report && running && run->state().step % progress_interval == 0) break;
      }
    }
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    if (report && running && run->state().step % progress_interval == 0) progress(progress_record(*run));
  }
  solver::RunRecord record;
  record.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  record.threads = threads;
  record.start = start ? (start->source.empty() ? "packing" : start->source) : "random";
  py::gil_scoped_release release;
  if (rigidity) {
    solver::RigidityOptions rigidity_options;
    rigidity_options.frictionless = run->params().mu == 0;
    record.rigidity = solver::analyse_rigidity(run->engine(), rigidity_options);
  }
  return solver::to_packing(*run, record);
}

// ---------------------------------------------------------------- stats

py::dict mean_dict(const stats::MeanWithError& m) {
  py::dict d;
  d["mean"] = m.mean;
  d["error"] = m.error;
  d["std_dev"] = m.std_dev;
  d["n"] = m.n;
  return d;
}

py::dict distribution_dict(const stats::DiscreteDistribution& q) {
  py::dict probability, error;
  for (const auto& [value, count] : q.counts) {
    probability[py::int_(value)] = q.probability(value);
    error[py::int_(value)] = q.probability_error(value);
  }
  py::dict d;
  d["probability"] = probability;
  d["error"] = error;
  d["total"] = q.total;
  d["mean"] = q.total > 0 ? q.mean() : NAN;
  return d;
}

py::object weibull_dict(const std::optional<stats::WeibullFit>& fit) {
  if (!fit) return py::none();
  py::dict d;
  d["lambda"] = fit->model.lambda;
  d["lambda_error"] = fit->lambda_error;
  d["m"] = fit->model.m;
  d["m_error"] = fit->m_error;
  d["covariance"] = fit->covariance;
  d["hmax"] = fit->model.hmax;
  d["log_likelihood"] = fit->log_likelihood;
  d["n"] = fit->n;
  d["ks_statistic"] = fit->ks_statistic;
  d["ks_p"] = fit->ks_p;
  return d;
}

py::dict correlation_dict(const stats::Correlation& c) {
  py::dict d;
  d["value"] = c.value;
  d["error"] = c.error;
  d["n"] = c.n;
  return d;
}

const char* note_kind_name(analysis::NoteKind kind) {
  using K = analysis::NoteKind;
  switch (kind) {
    case K::noncontractible_faces_left_out: return "noncontractible_faces_left_out";
    case K::open_cells_left_out: return "open_cells_left_out";
    case K::wall_cells_left_out: return "wall_cells_left_out";
    case K::wall_cells_kept: return "wall_cells_kept";
    case K::neighbour_class_skipped: return "neighbour_class_skipped";
    case K::self_neighbour_edges_left_out: return "self_neighbour_edges_left_out";
    case K::kgamma_zero_neighbours_left_out: return "kgamma_zero_neighbours_left_out";
    case K::kgamma_fit_failed: return "kgamma_fit_failed";
    case K::kgamma_estimator_failed: return "kgamma_estimator_failed";
    case K::undefined_h_left_out: return "undefined_h_left_out";
    case K::order_class_skipped: return "order_class_skipped";
    case K::hbar_slope_too_few_classes: return "hbar_slope_too_few_classes";
    case K::hbar_slope_fit_failed: return "hbar_slope_fit_failed";
    case K::weibull_zero_h_left_out: return "weibull_zero_h_left_out";
    case K::order_weibull_fit_failed: return "order_weibull_fit_failed";
    case K::collapse_weibull_too_few_cells: return "collapse_weibull_too_few_cells";
    case K::collapse_weibull_fit_failed: return "collapse_weibull_fit_failed";
  }
  return "";
}

py::dict system_dict(const analysis::SystemResult& s) {
  py::dict d;
  d["label"] = s.label;
  d["protocol"] = s.protocol;
  d["mu"] = s.mu ? py::cast(*s.mu) : py::none();
  d["folders"] = s.folders;
  d["n_cells"] = s.n_cells;
  d["z"] = mean_dict(s.z);
  d["stress_ratio"] = mean_dict(s.stress_ratio);
  d["order"] = distribution_dict(s.order);
  py::dict neighbour_order;
  for (const auto& [n, q] : s.neighbour_order) neighbour_order[py::int_(n)] = distribution_dict(q);
  d["neighbour_order"] = neighbour_order;
  if (s.kgamma) {
    py::dict k;
    k["k"] = s.kgamma->k;
    k["k_error"] = s.kgamma->k_error;
    k["log_likelihood"] = s.kgamma->log_likelihood;
    k["n"] = s.kgamma->n;
    d["kgamma"] = k;
  } else {
    d["kgamma"] = py::none();
  }
  py::list classes;
  for (const analysis::OrderClass& c : s.classes) {
    py::dict e;
    e["n"] = c.n;
    e["cells"] = c.cells;
    e["h"] = mean_dict(c.h);
    e["weibull"] = weibull_dict(c.weibull);
    py::dict angles;
    for (const auto& [key, a] : c.angles) {
      py::dict v;
      v["phi"] = correlation_dict(a.phi);
      v["axial"] = correlation_dict(a.axial);
      v["alignment"] = correlation_dict(a.alignment);
      angles[py::str(key)] = v;
    }
    e["angles"] = angles;
    classes.append(e);
  }
  d["classes"] = classes;
  if (s.hbar_slope) {
    py::dict f;
    f["slope"] = s.hbar_slope->slope;
    f["slope_error"] = s.hbar_slope->slope_error;
    f["intercept"] = s.hbar_slope->intercept;
    f["intercept_error"] = s.hbar_slope->intercept_error;
    f["chi2"] = s.hbar_slope->chi2;
    f["n"] = s.hbar_slope->n;
    f["bootstrap_error"] = s.hbar_slope_bootstrap_error;
    d["hbar_slope"] = f;
  } else {
    d["hbar_slope"] = py::none();
  }
  d["weibull"] = weibull_dict(s.weibull);
  if (s.rayleigh) {
    py::dict r;
    r["lnL_diff"] = s.rayleigh->lnL_diff;
    r["p"] = s.rayleigh->p;
    d["rayleigh"] = r;
  } else {
    d["rayleigh"] = py::none();
  }
  py::list hazard;
  for (const stats::HazardPoint& h : s.hazard) {
    py::dict e;
    e["lo"] = h.lo;
    e["hi"] = h.hi;
    e["rate"] = h.rate;
    e["error"] = h.error;
    e["events"] = h.events;
    e["at_risk"] = h.at_risk;
    hazard.append(e);
  }
  d["hazard"] = hazard;
  py::list notes;
  for (const analysis::Note& n : s.notes) {
    py::dict e;
    e["kind"] = note_kind_name(n.kind);
    e["order"] = n.order;
    e["count"] = n.count;
    e["reason"] = n.reason;
    notes.append(e);
  }
  d["notes"] = notes;
  d["chosen_shape"] = s.chosen_shape;
  d["chosen_stress"] = s.chosen_stress;
  return d;
}

// stresscorr's analysis of one system: the tables are its seeds, pooled.
py::dict system_statistics(const std::vector<const CellTablesHolder*>& tables, const std::vector<std::string>& names,
                           const std::string& label, std::size_t min_cells, std::size_t bins, std::size_t angle_bins,
                           std::size_t bootstrap, std::uint64_t seed, bool keep_wall_cells) {
  if (tables.empty()) throw py::value_error("stats: no tables given");
  if (min_cells < 3 || bootstrap < 2) throw py::value_error("min_cells must be >= 3 and bootstrap >= 2");
  analysis::Options options;
  options.min_cells = min_cells;
  options.bins = bins;
  options.angle_bins = angle_bins;
  options.bootstrap_resamples = bootstrap;
  options.seed = seed;
  analysis::SystemResult result;
  {
    py::gil_scoped_release release;
    std::vector<analysis::CellFolder> folders;
    folders.reserve(tables.size());
    for (std::size_t k = 0; k < tables.size(); ++k)
      folders.push_back(analysis::cell_folder_from_tables(tables[k]->tables, names[k], {keep_wall_cells}));
    analysis::System system;
    system.label = label;
    system.protocol = folders.front().protocol.value_or("");
    system.mu = folders.front().mu;
    for (const auto& folder : folders) system.folders.push_back(&folder);
    result = analysis::analyse_system(system, options);
  }
  return system_dict(result);
}

}  // namespace

PYBIND11_MODULE(_cellstress, m) {
  m.doc() = "C++ core of the cellstress package (use the package, not this module)";
  m.attr("version") = cellstress::version;
  m.attr("default_contact_columns") = io::default_contact_columns;

  static py::exception<io::InputError> input_error(m, "InputError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr failure) {
    try {
      if (failure) std::rethrow_exception(failure);
    } catch (const io::InputError& error) {
      input_error(error.what());
    }
  });

  py::class_<io::Packing>(m, "Packing")
      .def(py::init(&packing_from_arrays), py::arg("x"), py::arg("y"), py::arg("r"), py::arg("box"), py::kw_only(),
           py::arg("ids") = py::none(), py::arg("contacts") = py::none(), py::arg("images") = py::none(),
           py::arg("forces") = py::none(), py::arg("periodic") = std::make_pair(true, true),
           py::arg("walls") = std::vector<std::string>{}, py::arg("masses") = py::none(),
           py::arg("body_forces") = py::none(), py::arg("wall_contacts") = py::none(),
           py::arg("wall_forces") = py::none(), py::arg("metadata") = std::map<std::string, std::string>{},
           py::arg("name") = "arrays")
      .def("__len__", [](const io::Packing& p) { return p.discs.size(); })
      .def_property_readonly("box", [](const io::Packing& p) { return std::make_pair(p.box.lx(), p.box.ly()); })
      .def_property_readonly("tilt", [](const io::Packing& p) { return p.box.xy(); })
      .def_property_readonly("periodic", [](const io::Packing& p) { return std::make_pair(p.box.periodic_x(), p.box.periodic_y()); })
      .def_property_readonly("walls", [](const io::Packing& p) {
        std::vector<std::string> faces;
        for (const io::Wall& wall : p.walls) faces.push_back(io::face_name(wall.face));
        return faces;
      })
      .def_property_readonly("masses", [](py::object self) { return strided_view(self.cast<const io::Packing&>().discs, &io::Disc::mass, self); })
      .def_property_readonly("body_forces", [](py::object self) {
        const auto& b = self.cast<const io::Packing&>().body_forces;
        return pair_view<double>(b, b.empty() ? nullptr : &b.front().x, self);
      })
      .def_property_readonly("wall_contacts", [](py::object self) {
        const auto& c = self.cast<const io::Packing&>().wall_contacts;
        return pair_view<std::int64_t>(c, c.empty() ? nullptr : &c.front().disc, self);
      })
      .def_property_readonly("wall_forces", [](py::object self) {
        const auto& c = self.cast<const io::Packing&>().wall_contacts;
        return pair_view<double>(c, c.empty() ? nullptr : &c.front().fx, self);
      })
      .def_property_readonly("ids", [](py::object self) { return strided_view(self.cast<const io::Packing&>().discs, &io::Disc::id, self); })
      .def_property_readonly("x", [](py::object self) { return strided_view(self.cast<const io::Packing&>().discs, &io::Disc::x, self); })
      .def_property_readonly("y", [](py::object self) { return strided_view(self.cast<const io::Packing&>().discs, &io::Disc::y, self); })
      .def_property_readonly("r", [](py::object self) { return strided_view(self.cast<const io::Packing&>().discs, &io::Disc::r, self); })
      .def_property_readonly("vx", [](py::object self) { return strided_view(self.cast<const io::Packing&>().discs, &io::Disc::vx, self); })
      .def_property_readonly("vy", [](py::object self) { return strided_view(self.cast<const io::Packing&>().discs, &io::Disc::vy, self); })
      .def_property_readonly("omega", [](py::object self) { return strided_view(self.cast<const io::Packing&>().discs, &io::Disc::omega, self); })
      .def_property_readonly("contacts", [](py::object self) {
        // (i, j): size_t indices, below 2^63, read as int64.
        static_assert(sizeof(std::size_t) == sizeof(std::int64_t));
        const auto& c = self.cast<const io::Packing&>().contacts;
        return pair_view<std::int64_t>(c, c.empty() ? nullptr : &c.front().i, self);
      })
      .def_property_readonly("images", [](py::object self) {
        const auto& c = self.cast<const io::Packing&>().contacts;
        return pair_view<int>(c, c.empty() ? nullptr : &c.front().image.x, self);
      })
      .def_property_readonly("forces", [](py::object self) {
        const auto& c = self.cast<const io::Packing&>().contacts;
        return pair_view<double>(c, c.empty() ? nullptr : &c.front().fx, self);
      })
      .def_property_readonly("has_forces", [](const io::Packing& p) { return p.has_forces; })
      .def_property_readonly("source", [](const io::Packing& p) { return p.source; })
      .def_property_readonly("metadata", [](const io::Packing& p) {
        py::dict d;
        for (const auto& [key, value] : p.metadata) d[py::str(key)] = value;
        return d;
      })
      .def_property_readonly("notes", [](const io::Packing& p) { return p.notes; })
      .def("write", [](const io::Packing& p, const std::filesystem::path& path) {
        io::save_native_packing(p, path.string());
      }, py::arg("path"));

  m.def(
      "read_packing",
      [](const std::string& path, const std::optional<std::string>& contacts, const std::string& contact_columns,
         const std::string& force_on, const std::vector<std::string>& wall_fixes, const std::string& fixed_faces) {
        io::ReadOptions options;
        options.fixed_faces = pick<io::FixedFaces>("fixed_faces", fixed_faces,
                                                   {{"wall", io::FixedFaces::walls}, {"open", io::FixedFaces::open}});
        options.contacts_path = contacts.value_or("");
        options.wall_contact_fixes = wall_fixes;
        options.contact_columns = contact_columns;
        options.force_on = pick<io::ForceOn>("force_on", force_on, {{"i", io::ForceOn::i}, {"j", io::ForceOn::j}});
        py::gil_scoped_release release;
        return io::read_packing_file(path, options);
      },
      py::arg("path"), py::kw_only(), py::arg("contacts") = py::none(),
      py::arg("contact_columns") = io::default_contact_columns, py::arg("force_on") = "i",
      py::arg("wall_fixes") = std::vector<std::string>{}, py::arg("fixed_faces") = "wall");

  py::class_<CellTablesHolder>(m, "CellTables")
      .def("cell_columns", &cell_columns)
      .def("disc_columns", &disc_columns)
      .def("neighbour_columns", &neighbour_columns)
      .def("cell_discs", &cell_discs)
      .def("cell_kinds", &cell_kinds)
      .def("summary_json", [](const CellTablesHolder& h) { return io::cell_summary_text(h.tables.summary); });

  m.def("read_cell_tables", [](const std::string& folder) {
    py::gil_scoped_release release;
    return CellTablesHolder{io::read_cell_tables(folder)};
  }, py::arg("folder"));

  m.def("cellify", &cellify, py::arg("packing"), py::kw_only(), py::arg("kn") = py::none(),
        py::arg("contact_law") = py::none(), py::arg("gravity") = py::none(), py::arg("density") = py::none(),
        py::arg("accept_unbalanced") = false, py::arg("gap_tolerance") = py::none(), py::arg("rattler_threshold") = geometry::Options{}.rattler_threshold,
        py::arg("cell_stress") = "discs", py::arg("disc_weighting") = "distinct", py::arg("cell_shape") = "centres",
        py::arg("output") = py::none(), py::arg("svg") = py::none(), py::arg("svg_fill") = "order",
        py::arg("progress") = false);

  m.def("compress_defaults", &compress_defaults);
  m.def("compress", &compress, py::arg("options"), py::arg("start").none(true), py::arg("progress"),
        py::arg("progress_interval"));

  m.def("system_statistics", &system_statistics, py::arg("tables"), py::arg("names"), py::arg("label"),
        py::arg("min_cells"), py::arg("bins"), py::arg("angle_bins"), py::arg("bootstrap"), py::arg("seed"),
        py::arg("keep_wall_cells"));
}
