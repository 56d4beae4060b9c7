#include "cellstress/solver/packing_adapter.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numeric>
#include <stdexcept>

#include "cellstress/io/input_error.hpp"
#include "cellstress/version.hpp"

namespace cellstress::solver {
namespace {

std::string text(double v) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

}  // namespace

std::vector<std::pair<std::string, std::string>> parameter_records(const Params& p) {
  return {
      {"protocol", to_string(p.protocol)},
      {"mu", text(p.mu)},
      {"N", std::to_string(p.n_discs)},
      {"seed", std::to_string(p.seed)},
      {"kn", text(p.kn)},
      {"kt-over-kn", text(p.kt_over_kn)},
      {"restitution", text(p.restitution)},
      {"local-damping", text(p.local_damping)},
      {"drag", text(p.drag)},
      {"density", text(p.density)},
      {"phi0", text(p.phi0)},
      {"r-min", text(p.r_min)},
      {"r-max", text(p.r_max)},
      {"dt-fraction", text(p.dt_fraction)},
      {"skin", text(p.skin)},
      {"strain-rate", text(p.strain_rate)},
      {"max-strain-per-step", text(p.max_strain_per_step)},
      {"inertial-number", text(p.inertial_number)},
      {"hold-target", text(p.hold_target)},
      {"hold-band", text(p.hold_band)},
      {"sigma-c-over-kn", text(p.sigma_c_over_kn)},
      {"ek-over-kn", text(p.ek_over_kn)},
      {"polish", p.polish ? "on" : "off"},
      {"polish-tolerance", text(p.polish_tolerance)},
      {"polish-at-ek-over-kn", text(p.polish_at_ek_over_kn)},
      {"confirm-crossings", text(p.confirm_crossings)},
      {"polish-attempts-at-rest", std::to_string(p.polish_attempts_at_rest)},
      {"polish-max-iterations", std::to_string(p.polish_max_iterations)},
  };
}

io::Packing to_packing(const Compression& run, const RunRecord& record) {
  const Engine& e = run.engine();
  const std::size_t n = e.size();
  io::Packing packing;
  packing.box = e.box();
  packing.has_velocities = true;
  packing.has_forces = true;

  // Output in id order; wrapped positions and the box lengths each disc moved by.
  std::vector<std::size_t> by_id(n);
  std::iota(by_id.begin(), by_id.end(), 0);
  std::sort(by_id.begin(), by_id.end(), [&](std::size_t a, std::size_t b) { return e.id()[a] < e.id()[b]; });
  std::vector<std::size_t> out_index(n);
  std::vector<mechanics::Image> came_from(n);
  const mechanics::Box box = e.box();
  packing.discs.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = by_id[k];
    out_index[i] = k;
    io::Disc& d = packing.discs[k];
    d.id = e.id()[i];
    const mechanics::WrappedPoint wrapped = box.wrap(e.x()[i], e.y()[i]);
    d.x = wrapped.position.x;
    d.y = wrapped.position.y;
    came_from[i] = wrapped.image;
    d.r = e.r()[i];
    d.vx = e.vx()[i];
    d.vy = e.vy()[i];
    d.omega = e.omega()[i];
  }
  for (const PairView& pair : e.pairs()) {
    if (!pair.contact()) continue;
    const std::size_t i = pair.i, j = pair.j;
    const mechanics::Vector2 branch = e.branch(pair);
    const mechanics::PairGeometry g = mechanics::pair_geometry(branch.x, branch.y, e.r()[i], e.r()[j]);
    io::Contact c;
    c.i = out_index[i];
    c.j = out_index[j];
    c.image = pair.image + came_from[j] - came_from[i];
    c.fx = pair.force.fx;
    c.fy = pair.force.fy;
    c.has_point = true;
    const io::Disc& di = packing.discs[c.i];
    c.px = di.x + g.contact_x;
    c.py = di.y + g.contact_y;
    packing.contacts.push_back(c);
  }

  // Distance from static equilibrium: the largest net force and torque on
  // any disc, relative to the mean force of all contacts.
  const NetForces net = net_forces_of_discs(e, std::vector<char>(n, 1));
  const double mean_force = net.mean_contact_force, max_force = net.max_force, max_torque = net.max_torque;

  const CompressionState& s = run.state();
  packing.metadata = parameter_records(run.params());
  auto meta = [&](const std::string& key, const std::string& value) { packing.metadata.emplace_back(key, value); };
  meta("program", std::string("cellstress-compress ") + cellstress::version);
  meta("start", record.start);
  meta("threads", std::to_string(record.threads));
  meta("kt", text(run.params().kt()));
  meta("damping-ratio", text(run.engine().settings().law.zeta));
  meta("drag-rate", text(run.engine().settings().drag_rate));
  meta("dt", text(run.dt()));
  meta("final-phi", text(run.phi()));
  meta("Sigma-xx", text(e.totals().sxx));
  meta("Sigma-yy", text(e.totals().syy));
  meta("Sigma-xy", text(0.5 * (e.totals().sxy + e.totals().syx)));
  meta("Sigma-over-kn-driven", text(run.driven_stress() / run.params().kn));
  meta("steps", std::to_string(s.step));
  meta("wall-seconds", text(record.wall_seconds));
  meta("stop-reason", to_string(s.stop_reason));
  meta("phase", to_string(s.phase));
  meta("ek-per-disc-over-kn", text(run.ek_per_disc() / run.params().kn));
  meta("ek-over-elastic", text(run.ek_to_elastic()));
  meta("inertial-number-at-load-end", text(s.inertial_at_load_end));
  meta("max-net-force-over-mean-contact-force", text(mean_force > 0 ? max_force / mean_force : 0.0));
  meta("max-net-torque-over-mean-contact-force", text(mean_force > 0 ? max_torque / mean_force : 0.0));
  if (s.polish_attempts > 0) {
    const PolishReport& polish = s.last_polish;
    meta("polish-attempts", std::to_string(s.polish_attempts));
    meta("failed-confirmations", std::to_string(s.failed_confirmations));
    meta("polish-converged", polish.converged ? "yes" : "no");
    meta("polish-iterations", std::to_string(polish.iterations));
    meta("residual-force-before", text(polish.before.force));
    meta("residual-torque-before", text(polish.before.torque));
    meta("residual-force-after", text(polish.after.force));
    meta("residual-torque-after", text(polish.after.torque));
    meta("residual-round-off-floor", text(polish.floor));
    meta("sliding-contacts", std::to_string(polish.sliding));
  }
  if (record.rigidity) {
    const RigidityReport& rigidity = *record.rigidity;
    meta("rigidity-backbone-discs", std::to_string(rigidity.discs));
    meta("rigidity-rattlers", std::to_string(rigidity.rattlers));
    meta("rigidity-contacts", std::to_string(rigidity.contacts));
    meta("rigidity-sliding-contacts", std::to_string(rigidity.sliding));
    meta("rigidity-dof", std::to_string(rigidity.dof));
    meta("rigidity-constraints", std::to_string(rigidity.constraints));
    meta("rigidity-rank", std::to_string(rigidity.rank));
    meta("rigidity-rank-tolerance", text(rigidity.tolerance_used));
    meta("floppy-modes", std::to_string(rigidity.floppy_modes));
    meta("self-stress-states", std::to_string(rigidity.self_stress));
    meta("isostatic", rigidity.isostatic ? "yes" : "no");
  }
  return packing;
}

StartDiscs start_from_packing(const io::Packing& packing) {
  // The engine's box is the doubly periodic rectangle.
  if (!packing.box.fully_periodic() || packing.box.tilted())
    throw io::InputError(packing.source,
                         "compress starts only from a packing in a rectangular box periodic in x and y; this one is " +
                             std::string(packing.box.tilted() ? "tilted" : "bounded"));
  StartDiscs start;
  start.lx = packing.box.lx();
  start.ly = packing.box.ly();
  for (const io::Disc& d : packing.discs) {
    start.x.push_back(d.x);
    start.y.push_back(d.y);
    start.r.push_back(d.r);
    start.id.push_back(d.id);
    if (packing.has_velocities) {
      start.vx.push_back(d.vx);
      start.vy.push_back(d.vy);
      start.omega.push_back(d.omega);
    }
  }
  return start;
}

std::vector<double> springs_from_contact_forces(const Engine& engine, const io::Packing& packing,
                                                std::size_t* matched) {
  std::vector<double> springs(engine.pair_count(), 0.0);
  if (matched) *matched = 0;
  if (!packing.has_forces || !(engine.settings().law.kt > 0)) return springs;
  // The listed contacts by their discs' ids, with the force on the first
  // disc and the branch vector from it.
  struct Listed {
    std::int64_t id_i, id_j;
    mechanics::Vector2 branch, force;
  };
  std::multimap<std::pair<std::int64_t, std::int64_t>, Listed> listed;
  for (const io::Contact& c : packing.contacts) {
    const io::Disc &a = packing.discs[c.i], &b = packing.discs[c.j];
    const mechanics::Vector2 shift = packing.box.translation(c.image);
    const Listed entry{a.id, b.id, {b.x + shift.x - a.x, b.y + shift.y - a.y}, {c.fx, c.fy}};
    listed.emplace(std::minmax(a.id, b.id), entry);
  }
  constexpr double same_branch = 1e-6;
  const std::vector<PairView> pairs = engine.pairs();
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    const PairView& pair = pairs[p];
    if (!pair.contact()) continue;
    const std::int64_t id_i = engine.id()[pair.i], id_j = engine.id()[pair.j];
    const mechanics::Vector2 d = engine.branch(pair);
    const auto [first, last] = listed.equal_range(std::minmax(id_i, id_j));
    for (auto it = first; it != last; ++it) {
      const Listed& c = it->second;
      // The same contact seen from i (branch d) or from j (branch -d, the force on j).
      double sign = 0;
      if (c.id_i == id_i && std::hypot(c.branch.x - d.x, c.branch.y - d.y) < same_branch) sign = 1;
      else if (c.id_i == id_j && std::hypot(c.branch.x + d.x, c.branch.y + d.y) < same_branch) sign = -1;
      if (sign == 0) continue;
      const mechanics::PairGeometry g =
          mechanics::pair_geometry(d.x, d.y, engine.r()[pair.i], engine.r()[pair.j]);
      springs[p] = -sign * (c.force.x * g.tx + c.force.y * g.ty) / engine.settings().law.kt;
      if (matched) ++*matched;
      break;
    }
  }
  return springs;
}

}  // namespace cellstress::solver
