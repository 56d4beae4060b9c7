#pragma once
// Hand-made engine states for the equilibrium and rigidity tests: a
// compressed triangular (hexagonal) lattice, a square lattice and a lone
// pair, all of unit discs in a periodic box, at rest.

#include <cmath>
#include <numeric>
#include <vector>

#include "cellstress/solver/engine.hpp"

namespace lattices {

inline cellstress::solver::EngineSettings settings(double mu, double kt_over_kn = 2.0 / 7) {
  cellstress::solver::EngineSettings s;
  s.law.kn = 1e7;
  s.law.kt = kt_over_kn * 1e7;
  s.law.mu = mu;
  s.dt = 0.04 * cellstress::solver::contact_time(1e7, 1.0, 1.0);
  return s;
}

inline cellstress::solver::Engine make(const cellstress::solver::EngineSettings& s, double lx, double ly,
                                       std::vector<double> x, std::vector<double> y) {
  std::vector<double> r(x.size(), 1.0);
  std::vector<std::int64_t> id(x.size());
  std::iota(id.begin(), id.end(), 1);
  cellstress::solver::Engine e;
  e.init(s, lx, ly, std::move(x), std::move(y), std::move(r), std::move(id));
  return e;
}

// nx by ny discs (ny even) at spacing 2 - overlap: six contacts each.
inline cellstress::solver::Engine triangular(const cellstress::solver::EngineSettings& s, int nx, int ny,
                                             double overlap) {
  const double d = 2 - overlap, h = d * std::sqrt(3.0) / 2;
  std::vector<double> x, y;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) x.push_back((i + 0.5 * (j % 2) + 0.25) * d), y.push_back((j + 0.5) * h);
  return make(s, nx * d, ny * h, x, y);
}

// nx by ny discs at spacing 2 - overlap: four contacts each.
inline cellstress::solver::Engine square(const cellstress::solver::EngineSettings& s, int nx, int ny,
                                         double overlap) {
  const double d = 2 - overlap;
  std::vector<double> x, y;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) x.push_back((i + 0.5) * d), y.push_back((j + 0.5) * d);
  return make(s, nx * d, ny * d, x, y);
}

// Two overlapping discs in a box too large for any other contact.
inline cellstress::solver::Engine lone_pair(const cellstress::solver::EngineSettings& s, double overlap) {
  const double d = 2 - overlap, angle = 0.3;
  return make(s, 20, 20, {9.0, 9.0 + d * std::cos(angle)}, {10.0, 10.0 + d * std::sin(angle)});
}

}  // namespace lattices
