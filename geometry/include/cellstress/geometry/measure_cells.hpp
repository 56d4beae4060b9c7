#pragma once
// measure_cells: every per-cell and per-disc quantity of METHOD.md sections
// 3-5 and the invariants that check them.
//
// Inputs: the packing, its contact network, the plane graph (walls.hpp: the
// contacts and, in a bounded packing, the walls' vertices and edges), the
// backbone, the embedding and faces of the plane graph, the body force on
// each disc (empty: none) and the options (cell stress and shape choices).
// Outputs (Measures):
// - per cell (face): kind (interior, wall, open), order (every edge of the
//   walk, wall segments included), simple and contractible flags, centre
//   (mean of the contact points of the walk's disc-disc and disc-wall edges,
//   wrapped into the box), area V^c of the polygon through the unwrapped
//   vertices (disc centres, touching points, corners), both shape fits, both
//   cell stresses; chosen_measures() gives the ones Options choose, with
//   dtheta and tau/p. An open face has no area, shape or stress (NaN); on
//   the torus a face that is not a topological disc is measured as its walk
//   gives it, and flagged (contractible false);
// - per disc: z (wall contacts counted), rattler and outline flags, area A^g
//   (signed polygon of its contact points and the centres of the cells
//   between them; NaN for a disc on an open face), A^g sigma^g = -sum l (x) f
//   over its contacts with discs and walls, torque residual, net force with
//   the body force;
// - system stresses over all and over backbone contacts, z statistics, the
//   order histogram and the invariants.
// Cells and discs are measured in parallel (OpenMP); every sum runs in a
// fixed order, so the results do not depend on the number of threads.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "cellstress/geometry/contact_network.hpp"
#include "cellstress/geometry/embedding.hpp"
#include "cellstress/geometry/options.hpp"
#include "cellstress/geometry/tensor_measures.hpp"
#include "cellstress/geometry/walls.hpp"
#include "cellstress/io/cell_tables.hpp"
#include "cellstress/io/packing.hpp"
#include "cellstress/mechanics/backbone.hpp"
#include "cellstress/mechanics/box.hpp"

namespace cellstress::geometry {

// What closes a cell (METHOD.md section 8), as cells.csv writes it. In a
// packing with a bounded direction: open where the face is not a
// topological disc (the outer face, a face beyond a wall or a free outline
// of a cylinder), wall where its walk meets a wall vertex, interior
// otherwise. On the torus every face is interior (`contractible` flags those
// that are not topological discs).
using CellKind = io::CellKind;

// Cell c is face c of Faces; its boundary walk (discs and images) is there.
struct CellMeasures {
  Eigen::Vector2d centre{0, 0};    // wrapped into the box
  double area = 0;                 // V^c, signed
  ShapeFit shape_centres, shape_contacts;
  // Only with Options::cell_shape == conic: the least-squares ellipse
  // through the contact points (conic_fitted: where it exists).
  ShapeFit shape_conic;
  SymmetricTensor stress_discs, stress_boundary;
  mechanics::Image walk_frame;     // the centre in the walk's frame is centre + box.translation(walk_frame), up to rounding
  std::uint32_t order = 0;         // number of boundary edges
  bool simple = true;              // no disc met twice
  bool contractible = true;        // a topological disc: net image offset zero and area > 0
  CellKind kind = CellKind::interior;
  bool conic_fitted = false;
};

// The shape and stress that Options::cell_shape and Options::cell_stress
// choose (for conic, the centres ellipse where the fit failed), analysed,
// with their angle difference.
struct ChosenMeasures {
  ShapeFit shape;
  PrincipalStress stress;
  double dtheta = NAN;      // stress.theta - shape.theta in [-pi/2, pi/2)
  double tau_over_p = NAN;  // stress.h * sin(2 dtheta)
};
ChosenMeasures chosen_measures(const CellMeasures& cell, const Options& options);
// The same from both cell stresses, already analysed (principal_stress).
ChosenMeasures chosen_measures(const CellMeasures& cell, const Options& options, const PrincipalStress& discs,
                               const PrincipalStress& boundary);

struct DiscMeasures {
  int z = 0;             // mechanics::Backbone::z
  bool rattler = true;
  bool outline = false;  // on an open face: no enclosed area
  double area = 0;       // A^g; 0 for rattlers, NaN on the outline
  Eigen::Matrix2d moment = Eigen::Matrix2d::Zero();  // -sum l (x) f = A^g sigma^g; 0 for rattlers
  double torque_residual = NAN;  // |sum l x f| / sum |l||f|; NaN for rattlers or no force
  double net_force = NAN;        // |sum f|
  // Full sigma^g = moment / A^g; NaN for rattlers and A^g = 0.
  Eigen::Matrix2d stress() const {
    return rattler || area == 0 ? Eigen::Matrix2d::Constant(NAN) : Eigen::Matrix2d(moment / area);
  }
};

struct Invariants {
  long euler = 0;                    // V - E + F of the plane graph (wall vertices and segments counted)
  long euler_expected = 0;           // 0 on the torus; 1 + C = 2 on the plane or a cylinder
  std::size_t sum_order = 0;         // sum over cells of n
  std::size_t twice_edges = 0;       // 2E
  // The region the disc areas tile: lx ly on the torus; otherwise the area
  // the open faces' outline walks bound.
  double region_area = 0;
  // |sum A^g (+ outline discs' shares + wall cells' triangles) - region| / region
  double area_sum_residual = 0;
  // |sum A^g sigma^g - M| / |M| (Frobenius), M = -sum d (x) f over backbone
  // contacts, with wall contacts (d to the touching point): an identity.
  double stress_sum_residual = 0;
  // |sum A^g sigma^g - V| / |sum A^g sigma^g|, V the virial of the boundary
  // and body forces (METHOD.md 8, measure_cells.cpp): 0 when balanced.
  double virial_sum_residual = 0;
  double max_torque_residual = 0;    // max over backbone discs of DiscMeasures::torque_residual
  double max_net_force_ratio = 0;    // max |net force| on a backbone disc / mean backbone |f|
  std::size_t n_noncontractible_faces = 0;
};

struct Measures {
  std::vector<CellMeasures> cells;
  std::vector<DiscMeasures> discs;
  Eigen::Matrix2d system_stress = Eigen::Matrix2d::Zero();           // all contacts
  Eigen::Matrix2d system_stress_backbone = Eigen::Matrix2d::Zero();  // backbone contacts
  double z_mean = NAN, z_std = NAN;  // over backbone discs (population standard deviation)
  std::map<std::size_t, std::size_t> order_histogram;  // measured cells (open faces of a bounded packing left out)
  std::size_t n_nonsimple_cells = 0;
  std::size_t n_open_cells = 0, n_wall_cells = 0;
  std::size_t n_outline_discs = 0;
  std::size_t n_cells_p_nonpositive = 0;  // chosen cell stress with p <= 0 (h is NaN)
  std::size_t n_cells_conic_fallback = 0; // cell_shape conic: cells given the centres ellipse
  Invariants invariants;
};

Measures measure_cells(const io::Packing& packing, const ContactNetwork& network, const PlaneGraph& graph,
                       const mechanics::Backbone& backbone, const Embedding& embedding, const Faces& faces,
                       const std::vector<Eigen::Vector2d>& body, const Options& options);

}  // namespace cellstress::geometry
