#include "lattices.hpp"

#include <algorithm>
#include <cmath>
#include <random>

namespace cellstress::testing {
namespace {

// A packing of positions only whose overlaps carry the force kn * delta with
// kn = 1, as the hand-made files of data/handmade state it.
io::Packing unit_stiffness_packing() {
  io::Packing p;
  p.metadata.emplace_back("kn", "1");
  return p;
}

void add_disc(io::Packing& p, double x, double y, double r) {
  io::Disc d;
  d.id = static_cast<std::int64_t>(p.discs.size());
  d.x = x - p.box.lx() * std::floor(x / p.box.lx());
  d.y = y - p.box.ly() * std::floor(y / p.box.ly());
  if (d.x >= p.box.lx()) d.x = 0;
  if (d.y >= p.box.ly()) d.y = 0;
  d.r = r;
  p.discs.push_back(d);
}

}  // namespace

io::Packing hexagonal_lattice(int nx, int ny, double a, double r, double shift_x, double shift_y) {
  io::Packing p = unit_stiffness_packing();
  const double row = a * std::sqrt(3.0) / 2;
  p.box = mechanics::Box(nx * a, ny * row);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) add_disc(p, (i + 0.5 * (j % 2)) * a + shift_x, j * row + shift_y, r);
  return p;
}

io::Packing square_lattice(int nx, int ny, double a, double r) {
  io::Packing p = unit_stiffness_packing();
  p.box = mechanics::Box(nx * a, ny * a);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) add_disc(p, i * a, j * a, r);
  return p;
}

io::Packing centred_rectangular_lattice(int nx, int ny, double b, double c, double r) {
  io::Packing p = unit_stiffness_packing();
  p.box = mechanics::Box(nx * b, ny * c);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) add_disc(p, (i + 0.5 * (j % 2)) * b, j * c, r);
  return p;
}

io::Packing square_triangle_tiling(int nx, int periods, double a, double r) {
  io::Packing p = unit_stiffness_packing();
  const double h = a * std::sqrt(3.0) / 2;
  p.box = mechanics::Box(nx * a, periods * (2 * a + 2 * h));
  for (int k = 0; k < periods; ++k) {
    const double y0 = k * (2 * a + 2 * h);
    const double rows[4] = {y0, y0 + a, y0 + a + h, y0 + 2 * a + h};
    const double shifts[4] = {0, 0, 0.5, 0.5};
    for (int row = 0; row < 4; ++row)
      for (int i = 0; i < nx; ++i) add_disc(p, (i + shifts[row]) * a, rows[row], r);
  }
  return p;
}

io::Packing jittered_packing(int nx, int ny, double jitter, double r_min, double r_max, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> offset(-jitter, jitter), radius(r_min, r_max);
  io::Packing p = unit_stiffness_packing();
  const double row = std::sqrt(3.0) / 2;
  p.box = mechanics::Box(nx, ny * row);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const double dx = offset(rng), dy = offset(rng);
      add_disc(p, i + 0.5 * (j % 2) + dx, j * row + dy, radius(rng));
    }
  return p;
}

namespace {

void add_wrapped_disc(io::Packing& p, double x, double y, double r) {
  io::Disc d;
  d.id = static_cast<std::int64_t>(p.discs.size());
  const mechanics::WrappedPoint at = p.box.wrap(x, y);
  d.x = at.position.x;
  d.y = at.position.y;
  d.r = r;
  p.discs.push_back(d);
}

}  // namespace

io::Packing tilted_hexagonal_lattice(int nx, int ny, double a, double r) {
  io::Packing p = unit_stiffness_packing();
  const double row = a * std::sqrt(3.0) / 2, xy = ny * a / 2;
  p.box = mechanics::Box(nx * a, ny * row, xy, true, true);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) add_wrapped_disc(p, i * a + j * (xy / ny), j * row, r);
  return p;
}

io::Packing tilted_jittered_packing(int nx, int ny, double xy, double jitter, double r_min, double r_max,
                                    std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> offset(-jitter, jitter), radius(r_min, r_max);
  io::Packing p = unit_stiffness_packing();
  const double row = std::sqrt(3.0) / 2;
  p.box = mechanics::Box(nx, ny * row, xy, true, true);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const double dx = offset(rng), dy = offset(rng);
      add_wrapped_disc(p, i + j * (xy / ny) + dx, j * row + dy, radius(rng));
    }
  return p;
}

io::Packing in_box(const io::Packing& packing, const mechanics::Box& box) {
  io::Packing p = packing;
  p.box = box;
  for (io::Disc& d : p.discs) {
    const mechanics::WrappedPoint at = box.wrap(d.x, d.y);
    d.x = at.position.x;
    d.y = at.position.y;
  }
  return p;
}

io::Packing remove_discs(const io::Packing& packing, std::vector<std::size_t> indices) {
  std::sort(indices.begin(), indices.end());
  io::Packing p = packing;
  p.discs.clear();
  for (std::size_t k = 0; k < packing.discs.size(); ++k)
    if (!std::binary_search(indices.begin(), indices.end(), k)) p.discs.push_back(packing.discs[k]);
  return p;
}

}  // namespace cellstress::testing
