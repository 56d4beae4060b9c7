#include "cellstress/geometry/write_svg.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "cellstress/io/atomic_file.hpp"

namespace cellstress::geometry {
namespace {

// Colours for orders 3..10; larger orders take the last one.
constexpr std::array<const char*, 8> order_colours{"#4e79a7", "#f28e2b", "#59a14f", "#e15759",
                                                   "#b07aa1", "#edc948", "#76b7b2", "#9c755f"};
constexpr int first_order = 3;

const char* order_colour(std::size_t order) {
  const std::size_t k = order < first_order ? 0 : std::min(order - first_order, order_colours.size() - 1);
  return order_colours[k];
}

// Stress ratio h in [0, 1] on the viridis ramp (dark blue to yellow);
// cells without h (p <= 0) stay white.
std::string h_colour(double h) {
  if (std::isnan(h)) return "#ffffff";
  constexpr std::array<std::array<double, 3>, 5> stops{
      {{68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}}};
  const double u = std::clamp(h, 0.0, 1.0) * (stops.size() - 1);
  const std::size_t k = std::min<std::size_t>(stops.size() - 2, static_cast<std::size_t>(u));
  const double w = u - static_cast<double>(k);
  int rgb[3];
  for (int c = 0; c < 3; ++c) rgb[c] = static_cast<int>(std::lround(stops[k][c] + w * (stops[k + 1][c] - stops[k][c])));
  char text[8];
  std::snprintf(text, sizeof text, "#%02x%02x%02x", rgb[0], rgb[1], rgb[2]);
  return text;
}

// The translations at which a shape with this bounding box may show inside
// the box: the images whose fractional bounding box (Box::fractional of the
// corners) meets [0, lx] x [0, ly]; image 0 only along a bounded direction.
std::vector<Eigen::Vector2d> images_in_box(const io::Packing& p, Eigen::Vector2d lo, Eigen::Vector2d hi) {
  const mechanics::Box& box = p.box;
  double f_lo[2] = {INFINITY, INFINITY}, f_hi[2] = {-INFINITY, -INFINITY};
  for (const double x : {lo.x(), hi.x()})
    for (const double y : {lo.y(), hi.y()}) {
      const mechanics::Vector2 f = box.fractional({x, y});
      f_lo[0] = std::min(f_lo[0], f.x);
      f_hi[0] = std::max(f_hi[0], f.x);
      f_lo[1] = std::min(f_lo[1], f.y);
      f_hi[1] = std::max(f_hi[1], f.y);
    }
  const auto range = [](double f_min, double f_max, double length, bool periodic, int& first, int& last) {
    first = periodic ? static_cast<int>(std::ceil(-f_max / length)) : 0;
    last = periodic ? static_cast<int>(std::floor((length - f_min) / length)) : 0;
  };
  int x0, x1, y0, y1;
  range(f_lo[0], f_hi[0], box.lx(), box.periodic_x(), x0, x1);
  range(f_lo[1], f_hi[1], box.ly(), box.periodic_y(), y0, y1);
  std::vector<Eigen::Vector2d> shifts;
  for (int ix = x0; ix <= x1; ++ix)
    for (int iy = y0; iy <= y1; ++iy) {
      const mechanics::Vector2 t = box.translation(mechanics::Image{ix, iy});
      shifts.emplace_back(t.x, t.y);
    }
  return shifts;
}

// The box outline as SVG points: the parallelogram spanned by the box vectors.
std::string box_points(const mechanics::Box& box) {
  std::ostringstream points;
  points.precision(6);
  const mechanics::Vector2 a = box.translation({1, 0}), b = box.translation({0, 1}), ab = box.translation({1, 1});
  points << "0,0 " << a.x << ',' << a.y << ' ' << ab.x << ',' << ab.y << ' ' << b.x << ',' << b.y;
  return points.str();
}

void write_picture(std::ostream& out, const io::Packing& p, const CellDecomposition& d, SvgFill fill) {
  double mean_r = 0;
  for (const io::Disc& disc : p.discs) mean_r += disc.r;
  mean_r /= static_cast<double>(p.discs.size());
  const double stroke = 0.06 * mean_r;
  const mechanics::Box& box = p.box;
  // The legend keeps a readable size however many discs the box holds.
  // The parallelogram spans [x_left, x_left + extent_x] x [0, ly].
  const double x_left = std::min(0.0, box.xy()), extent_x = box.lx() + std::abs(box.xy());
  const double unit = std::max(mean_r, 0.025 * std::max(extent_x, box.ly()));
  const double margin = 2 * unit, size = 1.5 * unit, font = 1.2 * unit;
  const std::size_t legend_entries = fill == SvgFill::order ? order_colours.size() : 6;
  const double legend_width = 10 * unit;
  const double legend_height = 2 * margin + 4 * font + 1.4 * size * static_cast<double>(legend_entries);
  const double width = extent_x + 2 * margin + legend_width, height = std::max(box.ly() + 2 * margin, legend_height);
  const std::string outline = box_points(box);
  out.precision(6);
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 " << width << ' ' << height << "\" width=\""
      << std::min(2000.0, 800 * width / height) << "\" height=\"" << std::min(2000.0 * height / width, 800.0)
      << "\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      << "<defs><clipPath id=\"box\"><polygon points=\"" << outline << "\"/></clipPath></defs>\n"
      // y points up in the packing, down in SVG.
      << "<g transform=\"translate(" << margin - x_left << ' ' << margin + box.ly() << ") scale(1 -1)\">\n"
      << "<g clip-path=\"url(#box)\">\n";

  out << "<g stroke=\"none\" fill-opacity=\"0.75\">\n";
  std::vector<Eigen::Vector2d> polygon;
  for (std::size_t c = 0; c < d.measures.cells.size(); ++c) {
    const CellMeasures& cell = d.measures.cells[c];
    if (!cell.contractible) continue;
    polygon.clear();
    const mechanics::Vector2 frame = box.translation(cell.walk_frame);
    const Eigen::Vector2d to_box(-frame.x, -frame.y);
    Eigen::Vector2d lo = Eigen::Vector2d::Constant(INFINITY), hi = -lo;
    for (std::size_t w = d.faces.face_start[c]; w < d.faces.face_start[c + 1]; ++w) {
      const std::size_t g = d.embedding.source[d.faces.walk[w]];
      const mechanics::Vector2 t = box.translation(d.faces.source_image[d.faces.walk[w]]);
      const Eigen::Vector2d at = d.graph.is_wall_vertex(g) ? d.graph.wall_vertices[g - d.graph.n_discs]
                                                          : Eigen::Vector2d(p.discs[g].x, p.discs[g].y);
      const Eigen::Vector2d v = at + Eigen::Vector2d(t.x, t.y) + to_box;
      polygon.push_back(v);
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
    const std::string colour = fill == SvgFill::order ? order_colour(cell.order) : h_colour(chosen_measures(cell, d.options).stress.h);
    for (const Eigen::Vector2d& shift : images_in_box(p, lo, hi)) {
      out << "<polygon fill=\"" << colour << "\" points=\"";
      for (const Eigen::Vector2d& v : polygon) out << v.x() + shift.x() << ',' << v.y() + shift.y() << ' ';
      out << "\"/>\n";
    }
  }
  out << "</g>\n";

  out << "<g fill=\"none\" stroke=\"#333333\" stroke-width=\"" << stroke / 2 << "\">\n";
  for (std::size_t g = 0; g < p.discs.size(); ++g) {
    const io::Disc& disc = p.discs[g];
    const Eigen::Vector2d centre(disc.x, disc.y), reach = Eigen::Vector2d::Constant(disc.r);
    const char* colour = d.measures.discs[g].rattler ? " stroke=\"#aaaaaa\"" : "";
    for (const Eigen::Vector2d& shift : images_in_box(p, centre - reach, centre + reach))
      out << "<circle cx=\"" << disc.x + shift.x() << "\" cy=\"" << disc.y + shift.y() << "\" r=\"" << disc.r
          << '"' << colour << "/>\n";
  }
  out << "</g>\n";

  out << "<g stroke=\"black\" stroke-width=\"" << stroke << "\">\n";
  std::vector<char> in_backbone(d.network.edges.size(), 0);
  for (std::size_t k : d.backbone.edges) in_backbone[k] = 1;
  for (std::size_t k = 0; k < d.network.edges.size(); ++k) {
    const ContactEdge& e = d.network.edges[k];
    const Eigen::Vector2d a(p.discs[e.i].x, p.discs[e.i].y), b = a + e.branch;
    const char* colour = in_backbone[k] ? "" : " stroke=\"#aaaaaa\"";
    for (const Eigen::Vector2d& shift : images_in_box(p, a.cwiseMin(b), a.cwiseMax(b)))
      out << "<line x1=\"" << a.x() + shift.x() << "\" y1=\"" << a.y() + shift.y() << "\" x2=\"" << b.x() + shift.x()
          << "\" y2=\"" << b.y() + shift.y() << '"' << colour << "/>\n";
  }
  // Wall contacts and the wall segments between them.
  const std::vector<ContactEdge>& graph_edges = d.graph.edges(d.network);
  for (std::size_t k = d.graph.first_wall_edge; k < graph_edges.size(); ++k) {
    const ContactEdge& e = graph_edges[k];
    const Eigen::Vector2d a = d.graph.is_wall_vertex(e.i) ? d.graph.wall_vertices[e.i - d.graph.n_discs]
                                                          : Eigen::Vector2d(p.discs[e.i].x, p.discs[e.i].y);
    const Eigen::Vector2d b = a + e.branch;
    out << "<line x1=\"" << a.x() << "\" y1=\"" << a.y() << "\" x2=\"" << b.x() << "\" y2=\"" << b.y() << '"'
        << (d.graph.is_segment(k) ? " stroke=\"#1f5fbf\"" : "") << "/>\n";
  }
  out << "</g>\n</g>\n";
  out << "<polygon points=\"" << outline << "\" fill=\"none\" stroke=\"black\" stroke-width=\"" << stroke
      << "\"/>\n</g>\n";

  // Legend, in unflipped coordinates.
  const double x0 = margin * 1.5 + extent_x;
  double y = margin + font;
  out << "<g font-family=\"sans-serif\" font-size=\"" << font << "\">\n";
  out << "<text x=\"" << x0 << "\" y=\"" << y << "\">" << (fill == SvgFill::order ? "cell order n" : "stress ratio h")
      << "</text>\n";
  y += font;
  const auto entry = [&](const std::string& colour, const std::string& label) {
    out << "<rect x=\"" << x0 << "\" y=\"" << y << "\" width=\"" << size << "\" height=\"" << size << "\" fill=\""
        << colour << "\" fill-opacity=\"0.75\" stroke=\"#888888\" stroke-width=\"" << 0.05 * size << "\"/>\n"
        << "<text x=\"" << x0 + 1.5 * size << "\" y=\"" << y + 0.85 * size << "\">" << label << "</text>\n";
    y += 1.4 * size;
  };
  if (fill == SvgFill::order) {
    for (std::size_t k = 0; k < order_colours.size(); ++k)
      entry(order_colours[k], std::to_string(first_order + k) + (k + 1 == order_colours.size() ? "+" : ""));
  } else {
    for (double h : {0.0, 0.25, 0.5, 0.75, 1.0}) {
      char label[16];
      std::snprintf(label, sizeof label, "%.2f%s", h, h == 1.0 ? "+" : "");
      entry(h_colour(h), label);
    }
    entry(h_colour(NAN), "p &lt;= 0 (no h)");
  }
  out << "<text x=\"" << x0 << "\" y=\"" << y + font << "\">grey: rattlers</text>\n</g>\n</svg>\n";
}

}  // namespace

void write_svg(const io::Packing& packing, const CellDecomposition& decomposition, const std::string& path,
               SvgFill fill) {
  io::write_file_atomically(path, [&](std::ostream& out) { write_picture(out, packing, decomposition, fill); });
}

}  // namespace cellstress::geometry
