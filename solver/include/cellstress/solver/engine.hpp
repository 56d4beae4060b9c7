#pragma once
// Engine: discrete-element dynamics of frictional discs in a doubly periodic
// rectangular box whose lengths change with time.
//
// - State is structure-of-arrays; at every neighbour-list rebuild the discs
//   are wrapped into the box and sorted into cell order (locality), so the
//   index of a disc changes: `id` keeps its identity.
// - Between rebuilds positions are not wrapped: each pair of the list carries
//   the image shift (sx, sy) of j fixed at the rebuild.
// - Half Verlet list (cell lists, skin), rebuilt when the non-affine
//   displacements plus the affine change of pair distances could have
//   consumed the skin.
// - Velocity Verlet. step(fx, fy) multiplies the box lengths by (fx, fy) after
//   the drift and rescales every centre affinely. One OpenMP parallel region
//   per step (none on one thread): drift, barrier, forces and kick.
// - Forces: the discs (in index order) are grouped in tiles, and runs of
//   whole tiles make one block per thread. The blocks' shares of the work
//   (pairs plus discs) follow the speed each thread has shown, measured
//   over the last steps: on a shared machine one core is often slower than
//   the other. Half list: a pair's partner j >= i, so a block's pairs reach
//   only its own and later blocks; a pair whose j is in a later block is
//   computed there too, as that block's ghost (with its own copy of the
//   spring, which stays the same bits), and acts there on j only. A block
//   runs its ghosts first and then its tiles in order, each tile in three
//   passes: every pair tested for contact without a branch (the outcome is
//   random for a branch predictor) and the touching ones listed; their
//   forces, stored per pair (pout) and added to disc i and, with the
//   opposite sign, to disc j (Newton's third law); then damping and kick of
//   the tile's discs, whose sums are complete. So every disc adds its terms
//   in pair order, as one sweep over all pairs would, and sums over discs
//   and pairs (stress, energies) go tile by tile, the tiles' sums in order.
//   Together: the same state gives the same result bit for bit, whatever
//   the number of threads and wherever the blocks' boundaries fall.
// - Hot loops are compiled twice on x86 (plain x86-64 and AVX2, chosen at
//   run time); no FMA, so both give the same bits. The portable path
//   (CMake option CELLSTRESS_PORTABLE_SIMD, and any other processor) uses
//   GCC vector extensions and std::sqrt only, once, with the same bits.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "cellstress/mechanics/backbone.hpp"
#include "cellstress/mechanics/box.hpp"
#include "cellstress/mechanics/cell_grid.hpp"
#include "cellstress/mechanics/contact_law.hpp"
#include "cellstress/mechanics/lanes.hpp"
#include "cellstress/mechanics/pair_geometry.hpp"

namespace cellstress::solver {

using mechanics::LinearCoulombLaw;
using mechanics::Vec4;

struct EngineSettings {
  LinearCoulombLaw law;
  double dt = 0;
  double skin = 0.3;
  double density = 1;
  double drag_rate = 0;      // background drag: F = -drag_rate m v, T = -drag_rate I omega
  double local_damping = 0;  // Cundall: F_a -= alpha |F_a| sign(v_a), per component
};

// What the pair loop leaves for pair p: force on i (the force on j is its
// opposite) and the torques on i and j. One struct, so that the sum over the
// pairs in which a disc is second reads one cache line per pair.
struct PairOutput {
  double fx = 0, fy = 0, ti = 0, tj = 0;
};

// Sums over all discs/pairs after a force evaluation.
struct Totals {
  double sxx = 0, syy = 0, sxy = 0, syx = 0;  // system stress (compression positive), contacts only
  double kinetic = 0;                          // translational + rotational
  double elastic = 0;                          // 1/2 kn delta^2 + 1/2 kt xi^2 over contacts
  long contacts = 0;                           // pairs with overlap > 0
  double max_overlap = 0;
};

// One pair of the neighbour list, as read from outside the engine.
struct PairView {
  std::size_t i = 0, j = 0;  // first member (the row owning the pair) and partner, current order
  mechanics::Image image;    // image of j, fixed at the last rebuild
  double spring = 0;         // tangential spring elongation xi
  double fn = 0;             // normal force of the last evaluation (> 0: a contact)
  PairOutput force;          // last forces; read only for a contact (fn > 0)
  bool contact() const { return fn > 0; }
};

class CheckpointWriter;
class CheckpointReader;

class Engine {
 public:
  Engine() = default;
  // Takes the discs (centres anywhere, wrapped here), sets masses from
  // density, builds the neighbour list and evaluates the initial forces.
  void init(const EngineSettings& s, double box_x, double box_y, std::vector<double> x0, std::vector<double> y0,
            std::vector<double> r0, std::vector<std::int64_t> ids);

  // One velocity-Verlet step; box lengths are multiplied by (scale_x, scale_y).
  void step(double scale_x, double scale_y);

  // Changes from outside, in the current disc order (sizes as size(), pair
  // order as pairs()). Each re-evaluates the forces and totals at once (box
  // fixed, no kick), so what is read afterwards belongs to the new state.
  // The neighbour list stays: moves must stay well within the skin.
  void set_positions(std::vector<double> x, std::vector<double> y);
  void set_velocities(std::vector<double> vx, std::vector<double> vy, std::vector<double> omega);
  void set_springs(std::vector<double> springs);
  // Positions and springs of a static state, velocities zero (the polish).
  void set_static_state(std::vector<double> x, std::vector<double> y, std::vector<double> springs);

  // Discs, indexed by the current sort order (it changes at every rebuild;
  // id() keeps the identities). Positions are not wrapped between rebuilds.
  const std::vector<double>& x() const { return x_; }
  const std::vector<double>& y() const { return y_; }
  const std::vector<double>& vx() const { return vx_; }
  const std::vector<double>& vy() const { return vy_; }
  const std::vector<double>& omega() const { return omega_; }
  const std::vector<double>& r() const { return r_; }
  // Forces and torques of the last evaluation, damping included.
  const std::vector<double>& fx() const { return fx_; }
  const std::vector<double>& fy() const { return fy_; }
  const std::vector<double>& torque() const { return torque_; }
  const std::vector<std::int64_t>& id() const { return id_; }
  double lx() const { return lx_; }
  double ly() const { return ly_; }
  mechanics::Box box() const { return {lx_, ly_}; }
  const EngineSettings& settings() const { return settings_; }
  const Totals& totals() const { return totals_; }
  long rebuilds() const { return rebuilds_; }

  std::size_t size() const { return x_.size(); }
  std::size_t pair_count() const { return pj_.size(); }
  // Every pair of the list, in pair order (by first member, then as listed).
  std::vector<PairView> pairs() const;
  // The contacts (pairs with fn > 0) in pair order, as find_backbone takes them.
  std::vector<mechanics::DiscPair> contacts() const;
  // The tangential springs, in pair order.
  const std::vector<double>& springs() const { return pxi_; }
  // Branch vector of a pair (from i to the image of j), current positions.
  mechanics::Vector2 branch(const PairView& pair) const {
    return mechanics::branch_vector(box(), {x_[pair.i], y_[pair.i]}, {x_[pair.j], y_[pair.j]}, pair.image);
  }

  // The whole state (discs, list, springs, last forces, rebuild reference,
  // totals) into and out of a checkpoint, in one fixed order. read_checkpoint
  // checks the arrays' sizes and indices (CheckpointReader::fail otherwise)
  // and recomputes what follows from them.
  void write_checkpoint(CheckpointWriter& out) const;
  void read_checkpoint(CheckpointReader& in, const EngineSettings& s);

 private:
  // Discs (all arrays indexed by current position in the sort order).
  std::vector<double> x_, y_, vx_, vy_, omega_, r_;
  std::vector<double> fx_, fy_, torque_;  // forces of the last evaluation (damping included)
  std::vector<double> mass_, inertia_;
  std::vector<std::int64_t> id_;
  double lx_ = 0, ly_ = 0;

  // Half neighbour list in CSR form: pairs of disc i are [row_[i], row_[i+1]).
  // For a pair p: partner j, image shift, tangential spring, normal force
  // (> 0 for a contact) and, for a contact only, its last forces (the pout_
  // of a pair not in contact is left from an earlier step: read pfn_ first).
  std::vector<std::int64_t> row_;
  std::vector<std::int32_t> pj_;
  std::vector<std::int8_t> psx_, psy_;
  std::vector<double> pxi_;
  std::vector<PairOutput> pout_;
  std::vector<double> pfn_;
  // Pairs in which disc j is the second member, ascending: [col_[j], col_[j+1]) of col_pair_.
  std::vector<std::int64_t> col_, col_pair_;

  // Reference state of the last rebuild (non-affine displacement check).
  std::vector<double> x_ref_, y_ref_;
  double lx_ref_ = 0, ly_ref_ = 0;
  long rebuilds_ = 0;

  EngineSettings settings_;
  Totals totals_;

  // Forces and totals for the current state, after it was set from outside
  // (no box change, no kick: a step does its own in its pair loop).
  void compute_forces();
  // Rebuilds the neighbour list now (wrap, sort, list, carry the springs over).
  void rebuild();
  // Recomputes what follows from the stored arrays (column index, largest
  // radius, per-pair constants): after they were read from a checkpoint.
  void restore_derived();
  mechanics::Image image_of(std::size_t p) const { return {psx_[p], psy_[p]}; }
  // The fields of the checkpoint in their order, for both directions.
  template <class Self, class Field>
  static void checkpoint_fields(Self& self, Field&& field);

  // Two lanes (x, y) of one SSE2 register (GCC/Clang vector extension).
  using Vec2 = double __attribute__((vector_size(16)));
  // What the pair loop reads of a disc, in one cache line: a copy of the
  // disc arrays taken at the drift (mirror_discs after other changes),
  // and the inverse mass and moment of inertia, which the drift and the kick
  // then read from the same line.
  struct alignas(64) DiscView {
    Vec2 position, velocity;
    double omega, r;
    double inv_mass, inv_inertia;
  };
  // What the pair loop reads of a pair besides its history.
  struct PairKey {
    Vec2 shift;         // image shift of j (psx, psy)
    double gamma_n;     // normal dashpot
    std::int32_t i, j;  // first member (its row), partner (pj)
  };
  struct DiscMasses {
    double mass, inertia;
  };
  // Force and torque gathered on a disc by the pair loop.
  struct DiscSum {
    Vec2 force;
    double torque;
  };
  // What one block of discs (a run of whole tiles, one per thread) keeps:
  // its largest squared non-affine displacement; its ghost pairs (pairs of
  // earlier blocks whose partner j is in this block, ascending) with their
  // own copy of the spring; its work (discs + pairs + ghosts) and the work
  // and seconds of its drifts and pair loops since the last balance. Own
  // cache lines: each thread writes its own.
  struct alignas(64) BlockPart {
    double max_d2 = 0;
    std::vector<std::int64_t> ghost_pairs;
    std::vector<double> ghost_springs;
    double work = 0, work_done = 0, seconds = 0;
    std::vector<std::int64_t> contacts;  // scratch of the pair loop: the pairs in contact
  };
  // Discs in tiles of tile_discs (in index order; the last one shorter): the
  // unit of the pair loop (what a tile's two passes touch, about 90 bytes a
  // pair, stays in a 512 KiB L2 cache) and of the blocks' boundaries.
  static constexpr std::size_t tile_discs = 256;
  // Sums of one tile: over the pairs whose first member is in the tile and
  // over its discs. Own cache lines: neighbouring tiles may be in two blocks.
  struct alignas(64) TileTotals {
    Totals totals;
  };
  // Constants of one force evaluation.
  struct ForcePass {
    double ex, ey;        // affine relative displacement per unit branch component
    double kick;          // velocity kick F kick / m after the forces
    double box_x, box_y;  // box lengths of this evaluation
  };

  mechanics::CellGrid neighbour_grid() const;  // cells at least 2 r_max + skin wide
  void build_pairs();
  void rebuild_columns();
  void derive_constants();  // disc masses, pair keys, disc views; blocks invalid
  void mirror_discs(std::size_t begin, std::size_t end);  // disc views from the disc arrays
  // Cuts the tiles into `blocks` blocks, block b with about the share
  // block_share_[b] of the pairs + discs (equal shares first), and lists
  // their ghosts; nothing to do while the blocks are valid.
  void prepare_blocks(int blocks);
  void cut_blocks();     // block_begin_ from block_share_
  void assign_ghosts();  // ghost pairs, ghost springs and work of every block
  // Shares in proportion to the speed (work per second) each block's thread
  // has shown since the last balance, half way from the old shares; cuts
  // again when a boundary moves.
  void balance_blocks();
  // Whether displacements (largest squared non-affine one: max_d2) and the
  // box change since the rebuild (box now box_x, box_y) could have brought an
  // unlisted pair into contact.
  bool skin_used_up(double max_d2, double box_x, double box_y) const;
  // Pieces of a step for block b, run by one thread inside a parallel region.
  void drift_block(std::size_t b, double scale_x, double scale_y, double ax, double ay);
  void pair_block(std::size_t b, const ForcePass& pass);
  // Constants of a pair loop, as values: the loop stores doubles, which
  // could alias the settings.
  struct PairConstants {
    LinearCoulombLaw law;
    double dt, tangential_ratio;
    Vec2 box, affine;  // box lengths; affine relative displacement per unit branch component
  };
  // Four touching pairs' forces at once, one pair per lane: the same
  // arithmetic (so the same bits) for the block owning a pair and for its
  // ghost, whatever lane the pair falls in. k: the pairs; xi: their springs
  // (returned updated). A batch of fewer pairs repeats one of them. Vec4:
  // contact_law.hpp.
  struct PairBatch {
    Vec4 branch_x, branch_y;  // from i to the image of j
    Vec4 fi_x, fi_y;          // force on i (on j: -fi)
    Vec4 ti, tj, fn, overlap, xi;
  };
  static PairBatch evaluate_pairs(const PairKey (&k)[4], const DiscView* disc, Vec4 xi, const PairConstants& c);
  // Ghost springs from the pairs' springs (after these were set from outside).
  void copy_ghost_springs();
  // Drag and local damping rates (settings) and the velocity kick, as
  // values: the loops store doubles, which could alias the settings.
  struct Damping {
    double drag, alpha, kick;
  };
  // Damping, stored force and kick of disc i (view di, before the kick) with
  // contact force F and torque T; returns its kinetic energy after the kick.
  double finish_disc(std::size_t i, const DiscView& di, Vec2 F, double T, const Damping& damping);
  void sum_totals();

  double r_max_ = 0;  // largest radius (radii never change)
  std::vector<DiscMasses> disc_masses_;
  std::vector<DiscView> disc_view_;
  std::vector<PairKey> pair_key_;
  std::vector<DiscSum> disc_sum_;
  std::vector<std::size_t> block_begin_;  // blocks: [block_begin_[b], block_begin_[b + 1])
  std::vector<double> block_share_;       // fraction of the work for each block
  bool blocks_valid_ = false;
  long steps_since_balance_ = 0;
  std::vector<BlockPart> parts_;  // one per block
  std::vector<TileTotals> tile_totals_;
};

// Smallest binary-collision time pi sqrt(m_eff / kn) for discs of radius
// r_min (the stiffest contact) at the given density.
double contact_time(double kn, double r_min, double density);

}  // namespace cellstress::solver
