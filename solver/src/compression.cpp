#include "cellstress/solver/compression.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <sstream>
#include <stdexcept>

namespace cellstress::solver {

std::string to_string(Phase phase) {
  switch (phase) {
    case Phase::disperse: return "disperse";
    case Phase::load: return "load";
    case Phase::hold: return "hold";
  }
  return "?";
}

std::string to_string(StopReason reason) {
  switch (reason) {
    case StopReason::running: return "running";
    case StopReason::stable: return "stable";
    case StopReason::max_steps: return "max-steps";
  }
  return "?";
}

namespace {

// Steps of loading at one rate, below the held band, after which the rate doubles.
constexpr long level_steps = 5000;

// Uniform double in [0, 1) from the top 53 bits: the same on every platform
// (std::uniform_real_distribution is implementation-defined).
double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

double mean_mass(const Params& p) {
  // <r^2> of radii uniform in [r_min, r_max]
  const double a = p.r_min, b = p.r_max;
  const double r2 = b > a ? (b * b * b - a * a * a) / (3 * (b - a)) : a * a;
  return p.density * M_PI * r2;
}

PolishOptions polish_options(const Params& p) {
  PolishOptions options;
  options.tolerance = p.polish_tolerance;
  options.max_iterations = p.polish_max_iterations;
  return options;
}

}  // namespace

EngineSettings engine_settings(const Params& p) {
  EngineSettings s;
  s.law.kn = p.kn;
  s.law.kt = p.kt();
  s.law.mu = p.mu;
  s.law.zeta = LinearCoulombLaw::zeta_from_restitution(p.restitution);
  s.dt = p.dt_fraction * contact_time(p.kn, p.r_min, p.density);
  s.skin = p.skin;
  s.density = p.density;
  s.drag_rate = p.drag * std::sqrt(p.kn / mean_mass(p));
  s.local_damping = p.local_damping;
  return s;
}

Compression::Compression(const Params& params) : params_(params) {
  validate(params_);
  std::mt19937_64 rng(params_.seed);
  const std::size_t n = static_cast<std::size_t>(params_.n_discs);
  std::vector<double> r(n), x(n), y(n);
  std::vector<std::int64_t> ids(n);
  double area = 0;
  for (std::size_t i = 0; i < n; ++i) {
    r[i] = params_.r_min + (params_.r_max - params_.r_min) * uniform01(rng);
    area += M_PI * r[i] * r[i];
  }
  const double side = std::sqrt(area / params_.phi0);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = side * uniform01(rng);
    y[i] = side * uniform01(rng);
  }
  std::iota(ids.begin(), ids.end(), std::int64_t{1});
  engine_.init(engine_settings(params_), side, side, std::move(x), std::move(y), std::move(r), std::move(ids));
}

Compression::Compression(const Params& params, const StartDiscs& start) : params_(params) {
  validate(params_);
  const std::size_t n = start.x.size();
  if (n == 0) throw std::invalid_argument("the start packing has no discs");
  if (!(start.lx > 0 && start.ly > 0)) throw std::invalid_argument("the start packing has no box");
  const double r_largest = *std::max_element(start.r.begin(), start.r.end());
  if (!(r_largest < std::min(start.lx, start.ly)))
    throw std::invalid_argument("the start packing has a disc of radius " + std::to_string(r_largest) +
                                ", not smaller than the box");
  params_.n_discs = static_cast<long>(n);
  const double r_min = *std::min_element(start.r.begin(), start.r.end());
  if (r_min < params_.r_min) params_.r_min = r_min;  // the timestep follows the smallest disc
  params_.r_max = std::max(params_.r_max, *std::max_element(start.r.begin(), start.r.end()));
  engine_.init(engine_settings(params_), start.lx, start.ly, start.x, start.y, start.r, start.id);
  if (!start.vx.empty()) {
    // init sorted the discs: put the velocities where their discs went
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return start.id[a] < start.id[b]; });
    std::vector<double> vx(n), vy(n), omega(n);
    for (std::size_t k = 0; k < n; ++k) {
      const auto it = std::lower_bound(order.begin(), order.end(), engine_.id()[k],
                                       [&](std::size_t a, std::int64_t v) { return start.id[a] < v; });
      const std::size_t src = *it;
      vx[k] = start.vx[src];
      vy[k] = start.vy[src];
      omega[k] = start.omega.empty() ? 0.0 : start.omega[src];
    }
    engine_.set_velocities(std::move(vx), std::move(vy), std::move(omega));
  }
}

Compression::Compression(const Params& params, Engine engine, CompressionState state)
    : params_(params), engine_(std::move(engine)), state_(std::move(state)) {
  validate(params_);
}

double Compression::phi() const {
  double a = 0;
  for (double ri : engine_.r()) a += M_PI * ri * ri;
  return a / (engine_.lx() * engine_.ly());
}
double Compression::pressure() const { return 0.5 * (engine_.totals().sxx + engine_.totals().syy); }
double Compression::driven_stress() const {
  return params_.protocol == Protocol::iso ? pressure() : engine_.totals().syy;
}
double Compression::ek_per_disc() const { return engine_.totals().kinetic / static_cast<double>(engine_.size()); }
double Compression::ek_threshold() const { return params_.ek_over_kn * params_.kn; }
double Compression::ek_to_elastic() const {
  return engine_.totals().elastic > 0 ? engine_.totals().kinetic / engine_.totals().elastic : INFINITY;
}
double Compression::inertial_number() const {
  const double s = driven_stress();
  return s > 0 ? std::fabs(state_.strain_rate) * 2 * std::sqrt(params_.density / s) : INFINITY;
}
double Compression::mean_contacts() const {
  return 2.0 * static_cast<double>(engine_.totals().contacts) / static_cast<double>(engine_.size());
}

void Compression::control() {
  const double sigma_c = params_.sigma_c();
  const double s = driven_stress();
  const double rate_c = params_.inertial_number * std::sqrt(sigma_c / params_.density) / 2;
  const double rate_gas = std::max(rate_c, params_.max_strain_per_step / dt());
  if (state_.rate_level == 0) state_.rate_level = rate_gas;
  // Near the target the loading rate tapers to rate_c: rate_c Sigma_c / S,
  // capped by the current level.
  const double tapered = s > 0 ? std::clamp(rate_c * sigma_c / s, rate_c, state_.rate_level) : state_.rate_level;
  const double loading = params_.strain_rate > 0 ? params_.strain_rate : tapered;
  switch (state_.phase) {
    case Phase::disperse:
      state_.strain_rate = 0;
      if (s < sigma_c) state_.phase = Phase::load;
      break;
    case Phase::load:
      state_.strain_rate = loading;
      if (s >= sigma_c) {
        state_.inertial_at_load_end = inertial_number();
        state_.phase = Phase::hold;
        state_.strain_rate = 0;
      }
      break;
    case Phase::hold: {
      // Servo: box still inside the band; above it unload at the
      // quasi-static rate; below it the packing was not jammed at the rate
      // that brought it there: load again, four times slower.
      const double error = params_.hold_target - s / sigma_c;
      const bool was_loading = state_.strain_rate > 0;
      if (std::fabs(error) < params_.hold_band) {
        if (was_loading) state_.inertial_at_load_end = inertial_number();
        state_.strain_rate = 0;
      } else if (error > 0) {
        if (!was_loading && s < 0.5 * sigma_c) {
          state_.rate_level = std::max(rate_c, 0.25 * state_.rate_level);
          state_.steps_at_level = 0;
        } else if (!was_loading) {
          state_.steps_at_level = 0;
        } else if (++state_.steps_at_level >= level_steps) {
          // Loading for long without meeting the band: the packing is not
          // near jamming any more, speed up again.
          state_.rate_level = std::min(rate_gas, 2 * state_.rate_level);
          state_.steps_at_level = 0;
        }
        state_.strain_rate = params_.strain_rate > 0 ? params_.strain_rate
                                                     : std::clamp(rate_c * sigma_c / s, rate_c, state_.rate_level);
      } else {
        state_.strain_rate = rate_c * std::max(error / params_.hold_band, -1.0);
      }
      break;
    }
  }
  check_stop();
}

bool Compression::in_hold_band() const {
  const double s = driven_stress() / params_.sigma_c();
  return s >= 1 && std::fabs(params_.hold_target - s) < params_.hold_band;
}

long Compression::confirm_steps() const {
  const double sound_speed = 2 * std::sqrt(params_.kn / mean_mass(params_));
  const double crossing = std::max(engine_.lx(), engine_.ly()) / sound_speed;
  return std::max(1L, static_cast<long>(std::ceil(params_.confirm_crossings * crossing / dt())));
}

bool Compression::try_polish(bool at_rest) {
  Engine before = engine_;
  PolishOptions options = polish_options(params_);
  // A series of windows at rest after a failed polish: a packing settling
  // towards an equilibrium has a static residual that falls from window to
  // window (about 2x per window at iso mu 0.5, N = 5,000, where the polish
  // converged 6-8 windows after a first failure). A failed polish costs
  // far more than a window (10 s at N = 5,000, 100 s at N = 50,000, against
  // 0.7 s and 22 s), so the next polish runs only once the residual has
  // fallen 4x below that of the last one that ran; in between the window
  // only measures the residual (one force evaluation). A growing residual
  // means something is moving away from equilibrium (a disc slipping out
  // of place while the mean Ek is still below the threshold): the count
  // starts again from that residual.
  constexpr double settled_factor = 4;
  const bool series = at_rest && state_.windows_at_rest > 0;
  const PolishReport previous = state_.last_polish;
  if (series) options.skip_above = previous.before.force / settled_factor;
  const PolishReport report = polish_equilibrium(engine_, options);
  const bool ran = !(report.before.force > options.skip_above);
  if (ran) {
    ++state_.polish_attempts;
    state_.last_polish = report;
    if (report.converged && driven_stress() >= params_.sigma_c()) return true;
  }
  engine_ = std::move(before);
  state_.next_polish_step = state_.step + confirm_steps();
  if (at_rest) {
    const bool grew = series && report.before.force > previous.before.force;
    if (grew) state_.last_polish = report;  // the residual to fall from, the polish not run
    state_.windows_at_rest = series && !grew ? state_.windows_at_rest + 1 : 1;
  }
  return false;
}

PolishReport Compression::polish_only(std::vector<double> springs) {
  if (!springs.empty()) engine_.set_springs(std::move(springs));
  const PolishReport report = polish_equilibrium(engine_, polish_options(params_));
  ++state_.polish_attempts;
  state_.last_polish = report;
  if (report.converged && driven_stress() >= params_.sigma_c()) state_.stop_reason = StopReason::stable;
  return report;
}

void Compression::check_stop() {
  const bool loaded = state_.phase == Phase::hold && driven_stress() >= params_.sigma_c();
  const bool resting = ek_per_disc() < ek_threshold();
  if (!resting) state_.windows_at_rest = 0;
  if (!params_.polish) {
    if (loaded && resting) state_.stop_reason = StopReason::stable;
  } else if (state_.confirm_until >= 0) {
    if (!resting || !in_hold_band()) {
      // The polished state did not stay at rest: back to the dynamics.
      state_.confirm_until = -1;
      ++state_.failed_confirmations;
      state_.next_polish_step = state_.step + confirm_steps();
    } else if (state_.step >= state_.confirm_until) {
      state_.confirm_until = -1;
      if (try_polish(false)) state_.stop_reason = StopReason::stable;
    }
  } else if (loaded && state_.step >= state_.next_polish_step) {
    const bool early = params_.polish_at_ek_over_kn > 0 && ek_per_disc() < params_.polish_at_ek_over_kn * params_.kn;
    if (resting) {
      if (try_polish(true) || state_.windows_at_rest >= params_.polish_attempts_at_rest)
        state_.stop_reason = StopReason::stable;
    } else if (early && in_hold_band() && try_polish(false)) {
      state_.confirm_until = state_.step + confirm_steps();
    }
  }
  if (!done() && params_.max_steps > 0 && state_.step >= params_.max_steps) state_.stop_reason = StopReason::max_steps;
}

void Compression::set_max_steps(long max_steps) {
  params_.max_steps = max_steps;
  validate(params_);
  if (state_.stop_reason == StopReason::max_steps && (max_steps == 0 || state_.step < max_steps))
    state_.stop_reason = StopReason::running;
}

NonFiniteState::NonFiniteState(long at_step, const std::string& cause)
    : std::runtime_error("step " + std::to_string(at_step) + ": the state is not finite: " + cause), step(at_step) {}

void Compression::check_finite() const {
  const Totals& t = engine_.totals();
  const auto text = [](double v) {
    std::ostringstream s;
    s << v;
    return s.str();
  };
  std::string cause;
  if (!std::isfinite(engine_.lx()) || !std::isfinite(engine_.ly()))
    cause = "the box is " + text(engine_.lx()) + " x " + text(engine_.ly());
  else if (!std::isfinite(t.kinetic))
    cause = "the kinetic energy is " + text(t.kinetic);
  else if (!std::isfinite(t.elastic))
    cause = "the elastic energy is " + text(t.elastic);
  else if (!std::isfinite(t.sxx) || !std::isfinite(t.syy) || !std::isfinite(t.sxy) || !std::isfinite(t.syx))
    cause = "the stress is (" + text(t.sxx) + ", " + text(t.sxy) + ", " + text(t.syy) + ")";
  else
    return;
  const auto& x = engine_.x();
  const auto& y = engine_.y();
  const auto& vx = engine_.vx();
  const auto& vy = engine_.vy();
  for (std::size_t k = 0; k < engine_.size(); ++k)
    if (!std::isfinite(x[k]) || !std::isfinite(y[k]) || !std::isfinite(vx[k]) || !std::isfinite(vy[k])) {
      cause += "; disc " + std::to_string(engine_.id()[k]) + " is at (" + text(x[k]) + ", " + text(y[k]) +
               ") with velocity (" + text(vx[k]) + ", " + text(vy[k]) + ")";
      break;
    }
  throw NonFiniteState(state_.step, cause);
}

bool Compression::advance() {
  if (state_.step == 0 && state_.phase == Phase::disperse && state_.rate_level == 0) control();
  if (done()) return false;
  const double scale = 1 - state_.strain_rate * dt();
  engine_.step(params_.protocol == Protocol::iso ? scale : 1.0, scale);
  ++state_.step;
  check_finite();
  control();
  return !done();
}

}  // namespace cellstress::solver
