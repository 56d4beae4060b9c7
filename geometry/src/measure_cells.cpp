#include "cellstress/geometry/measure_cells.hpp"

#include <algorithm>
#include <cmath>

namespace cellstress::geometry {
namespace {

// Per half-edge quantities seen from its source disc.
struct HalfEdgeView {
  Eigen::Vector2d arm;    // from the source centre to the contact point
  Eigen::Vector2d force;  // on the source disc
};

HalfEdgeView view(const io::Packing& p, const ContactNetwork& net, const Embedding& em, std::size_t h) {
  const ContactEdge& e = net.edges[em.edge_ids[h / 2]];
  const bool at_j = (h & 1u) != 0;
  const Eigen::Vector2d unit = em.branch[h] / em.branch[h].norm();
  return {contact_arm(p, e, at_j) * unit, at_j ? Eigen::Vector2d(-e.force) : e.force};
}

Eigen::Vector2d position(const io::Packing& p, std::size_t disc, Image image) {
  return {p.discs[disc].x + image.x * p.lx, p.discs[disc].y + image.y * p.ly};
}

double wrap(double x, double length) {
  double w = x - length * std::floor(x / length);
  return w >= length ? 0.0 : w;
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

}  // namespace

Measures measure_cells(const io::Packing& p, const ContactNetwork& net, const Backbone& backbone,
                       const Embedding& em, const Faces& faces, const Options& options) {
  Measures out;
  const std::size_t n_faces = faces.n_faces();
  const std::size_t n_half = em.n_half_edges();
  std::vector<HalfEdgeView> views(n_half);
  for (std::size_t h = 0; h < n_half; ++h) views[h] = view(p, net, em, h);

  // Cell geometry and boundary stress.
  out.cells.resize(n_faces);
  // The walk centres again, compact: the disc loop below reads them in
  // random order.
  std::vector<Eigen::Vector2d> walk_centre(n_faces);
  std::vector<Eigen::Vector2d> centres_polygon, contacts_polygon;
  for (std::size_t f = 0; f < n_faces; ++f) {
    CellMeasures& cell = out.cells[f];
    centres_polygon.clear();
    contacts_polygon.clear();
    Eigen::Matrix2d boundary_moment = Eigen::Matrix2d::Zero();
    for (std::size_t w = faces.face_start[f]; w < faces.face_start[f + 1]; ++w) {
      const std::size_t h = faces.walk[w];
      const Eigen::Vector2d at = position(p, em.source[h], faces.walk_image[w]);
      centres_polygon.push_back(at);
      contacts_polygon.push_back(at + views[h].arm);
      boundary_moment -= em.branch[h] * views[h].force.transpose();
    }
    cell.order = centres_polygon.size();
    Eigen::Vector2d sum{0, 0};
    for (const Eigen::Vector2d& c : contacts_polygon) sum += c;
    cell.walk_centre = sum / static_cast<double>(cell.order);
    walk_centre[f] = cell.walk_centre;
    cell.centre = {wrap(cell.walk_centre.x(), p.lx), wrap(cell.walk_centre.y(), p.ly)};
    cell.area = signed_area(centres_polygon);
    // A topological disc: the walk closes on the torus and goes around the
    // face counterclockwise. The walk around the outside of a backbone that
    // does not wrap the box closes too, but clockwise (or with zero area).
    cell.contractible = faces.net_image[f] == Image{} && cell.area > 0;
    cell.shape_centres = second_moment_ellipse(centres_polygon);
    cell.shape_contacts = second_moment_ellipse(contacts_polygon);
    cell.stress_boundary = principal_stress(boundary_moment / cell.area);
  }

  // Disc areas and stresses.
  out.discs.resize(p.discs.size());
  std::vector<Eigen::Vector2d> disc_polygon;
  double area_sum = 0, max_net_force = 0;
  for (std::size_t g = 0; g < p.discs.size(); ++g) {
    DiscMeasures& disc = out.discs[g];
    disc.z = backbone.z[g];
    disc.rattler = !backbone.in_backbone[g];
    if (disc.rattler) continue;
    disc_polygon.clear();
    Eigen::Vector2d net_force{0, 0};
    double torque = 0, torque_scale = 0;
    for (std::size_t r = em.ring_start[g]; r < em.ring_start[g + 1]; ++r) {
      const std::size_t h = em.ring[r];
      const std::size_t w = faces.walk_index[h];
      // The cell to the left of h lies between h and the next contact
      // counterclockwise.
      disc_polygon.push_back(views[h].arm);
      disc_polygon.push_back(walk_centre[faces.face_of[h]] - position(p, g, faces.walk_image[w]));
      disc.moment -= views[h].arm * views[h].force.transpose();
      net_force += views[h].force;
      torque += views[h].arm.x() * views[h].force.y() - views[h].arm.y() * views[h].force.x();
      torque_scale += views[h].arm.norm() * views[h].force.norm();
    }
    disc.area = signed_area(disc_polygon);
    // A disc with one contact has a degenerate polygon: no area, no stress.
    if (disc.area != 0) disc.stress = disc.moment / disc.area;
    disc.torque_residual = torque_scale > 0 ? std::abs(torque) / torque_scale : NAN;
    disc.net_force = net_force.norm();
    area_sum += disc.area;
    max_net_force = std::max(max_net_force, disc.net_force);
    if (disc.torque_residual > out.invariants.max_torque_residual)
      out.invariants.max_torque_residual = disc.torque_residual;
  }

  // Cell stress from the discs around each cell; the chosen measures.
  std::vector<std::size_t> around;
  for (std::size_t f = 0; f < n_faces; ++f) {
    CellMeasures& cell = out.cells[f];
    around.clear();
    for (std::size_t w = faces.face_start[f]; w < faces.face_start[f + 1]; ++w)
      around.push_back(em.source[faces.walk[w]]);
    std::sort(around.begin(), around.end());
    const auto distinct_end = std::unique(around.begin(), around.end());
    cell.simple = distinct_end == around.end();
    if (options.disc_weighting == DiscWeighting::per_occurrence) {
      around.clear();
      for (std::size_t w = faces.face_start[f]; w < faces.face_start[f + 1]; ++w)
        around.push_back(em.source[faces.walk[w]]);
    } else {
      around.erase(distinct_end, around.end());
    }
    Eigen::Matrix2d moment = Eigen::Matrix2d::Zero();
    double weight = 0;
    for (std::size_t g : around) {
      moment += out.discs[g].moment;
      weight += out.discs[g].area;
    }
    cell.stress_discs = principal_stress(moment / weight);
    cell.shape = options.cell_shape == CellShape::centres ? cell.shape_centres : cell.shape_contacts;
    cell.stress = options.cell_stress == CellStress::discs ? cell.stress_discs : cell.stress_boundary;
    cell.dtheta = wrap_axial_difference(cell.stress.theta - cell.shape.theta);
    cell.tau_over_p = cell.stress.h * std::sin(2 * cell.dtheta);
    ++out.order_histogram[cell.order];
    if (!cell.simple) ++out.n_nonsimple_cells;
    if (!(cell.stress.p > 0)) ++out.n_cells_p_nonpositive;
    if (!cell.contractible) ++out.invariants.n_noncontractible_faces;
  }

  out.cell_neighbours.reserve(em.edge_ids.size());
  for (std::size_t k = 0; k < em.edge_ids.size(); ++k)
    out.cell_neighbours.emplace_back(faces.face_of[2 * k], faces.face_of[2 * k + 1]);

  // System stresses and invariants.
  const double box_area = p.lx * p.ly;
  out.system_stress = contact_moment(net, nullptr) / box_area;
  const Eigen::Matrix2d backbone_moment = contact_moment(net, &backbone.edges);
  out.system_stress_backbone = backbone_moment / box_area;
  Eigen::Matrix2d disc_moment_sum = Eigen::Matrix2d::Zero();
  for (const DiscMeasures& disc : out.discs) disc_moment_sum += disc.moment;
  Invariants& inv = out.invariants;
  inv.euler = static_cast<long>(backbone.n_discs) - static_cast<long>(backbone.edges.size()) +
              static_cast<long>(n_faces);
  inv.sum_order = faces.walk.size();
  inv.twice_edges = 2 * backbone.edges.size();
  inv.area_sum_residual = std::abs(area_sum - box_area) / box_area;
  inv.stress_sum_residual = (disc_moment_sum - backbone_moment).norm() / backbone_moment.norm();
  double force_sum = 0;
  for (std::size_t k : backbone.edges) force_sum += net.edges[k].force.norm();
  inv.max_net_force_ratio =
      backbone.edges.empty() ? NAN : max_net_force / (force_sum / static_cast<double>(backbone.edges.size()));

  double z_sum = 0, z2_sum = 0;
  for (std::size_t g = 0; g < p.discs.size(); ++g)
    if (backbone.in_backbone[g]) {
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

}  // namespace cellstress::geometry
