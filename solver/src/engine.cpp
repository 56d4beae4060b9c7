#include "cellstress/solver/engine.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <numeric>
#include <stdexcept>

namespace cellstress::solver {
namespace {

// Below this many discs a parallel region costs more than it saves.
constexpr std::size_t parallel_threshold = 2048;

// Pairs of one chunk of the pair loop: what its two passes touch (key,
// spring, outputs, about 90 bytes a pair) stays in a 512 KiB L2 cache.
constexpr std::int64_t pair_chunk = 2048;

// Threads of the parallel regions (one block of discs each).
int team_size(std::size_t n) { return n >= parallel_threshold ? omp_get_max_threads() : 1; }

using Vec2 = double __attribute__((vector_size(16)));
double dot(Vec2 a, Vec2 b) {
  const Vec2 p = a * b;
  return p[0] + p[1];
}
// The tangent t = (-ny, nx) of a normal n.
Vec2 perpendicular(Vec2 n) { return Vec2{-n[1], n[0]}; }

// v if keep, else +0, without a branch.
double kept_or_zero(double v, bool keep) {
  std::uint64_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  bits &= -static_cast<std::uint64_t>(keep);
  std::memcpy(&v, &bits, sizeof v);
  return v;
}

// Wraps v into [0, l) and returns the number of box lengths removed.
int wrap(double& v, double l) {
  const double k = std::floor(v / l);
  v -= k * l;
  if (v >= l) v -= l;  // round-off just below l
  if (v < 0) v = 0;
  return static_cast<int>(k);
}

template <class T>
void permute(std::vector<T>& a, const std::vector<std::size_t>& order) {
  std::vector<T> out(a.size());
  for (std::size_t k = 0; k < order.size(); ++k) out[k] = a[order[k]];
  a.swap(out);
}

struct HistoryItem {
  std::int64_t i, j;
  int sx, sy;
  double xi;
};

// A pair is stored once: from the lower index, and for a disc touching its
// own image with the shift pointing to +x (or +y when sx == 0).
void canonicalize(HistoryItem& h) {
  if (h.i > h.j || (h.i == h.j && (h.sx < 0 || (h.sx == 0 && h.sy < 0)))) {
    std::swap(h.i, h.j);  // the spring elongation is symmetric under the swap
    h.sx = -h.sx;
    h.sy = -h.sy;
  }
}

}  // namespace

double contact_time(double kn, double r_min, double density) {
  const double m_min = density * M_PI * r_min * r_min;
  return M_PI * std::sqrt(0.5 * m_min / kn);
}

void Engine::init(const EngineSettings& s, double box_x, double box_y, std::vector<double> x0, std::vector<double> y0,
                  std::vector<double> r0, std::vector<std::int64_t> ids) {
  settings = s;
  lx = box_x;
  ly = box_y;
  x = std::move(x0);
  y = std::move(y0);
  r = std::move(r0);
  id = std::move(ids);
  const std::size_t n = x.size();
  if (y.size() != n || r.size() != n || id.size() != n) throw std::invalid_argument("Engine::init: array sizes differ");
  vx.assign(n, 0);
  vy.assign(n, 0);
  omega.assign(n, 0);
  fx.assign(n, 0);
  fy.assign(n, 0);
  torque.assign(n, 0);
  mass.resize(n);
  inertia.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    mass[i] = s.density * M_PI * r[i] * r[i];
    inertia[i] = 0.5 * mass[i] * r[i] * r[i];
  }
  r_max_ = n ? *std::max_element(r.begin(), r.end()) : 0;
  row.assign(n + 1, 0);
  rebuild();
  compute_forces(1, 1, 0);
}

void Engine::derive_constants() {
  const std::size_t n = size();
  disc_masses_.resize(n);
  for (std::size_t i = 0; i < n; ++i) disc_masses_[i] = {mass[i], inertia[i]};
  pair_key_.resize(pair_count());
  for (std::size_t i = 0; i < n; ++i)
    for (std::int64_t p = row[i]; p < row[i + 1]; ++p) {
      const double mj = mass[pj[p]];
      const double gamma_n = settings.law.normal_dashpot(mass[i] * mj / (mass[i] + mj));
      pair_key_[p] = PairKey{{static_cast<double>(psx[p]), static_cast<double>(psy[p])}, gamma_n,
                             static_cast<std::int32_t>(i), pj[p]};
    }
  disc_view_.resize(n);
  disc_sum_.resize(n);
  mirror_discs(0, n);
  blocks_valid_ = false;
}

void Engine::mirror_discs(std::size_t begin, std::size_t end) {
  for (std::size_t i = begin; i < end; ++i)
    disc_view_[i] = DiscView{{x[i], y[i]}, {vx[i], vy[i]}, omega[i], r[i], 1 / mass[i], 1 / inertia[i]};
}

void Engine::prepare_blocks(int blocks) {
  if (blocks_valid_ && parts_.size() == static_cast<std::size_t>(blocks)) return;
  const std::size_t n = size();
  // Work of the discs before i: their pairs plus one unit per disc (drift and kick).
  auto work_before = [&](std::size_t i) { return static_cast<double>(row[i]) + static_cast<double>(i); };
  block_begin_.assign(blocks + 1, n);
  block_begin_[0] = 0;
  for (int b = 1; b < blocks; ++b) {
    const double goal = work_before(n) * b / blocks;
    std::size_t lo = block_begin_[b - 1], hi = n;  // first i with work_before(i) >= goal
    while (lo < hi) {
      const std::size_t mid = lo + (hi - lo) / 2;
      if (work_before(mid) < goal)
        lo = mid + 1;
      else
        hi = mid;
    }
    block_begin_[b] = lo;
  }
  deferred_disc_.assign(n, 0);
  for (int b = 1; b < blocks; ++b) {
    const std::int64_t own_pairs_begin = row[block_begin_[b]];
    for (std::size_t i = block_begin_[b]; i < block_begin_[b + 1]; ++i)
      deferred_disc_[i] = col[i] < col[i + 1] && col_pair[col[i]] < own_pairs_begin;
  }
  parts_.resize(blocks);
  for (int b = 0; b < blocks; ++b)
    parts_[b].contacts.resize(static_cast<std::size_t>(
        std::min<std::int64_t>(pair_chunk, row[block_begin_[b + 1]] - row[block_begin_[b]])) + 1);
  blocks_valid_ = true;
}

bool Engine::skin_used_up(double max_d2, double box_x, double box_y) const {
  const double s_min = std::min({box_x / lx_ref, box_y / ly_ref, 1.0});
  const double s_max = std::max({box_x / lx_ref, box_y / ly_ref, 1.0});
  const double affine = std::max(1 - s_min, s_max - 1) * (2 * r_max_ + settings.skin);
  return 2 * std::sqrt(max_d2) + affine >= settings.skin;
}

std::vector<std::int32_t> Engine::pair_first() const {
  std::vector<std::int32_t> first(pair_count());
  for (std::size_t i = 0; i < size(); ++i)
    for (std::int64_t p = row[i]; p < row[i + 1]; ++p) first[p] = static_cast<std::int32_t>(i);
  return first;
}

void Engine::rebuild() {
  const std::size_t n = size();
  // Springs to carry over, in terms of the discs' identities.
  std::vector<HistoryItem> history;
  for (std::size_t i = 0; i + 1 < row.size(); ++i)
    for (std::int64_t p = row[i]; p < row[i + 1]; ++p)
      if (pxi[p] != 0) history.push_back({static_cast<std::int64_t>(i), pj[p], psx[p], psy[p], pxi[p]});

  std::vector<int> wx(n), wy(n);
  for (std::size_t i = 0; i < n; ++i) {
    wx[i] = wrap(x[i], lx);
    wy[i] = wrap(y[i], ly);
  }
  for (auto& h : history) {
    h.sx += wx[h.j] - wx[h.i];
    h.sy += wy[h.j] - wy[h.i];
  }

  // Cell order: counting sort by cell (stable, so a sorted state stays as it is).
  const double cut = 2 * r_max_ + settings.skin;
  const int ncx = std::max(1, static_cast<int>(lx / cut)), ncy = std::max(1, static_cast<int>(ly / cut));
  std::vector<int> cell(n);
  for (std::size_t i = 0; i < n; ++i) {
    const int cx = std::min(ncx - 1, static_cast<int>(x[i] / lx * ncx));
    const int cy = std::min(ncy - 1, static_cast<int>(y[i] / ly * ncy));
    cell[i] = cy * ncx + cx;
  }
  std::vector<std::size_t> cell_start(static_cast<std::size_t>(ncx) * ncy + 1, 0);
  for (int c : cell) ++cell_start[c + 1];
  std::partial_sum(cell_start.begin(), cell_start.end(), cell_start.begin());
  std::vector<std::size_t> order(n);
  {
    std::vector<std::size_t> fill(cell_start.begin(), cell_start.end() - 1);
    for (std::size_t i = 0; i < n; ++i) order[fill[cell[i]]++] = i;
  }
  std::vector<std::int64_t> new_index(n);
  for (std::size_t k = 0; k < n; ++k) new_index[order[k]] = static_cast<std::int64_t>(k);
  for (auto* a : {&x, &y, &vx, &vy, &omega, &r, &fx, &fy, &torque, &mass, &inertia}) permute(*a, order);
  permute(id, order);
  for (auto& h : history) {
    h.i = new_index[h.i];
    h.j = new_index[h.j];
    canonicalize(h);
  }

  build_pairs();

  pxi.assign(pair_count(), 0);
  for (const auto& h : history) {
    for (std::int64_t p = row[h.i]; p < row[h.i + 1]; ++p) {
      if (pj[p] == h.j && psx[p] == h.sx && psy[p] == h.sy) {
        pxi[p] = h.xi;
        break;
      }
    }
  }
  const std::size_t np = pair_count();
  pout.assign(np, PairOutput{});
  pfn.assign(np, 0);
  rebuild_columns();
  derive_constants();
  x_ref = x;
  y_ref = y;
  lx_ref = lx;
  ly_ref = ly;
  ++rebuilds;
}

void Engine::build_pairs() {
  const std::size_t n = size();
  const double skin = settings.skin;
  const double cut = 2 * r_max_ + skin;
  const int ncx = std::max(1, static_cast<int>(lx / cut)), ncy = std::max(1, static_cast<int>(ly / cut));
  // With three cells or more per side every pair has at most one image in
  // range and cells give it; a smaller box is searched over all images.
  const bool use_cells = ncx >= 3 && ncy >= 3;
  std::vector<std::size_t> cell_start;
  if (use_cells) {
    cell_start.assign(static_cast<std::size_t>(ncx) * ncy + 1, 0);
    for (std::size_t i = 0; i < n; ++i) {
      const int cx = std::min(ncx - 1, static_cast<int>(x[i] / lx * ncx));
      const int cy = std::min(ncy - 1, static_cast<int>(y[i] / ly * ncy));
      ++cell_start[cy * ncx + cx + 1];
    }
    std::partial_sum(cell_start.begin(), cell_start.end(), cell_start.begin());
  }
  const int kx = static_cast<int>(std::ceil(cut / lx)) + 1, ky = static_cast<int>(std::ceil(cut / ly)) + 1;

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
      const double dx = x[j] + sx * lx - x[i], dy = y[j] + sy * ly - y[i];
      const double c = r[i] + r[j] + skin;
      if (dx * dx + dy * dy < c * c) {
        lj.push_back(static_cast<std::int32_t>(j));
        lsx.push_back(static_cast<std::int8_t>(sx));
        lsy.push_back(static_cast<std::int8_t>(sy));
        return 1;
      }
      return 0;
    };
    for (std::size_t i = begin; i < end; ++i) {
      std::int64_t c = 0;
      if (use_cells) {
        const int cx = std::min(ncx - 1, static_cast<int>(x[i] / lx * ncx));
        const int cy = std::min(ncy - 1, static_cast<int>(y[i] / ly * ncy));
        for (int oy = -1; oy <= 1; ++oy) {
          int ny = cy + oy, sy = 0;
          if (ny < 0) ny += ncy, sy = -1;
          if (ny >= ncy) ny -= ncy, sy = 1;
          for (int ox = -1; ox <= 1; ++ox) {
            int nx = cx + ox, sx = 0;
            if (nx < 0) nx += ncx, sx = -1;
            if (nx >= ncx) nx -= ncx, sx = 1;
            const std::size_t cc = static_cast<std::size_t>(ny) * ncx + nx;
            for (std::size_t j = std::max(cell_start[cc], i + 1); j < cell_start[cc + 1]; ++j) c += consider(i, j, sx, sy);
          }
        }
      } else {
        for (std::size_t j = i; j < n; ++j)
          for (int sy = -ky; sy <= ky; ++sy)
            for (int sx = -kx; sx <= kx; ++sx) {
              if (j == i && (sx < 0 || (sx == 0 && sy <= 0))) continue;  // each self-image once
              c += consider(i, j, sx, sy);
            }
      }
      count[i + 1] = c;
    }
  }
  row.assign(n + 1, 0);
  std::partial_sum(count.begin(), count.end(), row.begin());
  pj.clear();
  psx.clear();
  psy.clear();
  for (int t = 0; t < nthreads; ++t) {
    pj.insert(pj.end(), part_j[t].begin(), part_j[t].end());
    psx.insert(psx.end(), part_sx[t].begin(), part_sx[t].end());
    psy.insert(psy.end(), part_sy[t].begin(), part_sy[t].end());
  }
}

void Engine::restore_derived() {
  r_max_ = size() ? *std::max_element(r.begin(), r.end()) : 0;
  rebuild_columns();
  derive_constants();
}

void Engine::rebuild_columns() {
  const std::size_t n = size();
  col.assign(n + 1, 0);
  for (auto j : pj) ++col[j + 1];
  std::partial_sum(col.begin(), col.end(), col.begin());
  col_pair.assign(pj.size(), 0);
  std::vector<std::int64_t> fill(col.begin(), col.end() - 1);
  for (std::size_t p = 0; p < pj.size(); ++p) col_pair[fill[pj[p]]++] = static_cast<std::int64_t>(p);
}

void Engine::step(double scale_x, double scale_y) {
  const int threads = team_size(size());
  prepare_blocks(threads);
  // Affine image of the reference positions after this step's box change.
  const double ax = lx * scale_x / lx_ref, ay = ly * scale_y / ly_ref;
  const double box_x = lx * scale_x, box_y = ly * scale_y;
  const ForcePass pass{(scale_x - 1) / scale_x, (scale_y - 1) / scale_y, 0.5 * settings.dt, box_x, box_y};
#pragma omp parallel num_threads(threads) if (threads > 1)
  {
    for (std::size_t b = omp_get_thread_num(); b < parts_.size(); b += omp_get_num_threads())
      drift_block(b, scale_x, scale_y, ax, ay);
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
        lx = box_x;
        ly = box_y;
        rebuild();
        prepare_blocks(threads);
      }
    }
    for (std::size_t b = omp_get_thread_num(); b < parts_.size(); b += omp_get_num_threads()) pair_block(b, pass);
  }
  lx = box_x;
  ly = box_y;
  finish_deferred(pass);
}

void Engine::compute_forces(double scale_x, double scale_y, double kick) {
  const int threads = team_size(size());
  prepare_blocks(threads);
  const ForcePass pass{(scale_x - 1) / scale_x, (scale_y - 1) / scale_y, kick, lx, ly};
  mirror_discs(0, size());  // positions or velocities may have been set from outside
#pragma omp parallel num_threads(threads) if (threads > 1)
  for (std::size_t b = omp_get_thread_num(); b < parts_.size(); b += omp_get_num_threads()) pair_block(b, pass);
  finish_deferred(pass);
}

__attribute__((target_clones("avx2", "default")))
void Engine::drift_block(std::size_t b, double scale_x, double scale_y, double ax, double ay) {
  const double dt = settings.dt, half = 0.5 * dt;
  double max_d2 = 0;  // largest squared non-affine displacement since the rebuild
  for (std::size_t i = block_begin_[b]; i < block_begin_[b + 1]; ++i) {
    DiscView& view = disc_view_[i];  // radius and inverse masses stay
    const double wx = vx[i] += fx[i] * half * view.inv_mass;
    const double wy = vy[i] += fy[i] * half * view.inv_mass;
    const double w = omega[i] += torque[i] * half * view.inv_inertia;
    const double px = x[i] = (x[i] + wx * dt) * scale_x;
    const double py = y[i] = (y[i] + wy * dt) * scale_y;
    view.position = Vec2{px, py};
    view.velocity = Vec2{wx, wy};
    view.omega = w;
    const double dx = px - x_ref[i] * ax, dy = py - y_ref[i] * ay;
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
  fx[i] = F[0];
  fy[i] = F[1];
  torque[i] = T;
  const Vec2 v = di.velocity + F * kick * di.inv_mass;
  const double w = di.omega + T * kick * di.inv_inertia;
  vx[i] = v[0];
  vy[i] = v[1];
  omega[i] = w;
  return 0.5 * (c.mass * dot(v, v) + c.inertia * w * w);
}

__attribute__((target_clones("avx2", "default")))
void Engine::pair_block(std::size_t b, const ForcePass& pass) {
  const std::size_t begin = block_begin_[b], end = block_begin_[b + 1];
  const DiscView* disc = disc_view_.data();
  const PairKey* key = pair_key_.data();
  DiscSum* gathered = disc_sum_.data();
  double* spring = pxi.data();
  double* normal = pfn.data();
  PairOutput* out = pout.data();
  BlockPart& part = parts_[b];
  std::int64_t* contact = part.contacts.data();
  const LinearCoulombLaw law = settings.law;
  const double dt = settings.dt, tangential_ratio = law.tangential_dashpot_ratio();
  const Vec2 box{pass.box_x, pass.box_y}, affine{pass.ex, pass.ey};

  // The block's pairs go in chunks that stay in the L2 cache between the
  // first pass and the second; the contacts still come in pair order, so
  // the sums are the same bits as in one sweep.
  for (std::size_t i = begin; i < end; ++i) gathered[i] = DiscSum{};
  // Sums over the contacts: -(dx fx, dy fy), -(dx fy, dy fx), (overlap^2, xi^2), largest overlap.
  Vec2 stress_diagonal{0, 0}, stress_off_diagonal{0, 0}, squares{0, 0};
  double max_overlap = 0;
  long contacts = 0;
  for (std::int64_t chunk_begin = row[begin]; chunk_begin < row[end]; chunk_begin += pair_chunk) {
    const std::int64_t chunk_end = std::min(chunk_begin + pair_chunk, row[end]);
    // First pass, without branches (whether a pair touches is a coin toss
    // for the branch predictor): the touching pairs keep their spring and
    // are listed; the others lose it and their normal force. (Their stored
    // forces are left as they were: only contacts, pfn > 0, are read.)
    std::size_t touching = 0;
    for (std::int64_t p = chunk_begin; p < chunk_end; ++p) {
      const PairKey k = key[p];
      const DiscView& di = disc[k.i];
      const DiscView& dj = disc[k.j];
      const Vec2 d = dj.position + k.shift * box - di.position;
      const double rsum = di.r + dj.r, d2 = dot(d, d);
      const bool touches = d2 < rsum * rsum;
      contact[touching] = p;
      touching += touches;
      normal[p] = 0;
      spring[p] = kept_or_zero(spring[p], touches);
    }
    contacts += static_cast<long>(touching);

    // Second pass, over the chunk's contacts in pair order: forces, both discs' sums.
    for (std::size_t c = 0; c < touching; ++c) {
      const std::int64_t p = contact[c];
      const PairKey k = key[p];
      const DiscView& di = disc[k.i];
      const DiscView& dj = disc[k.j];
      const Vec2 d = dj.position + k.shift * box - di.position;
      const double dist = std::sqrt(dot(d, d));
      const Vec2 n = d * (1 / dist), t = perpendicular(n);
      const double overlap = di.r + dj.r - dist;
      const double ai = di.r - 0.5 * overlap, aj = dj.r - 0.5 * overlap;
      const Vec2 dv = di.velocity - dj.velocity;
      PairMotion motion;
      motion.overlap = overlap;
      motion.vn = dot(dv, n);
      motion.vt = dot(dv, t) + di.omega * ai + dj.omega * aj;
      motion.gamma_n = k.gamma_n;
      motion.gamma_t = k.gamma_n * tangential_ratio;
      const double affine_t = -dot(affine * d, t);
      double xi_p = spring[p];
      const PairForce f = law.evaluate(motion, xi_p, dt, affine_t);
      spring[p] = xi_p;
      const Vec2 fi = f.ft * t - f.fn * n;  // on i; on j: -fi
      const double ti = ai * f.ft, tj = aj * f.ft;
      out[p] = PairOutput{fi[0], fi[1], ti, tj};
      normal[p] = f.fn;
      gathered[k.i].force += fi;
      gathered[k.i].torque += ti;
      if (static_cast<std::size_t>(k.j) < end) {
        gathered[k.j].force -= fi;
        gathered[k.j].torque += tj;
      }  // else j is in a later block, which takes the pair from pout
      stress_diagonal -= d * fi;
      stress_off_diagonal -= d * Vec2{fi[1], fi[0]};
      squares += Vec2{overlap, xi_p} * Vec2{overlap, xi_p};
      max_overlap = std::max(max_overlap, overlap);
    }
  }

  // Third pass: damping and kick of every disc whose sum is complete.
  part.deferred.clear();
  double kinetic = 0;
  const Damping damping{settings.drag_rate, settings.local_damping, pass.kick};
  for (std::size_t i = begin; i < end; ++i) {
    if (deferred_disc_[i]) {  // finished after all blocks
      part.deferred.push_back(static_cast<std::int32_t>(i));
      continue;
    }
    kinetic += finish_disc(i, disc[i], gathered[i].force, gathered[i].torque, damping);
  }
  Totals& t = part.totals;
  t.sxx = stress_diagonal[0];
  t.syy = stress_diagonal[1];
  t.sxy = stress_off_diagonal[0];
  t.syx = stress_off_diagonal[1];
  t.kinetic = kinetic;
  t.elastic = 0.5 * (law.kn * squares[0] + law.kt * squares[1]);
  t.contacts = contacts;
  t.max_overlap = max_overlap;
}

void Engine::finish_deferred(const ForcePass& pass) {
  // One thread, after every pair loop: few discs (bands along the block
  // boundaries and along the periodic boundary in y), not worth a barrier.
  const Damping damping{settings.drag_rate, settings.local_damping, pass.kick};
  for (std::size_t b = 0; b < parts_.size(); ++b) {
    BlockPart& part = parts_[b];
    const std::int64_t own_pairs_begin = row[block_begin_[b]];
    for (const std::size_t j : part.deferred) {
      Vec2 F = disc_sum_[j].force;
      double T = disc_sum_[j].torque;
      for (std::int64_t q = col[j]; q < col[j + 1] && col_pair[q] < own_pairs_begin; ++q) {
        if (!(pfn[col_pair[q]] > 0)) continue;  // not a contact: its stored forces are old
        const PairOutput& o = pout[col_pair[q]];
        F -= Vec2{o.fx, o.fy};
        T += o.tj;
      }
      part.totals.kinetic += finish_disc(j, disc_view_[j], F, T, damping);
    }
  }
  sum_totals();
}

void Engine::sum_totals() {
  Totals sum;
  for (const auto& part : parts_) {
    const Totals& t = part.totals;
    sum.sxx += t.sxx;
    sum.syy += t.syy;
    sum.sxy += t.sxy;
    sum.syx += t.syx;
    sum.kinetic += t.kinetic;
    sum.elastic += t.elastic;
    sum.contacts += t.contacts;
    sum.max_overlap = std::max(sum.max_overlap, t.max_overlap);
  }
  const double area = lx * ly;
  sum.sxx /= area;
  sum.syy /= area;
  sum.sxy /= area;
  sum.syx /= area;
  totals = sum;
}

}  // namespace cellstress::solver
