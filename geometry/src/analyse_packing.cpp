#include "cellstress/geometry/analyse_packing.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <sstream>

#include "cellstress/geometry/check_planarity.hpp"
#include "cellstress/io/input_error.hpp"
#include "cellstress/io/progress.hpp"

namespace cellstress::geometry {
namespace {

// What the later stages rely on, checked again for packings made in memory.
void check_packing(const io::Packing& p) {
  const mechanics::Box& box = p.box;
  if (!(box.lx() > 0 && box.ly() > 0 && std::isfinite(box.lx()) && std::isfinite(box.ly()) && std::isfinite(box.xy())))
    throw io::InputError(p.source, "the box lengths must be positive and finite");
  if (p.discs.empty()) throw io::InputError(p.source, "the packing has no discs");
  // In the box: fractional coordinates in [0, l) along a periodic direction
  // (where wrapping puts them), in [0, l] along a bounded one.
  const auto inside = [](double f, double length, bool periodic) {
    return f >= 0 && (periodic ? f < length : f <= length);
  };
  const double narrowest = std::min(box.width_x(), box.width_y());
  for (const io::Disc& d : p.discs) {
    if (!(d.r > 0 && std::isfinite(d.r)))
      throw io::InputError(p.source, d.line, "disc " + std::to_string(d.id) + " has a radius that is not positive");
    const mechanics::Vector2 f = box.fractional({d.x, d.y});
    if (!(inside(f.x, box.lx(), box.periodic_x()) && inside(f.y, box.ly(), box.periodic_y())))
      throw io::InputError(p.source, d.line, "disc " + std::to_string(d.id) + " lies outside the box");
    if (!(d.r < narrowest))
      throw io::InputError(p.source, d.line,
                           "disc " + std::to_string(d.id) +
                               " has a radius not smaller than the box: a disc may overlap its first periodic images, "
                               "not the next ones");
  }
}

std::string format_number(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

// Whether every backbone contact's force lies along its line of centres (to
// round-off): a frictional packing written with the normal part only.
bool all_forces_normal(const ContactNetwork& net, const mechanics::Backbone& backbone) {
  for (std::size_t k : backbone.edges) {
    const ContactEdge& e = net.edges[k];
    const double cross = e.branch.x() * e.force.y() - e.branch.y() * e.force.x();
    if (std::abs(cross) > 1e-9 * e.branch.norm() * e.force.norm()) return false;
  }
  return true;
}

// Listed forces must leave every backbone disc in equilibrium (see the
// header): an error naming the worst disc and the likely cause, or with
// options.accept_unbalanced a note.
void check_force_balance(const io::Packing& p, CellDecomposition& out) {
  if (out.network.from_overlaps) {
    out.force_balance = ForceBalance::not_checked;
    return;
  }
  const double ratio = out.measures.invariants.max_net_force_ratio;
  if (!(ratio > max_net_force_ratio_limit)) {
    out.force_balance = ForceBalance::balanced;
    return;
  }
  std::size_t worst = 0;
  for (std::size_t g = 0; g < p.discs.size(); ++g)
    if (out.backbone.member[g] &&
        (!out.backbone.member[worst] || out.measures.discs[g].net_force > out.measures.discs[worst].net_force))
      worst = g;
  std::ostringstream what;
  what.precision(3);
  what << "the listed contact forces do not balance: disc " << p.discs[worst].id;
  if (p.discs[worst].line > 0) what << " (" << p.source << ":" << p.discs[worst].line << ")";
  what << " has a net force of " << ratio << " times the mean contact force, beyond the limit "
       << max_net_force_ratio_limit << " of a packing in equilibrium";
  if (out.options.accept_unbalanced) {
    out.force_balance = ForceBalance::accepted_unbalanced;
    out.notes.push_back(what.str() + " (accepted as unbalanced)");
    return;
  }
  const bool lammps = !p.contacts_source.empty();
  const std::string* stop_reason = io::find_metadata(p, "stop-reason");
  const std::size_t n_listed = out.network.edges.size() + out.network.n_nonrepulsive_dropped;
  if (stop_reason && *stop_reason != "stable")
    what << "; the packing's record says its run stopped by " << *stop_reason
         << ", before it came to rest: a snapshot of a moving packing";
  else if (out.network.n_nonrepulsive_dropped > 0)
    what << "; " << out.network.n_nonrepulsive_dropped << " of " << n_listed
         << " listed contacts were left out because their force is not repulsive: the force components are likely "
            "mapped to the wrong columns (fx and fy swapped, a sign) or given on the other disc"
         << (lammps ? " (--contact-columns, --force-on i|j)" : "");
  else if (all_forces_normal(out.network, out.backbone))
    what << "; every listed force lies along its line of centres: likely only the normal part of the force is "
            "given, without the tangential (friction) part"
         << (lammps ? " (--contact-columns: fx and fy must each be the normal plus the tangential column, as in "
                      "fx=c_pl[1]+c_pl[3])"
                    : "");
  else
    what << "; likely causes: a wrong force mapping (fx and fy swapped, a sign, a missing tangential part) or the "
            "force given on the other disc"
         << (lammps ? " (--contact-columns, --force-on i|j)" : "");
  if (!p.box.fully_periodic() && out.body.empty())
    what << "; a bounded packing at rest under gravity balances only with its weight: give it (--gravity gx,gy)";
  what << ". For a packing out of equilibrium on purpose (a snapshot of a flowing system) give --accept-unbalanced";
  throw io::InputError(contacts_file(p), what.str());
}

}  // namespace

CellDecomposition analyse_packing(const io::Packing& packing, const Options& options) {
  check_packing(packing);
  CellDecomposition out;
  out.options = options;
  out.notes = packing.notes;
  std::ostringstream sink;
  io::Progress progress("cells", 5, "stages", options.show_progress ? std::cerr : sink, 1.0);

  out.network = build_contact_network(packing, options);
  const ContactNetwork& net = out.network;
  if (net.from_overlaps)
    out.notes.push_back(std::string("contacts from overlaps, normal force ") +
                        (options.contact_law == mechanics::OverlapLaw::hertz ? "kn delta sqrt(delta R) (Hertz)"
                                                                             : "kn delta (linear)") +
                        " with kn = " + format_number(net.kn) +
                        (packing.has_forces ? " (listed contacts ignored)" : " (the packing carries no forces)"));
  if (net.n_small_gaps > 0)
    out.notes.push_back(std::to_string(net.n_small_gaps) + " listed contacts accepted with a gap below the tolerance " +
                        format_number(net.gap_tolerance));
  if (net.n_nonrepulsive_dropped > 0)
    out.notes.push_back(std::to_string(net.n_nonrepulsive_dropped) +
                        " listed contacts left out because their normal force is not repulsive");
  progress.update(1, "contacts");

  out.body = body_forces(packing, options);
  out.walls = find_wall_contacts(packing, net, out.body, options);
  if (out.walls.n_nonrepulsive_dropped > 0)
    out.notes.push_back(std::to_string(out.walls.n_nonrepulsive_dropped) +
                        " wall contacts left out because their normal force is not repulsive");
  BackboneWithWalls backbone = find_backbone_with_walls(packing, net, out.walls, options.rattler_threshold);
  out.backbone = std::move(backbone.backbone);
  const std::vector<std::size_t> backbone_wall_edges = std::move(backbone.wall_edges);
  if (out.backbone.n_discs == 0) {
    std::string why = "no load-bearing backbone: all " + std::to_string(packing.discs.size()) +
                      " discs are rattlers (fewer than " + std::to_string(options.rattler_threshold) +
                      " contacts after repeated removal)";
    if (net.n_nonrepulsive_dropped > 0)
      why += "; " + std::to_string(net.n_nonrepulsive_dropped) +
             " listed contacts were left out because their force is not repulsive (are the force columns and the "
             "side the force acts on right?)";
    throw io::InputError(packing.source, why);
  }
  progress.update(2, "rattlers");

  out.graph = plane_graph(packing, net, out.backbone, backbone_wall_edges, out.walls);
  const std::vector<ContactEdge>& graph_edges = out.graph.edges(net);
  check_planarity(packing, graph_edges, out.graph.edges_to_check(), out.graph.wall_vertices);
  progress.update(3, "planarity");

  out.embedding = build_embedding(packing.discs.size() + out.graph.wall_vertices.size(), graph_edges,
                                  out.graph.embedded);
  out.faces = trace_faces(out.embedding, graph_edges);
  progress.update(4, "faces");

  out.measures = measure_cells(packing, net, out.graph, out.backbone, out.embedding, out.faces, out.body, options);
  check_force_balance(packing, out);
  const Invariants& inv = out.measures.invariants;
  if (packing.box.fully_periodic() && inv.n_noncontractible_faces > 0)
    out.notes.push_back(std::to_string(inv.n_noncontractible_faces) +
                        " faces are not topological discs (the backbone does not wrap the torus simply); "
                        "Euler's V - E + F = 0 does not hold");
  if (!packing.box.fully_periodic() && inv.euler != inv.euler_expected)
    out.notes.push_back("Euler's V - E + F is " + std::to_string(inv.euler) + ", not " +
                        std::to_string(inv.euler_expected));
  progress.finish("areas and stresses");
  return out;
}

std::vector<std::size_t> boundary_discs(const CellDecomposition& d, std::size_t cell) {
  std::vector<std::size_t> discs;
  for (std::size_t w = d.faces.face_start[cell]; w < d.faces.face_start[cell + 1]; ++w)
    if (const std::size_t v = d.embedding.source[d.faces.walk[w]]; !d.graph.is_wall_vertex(v)) discs.push_back(v);
  return discs;
}

}  // namespace cellstress::geometry
