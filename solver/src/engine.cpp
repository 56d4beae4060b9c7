#include "cellstress/solver/engine.hpp"

#include "cellstress/mechanics/lanes.hpp"
#include "checkpoint_stream.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <numeric>
#include <stdexcept>

namespace cellstress::solver {
namespace {

// The hot loops (drift, pairs) twice on x86: plain x86-64 and AVX2, chosen
// at run time; once, for the compiler's target, on the portable path.
#if CELLSTRESS_X86_LANES
#define HOT_LOOP __attribute__((target_clones("avx2", "default")))
#else
#define HOT_LOOP
#endif

// Below this many discs a parallel region costs more than it saves.
constexpr std::size_t parallel_threshold = 2048;

// Steps between two balances of the blocks' work against their threads' speed.
constexpr long balance_interval = 50;

// Threads of the parallel regions (one block of discs each).
int team_size(std::size_t n) { return n >= parallel_threshold ? omp_get_max_threads() : 1; }

using Vec2 = double __attribute__((vector_size(16)));
double dot(Vec2 a, Vec2 b) {
  const Vec2 p = a * b;
  return p[0] + p[1];
}

// Whether the discs di and dj of pair key k overlap (the pair loop's
// contact test, for a pair and for its ghost alike).
template <class Key, class View>
[[gnu::always_inline]] inline bool touches(const Key& k, const View& di, const View& dj, Vec2 box) {
  const Vec2 d = dj.position + k.shift * box - di.position;
  return mechanics::overlapping(d[0], d[1], di.r, dj.r);
}

// v if keep, else +0, without a branch.
double kept_or_zero(double v, bool keep) {
  std::uint64_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  bits &= -static_cast<std::uint64_t>(keep);
  std::memcpy(&v, &bits, sizeof v);
  return v;
}

template <class T>
void permute(std::vector<T>& a, const std::vector<std::size_t>& order) {
  std::vector<T> out(a.size());
  for (std::size_t k = 0; k < order.size(); ++k) out[k] = a[order[k]];
  a.swap(out);
}

struct HistoryItem {
  std::int64_t i, j;
  mechanics::Image image;  // of j
  double xi;
};

// A pair is stored once: from the lower index, and for a disc touching its
// own image with the image after (0, 0) (+x, or +y when its x is 0).
void canonicalize(HistoryItem& h) {
  if (h.i > h.j || (h.i == h.j && h.image < mechanics::Image{})) {
    std::swap(h.i, h.j);  // the spring elongation is symmetric under the swap
    h.image = -h.image;
  }
}

}  // namespace

double contact_time(double kn, double r_min, double density) {
  const double m_min = density * M_PI * r_min * r_min;
  return M_PI * std::sqrt(0.5 * m_min / kn);
}

void Engine::init(const EngineSettings& s, double box_x, double box_y, std::vector<double> x0, std::vector<double> y0,
                  std::vector<double> r0, std::vector<std::int64_t> ids) {
  settings_ = s;
  lx_ = box_x;
  ly_ = box_y;
  x_ = std::move(x0);
  y_ = std::move(y0);
  r_ = std::move(r0);
  id_ = std::move(ids);
  const std::size_t n = x_.size();
  if (y_.size() != n || r_.size() != n || id_.size() != n) throw std::invalid_argument("Engine::init: array sizes differ");
  vx_.assign(n, 0);
  vy_.assign(n, 0);
  omega_.assign(n, 0);
  fx_.assign(n, 0);
  fy_.assign(n, 0);
  torque_.assign(n, 0);
  mass_.resize(n);
  inertia_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    mass_[i] = s.density * M_PI * r_[i] * r_[i];
    inertia_[i] = 0.5 * mass_[i] * r_[i] * r_[i];
  }
  r_max_ = n ? *std::max_element(r_.begin(), r_.end()) : 0;
  row_.assign(n + 1, 0);
  rebuild();
  compute_forces();
}

void Engine::derive_constants() {
  const std::size_t n = size();
  disc_masses_.resize(n);
  for (std::size_t i = 0; i < n; ++i) disc_masses_[i] = {mass_[i], inertia_[i]};
  pair_key_.resize(pair_count());
  for (std::size_t i = 0; i < n; ++i)
    for (std::int64_t p = row_[i]; p < row_[i + 1]; ++p) {
      const double mj = mass_[pj_[p]];
      const double gamma_n = settings_.law.normal_dashpot(mass_[i] * mj / (mass_[i] + mj));
      pair_key_[p] = PairKey{{static_cast<double>(psx_[p]), static_cast<double>(psy_[p])}, gamma_n,
                             static_cast<std::int32_t>(i), pj_[p]};
    }
  disc_view_.resize(n);
  disc_sum_.resize(n);
  mirror_discs(0, n);
  blocks_valid_ = false;
}

void Engine::mirror_discs(std::size_t begin, std::size_t end) {
  for (std::size_t i = begin; i < end; ++i)
    disc_view_[i] = DiscView{{x_[i], y_[i]}, {vx_[i], vy_[i]}, omega_[i], r_[i], 1 / mass_[i], 1 / inertia_[i]};
}

void Engine::prepare_blocks(int blocks) {
  if (blocks_valid_ && parts_.size() == static_cast<std::size_t>(blocks)) return;
  if (block_share_.size() != static_cast<std::size_t>(blocks)) block_share_.assign(blocks, 1.0 / blocks);
  parts_.resize(blocks);
  tile_totals_.resize((size() + tile_discs - 1) / tile_discs);
  cut_blocks();
  assign_ghosts();
  steps_since_balance_ = 0;
  blocks_valid_ = true;
}

void Engine::cut_blocks() {
  const std::size_t n = size(), tiles = tile_totals_.size(), blocks = block_share_.size();
  auto work_before_tile = [&](std::size_t t) {
    const std::size_t i = std::min(n, t * tile_discs);
    return static_cast<double>(row_[i]) + static_cast<double>(i);
  };
  block_begin_.assign(blocks + 1, n);
  block_begin_[0] = 0;
  double goal = 0;
  std::size_t t = 0;
  for (std::size_t b = 1; b < blocks; ++b) {
    goal += work_before_tile(tiles) * block_share_[b - 1];
    while (t < tiles && work_before_tile(t + 1) <= goal) ++t;  // the tile boundary nearest the goal
    if (t < tiles && goal - work_before_tile(t) > work_before_tile(t + 1) - goal) ++t;
    block_begin_[b] = std::min(n, t * tile_discs);
  }
}

void Engine::assign_ghosts() {
  for (std::size_t b = 0; b < parts_.size(); ++b) {
    BlockPart& part = parts_[b];
    const std::size_t begin = block_begin_[b], end = block_begin_[b + 1];
    const std::int64_t own_pairs_begin = row_[begin];
    part.ghost_pairs.clear();
    for (std::size_t j = begin; j < end; ++j)
      for (std::int64_t q = col_[j]; q < col_[j + 1] && col_pair_[q] < own_pairs_begin; ++q)
        part.ghost_pairs.push_back(col_pair_[q]);
    std::sort(part.ghost_pairs.begin(), part.ghost_pairs.end());
    part.ghost_springs.resize(part.ghost_pairs.size());
    part.work = static_cast<double>(end - begin) + static_cast<double>(row_[end] - own_pairs_begin) +
                static_cast<double>(part.ghost_pairs.size());
    std::int64_t tile_pairs = 0;
    for (std::size_t i = begin; i < end; i += tile_discs)
      tile_pairs = std::max(tile_pairs, row_[std::min(end, i + tile_discs)] - row_[i]);
    part.contacts.resize(static_cast<std::size_t>(tile_pairs) + 1);
  }
  copy_ghost_springs();
}

void Engine::balance_blocks() {
  double speed_sum = 0;
  std::vector<double> speed(parts_.size());
  for (std::size_t b = 0; b < parts_.size(); ++b) {
    speed[b] = parts_[b].seconds > 0 ? parts_[b].work_done / parts_[b].seconds : 0;
    speed_sum += speed[b];
  }
  for (auto& part : parts_) part.work_done = part.seconds = 0;
  steps_since_balance_ = 0;
  if (!(speed_sum > 0) || std::any_of(speed.begin(), speed.end(), [](double v) { return !(v > 0); })) return;
  for (std::size_t b = 0; b < parts_.size(); ++b) block_share_[b] = 0.5 * (block_share_[b] + speed[b] / speed_sum);
  const std::vector<std::size_t> old_begin = block_begin_;
  cut_blocks();
  if (block_begin_ != old_begin) assign_ghosts();
}

void Engine::copy_ghost_springs() {
  for (auto& part : parts_)
    for (std::size_t g = 0; g < part.ghost_pairs.size(); ++g) part.ghost_springs[g] = pxi_[part.ghost_pairs[g]];
}

bool Engine::skin_used_up(double max_d2, double box_x, double box_y) const {
  const double s_min = std::min({box_x / lx_ref_, box_y / ly_ref_, 1.0});
  const double s_max = std::max({box_x / lx_ref_, box_y / ly_ref_, 1.0});
  const double affine = std::max(1 - s_min, s_max - 1) * (2 * r_max_ + settings_.skin);
  return 2 * std::sqrt(max_d2) + affine >= settings_.skin;
}

std::vector<PairView> Engine::pairs() const {
  std::vector<PairView> out(pair_count());
  for (std::size_t i = 0; i < size(); ++i)
    for (std::int64_t p = row_[i]; p < row_[i + 1]; ++p)
      out[p] = PairView{i, static_cast<std::size_t>(pj_[p]), image_of(p), pxi_[p], pfn_[p], pout_[p]};
  return out;
}

std::vector<mechanics::DiscPair> Engine::contacts() const {
  std::vector<mechanics::DiscPair> out;
  for (std::size_t i = 0; i < size(); ++i)
    for (std::int64_t p = row_[i]; p < row_[i + 1]; ++p)
      if (pfn_[p] > 0) out.push_back({i, static_cast<std::size_t>(pj_[p])});
  return out;
}

void Engine::set_positions(std::vector<double> x, std::vector<double> y) {
  if (x.size() != size() || y.size() != size()) throw std::invalid_argument("Engine::set_positions: sizes differ");
  x_ = std::move(x);
  y_ = std::move(y);
  compute_forces();
}

void Engine::set_velocities(std::vector<double> vx, std::vector<double> vy, std::vector<double> omega) {
  if (vx.size() != size() || vy.size() != size() || omega.size() != size())
    throw std::invalid_argument("Engine::set_velocities: sizes differ");
  vx_ = std::move(vx);
  vy_ = std::move(vy);
  omega_ = std::move(omega);
  compute_forces();
}

void Engine::set_springs(std::vector<double> springs) {
  if (springs.size() != pair_count()) throw std::invalid_argument("Engine::set_springs: size differs");
  pxi_ = std::move(springs);
  compute_forces();
}

void Engine::set_static_state(std::vector<double> x, std::vector<double> y, std::vector<double> springs) {
  if (x.size() != size() || y.size() != size() || springs.size() != pair_count())
    throw std::invalid_argument("Engine::set_static_state: sizes differ");
  x_ = std::move(x);
  y_ = std::move(y);
  pxi_ = std::move(springs);
  std::fill(vx_.begin(), vx_.end(), 0.0);
  std::fill(vy_.begin(), vy_.end(), 0.0);
  std::fill(omega_.begin(), omega_.end(), 0.0);
  compute_forces();
}

template <class Self, class Field>
void Engine::checkpoint_fields(Self& e, Field&& f) {
  f(e.x_), f(e.y_), f(e.vx_), f(e.vy_), f(e.omega_), f(e.r_), f(e.fx_), f(e.fy_), f(e.torque_), f(e.mass_);
  f(e.inertia_), f(e.id_), f(e.lx_), f(e.ly_), f(e.row_), f(e.pj_), f(e.psx_), f(e.psy_), f(e.pxi_), f(e.pout_);
  f(e.pfn_), f(e.x_ref_), f(e.y_ref_), f(e.lx_ref_), f(e.ly_ref_), f(e.rebuilds_);
  auto& t = e.totals_;
  f(t.sxx), f(t.syy), f(t.sxy), f(t.syx), f(t.kinetic), f(t.elastic), f(t.contacts), f(t.max_overlap);
}

void Engine::write_checkpoint(CheckpointWriter& out) const {
  checkpoint_fields(*this, [&out](const auto& v) { out.put(v); });
}

void Engine::read_checkpoint(CheckpointReader& in, const EngineSettings& s) {
  Engine e;
  checkpoint_fields(e, [&in](auto& v) { in.get(v); });
  const std::size_t n = e.x_.size();
  const bool sizes_ok = e.y_.size() == n && e.vx_.size() == n && e.vy_.size() == n && e.omega_.size() == n &&
                        e.r_.size() == n && e.fx_.size() == n && e.fy_.size() == n && e.torque_.size() == n &&
                        e.mass_.size() == n && e.inertia_.size() == n && e.id_.size() == n &&
                        e.row_.size() == n + 1 && e.x_ref_.size() == n && e.y_ref_.size() == n &&
                        e.row_.front() == 0 && std::is_sorted(e.row_.begin(), e.row_.end()) &&
                        static_cast<std::size_t>(e.row_.back()) == e.pj_.size() && e.psx_.size() == e.pj_.size() &&
                        e.psy_.size() == e.pj_.size() && e.pxi_.size() == e.pj_.size() &&
                        e.pout_.size() == e.pj_.size() && e.pfn_.size() == e.pj_.size();
  if (!sizes_ok) CheckpointReader::fail("inconsistent array sizes");
  for (auto j : e.pj_)
    if (j < 0 || static_cast<std::size_t>(j) >= n) CheckpointReader::fail("neighbour index out of range");
  e.settings_ = s;
  e.restore_derived();
  *this = std::move(e);
}

void Engine::rebuild() {
  const std::size_t n = size();
  // Springs to carry over, in terms of the discs' identities.
  std::vector<HistoryItem> history;
  for (std::size_t i = 0; i + 1 < row_.size(); ++i)
    for (std::int64_t p = row_[i]; p < row_[i + 1]; ++p)
      if (pxi_[p] != 0) history.push_back({static_cast<std::int64_t>(i), pj_[p], image_of(p), pxi_[p]});

  // Into the box; a pair's image of j moves with the periods each disc came back by.
  const mechanics::Box periodic = box();
  std::vector<mechanics::Image> came_from(n);
  for (std::size_t i = 0; i < n; ++i) {
    const mechanics::WrappedPoint wrapped = periodic.wrap(x_[i], y_[i]);
    x_[i] = wrapped.position.x;
    y_[i] = wrapped.position.y;
    came_from[i] = wrapped.image;
  }
  for (auto& h : history) h.image = h.image + came_from[h.j] - came_from[h.i];

  // Cell order (the grid's order is stable, so a sorted state stays as it is).
  const std::vector<std::size_t> order = neighbour_grid().points_in_cell_order();
  std::vector<std::int64_t> new_index(n);
  for (std::size_t k = 0; k < n; ++k) new_index[order[k]] = static_cast<std::int64_t>(k);
  for (auto* a : {&x_, &y_, &vx_, &vy_, &omega_, &r_, &fx_, &fy_, &torque_, &mass_, &inertia_}) permute(*a, order);
  permute(id_, order);
  for (auto& h : history) {
    h.i = new_index[h.i];
    h.j = new_index[h.j];
    canonicalize(h);
  }

  build_pairs();

  pxi_.assign(pair_count(), 0);
  for (const auto& h : history) {
    for (std::int64_t p = row_[h.i]; p < row_[h.i + 1]; ++p) {
      if (pj_[p] == h.j && image_of(p) == h.image) {
        pxi_[p] = h.xi;
        break;
      }
    }
  }
  const std::size_t np = pair_count();
  pout_.assign(np, PairOutput{});
  pfn_.assign(np, 0);
  rebuild_columns();
  derive_constants();
  x_ref_ = x_;
  y_ref_ = y_;
  lx_ref_ = lx_;
  ly_ref_ = ly_;
  ++rebuilds_;
}

mechanics::CellGrid Engine::neighbour_grid() const {
  return mechanics::CellGrid(box(), 2 * r_max_ + settings_.skin, size(),
                                     [&](std::size_t i) { return mechanics::Vector2{x_[i], y_[i]}; });
}

void Engine::build_pairs() {
  const std::size_t n = size();
  const double skin = settings_.skin;
  const mechanics::CellGrid grid = neighbour_grid();
  const int nthreads = n >= parallel_threshold ? omp_get_max_threads() : 1;
  std::vector<std::vector<std::int32_t>> part_j(nthreads);
  std::vector<std::vector<std::int8_t>> part_sx(nthreads), part_sy(nthreads);
  std::vector<std::int64_t> count(n + 1, 0);
#pragma omp parallel num_threads(nthreads)
  {
    const int t = omp_get_thread_num();
    const int nt = omp_get_num_threads();
    const std::size_t begin = n * t / nt, end = n * (t + 1) / nt;
    auto& lj = part_j[t];
    auto& lsx = part_sx[t];
    auto& lsy = part_sy[t];
    auto consider = [&](std::size_t i, std::size_t j, int sx, int sy) {
      const double dx = x_[j] + sx * lx_ - x_[i], dy = y_[j] + sy * ly_ - y_[i];
      const double c = r_[i] + r_[j] + skin;
      if (dx * dx + dy * dy < c * c) {
        lj.push_back(static_cast<std::int32_t>(j));
        lsx.push_back(static_cast<std::int8_t>(sx));
        lsy.push_back(static_cast<std::int8_t>(sy));
        return 1;
      }
      return 0;
    };
    // The neighbour cells of the current cell, walked once for all its discs
    // (the discs are in cell order).
    struct NeighbourCell {
      const std::size_t *first, *last;
      mechanics::Image image;
    };
    std::vector<NeighbourCell> neighbours;
    std::size_t neighbours_of = grid.cell_count();
    // A half list: each pair once, with j > i, and each nonzero image of a
    // disc with itself (a small box) once, the one that points up or right.
    for (std::size_t i = begin; i < end; ++i) {
      if (grid.cell_of(i) != neighbours_of) {
        neighbours_of = grid.cell_of(i);
        neighbours.clear();
        grid.for_each_neighbour_cell(neighbours_of, [&](const std::size_t* first, const std::size_t* last,
                                                        mechanics::Image image) {
          if (first != last) neighbours.push_back({first, last, image});
        });
      }
      std::int64_t c = 0;
      for (const NeighbourCell& cell : neighbours) {
        // The first j to take: j > i, or j >= i through an image that counts i with itself.
        const std::size_t from = cell.image.x > 0 || (cell.image.x == 0 && cell.image.y > 0) ? i : i + 1;
        if (cell.last[-1] < from) continue;  // (in cell order, most cells lie wholly on one side of i)
        for (const std::size_t* j = *cell.first >= from ? cell.first : std::lower_bound(cell.first, cell.last, from);
             j != cell.last; ++j)
          c += consider(i, *j, cell.image.x, cell.image.y);
      }
      count[i + 1] = c;
    }
  }
  row_.assign(n + 1, 0);
  std::partial_sum(count.begin(), count.end(), row_.begin());
  pj_.clear();
  psx_.clear();
  psy_.clear();
  for (int t = 0; t < nthreads; ++t) {
    pj_.insert(pj_.end(), part_j[t].begin(), part_j[t].end());
    psx_.insert(psx_.end(), part_sx[t].begin(), part_sx[t].end());
    psy_.insert(psy_.end(), part_sy[t].begin(), part_sy[t].end());
  }
}

void Engine::restore_derived() {
  r_max_ = size() ? *std::max_element(r_.begin(), r_.end()) : 0;
  rebuild_columns();
  derive_constants();
}

void Engine::rebuild_columns() {
  const std::size_t n = size();
  col_.assign(n + 1, 0);
  for (auto j : pj_) ++col_[j + 1];
  std::partial_sum(col_.begin(), col_.end(), col_.begin());
  col_pair_.assign(pj_.size(), 0);
  std::vector<std::int64_t> fill(col_.begin(), col_.end() - 1);
  for (std::size_t p = 0; p < pj_.size(); ++p) col_pair_[fill[pj_[p]]++] = static_cast<std::int64_t>(p);
}

void Engine::step(double scale_x, double scale_y) {
  const int threads = team_size(size());
  prepare_blocks(threads);
  if (threads > 1 && ++steps_since_balance_ >= balance_interval) balance_blocks();
  // Affine image of the reference positions after this step's box change.
  const double ax = lx_ * scale_x / lx_ref_, ay = ly_ * scale_y / ly_ref_;
  const double box_x = lx_ * scale_x, box_y = ly_ * scale_y;
  const ForcePass pass{(scale_x - 1) / scale_x, (scale_y - 1) / scale_y, 0.5 * settings_.dt, box_x, box_y};
  // What each thread of the team does. One thread calls it outside a
  // parallel region, where the barriers and the single cost nothing (an
  // inactive region and its barrier cost about 2 us per step in libgomp);
  // inside a caller's region it needs a region of its own, or the barriers
  // would bind to the caller's team.
  auto phases = [&] {
    for (std::size_t b = omp_get_thread_num(); b < parts_.size(); b += omp_get_num_threads()) {
      const double start = omp_get_wtime();
      drift_block(b, scale_x, scale_y, ax, ay);
      parts_[b].seconds += omp_get_wtime() - start;
    }
#pragma omp barrier
    // Every thread reads the same displacements and takes the same branch:
    // the rebuild changes the reference box and the blocks only after the
    // barrier below, which every thread reaches once it has decided (a
    // thread still deciding would otherwise see the new reference, skip the
    // single and leave its partner waiting at it).
    double max_d2 = 0;
    for (const auto& part : parts_) max_d2 = std::max(max_d2, part.max_d2);
    if (skin_used_up(max_d2, box_x, box_y)) {
#pragma omp barrier
#pragma omp single
      {
        lx_ = box_x;
        ly_ = box_y;
        rebuild();
        prepare_blocks(threads);
      }
    }
    for (std::size_t b = omp_get_thread_num(); b < parts_.size(); b += omp_get_num_threads()) {
      const double start = omp_get_wtime();
      pair_block(b, pass);
      BlockPart& part = parts_[b];
      part.seconds += omp_get_wtime() - start;
      part.work_done += part.work;
    }
  };
  if (threads > 1 || omp_in_parallel()) {
#pragma omp parallel num_threads(threads)
    phases();
  } else {
    phases();
  }
  lx_ = box_x;
  ly_ = box_y;
  sum_totals();
}

void Engine::compute_forces() {
  const int threads = team_size(size());
  prepare_blocks(threads);
  const ForcePass pass{0, 0, 0, lx_, ly_};
  mirror_discs(0, size());  // positions, velocities or springs may have been set from outside
  copy_ghost_springs();
#pragma omp parallel num_threads(threads) if (threads > 1)
  for (std::size_t b = omp_get_thread_num(); b < parts_.size(); b += omp_get_num_threads()) pair_block(b, pass);
  sum_totals();
}

HOT_LOOP
void Engine::drift_block(std::size_t b, double scale_x, double scale_y, double ax, double ay) {
  const double dt = settings_.dt, half = 0.5 * dt;
  double max_d2 = 0;  // largest squared non-affine displacement since the rebuild
  for (std::size_t i = block_begin_[b]; i < block_begin_[b + 1]; ++i) {
    DiscView& view = disc_view_[i];  // radius and inverse masses stay
    const double wx = vx_[i] += fx_[i] * half * view.inv_mass;
    const double wy = vy_[i] += fy_[i] * half * view.inv_mass;
    const double w = omega_[i] += torque_[i] * half * view.inv_inertia;
    const double px = x_[i] = (x_[i] + wx * dt) * scale_x;
    const double py = y_[i] = (y_[i] + wy * dt) * scale_y;
    view.position = Vec2{px, py};
    view.velocity = Vec2{wx, wy};
    view.omega = w;
    const double dx = px - x_ref_[i] * ax, dy = py - y_ref_[i] * ay;
    max_d2 = std::max(max_d2, dx * dx + dy * dy);
  }
  parts_[b].max_d2 = max_d2;
}

[[gnu::always_inline]] inline double Engine::finish_disc(std::size_t i, const DiscView& di, Vec2 F, double T,
                                                         const Damping& damping) {
  const DiscMasses& c = disc_masses_[i];
  const double drag = damping.drag, alpha = damping.alpha, kick = damping.kick;
  if (drag > 0) {
    F -= drag * c.mass * di.velocity;
    T -= drag * c.inertia * di.omega;
  }
  if (alpha > 0) {
    auto sign = [](double v) { return v > 0 ? 1.0 : (v < 0 ? -1.0 : 0.0); };
    F[0] -= alpha * std::fabs(F[0]) * sign(di.velocity[0]);
    F[1] -= alpha * std::fabs(F[1]) * sign(di.velocity[1]);
    T -= alpha * std::fabs(T) * sign(di.omega);
  }
  fx_[i] = F[0];
  fy_[i] = F[1];
  torque_[i] = T;
  const Vec2 v = di.velocity + F * kick * di.inv_mass;
  const double w = di.omega + T * kick * di.inv_inertia;
  vx_[i] = v[0];
  vy_[i] = v[1];
  omega_[i] = w;
  return 0.5 * (c.mass * dot(v, v) + c.inertia * w * w);
}

[[gnu::always_inline]] inline Engine::PairBatch Engine::evaluate_pairs(const PairKey (&k)[4], const DiscView* disc,
                                                                         Vec4 xi, const PairConstants& c) {
  // Four (x, y) pairs to the vector of the x and the vector of the y.
  auto transpose = [](Vec2 a0, Vec2 a1, Vec2 a2, Vec2 a3, Vec4& first, Vec4& second) {
#if CELLSTRESS_X86_LANES
    const Vec4 even = __builtin_shufflevector(a0, a2, 0, 1, 2, 3), odd = __builtin_shufflevector(a1, a3, 0, 1, 2, 3);
    first = __builtin_shufflevector(even, odd, 0, 4, 2, 6);
    second = __builtin_shufflevector(even, odd, 1, 5, 3, 7);
#else
    first = Vec4{a0[0], a1[0], a2[0], a3[0]};
    second = Vec4{a0[1], a1[1], a2[1], a3[1]};
#endif
  };
  const DiscView &i0 = disc[k[0].i], &i1 = disc[k[1].i], &i2 = disc[k[2].i], &i3 = disc[k[3].i];
  const DiscView &j0 = disc[k[0].j], &j1 = disc[k[1].j], &j2 = disc[k[2].j], &j3 = disc[k[3].j];
  Vec4 pix, piy, vix, viy, wi, ri, pjx, pjy, vjx, vjy, wj, rj, sx, sy;
  transpose(i0.position, i1.position, i2.position, i3.position, pix, piy);
  transpose(i0.velocity, i1.velocity, i2.velocity, i3.velocity, vix, viy);
  transpose(Vec2{i0.omega, i0.r}, Vec2{i1.omega, i1.r}, Vec2{i2.omega, i2.r}, Vec2{i3.omega, i3.r}, wi, ri);
  transpose(j0.position, j1.position, j2.position, j3.position, pjx, pjy);
  transpose(j0.velocity, j1.velocity, j2.velocity, j3.velocity, vjx, vjy);
  transpose(Vec2{j0.omega, j0.r}, Vec2{j1.omega, j1.r}, Vec2{j2.omega, j2.r}, Vec2{j3.omega, j3.r}, wj, rj);
  transpose(k[0].shift, k[1].shift, k[2].shift, k[3].shift, sx, sy);
  const Vec4 gamma_n{k[0].gamma_n, k[1].gamma_n, k[2].gamma_n, k[3].gamma_n};

  const Vec4 dx = (pjx + sx * c.box[0]) - pix, dy = (pjy + sy * c.box[1]) - piy;
  const mechanics::PairGeometryOf<Vec4> g = mechanics::pair_geometry(dx, dy, ri, rj);
  const Vec4 dvx = vix - vjx, dvy = viy - vjy;
  mechanics::PairMotionOf<Vec4> motion;
  motion.overlap = g.overlap;
  motion.vn = dvx * g.nx + dvy * g.ny;
  motion.vt = (dvx * g.tx + dvy * g.ty) + wi * g.arm_i + wj * g.arm_j;
  motion.gamma_n = gamma_n;
  motion.gamma_t = gamma_n * c.tangential_ratio;
  const Vec4 affine_t = -((c.affine[0] * dx) * g.tx + (c.affine[1] * dy) * g.ty);
  const mechanics::PairForceOf<Vec4> f = c.law.evaluate(motion, xi, c.dt, affine_t);
  return PairBatch{dx,         dy,         f.ft * g.tx - f.fn * g.nx, f.ft * g.ty - f.fn * g.ny, g.arm_i * f.ft,
                   g.arm_j * f.ft, f.fn, g.overlap, xi};
}

HOT_LOOP
void Engine::pair_block(std::size_t b, const ForcePass& pass) {
  const std::size_t begin = block_begin_[b], end = block_begin_[b + 1];
  const DiscView* disc = disc_view_.data();
  const PairKey* key = pair_key_.data();
  DiscSum* gathered = disc_sum_.data();
  double* spring = pxi_.data();
  double* normal = pfn_.data();
  PairOutput* out = pout_.data();
  BlockPart& part = parts_[b];
  std::int64_t* contact = part.contacts.data();
  const LinearCoulombLaw law = settings_.law;
  const PairConstants constants{law, settings_.dt, law.tangential_dashpot_ratio(), {pass.box_x, pass.box_y}, {pass.ex, pass.ey}};
  const Vec2 box = constants.box;

  for (std::size_t i = begin; i < end; ++i) gathered[i] = DiscSum{};
  // Ghost pairs first: they come before the block's own pairs in pair order,
  // so every disc sums its terms in pair order, as in one sweep over all
  // pairs. Each ghost updates its own copy of the spring (the owner updates
  // the pair's at the same time, to the same bits) and acts on j only.
  // In batches of four touching ghosts, applied in ghost order.
  PairKey batch[4];
  std::size_t batch_ghost[4], batched = 0;
  auto apply_ghosts = [&] {
    Vec4 xi;
    for (std::size_t l = 0; l < 4; ++l) {
      if (l >= batched) batch[l] = batch[0];
      xi[l] = part.ghost_springs[batch_ghost[l < batched ? l : 0]];
    }
    const PairBatch e = evaluate_pairs(batch, disc, xi, constants);
    for (std::size_t l = 0; l < batched; ++l) {
      part.ghost_springs[batch_ghost[l]] = e.xi[l];
      gathered[batch[l].j].force -= Vec2{e.fi_x[l], e.fi_y[l]};
      gathered[batch[l].j].torque += e.tj[l];
    }
    batched = 0;
  };
  for (std::size_t g = 0; g < part.ghost_pairs.size(); ++g) {
    const PairKey& k = key[part.ghost_pairs[g]];
    if (!touches(k, disc[k.i], disc[k.j], box)) {
      part.ghost_springs[g] = 0;
      continue;
    }
    batch[batched] = k;
    batch_ghost[batched++] = g;
    if (batched == 4) apply_ghosts();
  }
  if (batched > 0) apply_ghosts();

  // Tile by tile: the pairs of the tile's discs in two passes (a tile's
  // pairs stay in the L2 cache between them), then its discs, whose sums are
  // complete (a disc's other pairs are in earlier tiles or are ghosts).
  const Damping damping{settings_.drag_rate, settings_.local_damping, pass.kick};
  for (std::size_t tile_begin = begin; tile_begin < end;) {
    const std::size_t tile_end = std::min(end, (tile_begin / tile_discs + 1) * tile_discs);
    // Sums over the contacts: -(dx fx, dy fy), -(dx fy, dy fx), (overlap^2, xi^2), largest overlap.
    Vec2 stress_diagonal{0, 0}, stress_off_diagonal{0, 0}, squares{0, 0};
    double max_overlap = 0;
    // First pass, without branches (whether a pair touches is a coin toss
    // for the branch predictor): the touching pairs keep their spring and
    // are listed; the others lose it and their normal force. (Their stored
    // forces are left as they were: only contacts, pfn > 0, are read.)
    std::size_t touching = 0;
    for (std::int64_t p = row_[tile_begin]; p < row_[tile_end]; ++p) {
      const PairKey k = key[p];
      const bool touch = touches(k, disc[k.i], disc[k.j], box);
      contact[touching] = p;
      touching += touch;
      normal[p] = 0;
      spring[p] = kept_or_zero(spring[p], touch);
    }

    // Second pass, over the contacts in batches of four: forces, then both
    // discs' sums in pair order.
    for (std::size_t c = 0; c < touching; c += 4) {
      const std::size_t lanes = std::min<std::size_t>(4, touching - c);
      Vec4 xi;
      for (std::size_t l = 0; l < 4; ++l) {
        const std::int64_t p = contact[c + (l < lanes ? l : 0)];
        batch[l] = key[p];
        xi[l] = spring[p];
      }
      const PairBatch e = evaluate_pairs(batch, disc, xi, constants);
      for (std::size_t l = 0; l < lanes; ++l) {
        const std::int64_t p = contact[c + l];
        const PairKey& k = batch[l];
        const Vec2 fi{e.fi_x[l], e.fi_y[l]}, branch{e.branch_x[l], e.branch_y[l]};
        spring[p] = e.xi[l];
        out[p] = PairOutput{fi[0], fi[1], e.ti[l], e.tj[l]};
        normal[p] = e.fn[l];
        gathered[k.i].force += fi;
        gathered[k.i].torque += e.ti[l];
        if (static_cast<std::size_t>(k.j) < end) {
          gathered[k.j].force -= fi;
          gathered[k.j].torque += e.tj[l];
        }  // else j is in a later block, whose ghost of the pair acts on it
        stress_diagonal -= branch * fi;
        stress_off_diagonal -= branch * Vec2{fi[1], fi[0]};
        squares += Vec2{e.overlap[l], e.xi[l]} * Vec2{e.overlap[l], e.xi[l]};
        max_overlap = std::max(max_overlap, e.overlap[l]);
      }
    }

    // Third pass: damping and kick of the tile's discs.
    double kinetic = 0;
    for (std::size_t i = tile_begin; i < tile_end; ++i)
      kinetic += finish_disc(i, disc[i], gathered[i].force, gathered[i].torque, damping);
    Totals& t = tile_totals_[tile_begin / tile_discs].totals;
    t.sxx = stress_diagonal[0];
    t.syy = stress_diagonal[1];
    t.sxy = stress_off_diagonal[0];
    t.syx = stress_off_diagonal[1];
    t.kinetic = kinetic;
    t.elastic = 0.5 * (constants.law.kn * squares[0] + constants.law.kt * squares[1]);
    t.contacts = static_cast<long>(touching);
    t.max_overlap = max_overlap;
    tile_begin = tile_end;
  }
}

void Engine::sum_totals() {
  Totals sum;
  for (const auto& tile : tile_totals_) {
    const Totals& t = tile.totals;
    sum.sxx += t.sxx;
    sum.syy += t.syy;
    sum.sxy += t.sxy;
    sum.syx += t.syx;
    sum.kinetic += t.kinetic;
    sum.elastic += t.elastic;
    sum.contacts += t.contacts;
    sum.max_overlap = std::max(sum.max_overlap, t.max_overlap);
  }
  const double area = lx_ * ly_;
  sum.sxx /= area;
  sum.syy /= area;
  sum.sxy /= area;
  sum.syx /= area;
  totals_ = sum;
}

}  // namespace cellstress::solver
