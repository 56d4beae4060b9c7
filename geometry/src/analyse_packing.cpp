#include "cellstress/geometry/analyse_packing.hpp"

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
  if (!(p.lx > 0 && p.ly > 0 && std::isfinite(p.lx) && std::isfinite(p.ly)))
    throw io::InputError(p.source, "the box lengths must be positive and finite");
  if (p.discs.empty()) throw io::InputError(p.source, "the packing has no discs");
  for (const io::Disc& d : p.discs) {
    if (!(d.r > 0 && std::isfinite(d.r)))
      throw io::InputError(p.source, d.line, "disc " + std::to_string(d.id) + " has a radius that is not positive");
    if (!(d.x >= 0 && d.x < p.lx && d.y >= 0 && d.y < p.ly))
      throw io::InputError(p.source, d.line, "disc " + std::to_string(d.id) + " lies outside the box");
  }
}

std::string format_number(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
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

  out.backbone = mechanics::find_backbone(packing.discs.size(), disc_pairs(net.edges), options.rattler_threshold);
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

  check_planarity(packing, net.edges, out.backbone.edges);
  progress.update(3, "planarity");

  out.embedding = build_embedding(packing.discs.size(), net.edges, out.backbone.edges);
  out.faces = trace_faces(out.embedding, net.edges);
  progress.update(4, "faces");

  out.measures = measure_cells(packing, net, out.backbone, out.embedding, out.faces, options);
  const Invariants& inv = out.measures.invariants;
  if (inv.n_noncontractible_faces > 0)
    out.notes.push_back(std::to_string(inv.n_noncontractible_faces) +
                        " faces are not topological discs (the backbone does not wrap the torus simply); "
                        "Euler's V - E + F = 0 does not hold");
  progress.finish("areas and stresses");
  return out;
}

std::vector<std::size_t> boundary_discs(const CellDecomposition& d, std::size_t cell) {
  std::vector<std::size_t> discs;
  for (std::size_t w = d.faces.face_start[cell]; w < d.faces.face_start[cell + 1]; ++w)
    discs.push_back(d.embedding.source[d.faces.walk[w]]);
  return discs;
}

}  // namespace cellstress::geometry
