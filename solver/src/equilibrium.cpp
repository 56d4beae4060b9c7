#include "cellstress/solver/equilibrium.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include <SuiteSparseQR.hpp>

#include "cholmod_session.hpp"

namespace cellstress::solver {
namespace {

// A pair of the engine's list with at least one backbone disc.
struct StaticPair {
  std::size_t p;      // index in the engine's list
  PairView pair;      // at the start: its spring xi_0 and whether it was a contact
                      // (otherwise its spring stays 0)
};

// What a pair does at the current trial positions.
struct PairState {
  bool active = false;  // overlapping
  mechanics::PairGeometry geometry{};
  mechanics::StaticContactForce force;  // sliding: the trial spring force was beyond the limit
};

class StaticProblem {
 public:
  StaticProblem(const Engine& e, const std::vector<char>& member) : e_(e) {
    const std::size_t n = e.size();
    // Unknowns dx, dy, dtheta of the k-th backbone disc at 3k, 3k+1, 3k+2; -1: pinned.
    slot_.assign(n, -1);
    for (std::size_t i = 0; i < n; ++i)
      if (member[i]) slot_[i] = 3 * discs_++;
    unknowns_ = 3 * discs_;
    const std::vector<PairView> pairs = e.pairs();
    for (std::size_t p = 0; p < pairs.size(); ++p)
      if (slot_[pairs[p].i] >= 0 || slot_[pairs[p].j] >= 0) pairs_.push_back(StaticPair{p, pairs[p]});
    rbar_ = n ? std::accumulate(e.r().begin(), e.r().end(), 0.0) / static_cast<double>(n) : 1;
    states_.resize(pairs_.size());
  }

  std::size_t unknowns() const { return static_cast<std::size_t>(unknowns_); }
  std::size_t discs() const { return static_cast<std::size_t>(discs_); }
  double rbar() const { return rbar_; }

  // Contact forces at displacement q; the net force and torque of every
  // backbone disc into residual; returns the mean contact force.
  double evaluate(const std::vector<double>& q, std::vector<double>& residual) {
    residual.assign(unknowns(), 0);
    const LinearCoulombLaw& law = e_.settings().law;
    const std::vector<double>&x = e_.x(), &y = e_.y(), &r = e_.r();
    const mechanics::Box box = e_.box();
    double force_sum = 0;
    long count = 0;
    for (std::size_t c = 0; c < pairs_.size(); ++c) {
      const PairView& pair = pairs_[c].pair;
      PairState& s = states_[c];
      s = PairState{};
      const long si = slot_[pair.i], sj = slot_[pair.j];
      auto at = [&](long slot, int k) { return slot < 0 ? 0.0 : q[slot + k]; };
      const mechanics::Vector2 t = box.translation(pair.image);
      const double dx = x[pair.j] + at(sj, 0) + t.x - x[pair.i] - at(si, 0);
      const double dy = y[pair.j] + at(sj, 1) + t.y - y[pair.i] - at(si, 1);
      if (!mechanics::overlapping(dx, dy, r[pair.i], r[pair.j])) continue;
      s.active = true;
      const mechanics::PairGeometry& g = s.geometry = mechanics::pair_geometry(dx, dy, r[pair.i], r[pair.j]);
      if (pair.contact()) {
        // Trial spring: the tangential slip since the start, with the
        // starting tangent and lever arms (the same linear map of q in every
        // evaluation); beyond the Coulomb limit the contact slides and the
        // spring keeps the elongation of the limit force, as in the engine.
        const StartGeometry& g0 = start_geometry(c);
        const double slip = (at(si, 0) - at(sj, 0)) * g0.tx + (at(si, 1) - at(sj, 1)) * g0.ty + g0.ai * at(si, 2) +
                            g0.aj * at(sj, 2);
        s.force = law.static_force(g.overlap, pair.spring + slip);
      } else {
        s.force = law.static_force(g.overlap);
      }
      const mechanics::StaticContactForce& f = s.force;
      const double fx = -f.fn * g.nx + f.ft * g.tx, fy = -f.fn * g.ny + f.ft * g.ty;
      if (si >= 0) residual[si] += fx, residual[si + 1] += fy, residual[si + 2] += g.arm_i * f.ft;
      if (sj >= 0) residual[sj] -= fx, residual[sj + 1] -= fy, residual[sj + 2] += g.arm_j * f.ft;
      force_sum += std::hypot(f.fn, f.ft);
      ++count;
    }
    return count ? force_sum / static_cast<double>(count) : 0.0;
  }

  // K + shift diag(K) (states_ of the last evaluate) in triplets: the upper
  // triangle of the symmetric part, or (full) every entry including the
  // unsymmetric stiffness of sliding contacts, -s mu kn b w^T (their
  // tangential force follows the normal one).
  void stiffness(std::vector<SuiteSparse_long>& ri, std::vector<SuiteSparse_long>& ci, std::vector<double>& v,
                 double shift, bool full) const {
    const LinearCoulombLaw& law = e_.settings().law;
    std::vector<double> diag(unknowns(), 0);
    ri.clear(), ci.clear(), v.clear();
    for (std::size_t c = 0; c < pairs_.size(); ++c) {
      const PairView& pair = pairs_[c].pair;
      const PairState& s = states_[c];
      if (!s.active) continue;
      const long si = slot_[pair.i], sj = slot_[pair.j];
      const long slot[6] = {si, si + 1, si + 2, sj, sj + 1, sj + 2};
      const bool known[6] = {si >= 0, si >= 0, si >= 0, sj >= 0, sj >= 0, sj >= 0};
      const mechanics::StaticStiffness stiffness = law.static_stiffness(s.geometry, s.force, pair.contact(), full);
      for (int a = 0; a < 6; ++a) {
        if (!known[a]) continue;
        for (int c2 = 0; c2 < 6; ++c2) {
          if (!known[c2] || (!full && slot[a] > slot[c2])) continue;
          const double k = stiffness.entry(a, c2);
          if (k == 0) continue;
          ri.push_back(slot[a]);
          ci.push_back(slot[c2]);
          v.push_back(k);
          if (slot[a] == slot[c2]) diag[slot[a]] += k;
        }
      }
    }
    // Levenberg-Marquardt shift on the diagonal; a floor keeps a direction
    // that nothing stiffens (the rotation of a disc whose contacts all slide)
    // from making the matrix singular.
    const double floor = 1e-12 * law.kn;
    for (std::size_t k = 0; k < unknowns(); ++k) {
      ri.push_back(static_cast<SuiteSparse_long>(k));
      ci.push_back(static_cast<SuiteSparse_long>(k));
      v.push_back(shift * std::max(std::fabs(diag[k]), floor) + floor);
    }
  }

  long sliding_contacts() const {
    long count = 0;
    for (const PairState& s : states_) count += s.active && s.force.sliding != 0;
    return count;
  }
  long active_contacts() const {
    long count = 0;
    for (const PairState& s : states_) count += s.active;
    return count;
  }

  // Largest net force and torque over backbone discs, reduced.
  EquilibriumResidual reduce(const std::vector<double>& residual, double mean_force) const {
    EquilibriumResidual out;
    for (std::size_t k = 0; k < discs(); ++k) {
      out.force = std::max(out.force, std::hypot(residual[3 * k], residual[3 * k + 1]));
      out.torque = std::max(out.torque, std::fabs(residual[3 * k + 2]));
    }
    if (mean_force > 0) {
      out.force /= mean_force;
      out.torque /= mean_force * rbar_;
    }
    return out;
  }

  // Positions and springs (states_ of the last evaluate) into the engine, at rest.
  void write_back(Engine& e, const std::vector<double>& q) const {
    std::vector<double> x = e.x(), y = e.y(), springs = e.springs();
    for (std::size_t i = 0; i < e.size(); ++i) {
      if (slot_[i] < 0) continue;
      x[i] += q[slot_[i]];
      y[i] += q[slot_[i] + 1];
    }
    for (std::size_t c = 0; c < pairs_.size(); ++c)
      springs[pairs_[c].p] = states_[c].active ? states_[c].force.xi : 0.0;
    e.set_static_state(std::move(x), std::move(y), std::move(springs));
  }

 private:
  struct StartGeometry {
    double tx, ty, ai, aj;
  };
  const StartGeometry& start_geometry(std::size_t c) {
    if (start_.empty()) {
      start_.resize(pairs_.size());
      for (std::size_t k = 0; k < pairs_.size(); ++k) {
        const PairView& pair = pairs_[k].pair;
        const std::vector<double>& r = e_.r();
        const mechanics::Vector2 d = e_.branch(pair);
        const mechanics::PairGeometry g = mechanics::pair_geometry(d.x, d.y, r[pair.i], r[pair.j]);
        start_[k] = StartGeometry{g.tx, g.ty, g.arm_i, g.arm_j};
      }
    }
    return start_[c];
  }

  const Engine& e_;
  std::vector<long> slot_;
  long unknowns_ = 0, discs_ = 0;
  std::vector<StaticPair> pairs_;
  std::vector<PairState> states_;
  std::vector<StartGeometry> start_;
  double rbar_ = 1;
};

// Merit of a residual: squared norm, torques per mean radius.
double merit(const std::vector<double>& residual, double rbar) {
  double sum = 0;
  for (std::size_t k = 0; k < residual.size(); ++k) {
    const double v = k % 3 == 2 ? residual[k] / rbar : residual[k];
    sum += v * v;
  }
  return sum;
}

// Solves (K + shift D) dq = residual. Without sliding contacts K is
// symmetric: CHOLMOD, false when the shifted matrix is not positive
// definite. With them it is not: SuiteSparseQR's sparse QR solve.
bool solve_step(const StaticProblem& problem, double shift, const std::vector<double>& residual,
                std::vector<double>& step, CholmodSession& session) {
  cholmod_common* cc = session.get();
  std::vector<SuiteSparse_long> ri, ci;
  std::vector<double> v;
  const std::size_t n = problem.unknowns();
  if (problem.sliding_contacts() > 0) {
    problem.stiffness(ri, ci, v, shift, true);
    cholmod_sparse* a = sparse_from_triplets(n, n, ri, ci, v, 0, cc);
    cholmod_dense* b = cholmod_l_allocate_dense(n, 1, n, CHOLMOD_REAL, cc);
    std::copy(residual.begin(), residual.end(), static_cast<double*>(b->x));
    cholmod_dense* x = SuiteSparseQR<double>(SPQR_ORDERING_DEFAULT, SPQR_DEFAULT_TOL, a, b, cc);
    const bool solved = x != nullptr && cc->status == CHOLMOD_OK;
    if (solved) {
      const double* xs = static_cast<const double*>(x->x);
      step.assign(xs, xs + n);
    }
    cholmod_l_free_dense(&x, cc);
    cholmod_l_free_dense(&b, cc);
    cholmod_l_free_sparse(&a, cc);
    return solved;
  }
  problem.stiffness(ri, ci, v, shift, false);
  cholmod_sparse* a = sparse_from_triplets(n, n, ri, ci, v, 1, cc);
  cholmod_factor* l = cholmod_l_analyze(a, cc);
  cholmod_l_factorize(a, l, cc);
  const bool positive = cc->status == CHOLMOD_OK && l->minor == l->n;
  if (positive) {
    cholmod_dense* b = cholmod_l_allocate_dense(n, 1, n, CHOLMOD_REAL, cc);
    std::copy(residual.begin(), residual.end(), static_cast<double*>(b->x));
    cholmod_dense* x = cholmod_l_solve(CHOLMOD_A, l, b, cc);
    const double* xs = static_cast<const double*>(x->x);
    step.assign(xs, xs + n);
    cholmod_l_free_dense(&x, cc);
    cholmod_l_free_dense(&b, cc);
  }
  cholmod_l_free_factor(&l, cc);
  cholmod_l_free_sparse(&a, cc);
  return positive;
}

bool below(const EquilibriumResidual& r, double limit) { return r.force < limit && r.torque < limit; }

}  // namespace

NetForces net_forces_of_discs(const Engine& engine, const std::vector<char>& discs) {
  NetForces out;
  double force_sum = 0;
  for (const PairView& pair : engine.pairs()) {
    if (!pair.contact() || !(discs[pair.i] || discs[pair.j])) continue;
    force_sum += std::hypot(pair.force.fx, pair.force.fy);
    ++out.contacts;
  }
  if (out.contacts > 0) out.mean_contact_force = force_sum / static_cast<double>(out.contacts);
  for (std::size_t i = 0; i < engine.size(); ++i) {
    if (!discs[i]) continue;
    out.max_force = std::max(out.max_force, std::hypot(engine.fx()[i], engine.fy()[i]));
    out.max_torque = std::max(out.max_torque, std::fabs(engine.torque()[i]));
  }
  return out;
}

double round_off_floor(const Engine& engine, double mean_contact_force) {
  if (!(mean_contact_force > 0)) return 0;
  double largest = std::max(engine.lx(), engine.ly());
  for (std::size_t i = 0; i < engine.size(); ++i)
    largest = std::max({largest, std::fabs(engine.x()[i]), std::fabs(engine.y()[i])});
  const double ulp = std::nextafter(largest, std::numeric_limits<double>::infinity()) - largest;
  return 4 * engine.settings().law.kn * ulp / mean_contact_force;
}

namespace {

// engine_residual on a backbone already found.
EquilibriumResidual residual_on(const Engine& engine, const mechanics::Backbone& backbone) {
  const NetForces net = net_forces_of_discs(engine, backbone.member);
  EquilibriumResidual out{net.max_force, net.max_torque};
  if (net.contacts > 0) {
    const double rbar = std::accumulate(engine.r().begin(), engine.r().end(), 0.0) / static_cast<double>(engine.size());
    out.force /= net.mean_contact_force;
    out.torque /= net.mean_contact_force * rbar;
  }
  return out;
}

}  // namespace

EquilibriumResidual engine_residual(const Engine& engine, int min_contacts) {
  return residual_on(engine, mechanics::find_backbone(engine.size(), engine.contacts(), min_contacts));
}

namespace {

// Newton iterations on one static problem from q = 0 (the iteration of the
// header comment). In: `residual` and `mean_force` of q = 0. Out: q, its
// residual and mean force, `report.iterations` raised by the accepted
// steps, `report.message` set on failure; true when the residual is below
// `limit`.
bool newton_iterations(StaticProblem& problem, double limit, int max_iterations, std::vector<double>& q,
                       std::vector<double>& residual, double& mean_force, PolishReport& report,
                       CholmodSession& session) {
  std::vector<double> trial_q, trial_residual, step;
  double current = merit(residual, problem.rbar());
  double shift = 1e-10;
  constexpr double max_shift = 1e6;
  // Contacts at the Coulomb limit switch between sticking and sliding in the
  // first iterates (hundreds of them at mu = 0.01), each switch changing the
  // Jacobian: progress is slow until the sliding set settles, then quadratic
  // (aniso mu = 0.01, N = 300: the merit fell by about 3 per ten iterations
  // for the first 12, then to the tolerance in 10). A state whose merit has
  // not halved in the last `stall_window` iterations is not near an
  // equilibrium.
  constexpr int stall_window = 10;
  std::vector<double> merits{current};
  int iterations = 0;
  while (iterations < max_iterations) {
    if (below(problem.reduce(residual, mean_force), limit)) return true;
    if (!solve_step(problem, shift, residual, step, session)) {
      shift *= 100;
      if (shift > max_shift) break;
      continue;
    }
    // Halving line search on the residual.
    bool accepted = false;
    for (double alpha = 1; alpha >= 1.0 / 64; alpha /= 2) {
      trial_q = q;
      for (std::size_t k = 0; k < q.size(); ++k) trial_q[k] += alpha * step[k];
      const double trial_mean = problem.evaluate(trial_q, trial_residual);
      const double trial = merit(trial_residual, problem.rbar());
      if (trial < current) {
        q.swap(trial_q);
        residual.swap(trial_residual);
        mean_force = trial_mean;
        current = trial;
        accepted = true;
        if (alpha == 1) shift = std::max(1e-14, shift / 10);
        break;
      }
    }
    if (accepted) {
      ++iterations;
      ++report.iterations;
      merits.push_back(current);
      const bool stalled = iterations >= stall_window && current > 0.5 * merits[merits.size() - 1 - stall_window];
      if (stalled && !below(problem.reduce(residual, mean_force), limit)) {
        report.message = "not near an equilibrium";
        return false;
      }
      continue;
    }
    // No descent along this step: the model is too far from the true
    // Jacobian at this shift. (The states of the contacts back to q's.)
    problem.evaluate(q, residual);
    shift *= 100;
    if (shift > max_shift) break;
  }
  if (below(problem.reduce(residual, mean_force), limit)) return true;
  report.message = iterations >= max_iterations ? "iteration limit" : "no descent";
  return false;
}

// The ids of the backbone's discs, sorted (the engine may re-sort its discs).
std::vector<std::int64_t> member_ids(const Engine& engine, const mechanics::Backbone& backbone) {
  std::vector<std::int64_t> ids;
  for (std::size_t i = 0; i < engine.size(); ++i)
    if (backbone.member[i]) ids.push_back(engine.id()[i]);
  std::sort(ids.begin(), ids.end());
  return ids;
}

}  // namespace

PolishReport polish_equilibrium(Engine& engine, const PolishOptions& options) {
  PolishReport report;
  mechanics::Backbone backbone = mechanics::find_backbone(engine.size(), engine.contacts(), options.min_contacts);
  report.backbone = static_cast<long>(backbone.n_discs);
  if (backbone.n_discs == 0) {
    report.message = "no backbone";
    return report;
  }
  const Engine saved = engine;
  CholmodSession session;
  const LinearCoulombLaw law = engine.settings().law;
  double limit = 0;
  // Rounds: a pinned rattler that the polished backbone comes to touch joins
  // the backbone with the force it was pinned under (at N = 50,000, five
  // rattlers gained a second contact and kept 1.6e-4 of the mean force);
  // the next round frees it. Each round starts from the last one's state.
  constexpr int max_rounds = 4;
  for (int round = 0; round < max_rounds; ++round) {
    StaticProblem problem(engine, backbone.member);
    const std::vector<std::int64_t> ids = member_ids(engine, backbone);
    std::vector<double> q(problem.unknowns(), 0), residual;
    double mean_force = problem.evaluate(q, residual);
    if (round == 0) {
      report.before = problem.reduce(residual, mean_force);
      report.floor = round_off_floor(engine, mean_force);
      limit = std::max(options.tolerance, report.floor);
      if (report.before.force > options.skip_above) {
        report.after = report.before;
        report.sliding = problem.sliding_contacts();
        report.contacts = problem.active_contacts();
        report.message = "residual grew since the last try";
        return report;
      }
    }
    const bool done =
        newton_iterations(problem, limit, options.max_iterations, q, residual, mean_force, report, session);
    problem.evaluate(q, residual);  // states_ for q
    report.sliding = problem.sliding_contacts();
    report.contacts = problem.active_contacts();
    if (!done) {
      report.after = problem.reduce(residual, mean_force);
      break;
    }
    problem.write_back(engine, q);
    // The engine's own forces are the judge, on the backbone of the polished state.
    mechanics::Backbone polished = mechanics::find_backbone(engine.size(), engine.contacts(), options.min_contacts);
    report.after = residual_on(engine, polished);
    bool coulomb = true;
    for (const PairView& pair : engine.pairs())
      coulomb = coulomb && std::fabs(law.kt * pair.spring) <= law.mu * pair.fn * (1 + 1e-12);
    report.converged = below(report.after, limit) && coulomb;
    if (report.converged || !coulomb) {
      if (!coulomb) report.message = "Coulomb violated";
      break;
    }
    if (member_ids(engine, polished) == ids) {
      report.message = "the engine's forces disagree with the static model";
      break;
    }
    backbone = std::move(polished);
    report.backbone = static_cast<long>(backbone.n_discs);
    report.message = "the backbone kept changing";
  }
  if (report.converged) {
    report.message.clear();
  } else {
    engine = saved;
  }
  return report;
}

}  // namespace cellstress::solver
