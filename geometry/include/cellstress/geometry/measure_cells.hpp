#pragma once
// measure_cells: every per-cell and per-disc quantity of METHOD.md sections
// 3-5 and the invariants that check them.
//
// Inputs: the packing, its contact network, backbone, embedding and faces,
// and the options (cell stress and shape choices).
// Outputs (Measures):
// - per cell (face): order, simple and contractible flags, centre (mean of
//   the boundary contact points, wrapped into the box), area V^c of the
//   polygon through the unwrapped disc centres, both shape fits, both cell
//   stresses; chosen_measures() gives the ones Options choose, with dtheta
//   and tau/p;
// - per disc: z, rattler flag, area A^g (signed polygon of its contact points
//   and the centres of the cells between them), A^g sigma^g = -sum l (x) f,
//   torque residual;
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
#include "cellstress/io/packing.hpp"
#include "cellstress/mechanics/backbone.hpp"
#include "cellstress/mechanics/box.hpp"

namespace cellstress::geometry {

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
  double area = 0;       // A^g; 0 for rattlers
  Eigen::Matrix2d moment = Eigen::Matrix2d::Zero();  // -sum l (x) f = A^g sigma^g; 0 for rattlers
  double torque_residual = NAN;  // |sum l x f| / sum |l||f|; NaN for rattlers or no force
  double net_force = NAN;        // |sum f|
  // Full sigma^g = moment / A^g; NaN for rattlers and A^g = 0.
  Eigen::Matrix2d stress() const {
    return rattler || area == 0 ? Eigen::Matrix2d::Constant(NAN) : Eigen::Matrix2d(moment / area);
  }
};

struct Invariants {
  long euler = 0;                    // V - E + F of the backbone
  std::size_t sum_order = 0;         // sum over cells of n
  std::size_t twice_edges = 0;       // 2E
  double area_sum_residual = 0;      // |sum A^g - lx ly| / (lx ly)
  double stress_sum_residual = 0;    // |sum A^g sigma^g - lx ly Sigma_bb| / |lx ly Sigma_bb| (Frobenius)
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
  std::map<std::size_t, std::size_t> order_histogram;
  std::size_t n_nonsimple_cells = 0;
  std::size_t n_cells_p_nonpositive = 0;  // chosen cell stress with p <= 0 (h is NaN)
  std::size_t n_cells_conic_fallback = 0; // cell_shape conic: cells given the centres ellipse
  Invariants invariants;
};

Measures measure_cells(const io::Packing& packing, const ContactNetwork& network, const mechanics::Backbone& backbone,
                       const Embedding& embedding, const Faces& faces, const Options& options);

}  // namespace cellstress::geometry
