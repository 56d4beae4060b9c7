#include "cellstress/solver/rigidity.hpp"

#include <SuiteSparseQR.hpp>
#include <algorithm>
#include <cmath>
#include <numeric>

#include "cholmod_session.hpp"

namespace cellstress::solver {

RigidityReport analyse_rigidity(const Engine& engine, const RigidityOptions& options) {
  RigidityReport report;
  const mechanics::Backbone backbone = mechanics::find_backbone(engine.size(), engine.contacts(), options.min_contacts);
  const std::size_t n = engine.size();
  report.discs = static_cast<long>(backbone.n_discs);
  report.rattlers = static_cast<long>(n - backbone.n_discs);
  const int per_disc = options.frictionless ? 2 : 3;
  std::vector<long> row_of(n, -1);
  long discs = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (backbone.member[i]) row_of[i] = per_disc * discs++;
  report.dof = per_disc * discs;
  report.trivial_modes = discs > 0 ? 2 : 0;
  const std::vector<double>& radius = engine.r();
  const double rbar = n ? std::accumulate(radius.begin(), radius.end(), 0.0) / static_cast<double>(n) : 1;
  const double mu = engine.settings().law.mu;

  std::vector<SuiteSparse_long> ri, ci;
  std::vector<double> v;
  long column = 0;
  // Entry of the current column: force (fx, fy) on disc i and torque t.
  auto add = [&](std::size_t i, double fx, double fy, double t) {
    const long r0 = row_of[i];
    const double entries[3] = {fx, fy, t / rbar};
    for (int k = 0; k < per_disc; ++k) {
      if (entries[k] == 0) continue;
      ri.push_back(r0 + k);
      ci.push_back(column);
      v.push_back(entries[k]);
    }
  };
  for (const PairView& pair : engine.pairs()) {
    const std::size_t i = pair.i, j = pair.j;
    if (!pair.contact() || !backbone.member[i] || !backbone.member[j]) continue;
    ++report.contacts;
    const mechanics::Vector2 d = engine.branch(pair);
    const mechanics::PairGeometry g = mechanics::pair_geometry(d.x, d.y, radius[i], radius[j]);
    const double nx = g.nx, ny = g.ny, tx = g.tx, ty = g.ty, ai = g.arm_i, aj = g.arm_j;
    if (options.frictionless) {
      add(i, -nx, -ny, 0), add(j, nx, ny, 0);
      ++column;
      continue;
    }
    const double ft = pair.force.fx * tx + pair.force.fy * ty;
    if (std::fabs(ft) >= mu * pair.fn * (1 - 1e-9)) {
      // Sliding: one unknown fn, force fn (-n + s mu t) on i.
      ++report.sliding;
      const double s = ft > 0 ? mu : -mu;
      const double fx = -nx + s * tx, fy = -ny + s * ty, norm = std::hypot(fx, fy);
      add(i, fx / norm, fy / norm, ai * s / norm), add(j, -fx / norm, -fy / norm, aj * s / norm);
      ++column;
      continue;
    }
    add(i, -nx, -ny, 0), add(j, nx, ny, 0);
    ++column;
    add(i, tx, ty, ai), add(j, -tx, -ty, aj);
    ++column;
  }
  report.constraints = column;

  if (report.dof > 0 && report.constraints > 0) {
    CholmodSession session;
    cholmod_common* cc = session.get();
    // The QR is of A^T: its column pivoting (Heath's rank detection) then
    // sees the dependencies among the balance equations (the global
    // translations, floppy modes), which a QR of the wide A would miss.
    // Duplicates (a disc touching its own image) are summed by the conversion.
    cholmod_sparse* a = sparse_from_triplets(report.constraints, report.dof, ci, ri, v, 0, cc);
    cholmod_sparse* r = nullptr;
    SuiteSparse_long* e = nullptr;
    const double tol = options.tolerance >= 0 ? options.tolerance : SPQR_DEFAULT_TOL;
    report.rank = SuiteSparseQR<double>(SPQR_ORDERING_DEFAULT, tol, 0, a, &r, &e, cc);
    report.tolerance_used = cc->SPQR_tol_used;
    cholmod_l_free_sparse(&r, cc);
    if (e) cholmod_l_free(report.dof, sizeof(SuiteSparse_long), e, cc);
    cholmod_l_free_sparse(&a, cc);
  }
  report.self_stress = report.constraints - report.rank;
  report.floppy_modes = report.dof - report.rank - report.trivial_modes;
  report.isostatic = report.discs > 0 && report.floppy_modes == 0 && report.self_stress == 1;
  return report;
}

}  // namespace cellstress::solver
