#include "cellstress/geometry/measure_cells.hpp"

#include <algorithm>
#include <cmath>

#include "cellstress/mechanics/net_force.hpp"
#include "cellstress/mechanics/pair_geometry.hpp"

namespace cellstress::geometry {
namespace {

// Per half-edge quantities seen from its source vertex, computed where they
// are needed rather than stored (storing them costs more in memory traffic
// than recomputing).
struct HalfEdgeView {
  Eigen::Vector2d branch;  // from the source to the target image
  Eigen::Vector2d arm;     // from the source to the contact point
  Eigen::Vector2d force;   // on the source
  bool contact;            // false for a wall segment, which has no contact point
};

// Plane: whether the graph may have wall vertices and open faces (a box
// with a bounded direction); measure_cells says why it is a template
// parameter.
template <bool Plane>
bool is_wall_vertex(const PlaneGraph& graph, std::size_t v) {
  return Plane && graph.is_wall_vertex(v);
}

// Forced inline: it runs twice per half-edge, and a call returns the view
// through memory.
template <bool Plane>
[[gnu::always_inline]] inline HalfEdgeView view(const io::Packing& p, const PlaneGraph& graph, const std::vector<ContactEdge>& edges,
                  const Embedding& em, std::size_t h) {
  const ContactEdge& e = em.edge(edges, h);
  const bool at_j = Embedding::reversed(h);
  const Eigen::Vector2d branch = at_j ? Eigen::Vector2d(-e.branch) : e.branch;
  const Eigen::Vector2d force = at_j ? Eigen::Vector2d(-e.force) : e.force;
  const std::size_t source = em.source[h], target = em.target(h);
  if (!Plane || std::max(source, target) < graph.n_discs) {
    const mechanics::PairGeometry g = mechanics::pair_geometry(branch.x(), branch.y(), p.discs[source].r, p.discs[target].r);
    return {branch, {g.contact_x, g.contact_y}, force, true};
  }
  // A disc and its touching point on a wall: the contact point is the touching point.
  if (!graph.is_wall_vertex(source)) return {branch, branch, force, true};
  if (!graph.is_wall_vertex(target)) return {branch, Eigen::Vector2d::Zero(), force, true};
  return {branch, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(), false};
}

template <bool Plane>
Eigen::Vector2d position(const io::Packing& p, const PlaneGraph& graph, const mechanics::Box& box, std::size_t vertex,
                         mechanics::Image image) {
  const mechanics::Vector2 t = box.translation(image);
  if (is_wall_vertex<Plane>(graph, vertex)) return graph.wall_vertices[vertex - graph.n_discs] + Eigen::Vector2d(t.x, t.y);
  return {p.discs[vertex].x + t.x, p.discs[vertex].y + t.y};
}

// -(sum over contacts of branch (x) force), the moment whose ratio to the
// box area is the system stress.
Eigen::Matrix2d contact_moment(const ContactNetwork& net, const std::vector<std::size_t>* subset) {
  Eigen::Matrix2d w = Eigen::Matrix2d::Zero();
  const std::size_t n = subset ? subset->size() : net.edges.size();
  for (std::size_t a = 0; a < n; ++a) {
    const ContactEdge& e = net.edges[subset ? (*subset)[a] : a];
    w -= e.branch * e.force.transpose();
  }
  return w;
}

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

using Index = std::ptrdiff_t;  // OpenMP loop counters are signed
// Fewer cells or discs than this are measured on one thread: starting the
// others would cost more than it saves.
constexpr std::size_t parallel_threshold = 4096;

ChosenMeasures choose(const CellMeasures& cell, const Options& options, const PrincipalStress& stress) {
  ChosenMeasures out;
  switch (options.cell_shape) {
    case CellShape::centres: out.shape = cell.shape_centres; break;
    case CellShape::contacts: out.shape = cell.shape_contacts; break;
    case CellShape::conic: out.shape = cell.conic_fitted ? cell.shape_conic : cell.shape_centres; break;
  }
  out.stress = stress;
  out.dtheta = wrap_axial_difference(out.stress.theta - out.shape.theta);
  out.tau_over_p = out.stress.h * std::sin(2 * out.dtheta);
  return out;
}

}  // namespace

ChosenMeasures chosen_measures(const CellMeasures& cell, const Options& options) {
  return choose(cell, options,
                principal_stress(options.cell_stress == CellStress::discs ? cell.stress_discs : cell.stress_boundary));
}

ChosenMeasures chosen_measures(const CellMeasures& cell, const Options& options, const PrincipalStress& discs,
                               const PrincipalStress& boundary) {
  return choose(cell, options, options.cell_stress == CellStress::discs ? discs : boundary);
}

namespace {

// measure_cells for a box with a bounded direction (Plane) or the torus.
// A template parameter rather than a run-time test: a periodic packing has
// no wall vertices and no open faces, and the tests for them at every
// half-edge of every walk and ring cost it 5 M of cellify's 1.47 G
// instructions at 5e4 discs; with Plane false they compile away.
template <bool Plane>
Measures measure(const io::Packing& p, const ContactNetwork& net, const PlaneGraph& graph,
                 const mechanics::Backbone& backbone, const Embedding& em, const Faces& faces,
                 const std::vector<Eigen::Vector2d>& body, const Options& options) {
  Measures out;
  const std::size_t n_faces = faces.n_faces();
  const mechanics::Box& box = p.box;
  const std::vector<ContactEdge>& edges = graph.edges(net);
  // On the torus every face is measured (a face that is not a topological
  // disc is flagged, as it always was); on the plane an open face is not.
  const auto unmeasured = [&](std::size_t f) { return Plane && out.cells[f].kind == CellKind::open; };

  // Cell geometry and boundary stress.
  out.cells.resize(n_faces);
  // The walk centres, compact: the disc loop below reads them in random
  // order.
  std::vector<Eigen::Vector2d> walk_centre(n_faces);
  // On the plane: per face, the area between its walk and the wall
  // segments' cell centre (wall cells), or the area its outline walk
  // encloses (open faces).
  std::vector<double> uncovered_area(Plane ? n_faces : 0, 0.0), outline_area(Plane ? n_faces : 0, 0.0);
#pragma omp parallel if (n_faces >= parallel_threshold)
  {
    std::vector<Eigen::Vector2d> centres_polygon, contacts_polygon;
#pragma omp for schedule(static)
    for (Index fi = 0; fi < static_cast<Index>(n_faces); ++fi) {
      const auto f = static_cast<std::size_t>(fi);
      CellMeasures& cell = out.cells[f];
      centres_polygon.clear();
      contacts_polygon.clear();
      Eigen::Matrix2d boundary_moment = Eigen::Matrix2d::Zero();
      bool at_wall = false;
      for (std::size_t w = faces.face_start[f]; w < faces.face_start[f + 1]; ++w) {
        const std::size_t h = faces.walk[w];
        const HalfEdgeView v = view<Plane>(p, graph, edges, em, h);
        const Eigen::Vector2d at = position<Plane>(p, graph, box, em.source[h], faces.source_image[h]);
        centres_polygon.push_back(at);
        if (v.contact) contacts_polygon.push_back(at + v.arm);
        boundary_moment -= v.branch * v.force.transpose();
        at_wall |= is_wall_vertex<Plane>(graph, em.source[h]);
      }
      cell.order = static_cast<std::uint32_t>(faces.face_start[f + 1] - faces.face_start[f]);
      cell.area = signed_area(centres_polygon);
      // A topological disc: the walk closes and goes around the face
      // counterclockwise. The walk around the outside of a backbone closes
      // too, but clockwise (or with zero area).
      cell.contractible = faces.net_image[f] == mechanics::Image{} && cell.area > 0;
      cell.kind = !Plane || (cell.contractible && !at_wall) ? CellKind::interior
                  : cell.contractible                          ? CellKind::wall
                                                               : CellKind::open;
      if (contacts_polygon.empty()) {
        walk_centre[f] = Eigen::Vector2d::Constant(NAN);
        cell.centre = walk_centre[f];
      } else {
        Eigen::Vector2d sum{0, 0};
        for (const Eigen::Vector2d& c : contacts_polygon) sum += c;
        walk_centre[f] = sum / static_cast<double>(contacts_polygon.size());
        const mechanics::WrappedPoint centre = box.wrap(walk_centre[f].x(), walk_centre[f].y());
        cell.centre = {centre.position.x, centre.position.y};
        cell.walk_frame = centre.image;
      }
      if (cell.kind == CellKind::open) {
        // The region it bounds on the other side: the area under (or, in a
        // box periodic in y, beside) its walk, which closes or runs once
        // along the periodic direction.
        const Eigen::Vector2d end = centres_polygon.front() + [&] {
          const mechanics::Vector2 t = box.translation(faces.net_image[f]);
          return Eigen::Vector2d(t.x, t.y);
        }();
        double enclosed = 0;
        for (std::size_t k = 0; k < centres_polygon.size(); ++k) {
          const Eigen::Vector2d& a = centres_polygon[k];
          const Eigen::Vector2d& b = k + 1 < centres_polygon.size() ? centres_polygon[k + 1] : end;
          enclosed += box.periodic_y() ? -(b.y() - a.y()) * (a.x() + b.x()) : (b.x() - a.x()) * (a.y() + b.y());
        }
        outline_area[f] = enclosed / 2;
        cell.area = NAN;
        continue;
      }
      if (cell.kind == CellKind::wall)
        for (std::size_t w = faces.face_start[f]; w < faces.face_start[f + 1]; ++w) {
          const std::size_t h = faces.walk[w];
          if (!graph.is_segment(em.edge_ids[h / 2])) continue;
          const Eigen::Vector2d a = position<Plane>(p, graph, box, em.source[h], faces.source_image[h]) - walk_centre[f];
          uncovered_area[f] += cross(a, a + em.branch(edges, h)) / 2;
        }
      cell.shape_centres = second_moment_ellipse(centres_polygon);
      cell.shape_contacts = second_moment_ellipse(contacts_polygon);
      if (options.cell_shape == CellShape::conic)
        if (const std::optional<ShapeFit> conic = conic_ellipse(contacts_polygon)) {
          cell.shape_conic = *conic;
          cell.conic_fitted = true;
        }
      cell.stress_boundary = symmetric_part(boundary_moment / cell.area);
    }
  }

  // Disc areas and stresses.
  out.discs.resize(p.discs.size());
  // A disc on an open face has no area; its part of the measured faces
  // still counts in the area sum.
  std::vector<double> outline_share(Plane ? p.discs.size() : 0, 0.0);
#pragma omp parallel if (p.discs.size() >= parallel_threshold)
  {
    std::vector<Eigen::Vector2d> disc_polygon;
#pragma omp for schedule(static)
    for (Index gi = 0; gi < static_cast<Index>(p.discs.size()); ++gi) {
      const auto g = static_cast<std::size_t>(gi);
      DiscMeasures& disc = out.discs[g];
      disc.z = backbone.z[g];
      disc.rattler = !backbone.member[g];
      if (disc.rattler) continue;
      disc_polygon.clear();
      Eigen::Vector2d net_force{0, 0};
      double torque = 0, torque_scale = 0;
      for (std::size_t r = em.ring_start[g]; r < em.ring_start[g + 1]; ++r) {
        const std::size_t h = em.ring[r];
        const HalfEdgeView v = view<Plane>(p, graph, edges, em, h);
        // The cell to the left of h lies between h and the next contact
        // counterclockwise.
        disc_polygon.push_back(v.arm);
        disc_polygon.push_back(walk_centre[faces.face_of[h]] - position<Plane>(p, graph, box, g, faces.source_image[h]));
        disc.outline |= unmeasured(faces.face_of[h]);
        disc.moment -= v.arm * v.force.transpose();
        net_force += v.force;
        torque += v.arm.x() * v.force.y() - v.arm.y() * v.force.x();
        torque_scale += v.arm.norm() * v.force.norm();
      }
      if (!body.empty()) net_force += body[g];
      if (disc.outline) {
        disc.area = NAN;
        const std::size_t m = disc_polygon.size();
        for (std::size_t k = 0; k < m; k += 2)
          if (!unmeasured(faces.face_of[em.ring[em.ring_start[g] + k / 2]]))
            outline_share[g] += (cross(disc_polygon[k], disc_polygon[k + 1]) +
                                 cross(disc_polygon[k + 1], disc_polygon[(k + 2) % m])) / 2;
      } else {
        disc.area = signed_area(disc_polygon);
      }
      disc.torque_residual = torque_scale > 0 ? std::abs(torque) / torque_scale : NAN;
      disc.net_force = net_force.norm();
    }
  }
  double area_sum = 0;
  for (std::size_t g = 0; g < out.discs.size(); ++g) {
    const DiscMeasures& disc = out.discs[g];
    if (disc.rattler) continue;
    if (disc.outline) {
      ++out.n_outline_discs;
      area_sum += outline_share[g];
    } else {
      area_sum += disc.area;
    }
    if (disc.torque_residual > out.invariants.max_torque_residual)
      out.invariants.max_torque_residual = disc.torque_residual;
  }

  // Cell stress from the discs around each cell.
  std::size_t n_p_nonpositive = 0;
#pragma omp parallel reduction(+ : n_p_nonpositive) if (n_faces >= parallel_threshold)
  {
    std::vector<std::size_t> around;
#pragma omp for schedule(static)
    for (Index fi = 0; fi < static_cast<Index>(n_faces); ++fi) {
      const auto f = static_cast<std::size_t>(fi);
      CellMeasures& cell = out.cells[f];
      around.clear();
      for (std::size_t w = faces.face_start[f]; w < faces.face_start[f + 1]; ++w)
        if (!is_wall_vertex<Plane>(graph, em.source[faces.walk[w]])) around.push_back(em.source[faces.walk[w]]);
      std::sort(around.begin(), around.end());
      const auto distinct_end = std::unique(around.begin(), around.end());
      cell.simple = distinct_end == around.end();
      if (unmeasured(f)) continue;
      if (options.disc_weighting == DiscWeighting::per_occurrence) {
        around.clear();
        for (std::size_t w = faces.face_start[f]; w < faces.face_start[f + 1]; ++w)
          if (!is_wall_vertex<Plane>(graph, em.source[faces.walk[w]])) around.push_back(em.source[faces.walk[w]]);
      } else {
        around.erase(distinct_end, around.end());
      }
      Eigen::Matrix2d moment = Eigen::Matrix2d::Zero();
      double weight = 0;
      for (std::size_t g : around) {
        moment += out.discs[g].moment;
        weight += out.discs[g].area;
      }
      cell.stress_discs = symmetric_part(moment / weight);
      // The chosen stress's p alone (chosen_measures would also fit the
      // shape's angle to it, a sine per cell for nothing).
      const SymmetricTensor& chosen = options.cell_stress == CellStress::discs ? cell.stress_discs : cell.stress_boundary;
      if (!(principal_stress(chosen).p > 0)) ++n_p_nonpositive;
    }
  }
  out.n_cells_p_nonpositive = n_p_nonpositive;
  double region_area = Plane ? 0 : box.area();
  for (std::size_t f = 0; f < n_faces; ++f) {
    const CellMeasures& cell = out.cells[f];
    if (!cell.contractible) ++out.invariants.n_noncontractible_faces;
    if (cell.kind == CellKind::open) ++out.n_open_cells;
    if (cell.kind == CellKind::wall) ++out.n_wall_cells;
    if (Plane) {
      region_area += outline_area[f];
      area_sum += uncovered_area[f];
    }
    if (unmeasured(f)) continue;
    ++out.order_histogram[cell.order];
    if (!cell.simple) ++out.n_nonsimple_cells;
    if (options.cell_shape == CellShape::conic && !cell.conic_fitted) ++out.n_cells_conic_fallback;
  }

  // System stresses and invariants.
  const double box_area = box.area();
  out.system_stress = contact_moment(net, nullptr) / box_area;
  Eigen::Matrix2d backbone_moment = contact_moment(net, &backbone.edges);
  out.system_stress_backbone = backbone_moment / box_area;
  // The virial sum rule (METHOD.md 8): with every backbone disc balanced,
  // sum_g A^g sigma^g = -sum over walls c (x) f - sum_g x^g (x) b^g
  // - sum over contacts through an image of its translation (x) f.
  Eigen::Matrix2d virial = Eigen::Matrix2d::Zero();
  for (std::size_t k : backbone.edges) {
    const ContactEdge& e = net.edges[k];
    if (e.image == mechanics::Image{}) continue;
    const mechanics::Vector2 t = box.translation(e.image);
    virial -= Eigen::Vector2d(t.x, t.y) * e.force.transpose();
  }
  for (std::size_t k = graph.first_wall_edge; k < graph.first_segment; ++k) {
    const ContactEdge& e = edges[k];
    backbone_moment -= e.branch * e.force.transpose();
    virial -= graph.wall_vertices[e.j - graph.n_discs] * e.force.transpose();
  }
  if (!body.empty())
    for (std::size_t g = 0; g < p.discs.size(); ++g)
      if (backbone.member[g]) virial -= Eigen::Vector2d(p.discs[g].x, p.discs[g].y) * body[g].transpose();
  Eigen::Matrix2d disc_moment_sum = Eigen::Matrix2d::Zero();
  for (const DiscMeasures& disc : out.discs) disc_moment_sum += disc.moment;
  Invariants& inv = out.invariants;
  inv.euler = static_cast<long>(backbone.n_discs + graph.wall_vertices.size()) -
              static_cast<long>(graph.embedded.size()) + static_cast<long>(n_faces);
  // The torus; the plane, or a cylinder (a box periodic in one direction:
  // a sphere with two points removed), for the one component the walls
  // join the backbone into: 1 + C.
  inv.euler_expected = Plane ? 2 : 0;
  inv.sum_order = faces.walk.size();
  inv.twice_edges = 2 * graph.embedded.size();
  inv.region_area = region_area;
  // Relative where there is a scale (a tree of discs on the plane encloses
  // no region: its residual is then the absolute one, 0).
  const auto relative = [](double difference, double scale) { return scale > 0 ? difference / scale : difference; };
  inv.area_sum_residual = relative(std::abs(area_sum - region_area), region_area);
  inv.stress_sum_residual = (disc_moment_sum - backbone_moment).norm() / backbone_moment.norm();
  inv.virial_sum_residual = relative((disc_moment_sum - virial).norm(), disc_moment_sum.norm());
  std::vector<double> net_force(out.discs.size()), contact_force(net.edges.size());
  for (std::size_t g = 0; g < out.discs.size(); ++g) net_force[g] = out.discs[g].net_force;
  for (std::size_t k : backbone.edges) contact_force[k] = net.edges[k].force.norm();
  inv.max_net_force_ratio = mechanics::max_net_force_over_mean_force_on_backbone(backbone, net_force, contact_force);

  double z_sum = 0, z2_sum = 0;
  for (std::size_t g = 0; g < p.discs.size(); ++g)
    if (backbone.member[g]) {
      z_sum += backbone.z[g];
      z2_sum += static_cast<double>(backbone.z[g]) * backbone.z[g];
    }
  if (backbone.n_discs > 0) {
    const double n = static_cast<double>(backbone.n_discs);
    out.z_mean = z_sum / n;
    out.z_std = std::sqrt(std::max(0.0, z2_sum / n - out.z_mean * out.z_mean));
  }
  return out;
}

}  // namespace

Measures measure_cells(const io::Packing& p, const ContactNetwork& net, const PlaneGraph& graph,
                       const mechanics::Backbone& backbone, const Embedding& em, const Faces& faces,
                       const std::vector<Eigen::Vector2d>& body, const Options& options) {
  if (p.box.fully_periodic()) return measure<false>(p, net, graph, backbone, em, faces, body, options);
  return measure<true>(p, net, graph, backbone, em, faces, body, options);
}

}  // namespace cellstress::geometry
